#pragma once
/// Body shapes as smooth blends of implicit primitives (negative inside, metres).
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"

namespace skinbot::mesh {

/// One primitive of an implicit body shape.
struct Primitive {
  enum class Type { kEllipsoid, kCapsule };
  Type type = Type::kEllipsoid;
  std::string name;  ///< for error messages and reports (e.g. "torso", "front_left_upper")
  /// kEllipsoid: centre (m), semi-axes (m, > 0) along the axes of R.
  Vec3 center = Vec3::Zero();
  Vec3 radii = Vec3::Ones();
  Mat3 R = Mat3::Identity();
  /// kCapsule (a round cone): segment a-b (m) with radius radius_a at a and radius_b at b (m, > 0).
  Vec3 a = Vec3::Zero(), b = Vec3::UnitX();
  double radius_a = 0.01, radius_b = 0.01;

  /// Approximate signed distance (m): exact for capsules, a first-order bound for ellipsoids.
  [[nodiscard]] double eval(const Vec3& p) const;
  /// Axis-aligned bounds (m) of the primitive's interior.
  void bounds(Vec3& lo, Vec3& hi) const;
};

/// Smooth union of primitives: f(p) = smin_k(f_1(p), ..., f_n(p)) with the quadratic
/// polynomial smooth minimum of blend radius k (m, >= 0; 0 = sharp union).
/// Central-difference gradient of a scalar field f (callable Vec3 -> double) at p, step h (m).
template <class Field>
Vec3 centralGradient(const Field& f, const Vec3& p, double h) {
  Vec3 g;
  for (int i = 0; i < 3; ++i) {
    Vec3 e = Vec3::Zero();
    e[i] = h;
    g[i] = (f(p + e) - f(p - e)) / (2 * h);
  }
  return g;
}

struct ImplicitShape {
  std::vector<Primitive> primitives;
  double blend_radius_m = 0.01;
  /// When set, the shape is cut flat at this height: f = max(f, floor_z - z) (flat soles).
  std::optional<double> floor_z_m;

  [[nodiscard]] double eval(const Vec3& p) const;
  /// Central-difference gradient with step h (m).
  [[nodiscard]] Vec3 gradient(const Vec3& p, double h = 1e-4) const;
  /// Bounds of all primitives enlarged by the blend radius.
  void bounds(Vec3& lo, Vec3& hi) const;
};

}  // namespace skinbot::mesh
