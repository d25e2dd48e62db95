// Properties of the two-way coupled step (skeleton + neo-Hookean skin + ground contact).
#include "physics/coupling/coupled_step.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"
#include "physics/coupling/leg_fixture.h"
#include "physics/fem/incremental_potential.h"
#include "physics/multibody/bias_forces.h"
#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/integrate.h"
#include "physics/multibody/link_jacobian.h"
#include "physics/multibody/mass_matrix.h"

using namespace skinbot;
using namespace skinbot::physics;
namespace cp = skinbot::physics::coupling;

using skinbot::test::Fixture;
using skinbot::test::legFixture;

TEST(CoupledStep, GlueStaysExactAndMomentumIsConservedWithoutGravityOrContact) {
  Fixture f = legFixture(true, false, false);
  cp::CoupledData d(f.model, f.q0);
  d.v << 0.2, -0.1, 0.05, 0.5, -0.3, 0.8, 2.0;  // translation, rotation (body frame), knee
  Vec3 p0, L0;
  cp::totalMomentum(f.model, d, p0, L0);
  const double e0 = cp::totalEnergy(f.model, d);
  double glue_max = 0;
  for (int s = 0; s < 80; ++s) {
    const auto rep = cp::coupledStep(f.model, d, {});
    glue_max = std::max(glue_max, rep.glue_violation_max_m);
    ASSERT_TRUE(rep.newton_converged) << "step " << s;
  }
  Vec3 p1, L1;
  cp::totalMomentum(f.model, d, p1, L1);
  // Glue is eliminated exactly: the violation is forward-kinematics round-off.
  EXPECT_LT(glue_max, 1e-12);
  // Internal glue forces cancel; what remains is the O(dt) drift of the semi-implicit skeleton
  // (about 4e-5 per second for the skeleton alone, measured in multibody_step_test).
  EXPECT_LT((p1 - p0).norm(), 2e-3 * p0.norm()) << p0.transpose() << " -> " << p1.transpose();
  EXPECT_LT((L1 - L0).norm(), 2e-2 * L0.norm()) << L0.transpose() << " -> " << L1.transpose();
  // Backward Euler on the skin dissipates: no energy gain.
  EXPECT_LE(cp::totalEnergy(f.model, d), e0 * 1.001);
}

