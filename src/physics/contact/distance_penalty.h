#pragma once
/// Penalty energies on the distance between a point and a segment (skin vertex vs a capsule
/// of the bracing) and between a point and a triangle (skin self-collision), with exact
/// gradients and Hessians in the point and primitive coordinates, and their PSD projections.
///
///   E(d) = k/2 (d_hat - d)^2   for d < d_hat,   0 otherwise        (J; k in N/m, d in m)
///
/// d is the Euclidean distance to the closest point of the primitive. It is piecewise smooth:
/// the region (closest feature: the segment's interior or an end point; the triangle's face, an
/// edge or a vertex) is picked at the evaluation point and the distance of that feature
/// (point-point, point-line, point-plane) is differentiated twice, exactly. E is C1 in the
/// coordinates (the gradient vanishes at d = d_hat); its Hessian jumps there and across region
/// boundaries, which Newton tolerates.
#include <Eigen/Core>

#include "core/types.h"

namespace skinbot::physics::contact {

using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec12P = Eigen::Matrix<double, 12, 1>;
using Mat12P = Eigen::Matrix<double, 12, 12>;

/// Closest feature of a primitive.
enum class DistanceRegion : char {
  kVertex0,  ///< closest to the first vertex (segment a, triangle a)
  kVertex1,  ///< b
  kVertex2,  ///< triangle c
  kEdge01,   ///< interior of the segment / triangle edge ab
  kEdge12,   ///< triangle edge bc
  kEdge20,   ///< triangle edge ca
  kFace,     ///< triangle interior
};

/// Squared distance (m^2) from p to the segment [a, b] and its closest region.
double pointSegmentDistance2(const Vec3& p, const Vec3& a, const Vec3& b, DistanceRegion* region);
/// Squared distance (m^2) from p to the triangle (a, b, c) and its closest region.
double pointTriangleDistance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                              DistanceRegion* region);

/// Penalty of p against the segment [a, b]: E = k/2 (d_hat - d)^2 for d < d_hat.
///   coordinates ordered (p, a, b) (9 dofs, m)
///   gradient   if not null: dE/d(p, a, b) (N)
///   hessian    if not null: d2E/d(p, a, b)^2 (N/m), PSD-projected (negative eigenvalues
///              clamped to 0) when `project` is set, exact otherwise
/// Returns E (J); 0 (gradient and Hessian zeroed) when d >= d_hat or d <= 1e-12 m.
/// Preconditions: k >= 0, d_hat > 0, a != b.
double pointSegmentPenalty(const Vec3& p, const Vec3& a, const Vec3& b, double d_hat, double k,
                           Vec9* gradient, Mat9* hessian, bool project);

/// Penalty of p against the triangle (a, b, c), coordinates ordered (p, a, b, c) (12 dofs), as
/// pointSegmentPenalty. Preconditions: a non-degenerate triangle.
double pointTrianglePenalty(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                            double d_hat, double k, Vec12P* gradient, Mat12P* hessian,
                            bool project);

}  // namespace skinbot::physics::contact
