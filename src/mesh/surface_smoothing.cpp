#include "mesh/surface_smoothing.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "core/error.h"

namespace skinbot::mesh {
namespace {

std::vector<std::vector<int>> vertexNeighbours(const TriMesh& m) {
  std::vector<std::vector<int>> nbr(static_cast<size_t>(m.numVertices()));
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      nbr[static_cast<size_t>(m.F(f, k))].push_back(m.F(f, (k + 1) % 3));
      nbr[static_cast<size_t>(m.F(f, (k + 1) % 3))].push_back(m.F(f, k));
    }
  for (auto& n : nbr) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return nbr;
}

Vec3 neighbourCentroid(const TriMesh& m, const std::vector<int>& n) {
  Vec3 c = Vec3::Zero();
  for (int u : n) c += m.V.row(u).transpose();
  return c / static_cast<double>(n.size());
}

}  // namespace

void taubinSmooth(TriMesh& m, int iterations) {
  if (iterations < 0) throwBadInput("taubinSmooth: iterations must be >= 0");
  const auto nbr = vertexNeighbours(m);
  MatX3 next = m.V;
  for (int it = 0; it < 2 * iterations; ++it) {
    const double w = it % 2 == 0 ? 0.5 : -0.53;
    for (int v = 0; v < m.numVertices(); ++v) {
      const auto& n = nbr[static_cast<size_t>(v)];
      if (n.empty()) continue;
      next.row(v) = m.V.row(v) + w * (neighbourCentroid(m, n).transpose() - m.V.row(v));
    }
    m.V = next;
  }
}

Vec3 visibleDirection(std::span<const Vec3> face_normals, const Vec3& start,
                      double min_visibility, double* min_dot) {
  Vec3 d = start;
  double worst = 2;
  for (int it = 0; it <= 20; ++it) {
    worst = 2;
    const Vec3* wf = nullptr;
    for (const Vec3& n : face_normals)
      if (d.dot(n) < worst) worst = d.dot(n), wf = &n;
    if (worst >= min_visibility || wf == nullptr || it == 20) break;
    d = (d + 0.5 * *wf).normalized();
  }
  if (min_dot) *min_dot = worst;
  return d;
}

VisibilityRelaxReport relaxInvisibleVertices(TriMesh& m, double min_visibility, int max_rounds) {
  if (!(min_visibility > 0 && min_visibility < 1))
    throwBadInput("relaxInvisibleVertices: min_visibility must be in (0, 1)");
  if (max_rounds < 0) throwBadInput("relaxInvisibleVertices: max_rounds must be >= 0");
  VisibilityRelaxReport rep;
  const int n = m.numVertices();
  const auto nbr = vertexNeighbours(m);
  std::vector<std::vector<int>> vfaces(static_cast<size_t>(n));
  for (int f = 0; f < m.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) vfaces[static_cast<size_t>(m.F(f, k))].push_back(f);
  const MatX3 start = m.V;
  std::vector<char> moved(static_cast<size_t>(n), 0);
  std::vector<Vec3> normals;
  for (int round = 0;; ++round) {
    std::vector<int> invisible;
    for (int v = 0; v < n; ++v) {
      const auto& fs = vfaces[static_cast<size_t>(v)];
      if (fs.empty()) continue;
      normals.clear();
      Vec3 sum = Vec3::Zero();
      for (int f : fs) {
        const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
        const Vec3 cr = (b - a).cross(c - a);
        sum += cr;
        normals.push_back(cr.norm() > 0 ? Vec3(cr.normalized()) : Vec3::Zero());
      }
      double min_dot = -1;
      if (sum.norm() > 0) visibleDirection(normals, sum.normalized(), min_visibility, &min_dot);
      if (min_dot < min_visibility) invisible.push_back(v);
    }
    if (round == 0) rep.invisible_initial = static_cast<int>(invisible.size());
    rep.invisible_final = static_cast<int>(invisible.size());
    rep.rounds = round;
    if (invisible.empty() || round == max_rounds) break;
    // Jacobi update: all moves of a round are computed from the same positions.
    std::vector<Vec3> target;
    for (int v : invisible)
      target.push_back(0.5 * (Vec3(m.V.row(v)) + neighbourCentroid(m, nbr[static_cast<size_t>(v)])));
    for (size_t i = 0; i < invisible.size(); ++i) {
      m.V.row(invisible[i]) = target[i].transpose();
      moved[static_cast<size_t>(invisible[i])] = 1;
    }
  }
  for (int v = 0; v < n; ++v)
    if (moved[static_cast<size_t>(v)]) {
      ++rep.relaxed_vertices;
      rep.max_move_m = std::max(rep.max_move_m, (m.V.row(v) - start.row(v)).norm());
    }
  return rep;
}

}  // namespace skinbot::mesh
