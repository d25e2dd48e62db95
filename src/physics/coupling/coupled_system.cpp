// Assembly stage of the coupled step: the skin's backward-Euler terms, the skeleton potential,
// the exact glue elimination and the Newton system (coupled_stages.h).
//
// Products are written `buffer.noalias() = expression` where the original code constructed a
// temporary from the same expression: Eigen evaluates both the same way, so the results are
// bit for bit those of the earlier single-function step, without the allocation.
#include <algorithm>
#include <cmath>
#include <string>

#include "core/timer.h"
#include "physics/coupling/coupled_stages.h"
#include "physics/fem/incremental_potential.h"
#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/integrate.h"
#include "physics/multibody/link_jacobian.h"

namespace skinbot::physics::coupling::stages {
namespace mb = physics::multibody;

StepContext makeContext(const CoupledModel& m, CoupledData& d, const CoupledSolverOptions& solver) {
  const auto& sk = m.skeleton;
  return StepContext{m,
                     d,
                     m.timestep_s,
                     sk.nv(),
                     m.skin.numDofs(),
                     static_cast<int>(m.glue.size()),
                     sk.numJoints(),
                     sk.floating_base ? 6 : 0,
                     solver};
}

std::string stepName(int step_index) { return "coupled step " + std::to_string(step_index); }

double torqueLimit(const CoupledModel& m, int j) {
  return m.skeleton.links[static_cast<size_t>(j + 1)].torque_limit_nm;
}

void setSkinStepTerms(const CoupledModel& m, CoupledData& d, double dt) {
  fem::IncrementalPotentialTerms& T = d.fem.terms;
  T.inertia_weight = 1.0 / (dt * dt);
  T.mass_damping_weight = m.skin.rayleigh_alpha_per_s / dt;
  T.stiffness_damping_weight = 0.0;  // stiffness damping is not used in the coupled step
  T.x_ref = d.fem.x;
  T.x_hat = d.fem.x + dt * d.fem.v;
  T.force = m.skin.gravity_force_W;
}

double skeletonPotential(const StepContext& c, const JointSetup& js, const VecX& w, VecX* g,
                         MatX* Hs) {
  const MatX& M = c.d.mb.M;
  const VecX& D = c.d.mb.damping;
  VecX& r = c.d.ws.skel_r;
  VecX& Mr = c.d.ws.skel_Mr;
  r.noalias() = w - c.dt * c.d.v;
  Mr.noalias() = M * r;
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
    const JointDrive drive = js.drive[static_cast<size_t>(j)];
    if (drive == JointDrive::kTorque) {
      phi -= js.torque_nm[j] * w[k];
      if (g) (*g)[k] -= js.torque_nm[j];
    } else if (drive == JointDrive::kServo) {
      const double e = js.target_step_rad[j] - w[k];
      phi += 0.5 * kp * e * e + 0.5 * kd / c.dt * w[k] * w[k];
      if (g) (*g)[k] += -kp * e + kd / c.dt * w[k];
      if (Hs) (*Hs)(k, k) += kp + kd / c.dt;
    }
  }
  return phi;
}

void setGlueDofs(const StepContext& c, const VecX& q_start, const VecX& w, VecX& y, bool jacobian) {
  const auto& sk = c.m.skeleton;
  VecX& qw = c.d.ws.q_trial;
  mb::integrate(sk, q_start, w, qw);
  mb::forwardKinematics(sk, c.d.mb, qw);
  for (int i = 0; i < c.ng; ++i) {
    const GlueVertex& g = c.m.glue[static_cast<size_t>(i)];
    y.segment<3>(3 * g.vertex) = c.d.mb.p_WL[g.link] + c.d.mb.R_WL[g.link] * g.p_LP;
    if (jacobian)
      c.d.Jg.middleRows<3>(3 * i) = mb::linkJacobian(sk, c.d.mb, g.link, g.p_LP).topRows<3>();
  }
}

