// Point-segment and point-triangle distance penalties: values against geometry, gradients and
// exact Hessians against central finite differences in every region, PSD projection.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <functional>

#include "physics/contact/distance_penalty.h"

using namespace skinbot;
namespace ct = skinbot::physics::contact;

namespace {

/// Checks gradient and Hessian of f (value, gradient, Hessian) at x by central differences.
template <int N>
void checkDerivatives(
    const std::function<double(const Eigen::Matrix<double, N, 1>&, Eigen::Matrix<double, N, 1>*,
                               Eigen::Matrix<double, N, N>*)>& f,
    const Eigen::Matrix<double, N, 1>& x, const char* what) {
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  VecN g;
  MatN H;
  const double e = f(x, &g, &H);
  ASSERT_GT(e, 0.0) << what << ": the penalty must be active for this check";
  const double h = 1e-7;
  VecN g_fd;
  MatN H_fd;
  for (int i = 0; i < N; ++i) {
    VecN xp = x, xm = x;
    xp[i] += h, xm[i] -= h;
    VecN gp, gm;
    const double ep = f(xp, &gp, nullptr), em = f(xm, &gm, nullptr);
    g_fd[i] = (ep - em) / (2 * h);
    H_fd.col(i) = (gp - gm) / (2 * h);
  }
  EXPECT_LT((g - g_fd).norm(), 1e-6 * std::max(1.0, g.norm())) << what;
  EXPECT_LT((H - H_fd).norm(), 1e-5 * std::max(1.0, H.norm())) << what << "\n" << H << "\n" << H_fd;
  EXPECT_LT((H - H.transpose()).norm(), 1e-9 * H.norm()) << what;
}

}  // namespace

TEST(DistancePenalty, PointSegmentValuesAndRegions) {
  const Vec3 a(0, 0, 0), b(1, 0, 0);
  ct::DistanceRegion r;
  EXPECT_NEAR(ct::pointSegmentDistance2(Vec3(0.5, 0.3, 0.4), a, b, &r), 0.25, 1e-15);
  EXPECT_EQ(r, ct::DistanceRegion::kEdge01);
  EXPECT_NEAR(ct::pointSegmentDistance2(Vec3(-0.3, 0.4, 0), a, b, &r), 0.25, 1e-15);
  EXPECT_EQ(r, ct::DistanceRegion::kVertex0);
  EXPECT_NEAR(ct::pointSegmentDistance2(Vec3(1.3, 0, 0.4), a, b, &r), 0.25, 1e-15);
  EXPECT_EQ(r, ct::DistanceRegion::kVertex1);
  // E = k/2 (d_hat - d)^2 inside, 0 outside.
  EXPECT_NEAR(ct::pointSegmentPenalty(Vec3(0.5, 0.3, 0.4), a, b, 0.7, 10.0, nullptr, nullptr, true),
              0.5 * 10.0 * 0.2 * 0.2, 1e-14);
  EXPECT_EQ(ct::pointSegmentPenalty(Vec3(0.5, 0.3, 0.4), a, b, 0.5, 10.0, nullptr, nullptr, true),
            0.0);
}

TEST(DistancePenalty, PointSegmentDerivativesInEveryRegion) {
  const double d_hat = 0.02, k = 3e4;
  const Vec3 a(0.01, -0.02, 0.03), b(0.09, 0.01, 0.035);
  const Vec3 points[3] = {Vec3(0.05, -0.002, 0.045),  // interior
                          Vec3(0.0, -0.03, 0.035),    // beyond a
                          Vec3(0.1, 0.015, 0.04)};    // beyond b
  const ct::DistanceRegion expect[3] = {ct::DistanceRegion::kEdge01, ct::DistanceRegion::kVertex0,
                                        ct::DistanceRegion::kVertex1};
  for (int i = 0; i < 3; ++i) {
    ct::DistanceRegion r;
    ct::pointSegmentDistance2(points[i], a, b, &r);
    ASSERT_EQ(r, expect[i]) << "point " << i;
    ct::Vec9 x;
    x << points[i], a, b;
    checkDerivatives<9>(
        [&](const ct::Vec9& y, ct::Vec9* g, ct::Mat9* H) {
          return ct::pointSegmentPenalty(y.segment<3>(0), y.segment<3>(3), y.segment<3>(6), d_hat,
                                         k, g, H, false);
        },
        x, "segment");
  }
}

