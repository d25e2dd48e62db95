// Skin-bracing (capsule) and skin self-collision penalties in the coupled step: derivatives by
// finite differences in skin positions and q, expulsion, momentum, two sheets kept apart.
#include "physics/coupling/skin_collision.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "mesh/tet_box.h"
#include "physics/coupling/coupled_step.h"
#include "physics/coupling/leg_fixture.h"
#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/integrate.h"

using namespace skinbot;
using namespace skinbot::physics;
namespace cp = skinbot::physics::coupling;
using skinbot::test::Fixture;
using skinbot::test::legFixture;

namespace {

constexpr double kRadius = 0.017;  // capsule radius inside the sleeve's 20 mm bore

/// Capsule on the upper link along the sleeve axis (link frame: x from 0.03 to 0.1).
void addCapsule(cp::CoupledModel& m) {
  cp::CapsuleCollider c;
  c.link = 0;
  c.p0_L = Vec3(0.03, 0, 0);
  c.p1_L = Vec3(0.1, 0, 0);
  c.radius_m = kRadius;
  m.collision.capsules = {c};
  m.collision.capsule_margin_m = 0.5e-3;
  m.collision.capsule_stiffness_n_per_m = 1e5;
}

/// A free inner-bore vertex near x = 0.07 (not glued).
int boreVertex(const Fixture& f, double axis_z) {
  std::vector<char> glued(f.model.skin.numVertices(), 0);
  for (const auto& g : f.model.glue) glued[g.vertex] = 1;
  for (int v = 0; v < f.model.skin.numVertices(); ++v) {
    const Vec3 p = f.model.skin.rest.V.row(v);
    if (!glued[v] && std::abs(p.x() - 0.07) < 1e-6 && std::hypot(p.y(), p.z() - axis_z) < 0.0201)
      return v;
  }
  return -1;
}

/// Moves vertex v radially to distance r from the axis (y = 0, z = axis_z).
void setRadius(VecX& x, int v, double r, double axis_z) {
  Vec3 p = x.segment<3>(3 * v);
  Vec2 yz(p.y(), p.z() - axis_z);
  yz *= r / yz.norm();
  x.segment<3>(3 * v) = Vec3(p.x(), yz.x(), yz.y() + axis_z);
}

double distanceToAxis(const VecX& x, int v, double axis_z) {
  return std::hypot(x[3 * v + 1], x[3 * v + 2] - axis_z);
}

}  // namespace

