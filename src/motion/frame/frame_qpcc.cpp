// One frame's QPCC (frame_qpcc.h): the affine maps of z = [tau; c; s], the objective, the
// constraints of each labelling round, and the rounds themselves.
#include "motion/frame/frame_qpcc.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/timer.h"
#include "physics/contact/support_polygon.h"

namespace skinbot::motion {
namespace cp = physics::coupling;

const char* patchLabelName(PatchLabel l) {
  switch (l) {
    case PatchLabel::kFree:
      return "free";
    case PatchLabel::kStatic:
      return "static";
    case PatchLabel::kSliding:
      return "sliding";
    case PatchLabel::kBreaking:
      return "breaking";
  }
  return "?";
}

char patchLabelLetter(PatchLabel l) {
  switch (l) {
    case PatchLabel::kFree:
      return '-';
    case PatchLabel::kStatic:
      return 'S';
    case PatchLabel::kSliding:
      return 'L';
    case PatchLabel::kBreaking:
      return 'B';
  }
  return '?';
}

namespace {

/// The affine maps of the QP's variables z (n = nj + 5 np + ne).
struct Maps {
  int nj = 0, np = 0, ne = 0, n = 0, nv = 0;
  VecX dq0;
  MatX Jdq;                  ///< nv x n
  std::vector<Vec3> p0;      ///< per patch: end-of-step position at z = 0 (m)
  std::vector<MatX> P;       ///< per patch: 3 x n
  std::vector<Vec2> edge_n;  ///< inward unit normals of the polygon's edges
  std::vector<double> edge_d;
  [[nodiscard]] int c(int k) const { return nj + 5 * k; }
  [[nodiscard]] int s(int e) const { return nj + 5 * np + e; }
};

void validate(const cp::CondensedFrame& cf, const FrameQpccInput& in, const FrameQpccOptions& o) {
  const int nv = static_cast<int>(cf.dq0.size()), nj = static_cast<int>(cf.DQ_tau.cols());
  const int np = static_cast<int>(in.patches.size());
  const int nx = static_cast<int>(cf.x0.size());
  const std::string w = "solveFrameQpcc: ";
  if (cf.DQ_tau.rows() != nv || cf.DQ_f.rows() != nv || cf.DQ_f.cols() != 3 * np)
    throwBadInput(w + "condensation DQ maps are " + std::to_string(cf.DQ_f.rows()) + " x " +
                  std::to_string(cf.DQ_f.cols()) + ", expected " + std::to_string(nv) + " x " +
                  std::to_string(3 * np) + " (3 columns per patch)");
  if (nx % 3 != 0 || cf.X_tau.rows() != nx || cf.X_tau.cols() != nj || cf.X_f.rows() != nx ||
      cf.X_f.cols() != 3 * np)
    throwBadInput(w + "condensation X maps do not match x0 (" + std::to_string(nx) + " rows), " +
                  std::to_string(nj) + " torques and " + std::to_string(np) + " patches");
  if (in.dq_prev.size() != nv || in.dq_target.size() != nv)
    throwBadInput(w + "dq_prev / dq_target must have nv = " + std::to_string(nv) + " entries");
  if (in.tau_prev.size() != nj || in.torque_limit_nm.size() != nj)
    throwBadInput(w + "tau_prev / torque_limit_nm must have nj = " + std::to_string(nj) +
                  " entries");
  for (int j = 0; j < nj; ++j)
    if (!(in.torque_limit_nm[j] >= 0))
      throwBadInput(w + "torque limit of joint " + std::to_string(j) + " must be >= 0");
  if (!(in.friction_mu >= 0)) throwBadInput(w + "friction_mu must be >= 0");
  if (!(in.timestep_s > 0)) throwBadInput(w + "timestep_s must be > 0");
  if (!(o.slack_weight > 0) || !(o.tikhonov > 0) || !(o.tikhonov_floor > 0) || o.max_rounds < 1)
    throwBadInput(w +
                  "options: slack_weight > 0, tikhonov > 0, tikhonov_floor > 0 and "
                  "max_rounds >= 1 expected");
  for (int k = 0; k < np; ++k) {
    const QpccPatch& p = in.patches[static_cast<size_t>(k)];
    const std::string pk = w + "patch " + std::to_string(k);
    if (p.rows.empty()) throwBadInput(pk + " has no rows");
    if (!p.weights.empty() && p.weights.size() != p.rows.size())
      throwBadInput(pk + " has " + std::to_string(p.weights.size()) + " weights for " +
                    std::to_string(p.rows.size()) + " rows");
    for (int r : p.rows)
      if (r < 0 || 3 * r + 2 >= nx)
        throwBadInput(pk + ": row " + std::to_string(r) + " is not a selected vertex (" +
                      std::to_string(nx / 3) + ")");
    for (double wi : p.weights)
      if (!(wi >= 0)) throwBadInput(pk + ": weights must be >= 0");
  }
}

Maps buildMaps(const cp::CondensedFrame& cf, const FrameQpccInput& in) {
  Maps m;
  m.nv = static_cast<int>(cf.dq0.size());
  m.nj = static_cast<int>(cf.DQ_tau.cols());
  m.np = static_cast<int>(in.patches.size());
  const std::vector<Vec2>& poly = in.support_polygon;
  if (poly.size() >= 3)
    for (size_t e = 0; e < poly.size(); ++e) {
      const Vec2 a = poly[e], b = poly[(e + 1) % poly.size()];
      const Vec2 t = b - a;
      if (t.norm() <= 0) continue;
      const Vec2 nrm = Vec2(-t.y(), t.x()).normalized();  // left of a counter-clockwise edge
      m.edge_n.push_back(nrm);
      m.edge_d.push_back(nrm.dot(a));
    }
  m.ne = static_cast<int>(m.edge_n.size());
  m.n = m.nj + 5 * m.np + m.ne;
  const Eigen::Matrix<double, 3, 5>& B = cf.pyramid_basis;
  m.dq0 = cf.dq0;
  m.Jdq = MatX::Zero(m.nv, m.n);
  m.Jdq.leftCols(m.nj) = cf.DQ_tau;
  for (int k = 0; k < m.np; ++k) m.Jdq.middleCols(m.c(k), 5) = cf.DQ_f.middleCols(3 * k, 3) * B;
  for (int k = 0; k < m.np; ++k) {
    const QpccPatch& p = in.patches[static_cast<size_t>(k)];
    const double wu = 1.0 / static_cast<double>(p.rows.size());
    double wsum = 0;
    for (size_t i = 0; i < p.rows.size(); ++i) wsum += p.weights.empty() ? wu : p.weights[i];
    if (!(wsum > 0))
      throwBadInput("solveFrameQpcc: patch " + std::to_string(k) + " weights sum to 0");
    Vec3 p0 = Vec3::Zero();
    MatX Xt = MatX::Zero(3, m.nj), Xf = MatX::Zero(3, 3 * m.np);
    for (size_t i = 0; i < p.rows.size(); ++i) {
      const double wi = (p.weights.empty() ? wu : p.weights[i]) / wsum;
      const int r = 3 * p.rows[i];
      p0 += wi * cf.x0.segment<3>(r);
      Xt += wi * cf.X_tau.middleRows(r, 3);
      Xf += wi * cf.X_f.middleRows(r, 3);
    }
    MatX P = MatX::Zero(3, m.n);
    P.leftCols(m.nj) = Xt;
    for (int l = 0; l < m.np; ++l) P.middleCols(m.c(l), 5) = Xf.middleCols(3 * l, 3) * B;
    m.p0.push_back(p0);
    m.P.push_back(std::move(P));
  }
  return m;
}

/// One least-squares term w |J z + r0|^2 of the objective.
struct Term {
  int id = 0;  ///< 0 smoothness, 1 follow, 2 orientation, 3 torque, 4 no sliding
  double w = 0;
  MatX J;
  VecX r0;
};

std::vector<Term> objectiveTerms(const Maps& m, const FrameQpccInput& in, const FrameWeights& fw) {
  const double idt = 1.0 / in.timestep_s;
  std::vector<Term> terms;
  if (m.nv > 0) {
    terms.push_back({0, fw.smoothness, idt * m.Jdq, idt * (m.dq0 - in.dq_prev)});
    terms.push_back({1, fw.follow, idt * m.Jdq, idt * (m.dq0 - in.dq_target)});
  }
  // Flatness: each foot's patch heights level (up to their offsets).
  int feet = 0;
  for (const QpccPatch& p : in.patches) feet = std::max(feet, p.foot + 1);
  for (int f = 0; f < feet; ++f) {
    std::vector<int> ks;
    for (int k = 0; k < m.np; ++k)
      if (in.patches[static_cast<size_t>(k)].foot == f) ks.push_back(k);
    if (ks.size() < 2) continue;
    VecX mean_row = VecX::Zero(m.n);
    double mean0 = 0;
    for (int k : ks) {
      mean_row += m.P[static_cast<size_t>(k)].row(2).transpose();
      mean0 += m.p0[static_cast<size_t>(k)].z();
    }
    mean_row /= static_cast<double>(ks.size());
    mean0 /= static_cast<double>(ks.size());
    Term t{2, fw.orientation, MatX(static_cast<int>(ks.size()), m.n),
           VecX(static_cast<int>(ks.size()))};
    for (size_t i = 0; i < ks.size(); ++i) {
      const int k = ks[i];
      t.J.row(static_cast<int>(i)) =
          idt * (m.P[static_cast<size_t>(k)].row(2) - mean_row.transpose());
      t.r0[static_cast<int>(i)] = idt * (m.p0[static_cast<size_t>(k)].z() - mean0 -
                                         in.patches[static_cast<size_t>(k)].flat_offset_m);
    }
    terms.push_back(std::move(t));
  }
  if (m.nj > 0) {
    Term t{3, fw.torque_smoothness, MatX::Zero(m.nj, m.n), -in.tau_prev};
    t.J.leftCols(m.nj).setIdentity();
    terms.push_back(std::move(t));
  }
  for (int k = 0; k < m.np; ++k) {
    const QpccPatch& p = in.patches[static_cast<size_t>(k)];
    if (!p.stance) continue;
    terms.push_back({4, fw.no_sliding, idt * m.P[static_cast<size_t>(k)].topRows(2),
                     idt * (m.p0[static_cast<size_t>(k)].head<2>() - p.p_start.head<2>())});
  }
  return terms;
}

/// Rows of a constraint block under construction.
struct Rows {
  std::vector<VecX> a;
  std::vector<double> b;
  void add(VecX row, double rhs) {
    a.push_back(std::move(row));
    b.push_back(rhs);
  }
  void pack(int n, MatX& A, VecX& bv) const {
    A.resize(static_cast<int>(a.size()), n);
    bv.resize(static_cast<int>(a.size()));
    for (size_t i = 0; i < a.size(); ++i) {
      A.row(static_cast<int>(i)) = a[i].transpose();
      bv[static_cast<int>(i)] = b[i];
    }
  }
};

VecX unit(int n, int i, double v = 1.0) {
  VecX r = VecX::Zero(n);
  r[i] = v;
  return r;
}

/// The constraints of one round (everything but the objective).
void roundConstraints(const Maps& m, const FrameQpccInput& in,
                      const std::vector<PatchLabel>& labels, const std::vector<Vec2>& slip,
                      DenseQp& qp) {
  Rows eq, ineq;
  const int n = m.n;
  for (int j = 0; j < m.nj; ++j) {
    const double U = in.torque_limit_nm[j];
    if (U <= 0) continue;
    ineq.add(unit(n, j), -U);        //  tau_j >= -U
    ineq.add(unit(n, j, -1.0), -U);  // -tau_j >= -U
  }
  for (int e = 0; e < m.ne; ++e) {
    VecX row = unit(n, m.s(e));
    for (int k = 0; k < m.np; ++k)
      row[m.c(k) + 4] = m.edge_n[static_cast<size_t>(e)].dot(
                            in.patches[static_cast<size_t>(k)].p_start.head<2>()) -
                        m.edge_d[static_cast<size_t>(e)];
    ineq.add(std::move(row), 0.0);   // sum_k F_n,k (n . p_k - d) + s_e >= 0
    ineq.add(unit(n, m.s(e)), 0.0);  // s_e >= 0
  }
  const double mu = in.friction_mu;
  for (int k = 0; k < m.np; ++k) {
    const QpccPatch& p = in.patches[static_cast<size_t>(k)];
    const MatX& P = m.P[static_cast<size_t>(k)];
    const Vec3& p0 = m.p0[static_cast<size_t>(k)];
    const int c = m.c(k);
    switch (labels[static_cast<size_t>(k)]) {
      case PatchLabel::kFree:
      case PatchLabel::kBreaking:
        for (int i = 0; i < 5; ++i) eq.add(unit(n, c + i), 0.0);
        break;
      case PatchLabel::kStatic:
        for (int a = 0; a < 2; ++a) eq.add(P.row(a).transpose(), p.p_start[a] - p0[a]);
        eq.add(P.row(2).transpose(), p.ground_height_m - p0.z());
        break;
      case PatchLabel::kSliding: {
        // Height held; the tangential motion is free (its direction is checked by the next
        // labelling: the force leaves a sliding patch one degree of freedom, F_n, so holding the
        // motion across u as well would over-determine the frame).
        const Vec2 u = slip[static_cast<size_t>(k)];
        eq.add(P.row(2).transpose(), p.ground_height_m - p0.z());
        const double kf = mu / std::max(std::abs(u.x()) + std::abs(u.y()), 1e-300);
        VecX fx = VecX::Zero(n), fy = VecX::Zero(n);
        fx[c] = 1, fx[c + 2] = -1, fx[c + 4] = kf * u.x();
        fy[c + 1] = 1, fy[c + 3] = -1, fy[c + 4] = kf * u.y();
        eq.add(std::move(fx), 0.0);  // F_t = -mu F_n u / |u|_1
        eq.add(std::move(fy), 0.0);
        for (int i = 0; i < 5; ++i) ineq.add(unit(n, c + i), 0.0);
        VecX cone = VecX::Zero(n);
        cone[c + 4] = mu;
        for (int i = 0; i < 4; ++i) cone[c + i] = -1;
        ineq.add(std::move(cone), 0.0);  // sum c_t <= mu c_n
        break;
      }
    }
  }
  eq.pack(n, qp.A_eq, qp.b_eq);
  ineq.pack(n, qp.A_in, qp.b_in);
}

/// The labels after a round's solution z (frame_qpcc.h: static, sliding, breaking, free).
std::vector<PatchLabel> relabel(const Maps& m, const FrameQpccInput& in,
                                const Eigen::Matrix<double, 3, 5>& B, const VecX& z,
                                const std::vector<PatchLabel>& labels, std::vector<Vec2>& slip,
                                double penetration_tol) {
  constexpr double kStopM = 1e-9;  // a sliding patch moving less than this along its slip stops
  std::vector<PatchLabel> out = labels;
  const double mu = in.friction_mu;
  for (int k = 0; k < m.np; ++k) {
    const QpccPatch& p = in.patches[static_cast<size_t>(k)];
    const Vec3 F = B * z.segment<5>(m.c(k));
    const Vec3 pe = m.p0[static_cast<size_t>(k)] + m.P[static_cast<size_t>(k)] * z;
    PatchLabel& l = out[static_cast<size_t>(k)];
    switch (labels[static_cast<size_t>(k)]) {
      case PatchLabel::kFree:
        break;
      case PatchLabel::kStatic:
        if (F.z() <= 0) {
          l = PatchLabel::kBreaking;
        } else if (std::abs(F.x()) + std::abs(F.y()) >= mu * F.z()) {
          l = PatchLabel::kSliding;
          const Vec2 ft = F.head<2>();
          slip[static_cast<size_t>(k)] = ft.norm() > 0 ? Vec2(-ft.normalized()) : Vec2(1, 0);
        }
        break;
      case PatchLabel::kSliding:
        if (F.z() <= 0)
          l = PatchLabel::kBreaking;
        else if (slip[static_cast<size_t>(k)].dot(pe.head<2>() - p.p_start.head<2>()) <= kStopM)
          l = PatchLabel::kStatic;
        break;
      case PatchLabel::kBreaking:
        if (pe.z() < p.ground_height_m - penetration_tol) l = PatchLabel::kStatic;
        break;
    }
  }
  return out;
}

/// The Tikhonov diagonal: per block (torques, pyramid coefficients, slacks) tikhonov x the
/// block's mean diagonal of the objective's Hessian (slacks: x slack_weight), at least
/// tikhonov_floor.
VecX tikhonovDiagonal(const MatX& H, const Maps& m, const FrameQpccOptions& o) {
  VecX t(m.n);
  const int starts[] = {0, m.nj, m.nj + 5 * m.np, m.n};
  for (int b = 0; b < 3; ++b) {
    const int len = starts[b + 1] - starts[b];
    if (len == 0) continue;
    double scale = H.diagonal().segment(starts[b], len).cwiseAbs().mean();
    // The slacks have no quadratic term: theirs is relative to their linear weight, which keeps
    // the scaled gradient moderate (the penalty stays exact: the slack of an active COP row is
    // fixed by the row, the quadratic term only moves its multiplier).
    if (b == 2) scale = std::max(scale, o.slack_weight);
    t.segment(starts[b], len).setConstant(std::max(o.tikhonov * scale, o.tikhonov_floor));
  }
  return t;
}

}  // namespace

FrameQpccResult solveFrameQpcc(const cp::CondensedFrame& cf, const FrameQpccInput& in,
                               const FrameQpccOptions& opt) {
  validate(cf, in, opt);
  FrameQpccResult res;
  res.assembly_s = cf.assembly_s;
  res.factorization_s = cf.factorization_s;
  res.solve_s = cf.solve_s;
  res.condense_s = cf.total_s;
  const double t_build = nowSeconds();
  const Maps m = buildMaps(cf, in);
  const std::vector<Term> terms = objectiveTerms(m, in, opt.weights);
  DenseQp qp;
  qp.H = MatX::Zero(m.n, m.n);
  qp.g = VecX::Zero(m.n);
  double cst = 0;
  for (const Term& t : terms) {
    qp.H.noalias() += (2 * t.w) * t.J.transpose() * t.J;
    qp.g.noalias() += (2 * t.w) * t.J.transpose() * t.r0;
    cst += t.w * t.r0.squaredNorm();
  }
  for (int e = 0; e < m.ne; ++e) qp.g[m.s(e)] += opt.slack_weight;
  // Tikhonov per block (torques, pyramid coefficients, slacks): relative to the block's mean
  // diagonal, with a floor.
  const VecX tik = tikhonovDiagonal(qp.H, m, opt);
  qp.H.diagonal() += tik;
  // Jacobi scaling z = D zs (unit diagonal): the torque and force blocks differ by orders of
  // magnitude (torques move the skeleton, forces mostly the soft skin), which the dual
  // active-set method's dependency tests would otherwise see.
  const VecX D = qp.H.diagonal().cwiseSqrt().cwiseInverse();
  DenseQp sqp;
  sqp.H = D.asDiagonal() * qp.H * D.asDiagonal();
  sqp.g = D.cwiseProduct(qp.g);
  double setup_s = nowSeconds() - t_build;

  std::vector<PatchLabel> labels(static_cast<size_t>(m.np), PatchLabel::kFree);
  for (int k = 0; k < m.np; ++k)
    if (in.patches[static_cast<size_t>(k)].stance)
      labels[static_cast<size_t>(k)] = PatchLabel::kStatic;
  std::vector<Vec2> slip(static_cast<size_t>(m.np), Vec2::Zero());
  std::vector<std::vector<PatchLabel>> seen;
  VecX z;  // the accepted round's solution
  std::vector<Vec2> slip_used;
  for (int r = 0; r < opt.max_rounds; ++r) {
    const double t0 = nowSeconds();
    roundConstraints(m, in, labels, slip, qp);
    sqp.A_eq = qp.A_eq * D.asDiagonal();
    sqp.b_eq = qp.b_eq;
    sqp.A_in = qp.A_in * D.asDiagonal();
    sqp.b_in = qp.b_in;
    QpResult qr = solveDenseQp(sqp, opt.qp);
    qr.x = D.cwiseProduct(qr.x);
    QpccRound round;
    round.labels = labels;
    round.status = qr.status;
    round.iterations = qr.iterations;
    round.objective = qr.objective + cst;
    round.qp_s = nowSeconds() - t0 + (r == 0 ? setup_s : 0.0);
    res.qp_s += round.qp_s;
    res.rounds.push_back(round);
    res.status = qr.status;
    if (qr.status != QpStatus::kOptimal) {
      std::string letters;
      for (PatchLabel l : labels) letters.push_back(patchLabelLetter(l));
      res.failure = "QPCC round " + std::to_string(r) + " (labels " + letters + "): QP " +
                    qpStatusName(qr.status) + (qr.message.empty() ? "" : ": " + qr.message);
      break;
    }
    z = qr.x;
    res.labels = labels;
    slip_used = slip;
    seen.push_back(labels);
    std::vector<PatchLabel> next =
        relabel(m, in, cf.pyramid_basis, z, labels, slip, opt.penetration_tolerance_m);
    if (next == labels) {
      res.converged = true;
      break;
    }
    if (std::find(seen.begin(), seen.end(), next) != seen.end()) break;  // a cycle
    labels = std::move(next);
  }
  res.ok = res.failure.empty();
  if (z.size() == 0) return res;  // round 0 failed: nothing to report

  // ---- the accepted solution ----
  const Eigen::Matrix<double, 3, 5>& B = cf.pyramid_basis;
  res.tau = z.head(m.nj);
  res.dq = m.dq0 + m.Jdq * z;
  res.c = VecX::Zero(5 * m.np);
  res.slip_dir.assign(static_cast<size_t>(m.np), Vec2::Zero());
  Vec2 moment = Vec2::Zero();
  for (int k = 0; k < m.np; ++k) {
    const Vec3 F = B * z.segment<5>(m.c(k));
    res.patch_force.push_back(F);
    res.patch_end.push_back(m.p0[static_cast<size_t>(k)] + m.P[static_cast<size_t>(k)] * z);
    // Non-negative pyramid coefficients of the same force.
    res.c.segment<5>(5 * k) << std::max(F.x(), 0.0), std::max(F.y(), 0.0), std::max(-F.x(), 0.0),
        std::max(-F.y(), 0.0), F.z();
    if (res.labels[static_cast<size_t>(k)] == PatchLabel::kSliding)
      res.slip_dir[static_cast<size_t>(k)] = slip_used[static_cast<size_t>(k)];
    res.normal_force_n += F.z();
    moment += F.z() * in.patches[static_cast<size_t>(k)].p_start.head<2>();
  }
  res.slack = z.tail(m.ne);
  res.slack_total = res.slack.sum();
  if (res.normal_force_n > 1e-9) {
    res.has_cop = true;
    res.cop = moment / res.normal_force_n;
    if (!in.support_polygon.empty())
      res.cop_margin_m = physics::contact::signedDistanceToPolygon(res.cop, in.support_polygon);
  }
  for (const Term& t : terms) {
    const double v = t.w * (t.J * z + t.r0).squaredNorm();
    double* slot[] = {&res.term_smoothness, &res.term_follow, &res.term_orientation,
                      &res.term_torque, &res.term_no_sliding};
    *slot[t.id] += v;
  }
  res.term_slack = opt.slack_weight * res.slack_total;
  res.objective = res.term_smoothness + res.term_follow + res.term_orientation + res.term_torque +
                  res.term_no_sliding + res.term_slack + 0.5 * z.dot(tik.cwiseProduct(z));
  return res;
}

}  // namespace skinbot::motion
