#include "physics/contact/distance_penalty.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace skinbot::physics::contact {
namespace {

/// A value with its exact gradient and Hessian in N variables (second-order forward mode):
/// enough arithmetic for the squared point-feature distances.
template <int N>
struct Dual2 {
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  double v = 0;
  VecN g = VecN::Zero();
  MatN H = MatN::Zero();
};

template <int N>
Dual2<N> operator+(const Dual2<N>& a, const Dual2<N>& b) {
  Dual2<N> r;
  r.v = a.v + b.v, r.g = a.g + b.g, r.H = a.H + b.H;
  return r;
}
template <int N>
Dual2<N> operator-(const Dual2<N>& a, const Dual2<N>& b) {
  Dual2<N> r;
  r.v = a.v - b.v, r.g = a.g - b.g, r.H = a.H - b.H;
  return r;
}
template <int N>
Dual2<N> operator*(const Dual2<N>& a, const Dual2<N>& b) {
  Dual2<N> r;
  r.v = a.v * b.v;
  r.g = a.v * b.g + b.v * a.g;
  r.H = a.v * b.H + b.v * a.H + a.g * b.g.transpose() + b.g * a.g.transpose();
  return r;
}
/// a / b for b != 0: a * (1/b) with (1/b)' = -b'/b^2, (1/b)'' = 2 b' b'^T / b^3 - b''/b^2.
template <int N>
Dual2<N> operator/(const Dual2<N>& a, const Dual2<N>& b) {
  Dual2<N> inv;
  inv.v = 1.0 / b.v;
  inv.g = -b.g / (b.v * b.v);
  inv.H = 2.0 * b.g * b.g.transpose() / (b.v * b.v * b.v) - b.H / (b.v * b.v);
  return a * inv;
}

template <int N>
struct V3 {
  Dual2<N> x, y, z;
};
template <int N>
V3<N> var(const Vec3& p, int first) {
  V3<N> r;
  r.x.v = p.x(), r.y.v = p.y(), r.z.v = p.z();
  r.x.g[first] = r.y.g[first + 1] = r.z.g[first + 2] = 1.0;
  return r;
}
template <int N>
V3<N> sub(const V3<N>& a, const V3<N>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <int N>
Dual2<N> dot(const V3<N>& a, const V3<N>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <int N>
V3<N> cross(const V3<N>& a, const V3<N>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/// Squared distance of the region's feature, differentiated exactly. vars: p, then the
/// primitive's vertices (indices 1, 2, 3 of `pts`).
template <int N>
Dual2<N> featureDistance2(const V3<N>* pts, DistanceRegion region) {
  const V3<N>& p = pts[0];
  auto pointPoint = [&](int i) {
    const V3<N> d = sub(p, pts[i]);
    return dot(d, d);
  };
  auto pointLine = [&](int i, int j) {
    const V3<N> e = sub(pts[j], pts[i]);
    const V3<N> c = cross(sub(p, pts[i]), e);
    return dot(c, c) / dot(e, e);
  };
  switch (region) {
    case DistanceRegion::kVertex0:
      return pointPoint(1);
    case DistanceRegion::kVertex1:
      return pointPoint(2);
    case DistanceRegion::kVertex2:
      return pointPoint(3);
    case DistanceRegion::kEdge01:
      return pointLine(1, 2);
    case DistanceRegion::kEdge12:
      return pointLine(2, 3);
    case DistanceRegion::kEdge20:
      return pointLine(3, 1);
    case DistanceRegion::kFace: {
      const V3<N> n = cross(sub(pts[2], pts[1]), sub(pts[3], pts[1]));
      const Dual2<N> e = dot(sub(p, pts[1]), n);
      return e * e / dot(n, n);
    }
  }
  return {};
}

/// E = k/2 (d_hat - d)^2 from d^2 with its derivatives (chain rule through d = sqrt(s)).
template <int N>
double penaltyFromDistance2(const Dual2<N>& s, double d_hat, double k,
                            Eigen::Matrix<double, N, 1>* gradient,
                            Eigen::Matrix<double, N, N>* hessian, bool project) {
  const double d = std::sqrt(std::max(s.v, 0.0));
  if (gradient) gradient->setZero();
  if (hessian) hessian->setZero();
  if (d >= d_hat || d <= 1e-12) return 0.0;
  const double gap = d_hat - d;
  const double e1 = -k * gap / (2.0 * d);           // dE/ds
  const double e2 = k * d_hat / (4.0 * d * d * d);  // d2E/ds2
  if (gradient) *gradient = e1 * s.g;
  if (hessian) {
    *hessian = e2 * s.g * s.g.transpose() + e1 * s.H;
    if (project) {
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> es(*hessian);
      *hessian = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() *
                 es.eigenvectors().transpose();
    }
  }
  return 0.5 * k * gap * gap;
}

double segmentParameter(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 e = b - a;
  return (p - a).dot(e) / e.squaredNorm();
}

}  // namespace

double pointSegmentDistance2(const Vec3& p, const Vec3& a, const Vec3& b, DistanceRegion* region) {
  const double t = segmentParameter(p, a, b);
  DistanceRegion r = DistanceRegion::kEdge01;
  double d2;
  if (t <= 0) {
    r = DistanceRegion::kVertex0;
    d2 = (p - a).squaredNorm();
  } else if (t >= 1) {
    r = DistanceRegion::kVertex1;
    d2 = (p - b).squaredNorm();
  } else {
    d2 = (p - (a + t * (b - a))).squaredNorm();
  }
  if (region) *region = r;
  return d2;
}

double pointTriangleDistance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                              DistanceRegion* region) {
  const Vec3 n = (b - a).cross(c - a);
  // Inside the prism over the triangle: the projection is in the face.
  if ((b - a).cross(p - a).dot(n) >= 0 && (c - b).cross(p - b).dot(n) >= 0 &&
      (a - c).cross(p - c).dot(n) >= 0) {
    if (region) *region = DistanceRegion::kFace;
    const double e = (p - a).dot(n);
    return e * e / n.squaredNorm();
  }
  // Otherwise the closest point is on the boundary: the nearest of the three edges.
  const Vec3* v[3] = {&a, &b, &c};
  const DistanceRegion edge_region[3] = {DistanceRegion::kEdge01, DistanceRegion::kEdge12,
                                         DistanceRegion::kEdge20};
  const DistanceRegion vertex_region[3] = {DistanceRegion::kVertex0, DistanceRegion::kVertex1,
                                           DistanceRegion::kVertex2};
  double best = std::numeric_limits<double>::infinity();
  DistanceRegion best_region = DistanceRegion::kFace;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3;
    DistanceRegion r;
    const double d2 = pointSegmentDistance2(p, *v[i], *v[j], &r);
    if (d2 < best) {
      best = d2;
      best_region = r == DistanceRegion::kEdge01    ? edge_region[i]
                    : r == DistanceRegion::kVertex0 ? vertex_region[i]
                                                    : vertex_region[j];
    }
  }
  if (region) *region = best_region;
  return best;
}

double pointSegmentPenalty(const Vec3& p, const Vec3& a, const Vec3& b, double d_hat, double k,
                           Vec9* gradient, Mat9* hessian, bool project) {
  DistanceRegion region;
  const double d2 = pointSegmentDistance2(p, a, b, &region);
  if (d2 >= d_hat * d_hat) {
    if (gradient) gradient->setZero();
    if (hessian) hessian->setZero();
    return 0.0;
  }
  const V3<9> pts[4] = {var<9>(p, 0), var<9>(a, 3), var<9>(b, 6), V3<9>{}};
  return penaltyFromDistance2<9>(featureDistance2<9>(pts, region), d_hat, k, gradient, hessian,
                                 project);
}

double pointTrianglePenalty(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                            double d_hat, double k, Vec12P* gradient, Mat12P* hessian,
                            bool project) {
  DistanceRegion region;
  const double d2 = pointTriangleDistance2(p, a, b, c, &region);
  if (d2 >= d_hat * d_hat) {
    if (gradient) gradient->setZero();
    if (hessian) hessian->setZero();
    return 0.0;
  }
  const V3<12> pts[4] = {var<12>(p, 0), var<12>(a, 3), var<12>(b, 6), var<12>(c, 9)};
  return penaltyFromDistance2<12>(featureDistance2<12>(pts, region), d_hat, k, gradient, hessian,
                                  project);
}

}  // namespace skinbot::physics::contact
