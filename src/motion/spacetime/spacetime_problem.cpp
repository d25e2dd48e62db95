#include "motion/spacetime/spacetime_problem.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <string>

#include "core/error.h"
#include "motion/spacetime/spacetime_impl.h"
#include "physics/multibody/autodiff_scalar.h"
#include "physics/multibody/inverse_dynamics_t.h"

namespace skinbot::motion {
namespace mb = physics::multibody;

namespace {

void validate(const mb::Model& model, const GaitPlan& plan, const std::vector<SpacetimeFoot>& feet,
              const SpacetimeOptions& o, const SpacetimeInputs& in) {
  const std::string where = "spacetime problem: ";
  if (!model.floating_base) throwBadInput(where + "the model must have a floating base");
  if (plan.frames < 3) throwBadInput(where + "the plan needs at least 3 frames");
  if (!(plan.timestep_s > 0)) throwBadInput(where + "plan timestep_s must be > 0");
  if (static_cast<int>(plan.p_WCom.size()) != plan.frames)
    throwBadInput(where + "plan p_WCom must have one entry per frame");
  if (plan.feet.size() != feet.size())
    throwBadInput(where + "the plan has " + std::to_string(plan.feet.size()) + " feet but " +
                  std::to_string(feet.size()) + " sole descriptions were given");
  for (size_t k = 0; k < feet.size(); ++k) {
    const FootPlan& fp = plan.feet[k];
    if (static_cast<int>(fp.stance.size()) != plan.frames ||
        static_cast<int>(fp.p_WSole.size()) != plan.frames)
      throwBadInput(where + "foot '" + fp.leg + "' needs stance and p_WSole per frame");
    if (feet[k].link <= 0 || feet[k].link >= model.numLinks())
      throwBadInput(where + "foot '" + fp.leg + "' link " + std::to_string(feet[k].link) +
                    " is not a model link");
    if (!(feet[k].radius_m > 0))
      throwBadInput(where + "foot '" + fp.leg + "' radius_m must be > 0");
  }
  if (!(o.friction > 0 && o.friction <= 2)) throwBadInput(where + "friction must be in (0, 2]");
  if (!(o.max_speed_rad_s > 0)) throwBadInput(where + "max_speed_rad_s must be > 0");
  if (!(o.torque_limit_fraction >= 0 && o.torque_limit_fraction <= 1))
    throwBadInput(where + "torque_limit_fraction must be in [0, 1] (0 = no torque constraints)");
  const SpacetimeWeights& w = o.weights;
  for (double v : {w.torque, w.smoothness, w.com, w.end_effector, w.follow, w.orientation})
    if (!(v >= 0)) throwBadInput(where + "weights must be >= 0");
  auto frames = [&](size_t s, const char* name) {
    if (s != 0 && static_cast<int>(s) != plan.frames)
      throwBadInput(where + name + " must be empty or have one entry per frame (" +
                    std::to_string(plan.frames) + ")");
  };
  frames(in.R_ref.size(), "R_ref");
  frames(in.follow.size(), "follow");
  frames(in.external.size(), "external");
  const int nx = 6 + model.numJoints();
  for (const VecX& f : in.follow)
    if (f.size() != nx) throwBadInput(where + "follow targets must have nx = 6 + joints entries");
  for (const auto& e : in.external)
    if (!e.empty() && static_cast<int>(e.size()) != model.numLinks())
      throwBadInput(where + "external forces must be empty or one per link at every frame");
  if (!o.kinematic_only && 3 * nx + 6 * static_cast<int>(feet.size()) > mb::kMaxAdDerivatives)
    throwBadInput(where + "the dynamics stencil (" + std::to_string(3 * nx + 6 * feet.size()) +
                  " variables) exceeds the AD capacity " + std::to_string(mb::kMaxAdDerivatives));
}

}  // namespace

SpacetimeProblem::Impl::Impl(const mb::Model& m, const GaitPlan& p, std::vector<SpacetimeFoot> f,
                             const SpacetimeOptions& o, SpacetimeInputs in)
    : model(m), plan(p), feet(std::move(f)), options(o), inputs(std::move(in)) {
  N = plan.frames;
  n = model.numJoints();
  nx = 6 + n;
  dt = plan.timestep_s;
  for (SpacetimeFoot& foot : feet)
    if (foot.outline_m.empty()) foot.outline_m = circlePoints(Vec2::Zero(), foot.radius_m, 8);
  buildLayout();
  buildGroups();
  buildHessianStructure();
  kin.resize(N);
  dyn.resize(N);
  if (inputs.x0.size() != 0 && inputs.x0.size() != nvar)
    throwBadInput("spacetime problem: x0 has " + std::to_string(inputs.x0.size()) +
                  " entries, expected " + std::to_string(nvar));
}

Mat3 SpacetimeProblem::Impl::reference(int i) const {
  if (!inputs.R_ref.empty()) return inputs.R_ref[i];
  const double yaw = plan.yaw_rad.empty() ? 0.0 : plan.yaw_rad[i];
  return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
}

SpacetimeProblem::SpacetimeProblem(const mb::Model& model, const GaitPlan& plan,
                                   std::vector<SpacetimeFoot> feet, const SpacetimeOptions& options,
                                   SpacetimeInputs inputs) {
  validate(model, plan, feet, options, inputs);
  impl_ = std::make_unique<Impl>(model, plan, std::move(feet), options, std::move(inputs));
}
SpacetimeProblem::~SpacetimeProblem() = default;

int SpacetimeProblem::frames() const { return impl_->N; }
int SpacetimeProblem::frameSize() const { return impl_->nx; }
int SpacetimeProblem::frameOffset(int frame) const { return impl_->frameOffset(frame); }
int SpacetimeProblem::wrenchOffset(int frame, int foot) const {
  return impl_->wrench_offset[frame][foot];
}
int SpacetimeProblem::numVariables() const { return impl_->nvar; }
const SupportPolygon& SpacetimeProblem::supportPolygon(int frame) const {
  return impl_->polygons[frame];
}
double SpacetimeProblem::derivativeSeconds() const { return impl_->derivative_s; }

VecX SpacetimeProblem::initialGuess(const VecX& q_rest) const {
  const Impl& s = *impl_;
  if (q_rest.size() != s.model.nq()) throwBadInput("spacetime initialGuess: q_rest must be nq");
  mb::KinematicsT<double> k(s.model);
  const Eigen::Quaterniond quat(q_rest(3), q_rest(4), q_rest(5), q_rest(6));
  const Mat3 R_rest = quat.normalized().toRotationMatrix();
  mb::forwardPosesT<double>(s.model, Vec3(q_rest.head<3>()), R_rest, VecX(q_rest.tail(s.n)), k);
  const Vec3 com_in_root =
      R_rest.transpose() * (mb::centerOfMassT<double>(s.model, k) - q_rest.head<3>());
  VecX x = VecX::Zero(s.nvar);
  const double weight = s.model.totalMass() * s.model.gravity_W.norm();
  for (int i = 0; i < s.N; ++i) {
    const Mat3 R = s.reference(i);
    x.segment<3>(s.frameOffset(i)) = s.plan.p_WCom[i] - R * com_in_root;
    const Eigen::AngleAxisd rel(R.transpose() * R_rest);
    x.segment<3>(s.frameOffset(i) + 3) = rel.angle() * rel.axis();
    x.segment(s.frameOffset(i) + 6, s.n) = q_rest.tail(s.n);
    const std::vector<int> st = s.stanceFeet(i);
    for (int k2 : st) x(s.wrench_offset[i][k2] + 2) = weight / static_cast<double>(st.size());
  }
  return x;
}

SpacetimeFrame SpacetimeProblem::frame(const VecX& x, int i) const {
  const Impl& s = *impl_;
  SpacetimeFrame out;
  const int o = s.frameOffset(i);
  const Mat3 R = s.reference(i) * mb::rotationFromVectorT<double>(Vec3(x.segment<3>(o + 3)));
  const Eigen::Quaterniond quat(R);
  out.q.resize(s.model.nq());
  out.q << x.segment<3>(o), quat.w(), quat.x(), quat.y(), quat.z(), x.segment(o + 6, s.n);
  DerivBlock kb;
  s.evaluateKinematics(x, i, kb);
  out.com = kb.value.head<3>();
  double cx = 0, cy = 0;
  for (int k = 0; k < static_cast<int>(s.feet.size()); ++k) {
    const Vec3 p = kb.value.segment<3>(3 + 6 * k);
    out.p_WSole.push_back(p);
    Vec6 w = Vec6::Zero();
    if (s.wrench_offset[i][k] >= 0) w = x.segment<6>(s.wrench_offset[i][k]);
    out.wrench.push_back(w);
    cx += p.x() * w(2) - p.z() * w(0) - w(4);
    cy += p.y() * w(2) - p.z() * w(1) + w(3);
    out.total_fz += w(2);
  }
  if (out.total_fz > 0) out.cop = Vec2(cx, cy) / out.total_fz;
  if (s.interior(i) && !s.options.kinematic_only) {
    DerivBlock db;
    s.evaluateDynamics(x, i, db);
    out.tau = db.value.head(6 + s.n);
  }
  return out;
}

std::vector<std::pair<std::string, double>> SpacetimeProblem::objectiveTerms(const VecX& x) {
  impl_->update(x, false);
  std::vector<std::pair<std::string, double>> terms;
  for (const char* name : {"torque", "smooth", "com", "end_effector", "follow", "orientation"})
    terms.emplace_back(name, 0.0);
  for (size_t g = 0; g < impl_->residual_groups.size(); ++g) {
    const std::string name = groupName(impl_->residual_groups[g].kind);
    for (auto& t : terms)
      if (t.first == name) t.second += impl_->group_values[g].squaredNorm();
  }
  return terms;
}

std::string SpacetimeProblem::constraintName(int row) const {
  for (const Group& g : impl_->constraint_groups)
    if (row >= g.first_row && row < g.first_row + g.rows)
      return std::string(groupName(g.kind)) + " (frame " + std::to_string(g.frame) + ")";
  return "?";
}

void SpacetimeProblem::residuals(const VecX& x, VecX& r, std::vector<int>& rows,
                                 std::vector<int>& cols, std::vector<double>& values) {
  impl_->update(x, false);
  r.setZero(impl_->num_residuals);
  rows.clear();
  cols.clear();
  values.clear();
  for (size_t g = 0; g < impl_->residual_groups.size(); ++g) {
    const Group& grp = impl_->residual_groups[g];
    r.segment(grp.first_row, grp.rows) = impl_->group_values[g];
    for (int a = 0; a < grp.rows; ++a)
      for (size_t b = 0; b < grp.cols.size(); ++b) {
        rows.push_back(grp.first_row + a);
        cols.push_back(grp.cols[b]);
        values.push_back(impl_->group_jacs[g](a, static_cast<Eigen::Index>(b)));
      }
  }
}

NlpSizes SpacetimeProblem::sizes() const {
  return {impl_->nvar, impl_->num_constraints, impl_->jac_nnz,
          static_cast<int>(impl_->hess_rows.size())};
}

void SpacetimeProblem::bounds(Eigen::Ref<VecX> x_l, Eigen::Ref<VecX> x_u, Eigen::Ref<VecX> g_l,
                              Eigen::Ref<VecX> g_u) const {
  const Impl& s = *impl_;
  x_l.setConstant(-kNlpInfinity);
  x_u.setConstant(kNlpInfinity);
  for (int i = 0; i < s.N; ++i) {
    for (int j = 0; j < s.n; ++j) {
      x_l(s.frameOffset(i) + 6 + j) = s.model.links[j + 1].lower_rad;
      x_u(s.frameOffset(i) + 6 + j) = s.model.links[j + 1].upper_rad;
    }
    for (int k : s.stanceFeet(i)) x_l(s.wrench_offset[i][k] + 2) = 0.0;  // f_z >= 0
  }
  for (const Group& g : s.constraint_groups) {
    g_l.segment(g.first_row, g.rows).setConstant(g.lower);
    g_u.segment(g.first_row, g.rows).setConstant(g.upper);
  }
}

void SpacetimeProblem::initialPoint(Eigen::Ref<VecX> x0) const {
  if (impl_->inputs.x0.size() == impl_->nvar) {
    x0 = impl_->inputs.x0;
    return;
  }
  VecX q_rest = VecX::Zero(impl_->model.nq());
  q_rest(3) = 1.0;
  x0 = initialGuess(q_rest);
}

bool SpacetimeProblem::objective(const Eigen::Ref<const VecX>& x, bool, double& f) {
  impl_->update(x, false);
  f = 0;
  for (size_t g = 0; g < impl_->residual_groups.size(); ++g)
    f += impl_->group_values[g].squaredNorm();
  return std::isfinite(f);
}

bool SpacetimeProblem::gradient(const Eigen::Ref<const VecX>& x, bool, Eigen::Ref<VecX> grad) {
  impl_->update(x, false);
  grad.setZero();
  for (size_t g = 0; g < impl_->residual_groups.size(); ++g) {
    const Group& grp = impl_->residual_groups[g];
    const VecX gl = 2.0 * impl_->group_jacs[g].transpose() * impl_->group_values[g];
    for (size_t b = 0; b < grp.cols.size(); ++b)
      grad(grp.cols[b]) += gl(static_cast<Eigen::Index>(b));
  }
  return true;
}

bool SpacetimeProblem::constraints(const Eigen::Ref<const VecX>& x, bool, Eigen::Ref<VecX> g) {
  impl_->update(x, false);
  const size_t R = impl_->residual_groups.size();
  for (size_t c = 0; c < impl_->constraint_groups.size(); ++c) {
    const Group& grp = impl_->constraint_groups[c];
    g.segment(grp.first_row, grp.rows) = impl_->group_values[R + c];
  }
  return g.allFinite();
}

void SpacetimeProblem::jacobianStructure(std::vector<int>& rows, std::vector<int>& cols) const {
  rows.clear();
  cols.clear();
  rows.reserve(impl_->jac_nnz);
  cols.reserve(impl_->jac_nnz);
  for (const Group& g : impl_->constraint_groups)
    for (int a = 0; a < g.rows; ++a)
      for (int c : g.cols) {
        rows.push_back(g.first_row + a);
        cols.push_back(c);
      }
}

bool SpacetimeProblem::jacobianValues(const Eigen::Ref<const VecX>& x, bool,
                                      Eigen::Ref<VecX> values) {
  impl_->update(x, false);
  const size_t R = impl_->residual_groups.size();
  for (size_t c = 0; c < impl_->constraint_groups.size(); ++c) {
    const Group& grp = impl_->constraint_groups[c];
    const MatX& J = impl_->group_jacs[R + c];
    int at = grp.first_nnz;
    for (int a = 0; a < grp.rows; ++a)
      for (Eigen::Index b = 0; b < J.cols(); ++b) values(at++) = J(a, b);
  }
  return true;
}

void SpacetimeProblem::hessianStructure(std::vector<int>& rows, std::vector<int>& cols) const {
  rows = impl_->hess_rows;
  cols = impl_->hess_cols;
}

bool SpacetimeProblem::hessianValues(const Eigen::Ref<const VecX>& x, bool, double sigma_f,
                                     const Eigen::Ref<const VecX>& lambda,
                                     Eigen::Ref<VecX> values) {
  impl_->update(x, false);
  const auto start = std::chrono::steady_clock::now();
  values.setZero();
  auto scatter = [&](const Group& grp, const MatX& H) {
    int at = 0;
    for (Eigen::Index a = 0; a < H.rows(); ++a)
      for (Eigen::Index b = 0; b <= a; ++b) values(grp.hess_index[at++]) += H(a, b);
  };
  // Step 1: Gauss-Newton of the least-squares objective.
  for (size_t g = 0; g < impl_->residual_groups.size(); ++g) {
    const MatX& J = impl_->group_jacs[g];
    scatter(impl_->residual_groups[g], 2.0 * sigma_f * J.transpose() * J);
  }
  // Step 2: partitioned SR1 estimate of the nonlinear constraints' curvature.
  if (impl_->options.constraint_curvature) {
    const size_t R = impl_->residual_groups.size();
    for (size_t c = 0; c < impl_->constraint_groups.size(); ++c) {
      Group& grp = impl_->constraint_groups[c];
      if (!isNonlinearConstraint(grp.kind)) continue;
      const MatX& J = impl_->group_jacs[R + c];
      const int nc = static_cast<int>(grp.cols.size());
      VecX xs(nc);
      for (int a = 0; a < nc; ++a) xs(a) = x(grp.cols[a]);
      const VecX lam = lambda.segment(grp.first_row, grp.rows);
      if (grp.curvature.rows() != nc) {
        grp.curvature.setZero(nc, nc);
      } else {
        const VecX s = xs - grp.x_prev;
        const VecX y = (J - grp.jac_prev).transpose() * lam;
        const VecX r = y - grp.curvature * s;
        const double rs = r.dot(s);
        if (std::abs(rs) > 1e-8 * r.norm() * s.norm() && s.norm() > 1e-12)
          grp.curvature += r * r.transpose() / rs;
      }
      grp.x_prev = xs;
      grp.jac_prev = J;
      // Only the positive part enters the Hessian: an indefinite block would make Ipopt
      // regularize the whole matrix heavily (tiny steps).
      const Eigen::SelfAdjointEigenSolver<MatX> eig(grp.curvature);
      scatter(grp, eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
                       eig.eigenvectors().transpose());
    }
  }
  impl_->derivative_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return values.allFinite();
}

}  // namespace skinbot::motion
