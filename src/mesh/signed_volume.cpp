#include "mesh/signed_volume.h"

#include <Eigen/Geometry>

namespace skinbot::mesh {

double tetSignedVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

double signedVolume(const TriMesh& mesh) {
  double v = 0;
  const Vec3 o = Vec3::Zero();
  for (int f = 0; f < mesh.numFaces(); ++f)
    v += tetSignedVolume(o, mesh.V.row(mesh.F(f, 0)), mesh.V.row(mesh.F(f, 1)),
                         mesh.V.row(mesh.F(f, 2)));
  return v;
}

}  // namespace skinbot::mesh
