#include "mesh/implicit_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace skinbot::mesh {

double Primitive::eval(const Vec3& p) const {
  if (type == Type::kEllipsoid) {
    const Vec3 q = R.transpose() * (p - center);
    const double k0 = q.cwiseQuotient(radii).norm();
    const double k1 = q.cwiseQuotient(radii.cwiseProduct(radii)).norm();
    if (k1 < 1e-12) return -radii.minCoeff();
    return k0 * (k0 - 1.0) / k1;
  }
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm() - (radius_a + t * (radius_b - radius_a));
}

void Primitive::bounds(Vec3& lo, Vec3& hi) const {
  if (type == Type::kEllipsoid) {
    // Extent of a rotated ellipsoid along world axis i: sqrt(sum_j (R_ij r_j)^2).
    Vec3 ext;
    for (int i = 0; i < 3; ++i) ext[i] = R.row(i).cwiseProduct(radii.transpose()).norm();
    lo = center - ext;
    hi = center + ext;
    return;
  }
  const double r = std::max(radius_a, radius_b);
  lo = a.cwiseMin(b) - Vec3::Constant(r);
  hi = a.cwiseMax(b) + Vec3::Constant(r);
}

double ImplicitShape::eval(const Vec3& p) const {
  double d = std::numeric_limits<double>::infinity();
  const double k = blend_radius_m;
  for (const Primitive& prim : primitives) {
    const double e = prim.eval(p);
    if (k <= 0 || !std::isfinite(d)) {
      d = std::min(d, e);
    } else {
      const double h = std::max(k - std::abs(d - e), 0.0) / k;
      d = std::min(d, e) - h * h * k * 0.25;
    }
  }
  if (floor_z_m) d = std::max(d, *floor_z_m - p.z());
  return d;
}

Vec3 ImplicitShape::gradient(const Vec3& p, double h) const {
  return centralGradient([this](const Vec3& x) { return eval(x); }, p, h);
}

void ImplicitShape::bounds(Vec3& lo, Vec3& hi) const {
  lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const Primitive& prim : primitives) {
    Vec3 a, b;
    prim.bounds(a, b);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  }
  lo -= Vec3::Constant(blend_radius_m);
  hi += Vec3::Constant(blend_radius_m);
  if (floor_z_m) lo.z() = std::max(lo.z(), *floor_z_m);
}

}  // namespace skinbot::mesh
