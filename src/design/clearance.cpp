#include "design/clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_distance.h"

namespace skinbot::design {

MatX3 sampleSurface(const TriMesh& mesh, double spacing_m) {
  if (!(spacing_m > 0)) throwBadInput("sampleSurface: spacing must be > 0");
  std::vector<Vec3> pts;
  pts.reserve(static_cast<size_t>(mesh.numVertices() + mesh.numFaces()));
  for (int v = 0; v < mesh.numVertices(); ++v) pts.emplace_back(mesh.V.row(v));
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const Vec3 a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)),
               c = mesh.V.row(mesh.F(f, 2));
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = static_cast<int>(std::ceil(longest / spacing_m));
    if (n <= 1) continue;
    // Interior and edge points of the barycentric grid (corners are the vertices above).
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const int k = n - i - j;
        if ((i == n) || (j == n) || (k == n)) continue;
        pts.push_back((i * a + j * b + k * c) / n);
      }
  }
  MatX3 P(static_cast<Eigen::Index>(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = pts[i];
  return P;
}

ClearanceReport skeletonClearance(const TriMesh& hollow, const std::vector<NamedPart>& parts,
                                  double required_m, double spacing_m) {
  if (!(required_m >= 0)) throwBadInput("skeleton clearance: the required clearance must be >= 0");
  const mesh::MeshReport rep = mesh::checkMesh(hollow);
  if (!rep.closed())
    throwBadInput("skeleton clearance: the skin's inner surface is not closed (" +
                  std::to_string(rep.boundary_edges) + " boundary edges)");
  const mesh::MeshDistance dist(hollow);
  ClearanceReport out;
  out.required_m = required_m;
  out.min_clearance_m = std::numeric_limits<double>::infinity();
  for (const NamedPart& part : parts) {
    if (part.mesh.numVertices() == 0 || part.mesh.numFaces() == 0)
      throwBadInput("skeleton clearance: part '" + part.name + "' has no surface");
    const MatX3 P = sampleSurface(part.mesh, spacing_m);
    const VecX d = dist.signedDistances(P);  // < 0 inside the hollow
    Eigen::Index worst = 0;
    const double dmax = d.maxCoeff(&worst);
    ClearanceReport::PartClearance pc;
    pc.name = part.name;
    pc.link = part.link;
    pc.min_clearance_m = -dmax;
    pc.p_W = P.row(worst);
    pc.samples = static_cast<int>(P.rows());
    if (pc.min_clearance_m < out.min_clearance_m) {
      out.min_clearance_m = pc.min_clearance_m;
      out.worst_part = static_cast<int>(out.parts.size());
    }
    out.parts.push_back(pc);
  }
  if (parts.empty()) out.min_clearance_m = 0;
  return out;
}

}  // namespace skinbot::design