TEST(CoupledStep, EliminationMatchesTheKktSystemOfOneLinearizedStep) {
  // One Newton iteration from the step's start = one solve of DESIGN.md's KKT system.
  Fixture f = legFixture(true, true, false, 1e5);
  cp::CoupledData d(f.model, f.q0);
  d.v << 0.1, 0.0, -0.05, 0.2, 0.4, -0.1, 1.5;
  const double dt = f.model.timestep_s;
  const auto& sk = f.model.skeleton;
  const int nv = sk.nv(), nx = f.model.skin.numDofs(), ng = static_cast<int>(f.model.glue.size());
  // Build the KKT system at the initial iterate (w0 = dt v, y0 = x_hat with glue at phi(q + w0)).
  multibody::Data mbd(sk);
  multibody::massMatrix(sk, mbd, d.q);
  multibody::biasForces(sk, mbd, d.q, d.v);
  const VecX w0 = dt * d.v;
  VecX qw(sk.nq());
  multibody::integrate(sk, d.q, w0, qw);
  multibody::forwardKinematics(sk, mbd, qw);
  fem::FemData fd(f.model.skin);
  fem::IncrementalPotentialTerms& T = fd.terms;
  T.inertia_weight = 1.0 / (dt * dt);
  T.x_ref = d.fem.x;
  T.x_hat = d.fem.x + dt * d.fem.v;
  T.force = f.model.skin.gravity_force_W;
  VecX y0 = T.x_hat;
  MatX Jg(3 * ng, nv);
  for (int i = 0; i < ng; ++i) {
    const auto& g = f.model.glue[i];
    y0.segment<3>(3 * g.vertex) = mbd.p_WL[g.link] + mbd.R_WL[g.link] * g.p_LP;
    Jg.middleRows<3>(3 * i) = multibody::linkJacobian(sk, mbd, g.link, g.p_LP).topRows<3>();
  }
  VecX grad;
  Eigen::SparseMatrix<double> H = f.model.skin.elastic.hessianPattern().pattern();
  fem::incrementalPotentialGradientHessian(f.model.skin, fd, y0, grad, &H);
  const Eigen::SparseMatrix<double> Hfull = H.selfadjointView<Eigen::Lower>();
  const MatX Hd = MatX(Hfull);
  const MatX Hs = mbd.M / (dt * dt);
  const VecX gr = mbd.M * (w0 - dt * d.v) / (dt * dt) + mbd.h;
  // Unknowns [dw, dy, mu]; constraint dy_G - Jg dw = 0 (the glue follows the links).
  const int n = nv + nx + 3 * ng;
  MatX K = MatX::Zero(n, n);
  VecX rhs = VecX::Zero(n);
  K.topLeftCorner(nv, nv) = Hs;
  K.block(nv, nv, nx, nx) = Hd;
  for (int i = 0; i < ng; ++i)
    for (int k = 0; k < 3; ++k) {
      const int row = nv + nx + 3 * i + k, dof = 3 * f.model.glue[i].vertex + k;
      K.block(row, 0, 1, nv) = -Jg.row(3 * i + k);
      K(row, nv + dof) = 1.0;
      K.block(0, row, nv, 1) = -Jg.row(3 * i + k).transpose();
      K(nv + dof, row) = 1.0;
    }
  rhs.head(nv) = -gr;
  rhs.segment(nv, nx) = -grad;
  const VecX sol = K.fullPivLu().solve(rhs);
  // Our step with a single Newton iteration.
  fem::NewtonOptions one;
  one.max_iterations = 1;
  const VecX q_start = d.q;
  cp::coupledStep(f.model, d, {}, one);
  VecX w(nv);
  multibody::difference(sk, q_start, d.q, w);
  const VecX dw = w - w0;
  const VecX dy_free_ours = d.fem.x - y0;
  EXPECT_LT((dw - sol.head(nv)).norm(), 1e-8 * std::max(1.0, sol.head(nv).norm()))
      << dw.transpose() << "\n"
      << sol.head(nv).transpose();
  // Free skin dofs agree (glue dofs follow the exact FK of q + w, a second-order difference).
  double err = 0, scale = 1e-12;
  std::vector<char> glued(nx, 0);
  for (const auto& g : f.model.glue)
    for (int k = 0; k < 3; ++k) glued[3 * g.vertex + k] = 1;
  for (int i = 0; i < nx; ++i)
    if (!glued[i]) {
      err = std::max(err, std::abs(dy_free_ours[i] - sol[nv + i]));
      scale = std::max(scale, std::abs(sol[nv + i]));
    }
  EXPECT_LT(err, 1e-6 * scale) << "free skin dofs";
  // (The multipliers, i.e. the glue forces, are checked by the skin's force balance in
  // Condensation.AffineMapsPredictTheLinearizedStep.)
}

TEST(CoupledStep, HangingSkinIsCarriedByTheGlue) {
  // Fixed-base arm held by a stiff servo: at rest the glue forces carry the skin's weight.
  Fixture f = legFixture(false, true, false, 5e5);
  f.model.servo.kp_nm_per_rad = 200;
  f.model.servo.kd_nms_per_rad = 2;
  f.model.skin.rayleigh_alpha_per_s = 0;
  cp::CoupledData d(f.model, f.q0);
  cp::Actuation act;
  act.drive = {cp::JointDrive::kServo};
  act.target_rad = VecX::Zero(1);
  for (int s = 0; s < 200; ++s) cp::coupledStep(f.model, d, act);
  Vec3 total = Vec3::Zero();
  for (int i = 0; i < static_cast<int>(f.model.glue.size()); ++i)
    total += d.glue_force.segment<3>(3 * i);
  const double weight = f.model.skin.total_mass_kg * 9.81;
  // Force on the skin from the glue balances gravity (+z), within the residual motion.
  EXPECT_NEAR(total.z(), weight, 0.03 * weight);
  EXPECT_NEAR(total.x(), 0.0, 0.03 * weight);
}