TEST(SkinCollision, CapsuleGradientAndHessianMatchFiniteDifferencesInSkinAndQ) {
  Fixture f = legFixture(true, false, false);
  addCapsule(f.model);
  cp::CoupledData d(f.model, f.q0);
  const auto& sk = f.model.skeleton;
  const int v = boreVertex(f, 0.2);
  ASSERT_GE(v, 0);
  VecX x = d.fem.x;
  setRadius(x, v, kRadius + 0.5e-3 - 2e-4, 0.2);  // 0.2 mm inside r + margin
  VecX q = f.q0;
  q[7] = 0.1;  // knee bent a little (the capsule's link is the root: all columns count)
  const int nv = sk.nv(), nx = static_cast<int>(x.size());
  auto eval = [&](const VecX& xx, const VecX& qq, VecX* gx, VecX* gw,
                  Eigen::SparseMatrix<double>* H, MatX* Hxw, MatX* Hww) {
    multibody::forwardKinematics(sk, d.mb, qq);
    cp::CollisionDerivatives cd;
    cd.grad_x = gx, cd.grad_w = gw, cd.H_xx = H, cd.H_xw = Hxw, cd.H_ww = Hww;
    if (gx) gx->setZero(nx);
    if (gw) gw->setZero(nv);
    if (Hxw) Hxw->setZero(nx, nv);
    if (Hww) Hww->setZero(nv, nv);
    if (H) {
      *H = f.model.skin.elastic.hessianPattern().pattern();
      H->coeffs().setZero();
    }
    cp::CollisionStats st;
    const double e =
        cp::skinCollisionPenalty(f.model.collision, sk, d.mb, d.collision, xx, cd, &st);
    return e;
  };
  VecX gx, gw;
  Eigen::SparseMatrix<double> H;
  MatX Hxw, Hww;
  const double e = eval(x, q, &gx, &gw, &H, &Hxw, &Hww);
  ASSERT_GT(e, 0.0);
  // Gradient: 3 skin coordinates of v and the nv tangent directions of q.
  const double h = 1e-7;
  for (int a = 0; a < 3; ++a) {
    VecX xp = x, xm = x;
    xp[3 * v + a] += h, xm[3 * v + a] -= h;
    const double fd = (eval(xp, q, nullptr, nullptr, nullptr, nullptr, nullptr) -
                       eval(xm, q, nullptr, nullptr, nullptr, nullptr, nullptr)) /
                      (2 * h);
    EXPECT_NEAR(gx[3 * v + a], fd, 1e-6 * gx.norm()) << "x " << a;
  }
  VecX qp(sk.nq()), qm(sk.nq());
  for (int k = 0; k < nv; ++k) {
    VecX dv = VecX::Zero(nv);
    dv[k] = h;
    multibody::integrate(sk, q, dv, qp);
    multibody::integrate(sk, q, -dv, qm);
    const double fd = (eval(x, qp, nullptr, nullptr, nullptr, nullptr, nullptr) -
                       eval(x, qm, nullptr, nullptr, nullptr, nullptr, nullptr)) /
                      (2 * h);
    EXPECT_NEAR(gw[k], fd, 1e-6 * gw.norm() + 1e-9) << "q direction " << k;
  }
  // Hessian in (x_v, w) against differences of the gradient. The PSD projection drops the
  // distance's curvature term (relative size gap / d ~ 1%) and the forward kinematics' second
  // derivatives (which multiply the small penalty force): agreement to a few percent.
  const int n = 3 + nv;
  MatX Hfd(n, n), Hours(n, n);
  for (int k = 0; k < n; ++k) {
    VecX xp = x, xm = x, qpp = q, qmm = q;
    if (k < 3) {
      xp[3 * v + k] += h, xm[3 * v + k] -= h;
    } else {
      VecX dv = VecX::Zero(nv);
      dv[k - 3] = h;
      multibody::integrate(sk, q, dv, qpp);
      multibody::integrate(sk, q, -dv, qmm);
    }
    VecX gxp, gwp, gxm, gwm;
    eval(xp, qpp, &gxp, &gwp, nullptr, nullptr, nullptr);
    eval(xm, qmm, &gxm, &gwm, nullptr, nullptr, nullptr);
    Hfd.col(k) << (gxp - gxm).segment<3>(3 * v) / (2 * h), (gwp - gwm) / (2 * h);
  }
  const MatX Hd = MatX(Eigen::SparseMatrix<double>(H.selfadjointView<Eigen::Lower>()));
  Hours.topLeftCorner(3, 3) = Hd.block(3 * v, 3 * v, 3, 3);
  Hours.topRightCorner(3, nv) = Hxw.middleRows(3 * v, 3);
  Hours.bottomLeftCorner(nv, 3) = Hxw.middleRows(3 * v, 3).transpose();
  Hours.bottomRightCorner(nv, nv) = Hww;
  const MatX Hfd_sym = 0.5 * (Hfd + Hfd.transpose());
  EXPECT_LT((Hours - Hfd_sym).norm(), 0.05 * Hfd_sym.norm()) << Hours << "\n\n" << Hfd_sym;
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatX>(Hours).eigenvalues().minCoeff(),
            -1e-9 * Hours.norm());
  // Two-way: translating skin and skeleton together changes nothing, so the forces on the skin
  // and the root's translational force cancel (linear momentum is kept).
  Vec3 sum = gw.head<3>();
  for (int i = 0; i < nx / 3; ++i) sum += gx.segment<3>(3 * i);
  EXPECT_LT(sum.norm(), 1e-9 * gx.norm());
  EXPECT_GT(gw.head<3>().norm(), 0.5 * gx.norm());
}

