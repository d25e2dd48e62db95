#include "mesh/winding_number.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace skinbot::mesh {

double windingNumber(const TriMesh& mesh, const Vec3& p) {
  double total = 0;
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const Vec3 a = mesh.V.row(mesh.F(f, 0)).transpose() - p;
    const Vec3 b = mesh.V.row(mesh.F(f, 1)).transpose() - p;
    const Vec3 c = mesh.V.row(mesh.F(f, 2)).transpose() - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * std::numbers::pi);
}

bool insideMesh(const TriMesh& mesh, const Vec3& p) { return windingNumber(mesh, p) > 0.5; }

}  // namespace skinbot::mesh
