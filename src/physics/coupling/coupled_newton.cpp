// Solve stage of the coupled step: Newton on Phi(w, y) over the skeleton's tangent step and the
// free skin dofs, with the glue eliminated, a Schur complement on the skeleton and a
// backtracking (Armijo) line search (coupled_stages.h).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "physics/coupling/coupled_stages.h"
#include "physics/fem/incremental_potential.h"

namespace skinbot::physics::coupling::stages {

double meritValue(const StepContext& c, const JointSetup& js, const VecX& w, VecX& y,
                  CoupledStepReport& rep) {
  CoupledData& d = c.d;
  setGlueDofs(c, d.ws.q_start, w, y, false);
  double e = fem::incrementalPotentialValue(c.m.skin, d.fem, y);
  if (collisionsEnabled(c.m.collision) && std::isfinite(e)) {
    const double tc = nowSeconds();
    e += skinCollisionPenalty(c.m.collision, c.m.skeleton, d.mb, d.collision, y, {}, nullptr);
    rep.collision_s += nowSeconds() - tc;
  }
  return std::isfinite(e) ? e + skeletonPotential(c, js, w, nullptr, nullptr) : e;
}

double meritSlope(const StepContext& c) {
  return c.d.g_w.dot(c.d.dw) + c.d.ws.gF.dot(c.d.dy);
}

namespace {

/// d.grad and d.g_w at the current iterate (d.w, d.y), for the force read-outs.
void refreshGradient(const StepContext& c, const JointSetup& js) {
  CoupledData& d = c.d;
  setGlueDofs(c, d.ws.q_start, d.w, d.y, true);
  fem::incrementalPotentialGradientHessian(c.m.skin, d.fem, d.y, d.grad, nullptr);
  skeletonPotential(c, js, d.w, &d.g_w, nullptr);
  if (collisionsEnabled(c.m.collision)) {
    CollisionDerivatives cd;
    cd.grad_x = &d.grad;
    cd.grad_w = &d.g_w;
    skinCollisionPenalty(c.m.collision, c.m.skeleton, d.mb, d.collision, d.y, cd,
                         &d.collision_stats);
  }
}

/// The Newton direction (d.dw, d.dy, d.ws.dyg) of the assembled system: a factorization of
/// Hff (fresh, or with `fresh` false the step's last one: a chord step), Y = Hff^-1 P and
/// z = Hff^-1 g_F, the skeleton's Schur complement (imposed joints held) and the skin's
/// back-substitution. Returns the directional derivative of Phi along it.
double newtonDirection(const StepContext& c, const JointSetup& js, int it, bool fresh,
                       CoupledStepReport& rep) {
  CoupledData& d = c.d;
  CoupledStepWorkspace& ws = d.ws;
  double t0 = nowSeconds();
  if (fresh) {
    analyzeIfNeeded(d, c.solver.simplicial_factor);
    d.factor.factorize(d.Hff);
    ++rep.factorizations;
    ws.factor_constrained = d.constrained_dof;  // same size: no allocation
    ws.factor_in_step = true;
  }
  rep.factorization_s += nowSeconds() - t0;
  t0 = nowSeconds();
  d.factor.solve(d.P, d.Y);    // Y = Hff^-1 B
  d.factor.solve(ws.gF, d.z);  // z = Hff^-1 g_F
  rep.solve_s += nowSeconds() - t0;
  t0 = nowSeconds();
  ws.Sc.noalias() = d.S - d.P.transpose() * d.Y;
  ws.schur_rhs.noalias() = -d.g_w + d.P.transpose() * d.z;
  for (int j = 0; j < c.nj; ++j)
    if (js.drive[static_cast<size_t>(j)] == JointDrive::kImposed) {
      const int k = c.base + j;
      // With PCG the held dof keeps its scale, for a later round that releases it.
      const double skk = d.S(k, k);
      ws.Sc.row(k).setZero();
      ws.Sc.col(k).setZero();
      ws.Sc(k, k) = c.solver.stale_factor_pcg_iterations > 0 && skk > 0 ? skk : 1.0;
      ws.schur_rhs[k] = 0.0;
    }
  ws.schur.compute(ws.Sc);
  ws.pcg_ready = true;  // d.factor, d.Y and schur now form the PCG preconditioner
  d.dw = ws.schur.solve(ws.schur_rhs);
  d.dy.noalias() = -d.z - d.Y * d.dw;
  for (int i = 0; i < c.nx; ++i)
    if (d.constrained_dof[static_cast<size_t>(i)]) d.dy[i] = 0.0;  // glue dofs follow w exactly
  ws.dyg.noalias() = d.Jg * d.dw;
  rep.skeleton_s += nowSeconds() - t0;
  if (!d.dw.allFinite() || !d.dy.allFinite())
    throwNumerical(stepName(rep.step_index) + ", stage Newton direction: the step (dw, dy) is " +
                   "not finite at Newton iteration " + std::to_string(it));
  return meritSlope(c);
}

/// True if every dof constrained in `old_set` is constrained in `now` (3 #V flags each).
bool constraintsContain(const std::vector<char>& now, const std::vector<char>& old_set) {
  for (size_t i = 0; i < now.size(); ++i)
    if (old_set[i] && !now[i]) return false;
  return true;
}

struct LineSearch {
  double alpha = 1.0;
  bool accepted = false;  ///< false: Armijo undecidable at round-off, the full step taken
};

/// Backtracking on Phi from (d.w, d.y) along (d.dw, d.dy); the accepted point is left in
/// d.w_trial, d.y_trial. Throws Error(kNumerical) when every step length inverts a tet.
LineSearch lineSearch(const StepContext& c, const JointSetup& js, const fem::NewtonOptions& opt,
                      double phi, double slope, CoupledStepReport& rep) {
  CoupledData& d = c.d;
  LineSearch ls;
  if (std::isnan(phi) || std::isnan(slope))  // NaN guard: no step length can help
    throwNumerical(stepName(rep.step_index) + ", stage line search: the merit (incremental " +
                   "potential) " + (std::isnan(phi) ? "value" : "slope") +
                   " is NaN at the current iterate (a non-finite parameter or state)");
  for (int h = 0; h <= opt.max_line_search_halvings; ++h) {
    d.w_trial = d.w + ls.alpha * d.dw;
    d.y_trial = d.y + ls.alpha * d.dy;
    const double phi_t = meritValue(c, js, d.w_trial, d.y_trial, rep);
    if (std::isfinite(phi_t) &&
        phi_t <= phi + opt.armijo_c * ls.alpha * slope + 1e-12 * std::abs(phi)) {
      ls.accepted = true;
      return ls;
    }
    ls.alpha *= 0.5;
  }
  // Armijo undecidable at round-off: take the full step if it is finite.
  d.w_trial = d.w + d.dw;
  d.y_trial = d.y + d.dy;
  if (!std::isfinite(meritValue(c, js, d.w_trial, d.y_trial, rep)))
    throwNumerical(stepName(rep.step_index) +
                   ": line search failed (a skin tetrahedron inverts along every step length)");
  return ls;
}

/// Adds the skin's pull through the glue to g_w at the final iterate: g_w += Jg^T g_G.
void addGluePull(const StepContext& c) {
  CoupledData& d = c.d;
  VecX& gG = d.ws.gG;
  for (int i = 0; i < c.ng; ++i)
    gG.segment<3>(3 * i) = d.grad.segment<3>(3 * c.m.glue[static_cast<size_t>(i)].vertex);
  d.ws.nv_tmp.noalias() = d.Jg.transpose() * gG;
  d.g_w += d.ws.nv_tmp;
}

}  // namespace

NewtonResult solveRound(const StepContext& c, const JointSetup& js, const fem::NewtonOptions& opt,
                        CoupledStepReport& rep) {
  CoupledData& d = c.d;
  NewtonResult res;
  // Imposed joints sit at their targets from the start.
  for (int j = 0; j < c.nj; ++j)
    if (js.drive[static_cast<size_t>(j)] == JointDrive::kImposed)
      d.w[c.base + j] = js.target_step_rad[j];
  // Forces balance to 1e-5 of the robot's weight (absolute tolerances stall at round-off).
  const double weight = std::max(1.0, 9.81 * (c.m.skeleton.totalMass() + c.m.skin.total_mass_kg));
  const double force_tol =
      std::max(opt.residual_tolerance_n, c.solver.force_tolerance_fraction * weight);
  const double step_tol = std::max(opt.step_tolerance_m, 1e-9);
  // A round whose constraints only add to those of the step's current factor (no dof released:
  // a released dof has an identity row there) starts with a chord step on it.
  const bool pcg = c.solver.stale_factor_pcg_iterations > 0;
  const bool carry_factor = !pcg && c.solver.max_factor_reuse > 0 && d.ws.factor_in_step &&
                            constraintsContain(d.constrained_dof, d.ws.factor_constrained);
  int reused = 0;  // chord steps since the last fresh factorization
  double last_resid = std::numeric_limits<double>::infinity();
  // NewtonOptions::max_iterations bounds the fresh (Newton) iterations; the chord steps between
  // them are extra (at most max_factor_reuse each), so a chord path is not stopped short.
  int fresh_its = 0;
  for (int it = 0; fresh_its < opt.max_iterations; ++it) {
    // ---- assemble; stop at force balance ----
    const double t0 = nowSeconds();
    SystemValues sv;
    try {
      sv = assembleNewtonSystem(c, d.ws.q_start, js, d.w, d.y);
    } catch (const Error& e) {  // e.g. an inverted tet: say where in the step it was met
      throw Error(e.kind(), stepName(rep.step_index) + ", stage assembly at Newton iteration " +
                                std::to_string(it) + " of contact round " +
                                std::to_string(rep.contact_rounds) + ": " + e.what());
    }
    res.residual = sv.resid;
    rep.assembly_s += nowSeconds() - t0;
    rep.collision_s += sv.collision_s;
    if (!std::isfinite(sv.resid))
      throwNumerical(stepName(rep.step_index) + ", stage assembly: the gradient (force " +
                     "residual) is not finite at Newton iteration " + std::to_string(it));
    if (sv.resid <= force_tol) {
      res.converged = true;
      break;
    }
    // ---- direction and line search ----
    // A fresh factorization on the round's first iterate (unless carry_factor), after
    // max_factor_reuse chord steps, and when the last chord step did not halve the residual.
    // With stale-factor PCG every direction is a (inexact) Newton one: by CG on the last
    // factorization, or from a fresh factorization when CG gives up.
    bool fresh = false;
    double slope = 0;
    if (pcg) {
      fresh = !d.ws.pcg_ready || !d.factor.ok() ||  // no factor (first, failed, condensed)
              !pcgDirection(c, js, sv.resid, force_tol, rep, slope);
      if (fresh) slope = newtonDirection(c, js, it, true, rep);
    } else {
      fresh = (it == 0 && !carry_factor) || reused >= c.solver.max_factor_reuse ||
              sv.resid > 0.5 * last_resid;
      last_resid = sv.resid;
      slope = newtonDirection(c, js, it, fresh, rep);
      if (!fresh && !(slope < 0)) {  // the stale factor gave no descent: refactor
        fresh = true;
        slope = newtonDirection(c, js, it, true, rep);
      }
    }
    reused = fresh ? 0 : reused + 1;
    const bool newton_step = fresh || pcg;
    if (newton_step) ++fresh_its;
    const double tl = nowSeconds();
    const LineSearch ls = lineSearch(c, js, opt, sv.phi, slope, rep);
    rep.line_search_s += nowSeconds() - tl;
    if (it >= 25)  // a slow solve: say why (only then is the message built)
      log::debug(stepName(rep.step_index) + ": Newton iteration " + std::to_string(it) +
                 " residual " + std::to_string(sv.resid) + " alpha " + std::to_string(ls.alpha) +
                 (ls.accepted ? "" : " (Armijo fallback)") + " slope " + std::to_string(slope) +
                 " |dw| " + std::to_string(d.dw.norm()));
    d.w.swap(d.w_trial);
    d.y.swap(d.y_trial);
    ++res.iterations;
    // ---- stop on a negligible step (a Newton one; after a chord step, refactor instead) ----
    if (ls.alpha * std::max(d.dy.cwiseAbs().maxCoeff(), d.dw.cwiseAbs().maxCoeff()) <= step_tol) {
      if (!newton_step) {
        reused = c.solver.max_factor_reuse;
        continue;
      }
      res.converged = true;
      refreshGradient(c, js);  // the gradient at the final iterate, for the force read-out
      break;
    }
  }
  if (!res.converged) refreshGradient(c, js);
  addGluePull(c);  // g_w at the final iterate includes the skin's pull through the glue
  return res;
}

}  // namespace skinbot::physics::coupling::stages