TEST(SkinCollision, SkinVertexPushedIntoTheCapsuleIsExpelled) {
  // Fixed base; an inner vertex starts 5 mm inside the capsule and is pushed inwards by 6 N.
  for (bool with_capsule : {true, false}) {
    Fixture f = legFixture(false, false, false);
    if (with_capsule) addCapsule(f.model);
    f.model.skin.rayleigh_alpha_per_s = 5.0;
    cp::CoupledData d(f.model, f.q0);
    const int v = boreVertex(f, 0.0);
    ASSERT_GE(v, 0);
    setRadius(d.fem.x, v, kRadius - 5e-3, 0.0);
    cp::Actuation act;
    act.drive = {cp::JointDrive::kServo};
    act.target_rad = VecX::Zero(1);
    act.skin_force_n = VecX::Zero(f.model.skin.numDofs());
    const Vec3 p = d.fem.x.segment<3>(3 * v);
    act.skin_force_n.segment<3>(3 * v) = -6.0 * Vec3(0, p.y(), p.z()).normalized();
    int active = 0;
    for (int s = 0; s < 60; ++s) active += cp::coupledStep(f.model, d, act).capsule_contacts;
    const double r = distanceToAxis(d.fem.x, v, 0.0);
    if (with_capsule) {
      EXPECT_GT(active, 0);
      EXPECT_GT(r, kRadius) << "the vertex stays inside the capsule";
      EXPECT_LT(r, kRadius + 0.5e-3) << "the penalty holds it against the 6 N push";
    } else {
      EXPECT_LT(r, kRadius) << "control: without the capsule the push keeps it inside";
    }
  }
}

TEST(SkinCollision, CapsulePenaltyConservesLinearMomentum) {
  // Floating leg at rest, no gravity: a bore vertex pushed into the capsule by 6 N. The momentum
  // changes by the push's impulse alone (the penalty is internal: skin and skeleton get equal and
  // opposite forces).
  Fixture f = legFixture(true, false, false);
  addCapsule(f.model);
  cp::CoupledData d(f.model, f.q0);
  const int v = boreVertex(f, 0.2);
  setRadius(d.fem.x, v, kRadius - 2e-3, 0.2);
  cp::Actuation act;
  act.skin_force_n = VecX::Zero(f.model.skin.numDofs());
  const Vec3 push = -6.0 * Vec3(0, d.fem.x[3 * v + 1], d.fem.x[3 * v + 2] - 0.2).normalized();
  act.skin_force_n.segment<3>(3 * v) = push;
  Vec3 p0, L0;
  cp::totalMomentum(f.model, d, p0, L0);
  int active = 0;
  const int steps = 4;  // short: the semi-implicit skeleton drifts O(dt |v|) per step once it spins
  for (int s = 0; s < steps; ++s) {
    const auto rep = cp::coupledStep(f.model, d, act);
    ASSERT_TRUE(rep.newton_converged) << "step " << s;
    active += rep.capsule_contacts;
  }
  EXPECT_GT(active, steps / 2) << "the vertex should stay in contact";
  Vec3 p1, L1;
  cp::totalMomentum(f.model, d, p1, L1);
  const Vec3 expected = p0 + steps * f.model.timestep_s * push;
  // A one-way penalty force (~6 N, as large as the push) would be off by ~100 x this bound.
  EXPECT_LT((p1 - expected).norm(), 1e-2 * (expected - p0).norm())
      << p0.transpose() << " -> " << p1.transpose() << " expected " << expected.transpose();
}