TEST(CoupledStep, DroppedSkinnedLegComesToRestOnTheGround) {
  Fixture f = legFixture(true, true, true, 2e5, 0.045);
  f.model.contact.friction_mu = 0.8;
  f.model.skin.rayleigh_alpha_per_s = 2.0;
  cp::CoupledData d(f.model, f.q0);
  cp::Actuation act;
  act.drive = {cp::JointDrive::kServo};
  act.target_rad = VecX::Zero(1);
  double pen = 0;
  Vec3 com_first = Vec3::Zero();
  cp::CoupledStepReport rep;
  for (int s = 0; s < 160; ++s) {
    rep = cp::coupledStep(f.model, d, act);
    pen = std::max(pen, rep.penetration_max_m);
    if (s == 100) com_first = d.q.head<3>();
  }
  EXPECT_LT(pen, 1e-3) << "penetration";
  EXPECT_GT(rep.stick_contacts + rep.slide_contacts, 3);
  const double weight = 9.81 * (f.model.skeleton.totalMass() + f.model.skin.total_mass_kg);
  EXPECT_NEAR(rep.contact_normal_force_n, weight, 0.05 * weight);
  // At rest and not sliding: the root hardly moves over the last 0.3 s.
  EXPECT_LT((d.q.head<3>() - com_first).head<2>().norm(), 1e-3);
  EXPECT_LT(d.v.head<3>().norm(), 0.02);
}

TEST(CoupledStep, ServoTorqueSaturatesAtTheMotorLimit) {
  Fixture f = legFixture(false, true, false);
  f.model.servo.kp_nm_per_rad = 500;  // a far target would need far more than 1.96 N·m
  cp::CoupledData d(f.model, f.q0);
  cp::Actuation act;
  act.drive = {cp::JointDrive::kServo};
  act.target_rad = VecX::Constant(1, 1.5);
  int saturated = 0;
  fem::NewtonOptions newton;
  newton.max_iterations = 12;  // projected Newton converges linearly on the strongly bent skin
  for (int s = 0; s < 30; ++s) {
    const auto rep = cp::coupledStep(f.model, d, act, newton);
    saturated += rep.saturated_joints;
    EXPECT_LE(std::abs(d.tau[0]), 1.96 + 1e-12) << "step " << s;
  }
  EXPECT_GT(saturated, 0);
}

TEST(CoupledStep, ImposedAnglesAreFollowedAndTheirTorqueIsReported) {
  Fixture f = legFixture(false, true, false);
  f.model.skeleton.links[1].torque_limit_nm = 50;  // wide enough not to saturate
  cp::CoupledData d(f.model, f.q0);
  cp::Actuation act;
  act.drive = {cp::JointDrive::kImposed};
  act.target_rad = VecX::Zero(1);
  for (int s = 1; s <= 40; ++s) {
    act.target_rad[0] = 0.3 * std::sin(2.0 * s * f.model.timestep_s);
    cp::coupledStep(f.model, d, act);
    EXPECT_NEAR(d.q[0], act.target_rad[0], 1e-12);
  }
  // Holding the arm horizontal against gravity needs roughly the static torque of the lower link
  // and its half of the skin (sign: the link hangs towards -z, so the torque about +y is negative).
  EXPECT_LT(d.tau[0], 0.0);
  EXPECT_GT(std::abs(d.tau[0]), 0.3 * 9.81 * 0.05 * 0.5);
}

