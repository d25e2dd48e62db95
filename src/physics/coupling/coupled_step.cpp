#include "physics/coupling/coupled_step.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "physics/fem/incremental_potential.h"
#include "physics/multibody/bias_forces.h"
#include "physics/multibody/energy.h"
#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/integrate.h"
#include "physics/multibody/link_jacobian.h"
#include "physics/multibody/mass_matrix.h"
#include "physics/multibody/momentum.h"

namespace skinbot::physics::coupling {
namespace mb = physics::multibody;

CoupledData::CoupledData(const CoupledModel& model, const VecX& q0)
    : q(q0), v(VecX::Zero(model.skeleton.nv())), mb(model.skeleton), fem(model.skin) {
  validateCoupledModel(model);
  if (q0.size() != model.skeleton.nq())
    throwBadInput("CoupledData: q0 has " + std::to_string(q0.size()) + " entries, expected " +
                  std::to_string(model.skeleton.nq()));
  const int nv = model.skeleton.nv(), nx = model.skin.numDofs(),
            ng = static_cast<int>(model.glue.size());
  tau = VecX::Zero(nv);
  glue_force = VecX::Zero(3 * ng);
  if (model.contact.candidates.empty()) {
    candidates.resize(static_cast<size_t>(model.skin.numVertices()));
    for (int i = 0; i < model.skin.numVertices(); ++i) candidates[static_cast<size_t>(i)] = i;
  } else {
    candidates = model.contact.candidates;
  }
  contact_mode.assign(candidates.size(), ContactMode::kFree);
  contact_force.assign(candidates.size(), Vec3::Zero());
  contact_anchor.assign(candidates.size(), Vec2::Zero());
  glue_dof.assign(static_cast<size_t>(nx), 0);
  glue_row_of_dof.assign(static_cast<size_t>(nx), -1);
  for (int i = 0; i < ng; ++i)
    for (int c = 0; c < 3; ++c) {
      const size_t dof = static_cast<size_t>(3 * model.glue[static_cast<size_t>(i)].vertex + c);
      glue_dof[dof] = 1;
      glue_row_of_dof[dof] = 3 * i + c;
    }
  constrained_dof = glue_dof;
  {
    std::vector<char> glue_vertex(static_cast<size_t>(model.skin.numVertices()), 0);
    for (const GlueVertex& g : model.glue) glue_vertex[static_cast<size_t>(g.vertex)] = 1;
    collision = makeSkinCollisionData(model.collision, model.skeleton, model.skin.numVertices(),
                                      glue_vertex);
  }
  Jg = MatX::Zero(3 * ng, nv);
  phi0 = VecX::Zero(3 * ng);
  H = model.skin.elastic.hessianPattern().pattern();
  Hff = H;
  grad = VecX::Zero(nx);
  y = y_trial = dy = z = VecX::Zero(nx);
  w = w_trial = dw = g_w = VecX::Zero(nv);
  P = MatX::Zero(nx, nv);
  Y = MatX::Zero(nx, nv);
  S = MatX::Zero(nv, nv);
}

VecX gluePoints(const CoupledModel& model, CoupledData& data, const Eigen::Ref<const VecX>& q) {
  mb::forwardKinematics(model.skeleton, data.mb, q);
  VecX out(3 * static_cast<int>(model.glue.size()));
  for (size_t i = 0; i < model.glue.size(); ++i) {
    const GlueVertex& g = model.glue[i];
    out.segment<3>(3 * static_cast<int>(i)) = data.mb.p_WL[g.link] + data.mb.R_WL[g.link] * g.p_LP;
  }
  return out;
}

double totalEnergy(const CoupledModel& model, CoupledData& data) {
  double e = mb::kineticEnergy(model.skeleton, data.mb, data.q, data.v) +
             mb::potentialEnergy(model.skeleton, data.mb, data.q);
  e += fem::kineticEnergy(model.skin, data.fem.v) + model.skin.elastic.value(data.fem.x) +
       fem::gravityPotential(model.skin, data.fem.x);
  if (collisionsEnabled(model.collision)) {
    mb::forwardKinematics(model.skeleton, data.mb, data.q);
    e += skinCollisionPenalty(model.collision, model.skeleton, data.mb, data.collision, data.fem.x,
                              {}, nullptr);
  }
  return e;
}

void totalMomentum(const CoupledModel& model, CoupledData& data, Vec3& linear, Vec3& angular) {
  const mb::Momentum m = mb::momentum(model.skeleton, data.mb, data.q, data.v);
  linear = m.linear_W + fem::linearMomentum(model.skin, data.fem.v);
  angular = m.angular_W + fem::angularMomentum(model.skin, data.fem.x, data.fem.v);
}

namespace {

enum class Dof : char { kTorque, kServo, kImposed };

/// Everything that is fixed during one Newton solve (one contact round).
struct RoundSetup {
  std::vector<Dof> joint;  ///< per joint
  VecX joint_torque;       ///< per joint: applied torque for kTorque (incl. saturated)
  VecX joint_target_step;  ///< per joint: target - q_j (servo/imposed), radians
};

struct Ctx {
  const CoupledModel& m;
  CoupledData& d;
  double dt;
  int nv, nx, ng, nj, base;  // base: index of the first joint dof in v
};

/// Skeleton potential Phi_r(w), its gradient and Hessian (nv x nv).
double skeletonPotential(const Ctx& c, const RoundSetup& rs, const VecX& w, VecX* g, MatX* Hs) {
  const MatX& M = c.d.mb.M;
  const VecX& D = c.d.mb.damping;
  const VecX r = w - c.dt * c.d.v;
  const VecX Mr = M * r;
  double phi = 0.5 * r.dot(Mr) / (c.dt * c.dt) +
               0.5 * (D.array() * w.array().square()).sum() / c.dt + c.d.mb.h.dot(w);
  if (g) *g = Mr / (c.dt * c.dt) + (D.array() * w.array()).matrix() / c.dt + c.d.mb.h;
  if (Hs) {
    *Hs = M / (c.dt * c.dt);
    Hs->diagonal() += D / c.dt;
  }
  const double kp = c.m.servo.kp_nm_per_rad, kd = c.m.servo.kd_nms_per_rad;
  for (int j = 0; j < c.nj; ++j) {
    const int k = c.base + j;
    if (rs.joint[j] == Dof::kTorque) {
      phi -= rs.joint_torque[j] * w[k];
      if (g) (*g)[k] -= rs.joint_torque[j];
    } else if (rs.joint[j] == Dof::kServo) {
      const double e = rs.joint_target_step[j] - w[k];
      phi += 0.5 * kp * e * e + 0.5 * kd / c.dt * w[k] * w[k];
      if (g) (*g)[k] += -kp * e + kd / c.dt * w[k];
      if (Hs) (*Hs)(k, k) += kp + kd / c.dt;
    }
  }
  return phi;
}

/// y's glue dofs from w, exactly: y_G = R(q (+) w) r + t(q (+) w); with `jacobian` also the
/// glue Jacobian d y_G / d w at q (+) w (root rotation: body-frame derivative, exact at w = 0).
void setGlueDofs(const Ctx& c, const VecX& q_start, const VecX& w, VecX& y, bool jacobian) {
  const auto& sk = c.m.skeleton;
  VecX qw(sk.nq());
  mb::integrate(sk, q_start, w, qw);
  mb::forwardKinematics(sk, c.d.mb, qw);
  for (int i = 0; i < c.ng; ++i) {
    const GlueVertex& g = c.m.glue[static_cast<size_t>(i)];
    y.segment<3>(3 * g.vertex) = c.d.mb.p_WL[g.link] + c.d.mb.R_WL[g.link] * g.p_LP;
    if (jacobian)
      c.d.Jg.middleRows<3>(3 * i) = mb::linkJacobian(sk, c.d.mb, g.link, g.p_LP).topRows<3>();
  }
}

/// The Newton system at (w, y): fills d.S (skeleton block incl. the skin through the glue),
/// d.g_w, d.grad (full skin gradient), d.H (full skin Hessian), d.Hff (constrained dofs ->
/// identity), d.P (= H_FG Jg on free rows, zero elsewhere); returns Phi, and through the
/// references the glue-row blocks and the free gradient and the max free residual.
struct NewtonSystem {
  double phi = 0, resid = 0, collision_s = 0;
  MatX PG;  ///< 3 #glue x nv: H_GG Jg
  VecX gG;  ///< 3 #glue: skin gradient at the glue dofs (= glue force on the skin)
  VecX gF;  ///< 3 #V: skin gradient with constrained dofs zeroed
};

NewtonSystem assembleNewtonSystem(const Ctx& c, const VecX& q_start, const RoundSetup& rs,
                                  const VecX& w, VecX& y) {
  CoupledData& d = c.d;
  const fem::FemModel& skin = c.m.skin;
  NewtonSystem ns;
  setGlueDofs(c, q_start, w, y, true);
  const bool extended = c.m.collision.self_collision && d.collision.self_pattern.nonZeros() > 0;
  double e_skin;
  if (extended) {
    if (d.H_fem.nonZeros() == 0) d.H_fem = skin.elastic.hessianPattern().pattern();
    e_skin = fem::incrementalPotentialGradientHessian(skin, d.fem, y, d.grad, &d.H_fem);
    d.H = d.H_fem + d.collision.self_pattern;  // union pattern, fixed within the step
  } else {
    const Eigen::SparseMatrix<double>& pat = skin.elastic.hessianPattern().pattern();
    if (d.H.nonZeros() != pat.nonZeros()) d.H = pat;  // back from an extended pattern
    e_skin = fem::incrementalPotentialGradientHessian(skin, d.fem, y, d.grad, &d.H);
  }
  MatX Hs;
  const double phi_r = skeletonPotential(c, rs, w, &d.g_w, &Hs);
  ns.phi = e_skin + phi_r;
  // P = H Jfull restricted: rows of every dof coupled to a glue dof (H symmetric, lower stored),
  // plus the capsules' skin-skeleton cross terms.
  d.P.setZero();
  if (collisionsEnabled(c.m.collision)) {
    const double tc = nowSeconds();
    CollisionDerivatives cd;
    cd.grad_x = &d.grad;
    cd.grad_w = &d.g_w;
    cd.H_xx = &d.H;
    cd.H_xw = &d.P;
    cd.H_ww = &Hs;
    ns.phi += skinCollisionPenalty(c.m.collision, c.m.skeleton, d.mb, d.collision, y, cd,
                                   &d.collision_stats);
    ns.collision_s = nowSeconds() - tc;
  }
  const std::vector<int>& glue_row_of_dof = d.glue_row_of_dof;
  const auto& H = d.H;
  for (int col = 0; col < H.outerSize(); ++col) {
    const int gc = glue_row_of_dof[static_cast<size_t>(col)];
    for (Eigen::SparseMatrix<double>::InnerIterator itr(H, col); itr; ++itr) {
      const int row = static_cast<int>(itr.row());
      const int gr = glue_row_of_dof[static_cast<size_t>(row)];
      if (gc >= 0) d.P.row(row) += itr.value() * d.Jg.row(gc);
      if (gr >= 0 && row != col) d.P.row(col) += itr.value() * d.Jg.row(gr);
    }
  }
  // Skeleton block: H_ww = Hs + Jg^T H_GG Jg; gradient g_w += Jg^T g_G.
  MatX& PG = ns.PG;
  VecX& gG = ns.gG;
  PG.resize(3 * c.ng, c.nv);
  gG.resize(3 * c.ng);
  for (int i = 0; i < c.ng; ++i)
    for (int k = 0; k < 3; ++k) {
      const int dof = 3 * c.m.glue[static_cast<size_t>(i)].vertex + k;
      PG.row(3 * i + k) = d.P.row(dof);
      gG[3 * i + k] = d.grad[dof];
    }
  d.S = Hs + d.Jg.transpose() * PG;
  d.g_w += d.Jg.transpose() * gG;
  // Free-dof system: constrained rows/cols -> identity; B = P on free rows.
  d.Hff = d.H;
  {
    double* val = d.Hff.valuePtr();
    for (int col = 0; col < d.Hff.outerSize(); ++col) {
      for (Eigen::SparseMatrix<double>::InnerIterator itr(d.Hff, col); itr; ++itr) {
        const int row = static_cast<int>(itr.row());
        if (d.constrained_dof[static_cast<size_t>(row)] ||
            d.constrained_dof[static_cast<size_t>(col)]) {
          val[&itr.valueRef() - val] = (row == col) ? 1.0 : 0.0;
        }
      }
    }
  }
  VecX& gF = ns.gF;
  gF = d.grad;
  for (int i = 0; i < c.nx; ++i)
    if (d.constrained_dof[static_cast<size_t>(i)]) {
      gF[i] = 0.0;
      d.P.row(i).setZero();
    }
  // Residual check (free skin dofs and non-imposed skeleton dofs).
  double resid = gF.cwiseAbs().maxCoeff();
  for (int k = 0; k < c.nv; ++k) {
    const int j = k - c.base;
    if (j >= 0 && rs.joint[j] == Dof::kImposed) continue;
    resid = std::max(resid, std::abs(d.g_w[k]));
  }
  ns.resid = resid;
  return ns;
}

/// Symbolic analysis on the first factorization and after a self-collision pattern change.
void analyzeIfNeeded(CoupledData& d) {
  if (!d.factor.analyzed() || d.collision.pattern_changed ||
      d.factor.analyzedNonZeros() != d.Hff.nonZeros()) {
    d.factor.analyze(d.Hff);
    d.collision.pattern_changed = false;
  }
}

struct NewtonResult {
  int iterations = 0;
  bool converged = false;
  double residual = 0;
};

/// Minimizes Phi over (w, free skin dofs) with the round's constraints.
NewtonResult solveRound(const Ctx& c, const VecX& q_start, const RoundSetup& rs,
                        const fem::NewtonOptions& opt, CoupledStepReport& rep,
                        const std::string& what) {
  CoupledData& d = c.d;
  const fem::FemModel& skin = c.m.skin;
  NewtonResult res;
  VecX& y = d.y;
  VecX& w = d.w;
  // Imposed joints sit at their targets from the start.
  for (int j = 0; j < c.nj; ++j)
    if (rs.joint[j] == Dof::kImposed) w[c.base + j] = rs.joint_target_step[j];
  const bool collide = collisionsEnabled(c.m.collision);
  auto totalPhi = [&](const VecX& ww, VecX& yy) {
    setGlueDofs(c, q_start, ww, yy, false);
    double e = fem::incrementalPotentialValue(skin, d.fem, yy);
    if (collide && std::isfinite(e)) {
      const double tc = nowSeconds();
      e += skinCollisionPenalty(c.m.collision, c.m.skeleton, d.mb, d.collision, yy, {}, nullptr);
      rep.collision_s += nowSeconds() - tc;
    }
    return std::isfinite(e) ? e + skeletonPotential(c, rs, ww, nullptr, nullptr) : e;
  };
  // Gradient refresh at the final iterate (for the force read-outs).
  auto refreshGradient = [&]() {
    setGlueDofs(c, q_start, w, y, true);
    fem::incrementalPotentialGradientHessian(skin, d.fem, y, d.grad, nullptr);
    skeletonPotential(c, rs, w, &d.g_w, nullptr);
    if (collide) {
      CollisionDerivatives cd;
      cd.grad_x = &d.grad;
      cd.grad_w = &d.g_w;
      skinCollisionPenalty(c.m.collision, c.m.skeleton, d.mb, d.collision, y, cd,
                           &d.collision_stats);
    }
  };
  double weight = std::max(1.0, 9.81 * (c.m.skeleton.totalMass() + skin.total_mass_kg));
  // Forces balance to 1e-5 of the robot's weight (absolute tolerances stall at round-off).
  const double force_tol = std::max(opt.residual_tolerance_n, 1e-5 * weight);
  const double step_tol = std::max(opt.step_tolerance_m, 1e-9);
  for (int it = 0; it < opt.max_iterations; ++it) {
    double t0 = nowSeconds();
    NewtonSystem ns = assembleNewtonSystem(c, q_start, rs, w, y);
    const double phi = ns.phi;
    const double resid = ns.resid;
    res.residual = resid;
    const VecX& gF = ns.gF;
    const VecX& gG = ns.gG;
    rep.assembly_s += nowSeconds() - t0;
    rep.collision_s += ns.collision_s;
    if (!std::isfinite(resid))
      throwNumerical(what + ": non-finite gradient at Newton iteration " + std::to_string(it));
    if (resid <= force_tol) {
      res.converged = true;
      break;
    }
    t0 = nowSeconds();
    analyzeIfNeeded(d);
    d.factor.factorize(d.Hff);
    rep.factorization_s += nowSeconds() - t0;
    t0 = nowSeconds();
    d.factor.solve(d.P, d.Y);  // Y = Hff^-1 B
    d.factor.solve(gF, d.z);   // z = Hff^-1 g_F
    rep.solve_s += nowSeconds() - t0;
    t0 = nowSeconds();
    MatX Sc = d.S - d.P.transpose() * d.Y;
    VecX r = -d.g_w + d.P.transpose() * d.z;
    for (int j = 0; j < c.nj; ++j)
      if (rs.joint[j] == Dof::kImposed) {
        const int k = c.base + j;
        Sc.row(k).setZero();
        Sc.col(k).setZero();
        Sc(k, k) = 1.0;
        r[k] = 0.0;
      }
    Eigen::LDLT<MatX> ldlt(Sc);
    d.dw = ldlt.solve(r);
    d.dy = -d.z - d.Y * d.dw;
    for (int i = 0; i < c.nx; ++i)
      if (d.constrained_dof[static_cast<size_t>(i)]) d.dy[i] = 0.0;  // glue dofs follow w exactly
    const VecX dyg = d.Jg * d.dw;
    rep.skeleton_s += nowSeconds() - t0;
    if (!d.dw.allFinite() || !d.dy.allFinite())
      throwNumerical(what + ": non-finite Newton step at iteration " + std::to_string(it));
    // Backtracking line search on Phi.
    const double slope = d.g_w.dot(d.dw) + gF.dot(d.dy) + gG.dot(dyg);
    double alpha = 1.0;
    bool accepted = false;
    for (int h = 0; h <= opt.max_line_search_halvings; ++h) {
      d.w_trial = w + alpha * d.dw;
      d.y_trial = y + alpha * d.dy;
      const double phi_t = totalPhi(d.w_trial, d.y_trial);
      if (std::isfinite(phi_t) &&
          phi_t <= phi + opt.armijo_c * alpha * slope + 1e-12 * std::abs(phi)) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) {
      // Armijo undecidable at round-off: take the full step if it is finite.
      d.w_trial = w + d.dw;
      d.y_trial = y + d.dy;
      if (!std::isfinite(totalPhi(d.w_trial, d.y_trial)))
        throwNumerical(what +
                       ": line search failed (a skin tetrahedron inverts along every step length)");
    }
    if (it >= 25)
      log::debug(what + ": Newton iteration " + std::to_string(it) + " residual " +
                 std::to_string(resid) + " alpha " + std::to_string(alpha) +
                 (accepted ? "" : " (Armijo fallback)") + " slope " + std::to_string(slope) +
                 " |dw| " + std::to_string(d.dw.norm()));
    w.swap(d.w_trial);
    y.swap(d.y_trial);
    ++res.iterations;
    if (alpha * std::max(d.dy.cwiseAbs().maxCoeff(), d.dw.cwiseAbs().maxCoeff()) <= step_tol) {
      res.converged = true;
      refreshGradient();  // the gradient at the final iterate, for the force read-out
      break;
    }
  }
  if (!res.converged) refreshGradient();
  // g_w at the final iterate includes the skin's pull through the glue.
  VecX gG(3 * c.ng);
  for (int i = 0; i < c.ng; ++i)
    gG.segment<3>(3 * i) = d.grad.segment<3>(3 * c.m.glue[static_cast<size_t>(i)].vertex);
  d.g_w += d.Jg.transpose() * gG;
  return res;
}

Ctx makeCtx(const CoupledModel& m, CoupledData& d) {
  const auto& sk = m.skeleton;
  return Ctx{m,
             d,
             m.timestep_s,
             sk.nv(),
             m.skin.numDofs(),
             static_cast<int>(m.glue.size()),
             sk.numJoints(),
             sk.floating_base ? 6 : 0};
}

/// Backward-Euler terms of the skin's incremental potential for a step from (x, v).
void setSkinStepTerms(const CoupledModel& m, CoupledData& d, double dt) {
  fem::IncrementalPotentialTerms& T = d.fem.terms;
  T.inertia_weight = 1.0 / (dt * dt);
  T.mass_damping_weight = m.skin.rayleigh_alpha_per_s / dt;
  T.stiffness_damping_weight = 0.0;  // stiffness damping is not used in the coupled step
  T.x_ref = d.fem.x;
  T.x_hat = d.fem.x + dt * d.fem.v;
  T.force = m.skin.gravity_force_W;
}

}  // namespace

CoupledStepReport coupledStep(const CoupledModel& m, CoupledData& d, const Actuation& act,
                              const fem::NewtonOptions& newton) {
  const double t_start = nowSeconds();
  const auto& sk = m.skeleton;
  const Ctx c = makeCtx(m, d);
  const std::string what = "coupled step " + std::to_string(d.step_index);
  if (!act.drive.empty() && static_cast<int>(act.drive.size()) != c.nj)
    throwBadInput(what + ": actuation has " + std::to_string(act.drive.size()) +
                  " drives, expected " + std::to_string(c.nj));
  if (act.torque_nm.size() != 0 && act.torque_nm.size() != c.nj)
    throwBadInput(what + ": actuation torque has " + std::to_string(act.torque_nm.size()) +
                  " entries, expected " + std::to_string(c.nj));
  if (act.target_rad.size() != 0 && act.target_rad.size() != c.nj)
    throwBadInput(what + ": actuation target has " + std::to_string(act.target_rad.size()) +
                  " entries, expected " + std::to_string(c.nj));
  CoupledStepReport rep;
  rep.step_index = d.step_index;
  const VecX q_start = d.q, v_start = d.v, x_start = d.fem.x, xd_start = d.fem.v;

  // ---- skeleton and glue at the start of the step ----
  double t0 = nowSeconds();
  mb::massMatrix(sk, d.mb, d.q);
  mb::biasForces(sk, d.mb, d.q, d.v);
  mb::forwardKinematics(sk, d.mb, d.q);
  for (int i = 0; i < c.ng; ++i) {
    const GlueVertex& g = m.glue[static_cast<size_t>(i)];
    d.phi0.segment<3>(3 * i) = d.mb.p_WL[g.link] + d.mb.R_WL[g.link] * g.p_LP;
    const MatX& J = mb::linkJacobian(sk, d.mb, g.link, g.p_LP);
    d.Jg.middleRows<3>(3 * i) = J.topRows<3>();
  }
  rep.skeleton_s += nowSeconds() - t0;

  // ---- joint setup ----
  RoundSetup rs;
  rs.joint.assign(static_cast<size_t>(c.nj), Dof::kTorque);
  rs.joint_torque = VecX::Zero(c.nj);
  rs.joint_target_step = VecX::Zero(c.nj);
  for (int j = 0; j < c.nj; ++j) {
    const JointDrive drv =
        act.drive.empty() ? JointDrive::kTorque : act.drive[static_cast<size_t>(j)];
    if (drv == JointDrive::kTorque) {
      rs.joint[j] = Dof::kTorque;
      rs.joint_torque[j] = act.torque_nm.size() ? act.torque_nm[j] : 0.0;
    } else {
      if (act.target_rad.size() == 0)
        throwBadInput(what + ": servo or imposed joints need target angles");
      rs.joint[j] = drv == JointDrive::kServo ? Dof::kServo : Dof::kImposed;
      rs.joint_target_step[j] = act.target_rad[j] - d.q[sk.jointQIndex(j)];
    }
  }
  auto limitOf = [&](int j) { return sk.links[static_cast<size_t>(j + 1)].torque_limit_nm; };
  if (m.saturate_torques)
    for (int j = 0; j < c.nj; ++j)
      if (rs.joint[j] == Dof::kTorque && limitOf(j) > 0)
        rs.joint_torque[j] = std::clamp(rs.joint_torque[j], -limitOf(j), limitOf(j));

  // ---- skin terms (backward Euler) ----
  setSkinStepTerms(m, d, c.dt);
  fem::IncrementalPotentialTerms& T = d.fem.terms;
  if (m.collision.self_collision) {
    const double tc = nowSeconds();
    updateSelfCollisionCandidates(m.collision, d.collision, d.fem.x, T.x_hat);
    rep.collision_s += nowSeconds() - tc;
    rep.assembly_s += nowSeconds() - tc;
  }
  VecX base_force = m.skin.gravity_force_W;
  if (act.skin_force_n.size() != 0) {
    if (act.skin_force_n.size() != c.nx)
      throwBadInput(what + ": skin_force_n has " + std::to_string(act.skin_force_n.size()) +
                    " entries, expected 3 #V = " + std::to_string(c.nx));
    base_force += act.skin_force_n;
  }

  // ---- contact: initial active set ----
  const double gz = m.contact.ground_z_m;
  const size_t ncand = d.candidates.size();
  if (m.contact.enabled) {
    for (size_t k = 0; k < ncand; ++k) {
      const int vtx = d.candidates[k];
      if (d.contact_mode[k] == ContactMode::kFree && T.x_hat[3 * vtx + 2] < gz) {
        d.contact_mode[k] = ContactMode::kStick;
        d.contact_anchor[k] = d.fem.x.segment<2>(3 * vtx);
      } else if (d.contact_mode[k] != ContactMode::kFree) {
        // Every step starts from static friction; the rounds below switch to sliding where the
        // holding force leaves the friction cone.
        d.contact_mode[k] = ContactMode::kStick;
        d.contact_anchor[k] = d.fem.x.segment<2>(3 * vtx);
      }
    }
  } else {
    std::fill(d.contact_mode.begin(), d.contact_mode.end(), ContactMode::kFree);
  }

  // Initial iterate: skeleton predictor w = dt v, skin at x_hat (at x_n, which is collision-
  // free, when self-collision candidates exist: the predictor may have crossed a sheet).
  d.w = c.dt * d.v;
  d.y = d.collision.self_pairs.empty() ? T.x_hat : d.fem.x;
  std::vector<Vec2> slide_dir(ncand, Vec2::Zero());

  try {
    for (int round = 0; round < m.contact.max_rounds; ++round) {
      ++rep.contact_rounds;
      // Constraints of this round.
      d.constrained_dof = d.glue_dof;
      T.force = base_force;
      for (size_t k = 0; k < ncand; ++k) {
        const int vtx = d.candidates[k];
        if (d.contact_mode[k] == ContactMode::kStick) {
          for (int a = 0; a < 3; ++a) d.constrained_dof[static_cast<size_t>(3 * vtx + a)] = 1;
          d.y.segment<2>(3 * vtx) = d.contact_anchor[k];
          d.y[3 * vtx + 2] = gz;
        } else if (d.contact_mode[k] == ContactMode::kSlide) {
          d.constrained_dof[static_cast<size_t>(3 * vtx + 2)] = 1;
          d.y[3 * vtx + 2] = gz;
          const double fn = std::max(d.contact_force[k].z(), 0.0);
          T.force.segment<2>(3 * vtx) -= m.contact.friction_mu * fn * slide_dir[k];
        }
      }
      const NewtonResult nr = solveRound(c, q_start, rs, newton, rep, what);
      rep.newton_iterations += nr.iterations;
      rep.newton_converged = rep.newton_converged && nr.converged;
      rep.residual_n = nr.residual;

      bool changed = false;
      // Torques: saturation of servo / imposed joints.
      const double kp = m.servo.kp_nm_per_rad, kd = m.servo.kd_nms_per_rad;
      for (int j = 0; j < c.nj; ++j) {
        const int k = c.base + j;
        double tj = 0;
        if (rs.joint[j] == Dof::kServo)
          tj = kp * (rs.joint_target_step[j] - d.w[k]) - kd * d.w[k] / c.dt;
        else if (rs.joint[j] == Dof::kImposed)
          tj = d.g_w[k];  // the torque the motion needs
        else
          continue;
        if (m.saturate_torques && limitOf(j) > 0 && std::abs(tj) > limitOf(j)) {
          rs.joint[j] = Dof::kTorque;
          rs.joint_torque[j] = std::copysign(limitOf(j), tj);
          ++rep.saturated_joints;
          changed = true;
        }
      }
      // Contact forces and mode changes.
      if (m.contact.enabled) {
        for (size_t k = 0; k < ncand; ++k) {
          const int vtx = d.candidates[k];
          const ContactMode mode = d.contact_mode[k];
          if (mode == ContactMode::kFree) {
            d.contact_force[k].setZero();
            if (d.y[3 * vtx + 2] < gz - m.contact.penetration_tolerance_m) {
              d.contact_mode[k] = ContactMode::kStick;
              d.contact_anchor[k] = x_start.segment<2>(3 * vtx);
              changed = true;
            }
            continue;
          }
          Vec3 f = d.grad.segment<3>(3 * vtx);  // ground force on the skin
          if (mode == ContactMode::kSlide)
            f.head<2>() = -m.contact.friction_mu * std::max(f.z(), 0.0) * slide_dir[k];
          d.contact_force[k] = f;
          if (f.z() <= 0) {  // breaking: the ground would have to pull
            d.contact_mode[k] = ContactMode::kFree;
            d.contact_force[k].setZero();
            changed = true;
          } else if (mode == ContactMode::kStick &&
                     f.head<2>().norm() > m.contact.friction_mu * f.z() * (1 + 1e-9)) {
            d.contact_mode[k] = ContactMode::kSlide;
            slide_dir[k] = -f.head<2>().normalized();  // it slips against the holding force
            changed = true;
          } else if (mode == ContactMode::kSlide) {
            // Sliding needs motion along the assumed slip direction; otherwise friction holds it.
            const Vec2 slip = d.y.segment<2>(3 * vtx) - d.contact_anchor[k];
            if (slip.dot(slide_dir[k]) <= 0) {
              d.contact_mode[k] = ContactMode::kStick;
              changed = true;
            }
          }
        }
      }
      if (!changed) break;
      if (round + 1 == m.contact.max_rounds) rep.contact_converged = false;
    }
  } catch (const Error&) {
    d.q = q_start;
    d.v = v_start;
    d.fem.x = x_start;
    d.fem.v = xd_start;
    throw;
  }

  // ---- commit ----
  const VecX w = d.w;
  VecX q_next(sk.nq());
  mb::integrate(sk, d.q, w, q_next);
  const VecX v_next = w / c.dt;
  VecX y = d.y;
  // The glue dofs were set from q (+) w exactly: the violation is the round-off of the FK.
  const VecX glue_exact = gluePoints(m, d, q_next);
  rep.glue_violation_max_m = 0.0;
  for (int i = 0; i < c.ng; ++i)
    rep.glue_violation_max_m = std::max(
        rep.glue_violation_max_m,
        (y.segment<3>(3 * m.glue[static_cast<size_t>(i)].vertex) - glue_exact.segment<3>(3 * i))
            .norm());
  const VecX xd_next = (y - x_start) / c.dt;
  if (!q_next.allFinite() || !v_next.allFinite() || !y.allFinite() || !xd_next.allFinite()) {
    d.q = q_start;
    d.v = v_start;
    d.fem.x = x_start;
    d.fem.v = xd_start;
    throwNumerical(what + ": non-finite state after the solve; the previous state is kept");
  }
  for (int i = 0; i < c.ng; ++i)
    d.glue_force.segment<3>(3 * i) = d.grad.segment<3>(3 * m.glue[static_cast<size_t>(i)].vertex);
  d.tau.setZero();
  const double kp = m.servo.kp_nm_per_rad, kd = m.servo.kd_nms_per_rad;
  for (int j = 0; j < c.nj; ++j) {
    const int k = c.base + j;
    if (rs.joint[j] == Dof::kTorque)
      d.tau[k] = rs.joint_torque[j];
    else if (rs.joint[j] == Dof::kServo)
      d.tau[k] = kp * (rs.joint_target_step[j] - w[k]) - kd * w[k] / c.dt;
    else
      d.tau[k] = d.g_w[k];
  }
  d.q = q_next;
  d.v = v_next;
  d.fem.x = y;
  d.fem.v = xd_next;
  ++d.step_index;
  ++d.fem.step_index;

  double pen = 0;
  for (int i = 0; i < m.skin.numVertices(); ++i) pen = std::max(pen, gz - y[3 * i + 2]);
  rep.penetration_max_m = m.contact.enabled ? pen : 0.0;
  for (size_t k = 0; k < ncand; ++k) {
    if (d.contact_mode[k] == ContactMode::kStick) ++rep.stick_contacts;
    if (d.contact_mode[k] == ContactMode::kSlide) ++rep.slide_contacts;
    rep.contact_normal_force_n += d.contact_force[k].z();
  }
  rep.capsule_contacts = d.collision_stats.capsule_active;
  rep.self_contacts = d.collision_stats.self_active;
  rep.self_candidates = static_cast<int>(d.collision.self_pairs.size());
  rep.capsule_depth_max_m = d.collision_stats.capsule_depth_max_m;
  rep.self_gap_min_m = d.collision_stats.self_gap_min_m;
  rep.energy_j = totalEnergy(m, d);
  rep.total_s = nowSeconds() - t_start;
  d.last = rep;
  return rep;
}

CondensedFrame condenseFrame(const CoupledModel& m, CoupledData& d, const std::vector<int>& contact,
                             const std::vector<int>& selected) {
  std::vector<ContactGroup> groups(contact.size());
  for (size_t k = 0; k < contact.size(); ++k) groups[k].vertices = {contact[k]};
  return condenseFrame(m, d, groups, selected);
}

CondensedFrame condenseFrame(const CoupledModel& m, CoupledData& d,
                             const std::vector<ContactGroup>& groups,
                             const std::vector<int>& selected) {
  const double t_start = nowSeconds();
  const auto& sk = m.skeleton;
  const Ctx c = makeCtx(m, d);
  for (size_t k = 0; k < groups.size(); ++k) {
    const ContactGroup& g = groups[k];
    const std::string where = "condenseFrame: contact group " + std::to_string(k);
    if (g.vertices.empty()) throwBadInput(where + " has no vertices");
    if (!g.weights.empty() && g.weights.size() != g.vertices.size())
      throwBadInput(where + " has " + std::to_string(g.weights.size()) + " weights for " +
                    std::to_string(g.vertices.size()) + " vertices");
    for (int v : g.vertices) {
      if (v < 0 || v >= m.skin.numVertices())
        throwBadInput(where + ": vertex " + std::to_string(v) + " out of range");
      if (d.glue_dof[static_cast<size_t>(3 * v)])
        throwBadInput(where + ": vertex " + std::to_string(v) + " is a glue vertex");
    }
  }
  for (int v : selected)
    if (v < 0 || v >= m.skin.numVertices())
      throwBadInput("condenseFrame: selected vertex " + std::to_string(v) + " out of range");
  CondensedFrame cf;
  double t0 = nowSeconds();
  mb::massMatrix(sk, d.mb, d.q);
  mb::biasForces(sk, d.mb, d.q, d.v);
  RoundSetup rs;
  rs.joint.assign(static_cast<size_t>(c.nj), Dof::kTorque);
  rs.joint_torque = VecX::Zero(c.nj);  // tau enters linearly below
  rs.joint_target_step = VecX::Zero(c.nj);
  setSkinStepTerms(m, d, c.dt);
  const fem::IncrementalPotentialTerms& T = d.fem.terms;
  d.constrained_dof = d.glue_dof;
  if (m.collision.self_collision)
    updateSelfCollisionCandidates(m.collision, d.collision, d.fem.x, T.x_hat);
  VecX w = c.dt * d.v;
  VecX y = T.x_hat;
  NewtonSystem ns = assembleNewtonSystem(c, d.q, rs, w, y);
  cf.assembly_s = nowSeconds() - t0;
  t0 = nowSeconds();
  analyzeIfNeeded(d);
  d.factor.factorize(d.Hff);
  cf.factorization_s = nowSeconds() - t0;
  // One multi-column solve: [B | g_F | E_f] (nv + 1 + 3 #groups columns).
  t0 = nowSeconds();
  const int nc = static_cast<int>(groups.size());
  const int ncol = c.nv + 1 + 3 * nc;
  MatX rhs = MatX::Zero(c.nx, ncol);
  rhs.leftCols(c.nv) = d.P;
  rhs.col(c.nv) = ns.gF;
  for (int k = 0; k < nc; ++k) {
    const ContactGroup& g = groups[static_cast<size_t>(k)];
    for (size_t i = 0; i < g.vertices.size(); ++i) {
      const double wi =
          g.weights.empty() ? 1.0 / static_cast<double>(g.vertices.size()) : g.weights[i];
      for (int a = 0; a < 3; ++a) rhs(3 * g.vertices[i] + a, c.nv + 1 + 3 * k + a) += wi;
    }
  }
  const MatX sol = d.factor.solve(rhs);
  cf.solve_s = nowSeconds() - t0;
  // B = P is non-zero only on the rows coupled to the skeleton (next to glue or capsule
  // vertices): its products use those rows alone.
  std::vector<int> prow;
  for (int i = 0; i < c.nx; ++i)
    if (d.P.row(i).cwiseAbs().maxCoeff() > 0) prow.push_back(i);
  auto BtTimes = [&](const auto& X) {  // P^T X over the coupled rows
    MatX out = MatX::Zero(c.nv, X.cols());
    for (int i : prow) out.noalias() += d.P.row(i).transpose() * X.row(i);
    return out;
  };
  const auto Y = sol.leftCols(c.nv);
  const auto z = sol.col(c.nv);
  const auto Z = sol.rightCols(3 * nc);
  const MatX Sc = d.S - BtTimes(Y);
  const Eigen::LDLT<MatX> ldlt(Sc);
  // dw = Sc^-1 (-g_w + B^T z + E_tau tau - B^T Z f); dy_F = -z + Z f - Y dw.
  // Columns of the affine maps: [constant | tau (nj) | f (3 #groups)].
  const int nm = 1 + c.nj + 3 * nc;
  MatX Wr = MatX::Zero(c.nv, nm);
  Wr.col(0) = -d.g_w + BtTimes(z);
  for (int j = 0; j < c.nj; ++j) Wr(c.base + j, 1 + j) = 1.0;
  if (nc > 0) Wr.rightCols(3 * nc) = -BtTimes(Z);
  const MatX DW = ldlt.solve(Wr);
  cf.dq0 = w + DW.col(0);  // tangent step: dq = w + dw (w = dt v, the predictor)
  cf.DQ_tau = DW.middleCols(1, c.nj);
  cf.DQ_f = DW.rightCols(3 * nc);
  // Skin rows, only where needed: the selected vertices and the dofs next to glue dofs (for
  // the glue forces). Free dofs: dy = [-z | 0 | Z] - Y DW; glue dofs: dy = Jg DW.
  std::vector<char> need(static_cast<size_t>(c.nx), 0);
  for (int v : selected)
    for (int a = 0; a < 3; ++a) need[static_cast<size_t>(3 * v + a)] = 1;
  const std::vector<int>& row_of = d.glue_row_of_dof;
  for (int col = 0; col < d.H.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.H, col); it; ++it) {
      const int row = static_cast<int>(it.row());
      if (row_of[static_cast<size_t>(row)] >= 0 || row_of[static_cast<size_t>(col)] >= 0)
        need[static_cast<size_t>(row)] = need[static_cast<size_t>(col)] = 1;
    }
  std::vector<int> pos(static_cast<size_t>(c.nx), -1);
  std::vector<int> rows;
  for (int i = 0; i < c.nx; ++i)
    if (need[static_cast<size_t>(i)]) {
      pos[static_cast<size_t>(i)] = static_cast<int>(rows.size());
      rows.push_back(i);
    }
  MatX DY(static_cast<int>(rows.size()), nm);
  for (size_t r = 0; r < rows.size(); ++r) {
    const int i = rows[r];
    const int g = row_of[static_cast<size_t>(i)];
    if (g >= 0) {
      DY.row(static_cast<int>(r)) = d.Jg.row(g) * DW;
    } else {
      DY.row(static_cast<int>(r)) = -Y.row(i) * DW;
      DY(static_cast<int>(r), 0) -= z[i];
      if (nc > 0) DY.row(static_cast<int>(r)).tail(3 * nc) += Z.row(i);
    }
  }
  const int ns_sel = static_cast<int>(selected.size());
  MatX Xs(3 * ns_sel, nm);
  for (int k = 0; k < ns_sel; ++k)
    for (int a = 0; a < 3; ++a) {
      const int i = 3 * selected[static_cast<size_t>(k)] + a;
      Xs.row(3 * k + a) = DY.row(pos[static_cast<size_t>(i)]);
      Xs(3 * k + a, 0) += y[i];
    }
  cf.x0 = Xs.col(0);
  cf.X_tau = Xs.middleCols(1, c.nj);
  cf.X_f = Xs.rightCols(3 * nc);
  // Glue forces: lambda = g_G + (rows G of H) dy, linearized.
  MatX L = MatX::Zero(3 * c.ng, nm);
  for (int col = 0; col < d.H.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.H, col); it; ++it) {
      const int row = static_cast<int>(it.row());
      if (row_of[static_cast<size_t>(row)] >= 0)
        L.row(row_of[static_cast<size_t>(row)]) +=
            it.value() * DY.row(pos[static_cast<size_t>(col)]);
      if (row != col && row_of[static_cast<size_t>(col)] >= 0)
        L.row(row_of[static_cast<size_t>(col)]) +=
            it.value() * DY.row(pos[static_cast<size_t>(row)]);
    }
  cf.l0 = ns.gG + L.col(0);
  cf.L_tau = L.middleCols(1, c.nj);
  cf.L_f = L.rightCols(3 * nc);
  cf.total_s = nowSeconds() - t_start;
  return cf;
}

}  // namespace skinbot::physics::coupling
