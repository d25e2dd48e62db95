// The scalar-templated inverse dynamics (physics/multibody/inverse_dynamics_t) against the double
// RNEA on the three built-in robots, and its automatic-differentiation Jacobian against central
// finite differences of the double RNEA.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "design/robot_spec.h"
#include "physics/multibody/autodiff_scalar.h"
#include "physics/multibody/data.h"
#include "physics/multibody/inverse_dynamics.h"
#include "physics/multibody/inverse_dynamics_t.h"

using namespace skinbot;
using namespace skinbot::physics::multibody;

namespace {

Model builtInModel(const std::string& name) {
  const auto robot =
      design::loadRobot(design::dataDir() / "robots" / name / "robot.toml", /*load_mesh=*/false);
  return design::toMultibodyModel(robot);
}

/// Leaf links (the feet): the wrenches act there.
std::vector<int> leafLinks(const Model& m) {
  std::vector<char> has_child(m.numLinks(), 0);
  for (int k = 1; k < m.numLinks(); ++k) has_child[m.links[k].parent] = 1;
  std::vector<int> leaves;
  for (int k = 1; k < m.numLinks(); ++k)
    if (!has_child[k]) leaves.push_back(k);
  return leaves;
}

/// A random state packed as x = [p_WR (3), r (3, rotation vector about R0), theta (n), v (nv),
/// a (nv), per leaf a force (3) and torque (3)].
struct Layout {
  int n = 0, nv = 0, leaves = 0;
  [[nodiscard]] int size() const { return 6 + n + 2 * nv + 6 * leaves; }
};

/// The double RNEA of physics/multibody at x (the reference).
VecX referenceTau(const Model& m, Data& data, const Layout& L, const Mat3& R0,
                  const std::vector<int>& leaves, const std::vector<Vec3>& p_LP, const VecX& x) {
  const Mat3 R = R0 * rotationFromVectorT<double>(Vec3(x.segment<3>(3)));
  const Eigen::Quaterniond quat(R);
  VecX q(m.nq());
  q << x.head<3>(), quat.w(), quat.x(), quat.y(), quat.z(), x.segment(6, L.n);
  std::vector<LinkWrench> w(m.numLinks());
  for (int f = 0; f < L.leaves; ++f) {
    const int o = 6 + L.n + 2 * L.nv + 6 * f;
    w[leaves[f]].force_W = x.segment<3>(o);
    w[leaves[f]].torque_W = x.segment<3>(o + 3);
    w[leaves[f]].p_LP = p_LP[f];
  }
  return inverseDynamics(m, data, q, x.segment(6 + L.n, L.nv), x.segment(6 + L.n + L.nv, L.nv), w);
}

/// inverseDynamicsT at x with scalar T (AdScalar seeded with one derivative per entry of x).
template <class T>
VecXT<T> templatedTau(const Model& m, const Layout& L, const Mat3& R0,
                      const std::vector<int>& leaves, const std::vector<Vec3>& p_LP,
                      const VecXT<T>& x) {
  KinematicsT<T> kin(m);
  const Mat3T<T> R = R0.cast<T>() * rotationFromVectorT<T>(Vec3T<T>(x.template segment<3>(3)));
  std::vector<LinkWrenchT<T>> w(L.leaves);
  for (int f = 0; f < L.leaves; ++f) {
    const int o = 6 + L.n + 2 * L.nv + 6 * f;
    w[f].link = leaves[f];
    w[f].p_LP = p_LP[f];
    w[f].force_W = x.template segment<3>(o);
    w[f].torque_W = x.template segment<3>(o + 3);
  }
  VecXT<T> tau;
  inverseDynamicsT<T>(m, Vec3T<T>(x.template head<3>()), R, VecXT<T>(x.segment(6, L.n)),
                      VecXT<T>(x.segment(6 + L.n, L.nv)), VecXT<T>(x.segment(6 + L.n + L.nv, L.nv)),
                      w, kin, tau);
  return tau;
}

struct RandomCase {
  Layout L;
  Mat3 R0;
  std::vector<int> leaves;
  std::vector<Vec3> p_LP;
  VecX x;
};

RandomCase randomCase(const Model& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomCase c;
  c.leaves = leafLinks(m);
  c.L = {m.numJoints(), m.nv(), static_cast<int>(c.leaves.size())};
  c.R0 = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())
             .toRotationMatrix();
  for (size_t f = 0; f < c.leaves.size(); ++f)
    c.p_LP.emplace_back(0.1 * u(rng), 0.1 * u(rng), -0.05);
  c.x.resize(c.L.size());
  for (int i = 0; i < c.x.size(); ++i) c.x(i) = u(rng);
  c.x.segment<3>(3) *= 0.5;
  c.x.tail(6 * c.L.leaves) *= 10.0;
  return c;
}