TEST(Condensation, AffineMapsPredictTheLinearizedStep) {
  Fixture f = legFixture(true, true, false, 1e5);
  cp::CoupledData d(f.model, f.q0);
  d.v << 0.05, 0.0, -0.02, 0.1, 0.2, -0.05, 0.5;
  const auto& sk = f.model.skeleton;
  // Contact vertices: a few outer vertices of the lower half; selected: others, not glued.
  std::vector<char> glued(f.model.skin.numVertices(), 0);
  for (const auto& g : f.model.glue) glued[g.vertex] = 1;
  std::vector<int> contact, selected;
  for (int v = 0; v < f.model.skin.numVertices() && (contact.size() < 6 || selected.size() < 5);
       ++v) {
    if (glued[v]) continue;
    if (contact.size() < 6 && v % 7 == 0)
      contact.push_back(v);
    else if (selected.size() < 5 && v % 5 == 0)
      selected.push_back(v);
  }
  const cp::CondensedFrame cf = cp::condenseFrame(f.model, d, contact, selected);
  ASSERT_EQ(cf.DQ_tau.rows(), sk.nv());
  ASSERT_EQ(cf.DQ_f.cols(), 3 * static_cast<int>(contact.size()));
  // A small torque and small contact forces, applied through the full step (one Newton iteration).
  const VecX tau = VecX::Constant(1, 0.05);
  VecX fc(3 * contact.size());
  for (int k = 0; k < fc.size(); ++k) fc[k] = 0.02 * std::sin(1.0 + k);
  cp::Actuation act;
  act.torque_nm = tau;
  act.skin_force_n = VecX::Zero(f.model.skin.numDofs());
  for (size_t k = 0; k < contact.size(); ++k)
    act.skin_force_n.segment<3>(3 * contact[k]) = fc.segment<3>(3 * k);
  fem::NewtonOptions one;
  one.max_iterations = 1;
  const VecX q_start = d.q;
  cp::coupledStep(f.model, d, act, one);
  VecX dq(sk.nv());
  multibody::difference(sk, q_start, d.q, dq);
  const VecX dq_pred = cf.dq0 + cf.DQ_tau * tau + cf.DQ_f * fc;
  EXPECT_LT((dq - dq_pred).norm(), 1e-7 * std::max(1e-3, dq.norm())) << dq.transpose() << "\n"
                                                                     << dq_pred.transpose();
  const VecX x_pred = cf.x0 + cf.X_tau * tau + cf.X_f * fc;
  for (size_t k = 0; k < selected.size(); ++k)
    EXPECT_LT((d.fem.x.segment<3>(3 * selected[k]) - x_pred.segment<3>(3 * k)).norm(), 1e-9)
        << "vertex " << selected[k];
  // The torque map is not trivial: the torque moves the knee and, through the skin, the root.
  EXPECT_GT(std::abs(cf.DQ_tau(6, 0)), 0.0);
  EXPECT_GT(cf.DQ_tau.topRows(6).norm(), 0.0);
  // Glue forces: the linearized skin is in force balance. Elastic forces are internal (the
  // Hessian annihilates translations), so the glue forces plus gravity plus the contact forces
  // equal the skin's inertial force sum_i m_i (x_i - x_hat_i) / dt^2 over all vertices.
  std::vector<int> all(f.model.skin.numVertices());
  for (int v = 0; v < static_cast<int>(all.size()); ++v) all[v] = v;
  cp::CoupledData d2(f.model, f.q0);
  d2.v << 0.05, 0.0, -0.02, 0.1, 0.2, -0.05, 0.5;
  const cp::CondensedFrame cf2 = cp::condenseFrame(f.model, d2, contact, all);
  const VecX x_all = cf2.x0 + cf2.X_tau * tau + cf2.X_f * fc;
  const VecX lambda = cf2.l0 + cf2.L_tau * tau + cf2.L_f * fc;
  const double dt = f.model.timestep_s;
  Vec3 inertial = Vec3::Zero(), glue_sum = Vec3::Zero(), fsum = Vec3::Zero();
  for (int v = 0; v < f.model.skin.numVertices(); ++v) {
    const Vec3 x_hat = d2.fem.x.segment<3>(3 * v) + dt * d2.fem.v.segment<3>(3 * v);
    inertial += f.model.skin.vertex_mass_kg[v] * (x_all.segment<3>(3 * v) - x_hat) / (dt * dt);
  }
  for (int i = 0; i < lambda.size() / 3; ++i) glue_sum += lambda.segment<3>(3 * i);
  for (int k = 0; k < fc.size() / 3; ++k) fsum += fc.segment<3>(3 * k);
  const Vec3 gravity = f.model.skin.total_mass_kg * f.model.skeleton.gravity_W;
  EXPECT_LT((glue_sum + gravity + fsum - inertial).norm(), 1e-6 * std::max(1.0, inertial.norm()))
      << "glue " << glue_sum.transpose() << " inertial " << inertial.transpose();
}