namespace {

/// Two rubber slabs (20 x 20 x 4 mm below, 15 x 15 x 4 mm above, `gap` apart); no glue.
Fixture twoSheets(double gap, bool self_collision) {
  Fixture f;
  f.model.skeleton = skinbot::test::twoLinkLeg(true);
  f.model.skeleton.gravity_W = Vec3::Zero();
  TetMesh a = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.02, 0.02, 0.004), 4, 4, 2);
  // Centred over the lower one (no tipping moment: the gap below is the sheets' distance).
  TetMesh b = mesh::makeTetBox(Vec3(0.0025, 0.0025, 0.004 + gap), Vec3(0.0175, 0.0175, 0.008 + gap),
                               3, 3, 2);
  TetMesh s;
  s.V.resize(a.numVertices() + b.numVertices(), 3);
  s.V << a.V, b.V;
  s.T.resize(a.numTets() + b.numTets(), 4);
  s.T << a.T, (b.T.array() + a.numVertices()).matrix();
  fem::NeoHookeanMaterial mat;
  mat.youngs_modulus_pa = 1e5;
  mat.poisson_ratio = 0.45;
  mat.density_kg_m3 = 1100;
  fem::FemModelOptions fo;
  fo.gravity_W = Vec3::Zero();
  f.model.skin = fem::makeFemModel(s, {mat}, {}, fo);
  f.model.contact.enabled = false;
  f.q0 = VecX::Zero(f.model.skeleton.nq());
  f.q0[3] = 1.0;
  // Boundary faces (each appears in one tet only).
  std::map<std::array<int, 3>, std::array<int, 3>> faces;
  const int tf[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (int t = 0; t < s.numTets(); ++t)
    for (const auto& lf : tf) {
      std::array<int, 3> tri = {s.T(t, lf[0]), s.T(t, lf[1]), s.T(t, lf[2])};
      std::array<int, 3> key = tri;
      std::sort(key.begin(), key.end());
      if (!faces.erase(key)) faces[key] = tri;
    }
  f.model.collision.self_collision = self_collision;
  f.model.collision.self_faces.resize(static_cast<int>(faces.size()), 3);
  int r = 0;
  for (const auto& [k, tri] : faces)
    f.model.collision.self_faces.row(r++) << tri[0], tri[1], tri[2];
  return f;
}

}  // namespace

TEST(SkinCollision, TwoSheetsPressedTogetherStayApartAndKeepMomentum) {
  // Momentum to round-off needs exact Newton directions (factorizations: stale-factor PCG off);
  // the default PCG keeps it to its linear-solve tolerance (coupled_pcg.cpp).
  cp::CoupledSolverOptions direct;
  direct.stale_factor_pcg_iterations = 0;
  struct Case {
    bool self;
    cp::CoupledSolverOptions solver;
    double momentum_rel;  ///< bound on |p1 - p0| / |p0|
    const char* name;
  };
  for (const Case& k : {Case{true, direct, 1e-8, "direct"}, Case{true, {}, 1e-6, "PCG"},
                        Case{false, {}, 0.0, "PCG"}}) {
    Fixture f = twoSheets(0.002, k.self);
    cp::CoupledData d(f.model, f.q0);
    const int na = 5 * 5 * 3;  // vertices of the lower slab
    // 1 mm per step towards the other sheet (less than d_hat: see skin_collision.h).
    for (int v = na; v < f.model.skin.numVertices(); ++v) d.fem.v[3 * v + 2] = -0.2;
    const Vec3 p0 = fem::linearMomentum(f.model.skin, d.fem.v);
    double gap_min = 1e9;
    int contacts = 0;
    for (int s = 0; s < 30; ++s) {
      const auto rep = cp::coupledStep(f.model, d, {}, {}, k.solver);
      contacts += rep.self_contacts;
      double top_a = -1e9, bottom_b = 1e9;
      for (int v = 0; v < na; ++v) top_a = std::max(top_a, d.fem.x[3 * v + 2]);
      for (int v = na; v < f.model.skin.numVertices(); ++v)
        bottom_b = std::min(bottom_b, d.fem.x[3 * v + 2]);
      gap_min = std::min(gap_min, bottom_b - top_a);
    }
    const Vec3 p1 = fem::linearMomentum(f.model.skin, d.fem.v);
    if (k.self) {
      EXPECT_GT(contacts, 0) << k.name;
      EXPECT_GT(gap_min, 0.0) << k.name << ": the sheets interpenetrate";
      // Penalty forces are internal: the skin's momentum is kept (no glue, no gravity).
      std::printf("%s: relative momentum change %.3g\n", k.name, (p1 - p0).norm() / p0.norm());
      EXPECT_LT((p1 - p0).norm(), k.momentum_rel * p0.norm())
          << k.name << ": " << p0.transpose() << " -> " << p1.transpose();
    } else {
      EXPECT_LT(gap_min, 0.0) << "control: without self-collision the sheets pass through";
    }
  }
}