class InverseDynamicsT : public ::testing::TestWithParam<std::string> {};

TEST_P(InverseDynamicsT, DoubleMatchesTheRnea) {
  const Model m = builtInModel(GetParam());
  Data data(m);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const RandomCase c = randomCase(m, rng);
    const VecX ref = referenceTau(m, data, c.L, c.R0, c.leaves, c.p_LP, c.x);
    const VecX got = templatedTau<double>(m, c.L, c.R0, c.leaves, c.p_LP, c.x);
    EXPECT_LT((got - ref).lpNorm<Eigen::Infinity>(), 1e-10 * (1.0 + ref.lpNorm<Eigen::Infinity>()))
        << GetParam() << " trial " << trial << "\nref " << ref.transpose() << "\ngot "
        << got.transpose();
  }
}

TEST_P(InverseDynamicsT, AutodiffJacobianMatchesCentralDifferences) {
  const Model m = builtInModel(GetParam());
  Data data(m);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 2; ++trial) {
    const RandomCase c = randomCase(m, rng);
    const int nx = c.L.size();
    ASSERT_LE(nx, kMaxAdDerivatives);
    VecXT<AdScalar> xa(nx);
    for (int i = 0; i < nx; ++i) xa(i) = adVariable(c.x(i), nx, i);
    const VecXT<AdScalar> ta = templatedTau<AdScalar>(m, c.L, c.R0, c.leaves, c.p_LP, xa);
    MatX J_ad(m.nv(), nx), J_fd(m.nv(), nx);
    for (int r = 0; r < m.nv(); ++r) J_ad.row(r) = ta(r).derivatives().transpose();
    const double h = 1e-6;
    for (int i = 0; i < nx; ++i) {
      VecX xp = c.x, xm = c.x;
      xp(i) += h;
      xm(i) -= h;
      J_fd.col(i) = (referenceTau(m, data, c.L, c.R0, c.leaves, c.p_LP, xp) -
                     referenceTau(m, data, c.L, c.R0, c.leaves, c.p_LP, xm)) /
                    (2 * h);
    }
    const double scale = 1.0 + J_fd.lpNorm<Eigen::Infinity>();
    EXPECT_LT((J_ad - J_fd).lpNorm<Eigen::Infinity>(), 1e-6 * scale) << GetParam();
    // The Jacobian is not trivially zero in any block (state, velocity, acceleration, wrench).
    EXPECT_GT(J_ad.middleCols(6 + c.L.n + c.L.nv, c.L.nv).norm(), 1e-3);
    EXPECT_GT(J_ad.rightCols(6 * c.L.leaves).norm(), 1e-3);
  }
}

TEST(InverseDynamicsT, RotationVectorIsSmoothAtZero) {
  // exp([r]x) at r = 0: the derivative along e_i is [e_i]x.
  VecXT<AdScalar> r(3);
  for (int i = 0; i < 3; ++i) r(i) = adVariable(0.0, 3, i);
  const Mat3T<AdScalar> R = rotationFromVectorT<AdScalar>(Vec3T<AdScalar>(r));
  EXPECT_NEAR(R(1, 0).derivatives()(2), 1.0, 1e-14);  // d R_10 / d r_z
  EXPECT_NEAR(R(0, 2).derivatives()(1), 1.0, 1e-14);  // d R_02 / d r_y
  EXPECT_NEAR(R(2, 1).derivatives()(0), 1.0, 1e-14);  // d R_21 / d r_x
  const Vec3 big(0.3, -0.2, 0.5);
  const Mat3 Rb = rotationFromVectorT<double>(big);
  EXPECT_LT((Rb - Eigen::AngleAxisd(big.norm(), big.normalized()).toRotationMatrix()).norm(),
            1e-14);
}

INSTANTIATE_TEST_SUITE_P(BuiltInRobots, InverseDynamicsT,
                         ::testing::Values("beetle", "monster", "lizard"));

}  // namespace