TEST(Condensation, PerPatchForcesAreTheWeightedPerVertexMaps) {
  // Contact vertices in two patches with unequal weights: the per-patch maps equal the
  // per-vertex maps times the spreading matrix W (f_vertex = W f_patch), and the constant
  // parts agree; the per-vertex maps are checked against the stepped system above.
  Fixture f = legFixture(true, true, false, 1e5);
  std::vector<char> glued(f.model.skin.numVertices(), 0);
  for (const auto& g : f.model.glue) glued[g.vertex] = 1;
  std::vector<int> contact, selected;
  for (int v = 0; v < f.model.skin.numVertices() && contact.size() < 6; ++v)
    if (!glued[v] && v % 7 == 0) contact.push_back(v);
  for (int v = 1; v < f.model.skin.numVertices() && selected.size() < 4; v += 11)
    selected.push_back(v);
  std::vector<cp::ContactGroup> groups(2);
  groups[0].vertices = {contact[0], contact[1], contact[2]};
  groups[0].weights = {0.5, 0.3, 0.2};
  groups[1].vertices = {contact[3], contact[4], contact[5]};  // uniform
  auto state = [&](cp::CoupledData& d) { d.v << 0.05, 0.0, -0.02, 0.1, 0.2, -0.05, 0.5; };
  cp::CoupledData d1(f.model, f.q0), d2(f.model, f.q0);
  state(d1), state(d2);
  const cp::CondensedFrame pv = cp::condenseFrame(f.model, d1, contact, selected);
  const cp::CondensedFrame pp = cp::condenseFrame(f.model, d2, groups, selected);
  ASSERT_EQ(pp.DQ_f.cols(), 6);
  MatX W = MatX::Zero(18, 6);
  const double w[6] = {0.5, 0.3, 0.2, 1.0 / 3, 1.0 / 3, 1.0 / 3};
  for (int k = 0; k < 6; ++k) W.block<3, 3>(3 * k, 3 * (k / 3)) = w[k] * Mat3::Identity();
  auto near = [](const MatX& a, const MatX& b) {
    return (a - b).norm() <= 1e-9 * std::max(1.0, b.norm());
  };
  EXPECT_TRUE(near(pp.DQ_f, pv.DQ_f * W));
  EXPECT_TRUE(near(pp.X_f, pv.X_f * W));
  EXPECT_TRUE(near(pp.L_f, pv.L_f * W));
  EXPECT_TRUE(near(pp.DQ_tau, pv.DQ_tau));
  EXPECT_TRUE(near(pp.dq0, pv.dq0));
  EXPECT_TRUE(near(pp.x0, pv.x0));
  EXPECT_TRUE(near(pp.l0, pv.l0));
  EXPECT_GT(pp.DQ_f.norm(), 0.0);
  // The pyramid basis spans the cone's edges: unit tangents orthogonal to the normal.
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(pp.pyramid_basis.col(k).norm(), 1.0, 1e-15);
    EXPECT_NEAR(pp.pyramid_basis.col(k).dot(pp.pyramid_basis.col(4)), 0.0, 1e-15);
  }
}

TEST(CoupledStep, NonFiniteInputsAndResultsStopTheStepNamingStageAndQuantity) {
  Fixture f = legFixture(false, true, false);
  cp::CoupledData d(f.model, f.q0);
  cp::Actuation act;
  act.drive = {cp::JointDrive::kServo};
  act.target_rad = VecX::Zero(1);
  cp::coupledStep(f.model, d, act);  // one good step: the state to keep
  const VecX q = d.q, x = d.fem.x;
  const auto message = [&](const cp::Actuation& a) -> std::string {
    try {
      cp::coupledStep(f.model, d, a);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kNumerical) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "a NaN did not stop the step";
    return "";
  };
  act.target_rad[0] = std::nan("");
  const std::string m = message(act);
  EXPECT_NE(m.find("coupled step 1, stage actuation: target_rad of joint 0 '" +
                   f.model.skeleton.links[1].joint_name + "' is not finite"),
            std::string::npos)
      << m;
  EXPECT_EQ(d.q, q);
  EXPECT_EQ(d.fem.x, x);
  // A NaN parameter (the servo gain) passes the input check and stops the Newton solve at its
  // line search, naming the stage and the quantity; the previous state is kept.
  act.target_rad[0] = 0.1;
  f.model.servo.kp_nm_per_rad = std::nan("");
  const std::string s = message(act);
  EXPECT_NE(s.find("coupled step 1, stage line search: the merit (incremental potential) value "
                   "is NaN"),
            std::string::npos)
      << s;
  EXPECT_EQ(d.q, q);
  EXPECT_EQ(d.fem.x, x);
}