namespace {

/// Skin part of Phi with its gradient d.grad and Hessian d.H (on the elastic pattern, or on its
/// union with this step's self-collision pattern).
double assembleSkin(const StepContext& c, const VecX& y) {
  CoupledData& d = c.d;
  const fem::FemModel& skin = c.m.skin;
  const bool extended = c.m.collision.self_collision && d.collision.self_pattern.nonZeros() > 0;
  if (extended) {
    // Self-collision only: the union pattern is rebuilt here (allocates; fixed within the step).
    if (d.H_fem.nonZeros() == 0) d.H_fem = skin.elastic.hessianPattern().pattern();
    const double e = fem::incrementalPotentialGradientHessian(skin, d.fem, y, d.grad, &d.H_fem);
    d.H = d.H_fem + d.collision.self_pattern;
    return e;
  }
  const Eigen::SparseMatrix<double>& pat = skin.elastic.hessianPattern().pattern();
  if (d.H.nonZeros() != pat.nonZeros()) d.H = pat;  // back from an extended pattern
  return fem::incrementalPotentialGradientHessian(skin, d.fem, y, d.grad, &d.H);
}

/// d.P = H Jfull restricted: the rows of every dof coupled to a glue dof (H symmetric, lower
/// stored), on top of the capsules' skin-skeleton cross terms already in d.P.
void addGlueCoupling(CoupledData& d) {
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
}

/// Skeleton block through the glue: S = Hs + Jg^T H_GG Jg, g_w += Jg^T g_G.
void eliminateGlue(const StepContext& c) {
  CoupledData& d = c.d;
  MatX& PG = d.ws.PG;
  VecX& gG = d.ws.gG;
  for (int i = 0; i < c.ng; ++i)
    for (int k = 0; k < 3; ++k) {
      const int dof = 3 * c.m.glue[static_cast<size_t>(i)].vertex + k;
      PG.row(3 * i + k) = d.P.row(dof);
      gG[3 * i + k] = d.grad[dof];
    }
  d.S.noalias() = d.ws.Hs + d.Jg.transpose() * PG;
  d.ws.nv_tmp.noalias() = d.Jg.transpose() * gG;
  d.g_w += d.ws.nv_tmp;
}

/// Free-dof system: Hff = H with constrained rows/cols replaced by identity (with stale-factor
/// PCG: by the Hessian's diagonal, see CoupledSolverOptions::stale_factor_pcg_iterations); g_F
/// and P zeroed on constrained dofs.
void restrictToFreeDofs(const StepContext& c) {
  CoupledData& d = c.d;
  const bool keep_diagonal = c.solver.stale_factor_pcg_iterations > 0;
  d.Hff = d.H;
  double* val = d.Hff.valuePtr();
  for (int col = 0; col < d.Hff.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator itr(d.Hff, col); itr; ++itr) {
      const int row = static_cast<int>(itr.row());
      if (d.constrained_dof[static_cast<size_t>(row)] ||
          d.constrained_dof[static_cast<size_t>(col)]) {
        const double h = itr.value();
        val[&itr.valueRef() - val] =
            (row == col) ? (keep_diagonal && h > 0 && std::isfinite(h) ? h : 1.0) : 0.0;
      }
    }
  }
  VecX& gF = d.ws.gF;
  gF = d.grad;
  for (int i = 0; i < c.nx; ++i)
    if (d.constrained_dof[static_cast<size_t>(i)]) {
      gF[i] = 0.0;
      d.P.row(i).setZero();
    }
}

/// Max |gradient| over free skin dofs and non-imposed skeleton dofs (N, N·m).
double freeResidual(const StepContext& c, const JointSetup& js) {
  double resid = c.d.ws.gF.cwiseAbs().maxCoeff();
  for (int k = 0; k < c.nv; ++k) {
    const int j = k - c.base;
    if (j >= 0 && js.drive[static_cast<size_t>(j)] == JointDrive::kImposed) continue;
    resid = std::max(resid, std::abs(c.d.g_w[k]));
  }
  return resid;
}

}  // namespace

SystemValues assembleNewtonSystem(const StepContext& c, const VecX& q_start, const JointSetup& js,
                                  const VecX& w, VecX& y) {
  CoupledData& d = c.d;
  SystemValues sv;
  setGlueDofs(c, q_start, w, y, true);
  const double e_skin = assembleSkin(c, y);
  MatX& Hs = d.ws.Hs;
  const double phi_r = skeletonPotential(c, js, w, &d.g_w, &Hs);
  sv.phi = e_skin + phi_r;
  d.P.setZero();
  if (collisionsEnabled(c.m.collision)) {
    const double tc = nowSeconds();
    CollisionDerivatives cd;
    cd.grad_x = &d.grad;
    cd.grad_w = &d.g_w;
    cd.H_xx = &d.H;
    cd.H_xw = &d.P;
    cd.H_ww = &Hs;
    sv.phi += skinCollisionPenalty(c.m.collision, c.m.skeleton, d.mb, d.collision, y, cd,
                                   &d.collision_stats);
    sv.collision_s = nowSeconds() - tc;
  }
  addGlueCoupling(d);
  eliminateGlue(c);
  restrictToFreeDofs(c);
  sv.resid = freeResidual(c, js);
  return sv;
}

void analyzeIfNeeded(CoupledData& d, bool simplicial) {
  if (!d.factor.analyzed() && d.factor.analyzeCount() == 0) {
    linalg::SparseCholeskyOptions o;
    o.force_simplicial = simplicial;
    d.factor = linalg::SparseCholesky(o);
  }
  if (!d.factor.analyzed() || d.collision.pattern_changed ||
      d.factor.analyzedNonZeros() != d.Hff.nonZeros()) {
    d.factor.analyze(d.Hff);
    d.collision.pattern_changed = false;
  }
}

}  // namespace skinbot::physics::coupling::stages
