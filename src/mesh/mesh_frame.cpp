#include "mesh/mesh_frame.h"

#include <Eigen/Geometry>
#include <cctype>
#include <cmath>

#include "core/error.h"

namespace skinbot::mesh {

Vec3 parseSignedAxis(const std::string& name, const std::string& what) {
  std::string s;
  for (char c : name)
    if (!std::isspace(static_cast<unsigned char>(c)))
      s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  double sign = 1;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    sign = s[0] == '-' ? -1 : 1;
    s.erase(0, 1);
  }
  if (s.size() != 1 || s[0] < 'x' || s[0] > 'z')
    throwBadInput(what + " must be a signed axis name such as \"+y\" or \"-x\", got \"" + name +
                  "\"");
  Vec3 a = Vec3::Zero();
  a[s[0] - 'x'] = sign;
  return a;
}

Mat3 placementRotation(const MeshPlacement& p) {
  const Vec3 up = parseSignedAxis(p.up_axis, "up_axis");
  const Vec3 fwd = parseSignedAxis(p.forward_axis, "forward_axis");
  if (up.dot(fwd) != 0)
    throwBadInput("up_axis \"" + p.up_axis + "\" and forward_axis \"" + p.forward_axis +
                  "\" must be orthogonal (different axes)");
  Mat3 R_WM;  // rows: the mesh-frame directions that become world x, y, z
  R_WM.row(0) = fwd.transpose();
  R_WM.row(1) = up.cross(fwd).transpose();  // y = z cross x
  R_WM.row(2) = up.transpose();
  return R_WM;
}

TriMesh toWorldFrame(const TriMesh& m, const MeshPlacement& p) {
  if (m.numVertices() == 0) throwBadInput("toWorldFrame: the mesh has no vertices");
  if (!(p.length_m >= 0) || !std::isfinite(p.length_m))
    throwBadInput("length_m must be >= 0 m, got " + std::to_string(p.length_m));
  if (!(p.scale > 0) || !std::isfinite(p.scale))
    throwBadInput("scale must be > 0 (metres per mesh unit), got " + std::to_string(p.scale));
  if (p.length_m > 0 && p.scale != 1.0)
    throwBadInput("give either scale or length_m, not both (scale " + std::to_string(p.scale) +
                  ", length_m " + std::to_string(p.length_m) + ")");
  const Mat3 R_WM = placementRotation(p);
  TriMesh w;
  w.F = m.F;
  w.V = m.V * R_WM.transpose();  // rows are points: p_W^T = p_M^T R^T
  double s = p.scale;
  if (p.length_m > 0) {
    const double len = w.V.col(0).maxCoeff() - w.V.col(0).minCoeff();
    if (!(len > 0)) throwBadInput("the mesh has zero extent along forward_axis " + p.forward_axis);
    s = p.length_m / len;
  }
  w.V *= s;
  const Vec3 lo = w.V.colwise().minCoeff().transpose(), hi = w.V.colwise().maxCoeff().transpose();
  const Vec3 t(-0.5 * (lo.x() + hi.x()), -0.5 * (lo.y() + hi.y()), -lo.z());
  w.V.rowwise() += t.transpose();
  return w;
}

}  // namespace skinbot::mesh