TEST(DistancePenalty, PointTriangleDerivativesInEveryRegion) {
  const double d_hat = 1.5e-3, k = 1e4;
  const Vec3 a(0, 0, 0), b(4e-3, 0.5e-3, 0.2e-3), c(1e-3, 3.5e-3, -0.3e-3);
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 centre = (a + b + c) / 3;
  struct Case {
    Vec3 p;
    ct::DistanceRegion region;
  };
  const Case cases[7] = {
      {centre + 0.8e-3 * n, ct::DistanceRegion::kFace},
      {centre - 0.6e-3 * n, ct::DistanceRegion::kFace},
      {0.5 * (a + b) + Vec3(0, -0.7e-3, 0.3e-3), ct::DistanceRegion::kEdge01},
      {0.5 * (b + c) + 0.6e-3 * (0.5 * (b + c) - centre).normalized() + 0.2e-3 * n,
       ct::DistanceRegion::kEdge12},
      {0.5 * (c + a) + Vec3(-0.6e-3, 0, 0.2e-3), ct::DistanceRegion::kEdge20},
      {a + Vec3(-0.5e-3, -0.5e-3, 0.3e-3), ct::DistanceRegion::kVertex0},
      {b + Vec3(0.6e-3, -0.3e-3, -0.2e-3), ct::DistanceRegion::kVertex1},
  };
  for (int i = 0; i < 7; ++i) {
    ct::DistanceRegion r;
    ct::pointTriangleDistance2(cases[i].p, a, b, c, &r);
    ASSERT_EQ(r, cases[i].region) << "case " << i;
    ct::Vec12P x;
    x << cases[i].p, a, b, c;
    checkDerivatives<12>(
        [&](const ct::Vec12P& y, ct::Vec12P* g, ct::Mat12P* H) {
          return ct::pointTrianglePenalty(y.segment<3>(0), y.segment<3>(3), y.segment<3>(6),
                                          y.segment<3>(9), d_hat, k, g, H, false);
        },
        x, "triangle");
  }
  // Vertex c region too.
  const Vec3 pc = c + Vec3(0, 0.6e-3, 0.2e-3);
  ct::DistanceRegion rc;
  ct::pointTriangleDistance2(pc, a, b, c, &rc);
  EXPECT_EQ(rc, ct::DistanceRegion::kVertex2);
  // Face distance equals the plane distance.
  EXPECT_NEAR(std::sqrt(ct::pointTriangleDistance2(cases[0].p, a, b, c, nullptr)), 0.8e-3, 1e-15);
}

TEST(DistancePenalty, ProjectedHessianIsPsdAndKeepsTheGradient) {
  const Vec3 a(0, 0, 0), b(4e-3, 0, 0), c(0, 4e-3, 0), p(1e-3, 1e-3, 0.5e-3);
  ct::Vec12P g_exact, g_proj;
  ct::Mat12P H_exact, H_proj;
  const double e1 = ct::pointTrianglePenalty(p, a, b, c, 1.5e-3, 1e4, &g_exact, &H_exact, false);
  const double e2 = ct::pointTrianglePenalty(p, a, b, c, 1.5e-3, 1e4, &g_proj, &H_proj, true);
  EXPECT_EQ(e1, e2);
  EXPECT_EQ((g_exact - g_proj).norm(), 0.0);
  const Eigen::SelfAdjointEigenSolver<ct::Mat12P> exact(H_exact), proj(H_proj);
  EXPECT_LT(exact.eigenvalues().minCoeff(), 0.0);  // the exact Hessian is indefinite here
  EXPECT_GT(proj.eigenvalues().minCoeff(), -1e-9 * proj.eigenvalues().maxCoeff());
  // Translation invariance: the forces on the four points sum to zero.
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < 4; ++i) sum += g_exact.segment<3>(3 * i);
  EXPECT_LT(sum.norm(), 1e-12 * g_exact.norm());
}
