// Stale-factor preconditioned conjugate gradients on the coupled Newton system (issue 12;
// CoupledSolverOptions::stale_factor_pcg_iterations, coupled_stages.h).
//
// The system newtonDirection solves by a Schur complement, written whole: with the skeleton
// step dw (nv) and the skin step dy (nx),
//   K [dw; dy] = -[g_w; g_F],   K = [S  P^T; P  Hff],
// imposed joint dofs and constrained skin dofs held at zero (their rows and columns projected
// out). K is the Gauss-Newton Hessian of Phi in (w, free y): symmetric positive definite on the
// free dofs when Hff and the Schur complement are. The preconditioner is the block
// factorization of the last newtonDirection (d.factor of Hff, d.Y = Hff^-1 P, ws.schur of
// S - P^T Y), from an earlier iterate, round or step:
//   t = Hff^-1 r_y,  z_w = Sc^-1 (r_w - Y^T r_y),  z_y = t - Y z_w,
// held entries zeroed: one factor solve per CG iteration instead of the nv + 1 columns of a
// fresh direction. It is symmetric positive definite on the free dofs, whatever the labels it
// was built for (a dof released since then sits on its own diagonal there).
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/timer.h"
#include "physics/coupling/coupled_stages.h"

namespace skinbot::physics::coupling::stages {
namespace {

/// Zeroes the held entries: imposed joint dofs of a (nv), constrained skin dofs of b (nx).
void projectHeld(const StepContext& c, const JointSetup& js, VecX& a, VecX& b) {
  for (int j = 0; j < c.nj; ++j)
    if (js.drive[static_cast<size_t>(j)] == JointDrive::kImposed) a[c.base + j] = 0.0;
  const std::vector<char>& held = c.d.constrained_dof;
  for (int i = 0; i < c.nx; ++i)
    if (held[static_cast<size_t>(i)]) b[i] = 0.0;
}

/// (qw, qy) = K (pw, py) with the current system (Hff stored lower: entries above the diagonal,
/// if any, are skipped, as CHOLMOD skips them).
void applySystem(const CoupledData& d, const VecX& pw, const VecX& py, VecX& qw, VecX& qy) {
  qy.noalias() = d.P * pw;
  const Eigen::SparseMatrix<double>& A = d.Hff;
  for (int col = 0; col < A.outerSize(); ++col) {
    const double pc = py[col];
    double acc = 0.0;
    for (Eigen::SparseMatrix<double>::InnerIterator itr(A, col); itr; ++itr) {
      const int row = static_cast<int>(itr.row());
      if (row < col) continue;
      const double a = itr.value();
      qy[row] += a * pc;
      if (row != col) acc += a * py[row];
    }
    qy[col] += acc;
  }
  qw.noalias() = d.S * pw;
  qw.noalias() += d.P.transpose() * py;
}

/// (zw, zy) = M^-1 (rw, ry) with the stale block factorization (file comment); ry is zero on
/// the constrained dofs.
void applyPreconditioner(const StepContext& c, const JointSetup& js, const VecX& rw, const VecX& ry,
                         VecX& zw, VecX& zy) {
  CoupledData& d = c.d;
  CoupledStepWorkspace& ws = d.ws;
  d.factor.solve(ry, ws.cg_t);  // t = Hff_old^-1 r_y
  ws.cg_sw = rw;
  ws.cg_sw.noalias() -= d.Y.transpose() * ry;  // Y^T r_y = P_old^T Hff_old^-1 r_y
  for (int j = 0; j < c.nj; ++j)
    if (js.drive[static_cast<size_t>(j)] == JointDrive::kImposed) ws.cg_sw[c.base + j] = 0.0;
  zw = ws.schur.solve(ws.cg_sw);
  zy = ws.cg_t;
  projectHeld(c, js, zw, zy);  // zw first: z_y = t - Y z_w with the held z_w zeroed
  zy.noalias() -= d.Y * zw;
  projectHeld(c, js, zw, zy);
}

double maxAbs(const VecX& a, const VecX& b) {
  return std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
}

}  // namespace

bool pcgDirection(const StepContext& c, const JointSetup& js, double resid, double force_tol,
                  CoupledStepReport& rep, double& slope) {
  CoupledData& d = c.d;
  CoupledStepWorkspace& ws = d.ws;
  const double t0 = nowSeconds();
  const int max_it = c.solver.stale_factor_pcg_iterations;
  const double tol =
      std::max(c.solver.pcg_forcing * resid, c.solver.pcg_floor_fraction * force_tol);
  VecX &rw = ws.cg_rw, &ry = ws.cg_ry, &zw = ws.cg_zw, &zy = ws.cg_zy;
  VecX &pw = ws.cg_pw, &py = ws.cg_py, &qw = ws.cg_qw, &qy = ws.cg_qy;
  rw = -d.g_w;
  ry = -ws.gF;
  projectHeld(c, js, rw, ry);
  d.dw.setZero();
  d.dy.setZero();
  const double r0 = maxAbs(rw, ry);
  applyPreconditioner(c, js, rw, ry, zw, zy);
  double rz = rw.dot(zw) + ry.dot(zy);
  pw = zw;
  py = zy;
  bool ok = false;
  for (int k = 1; k <= max_it && std::isfinite(rz) && rz > 0; ++k) {
    applySystem(d, pw, py, qw, qy);
    projectHeld(c, js, qw, qy);
    const double pq = pw.dot(qw) + py.dot(qy);
    ++rep.cg_iterations;
    if (!(pq > 0) || !std::isfinite(pq)) break;  // not positive definite here: refactor
    const double alpha = rz / pq;
    d.dw += alpha * pw;
    d.dy += alpha * py;
    rw -= alpha * qw;
    ry -= alpha * qy;
    const double r_inf = maxAbs(rw, ry);
    if (r_inf <= tol) {
      ok = true;
      break;
    }
    // Stagnation: at the mean contraction so far it would need more than 1.5 max_it.
    if (k >= 4) {
      const double rate = std::pow(r_inf / r0, 1.0 / k);
      if (!(rate < 1.0) || k + std::log(tol / r_inf) / std::log(rate) > 1.5 * max_it) break;
    }
    applyPreconditioner(c, js, rw, ry, zw, zy);
    const double rz_next = rw.dot(zw) + ry.dot(zy);
    const double beta = rz_next / rz;
    rz = rz_next;
    pw = zw + beta * pw;
    py = zy + beta * py;
  }
  if (ok) {
    ws.dyg.noalias() = d.Jg * d.dw;
    slope = meritSlope(c);
    ok = d.dw.allFinite() && d.dy.allFinite() && slope < 0;
  }
  rep.cg_s += nowSeconds() - t0;
  ++(ok ? rep.pcg_directions : rep.pcg_abandoned);
  return ok;
}

}  // namespace skinbot::physics::coupling::stages
