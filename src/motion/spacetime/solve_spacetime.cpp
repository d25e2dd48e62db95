#include "motion/spacetime/solve_spacetime.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"

namespace skinbot::motion {

namespace {

/// A warm start keeps the previous references, so the previous x means the same motion.
void applyWarmStart(const SpacetimeResult& warm, SpacetimeInputs& inputs, IpoptOptions& ipopt) {
  inputs.R_ref = warm.R_ref;
  inputs.x0 = warm.x;
  ipopt.x_start = warm.x;
  ipopt.multipliers_start = warm.multipliers;
}

void decode(SpacetimeProblem& problem, const VecX& x, int n, SpacetimeResult& r) {
  const int N = problem.frames();
  for (int i = 0; i < N; ++i) {
    const SpacetimeFrame f = problem.frame(x, i);
    r.q.push_back(f.q);
    r.com.push_back(f.com);
    r.p_WSole.push_back(f.p_WSole);
    r.wrenches.push_back(f.wrench);
    VecX tau = VecX::Zero(n);
    Vec6 root = Vec6::Zero();
    if (f.tau.size() == 6 + n) {
      tau = f.tau.tail(n);
      root = f.tau.head<6>();
      r.max_root_residual = std::max(r.max_root_residual, root.lpNorm<Eigen::Infinity>());
    }
    r.joint_torques.push_back(tau);
    r.root_residual.push_back(root);
    const Vec2 cop = f.total_fz > 1e-9 ? f.cop : Vec2(f.com.head<2>());
    r.cop.push_back(cop);
    r.cop_margin_m.push_back(problem.supportPolygon(i).margin(cop));
  }
}

}  // namespace

SpacetimeResult solveSpacetime(const physics::multibody::Model& model, const GaitPlan& plan,
                               const std::vector<SpacetimeFoot>& feet, const VecX& q_rest,
                               const SpacetimeSolveOptions& options, SpacetimeInputs inputs,
                               const SpacetimeResult* warm) {
  const auto start = std::chrono::steady_clock::now();
  IpoptOptions ipopt = options.ipopt;
  if (warm) applyWarmStart(*warm, inputs, ipopt);
  if (inputs.R_ref.empty()) {
    for (int i = 0; i < plan.frames; ++i) {
      const double yaw = plan.yaw_rad.empty() ? 0.0 : plan.yaw_rad[i];
      inputs.R_ref.push_back(Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix());
    }
  }
  const std::vector<Mat3> R_ref = inputs.R_ref;
  SpacetimeProblem problem(model, plan, feet, options.problem, std::move(inputs));
  if (ipopt.x_start.size() == 0) ipopt.x_start = problem.initialGuess(q_rest);
  if (ipopt.x_start.size() != problem.numVariables()) {
    throwBadInput("solveSpacetime: the warm start has " + std::to_string(ipopt.x_start.size()) +
                  " variables, the problem " + std::to_string(problem.numVariables()) +
                  " (a different plan or feet?)");
  }
  if (!ipopt.multipliers_start.empty() &&
      ipopt.multipliers_start.lambda.size() != problem.sizes().m) {
    ipopt.multipliers_start = {};
  }
  const IpoptResult ir = solveWithIpopt(problem, ipopt);
  SpacetimeResult r;
  r.status = ir.status;
  r.success = ir.success;
  r.iterations = ir.iterations;
  r.objective = ir.objective;
  r.max_constraint_violation = ir.max_constraint_violation;
  r.x = ir.x;
  r.multipliers = ir.multipliers;
  r.R_ref = R_ref;
  r.derivative_seconds = problem.derivativeSeconds();
  r.ipopt_seconds = std::max(0.0, ir.seconds - r.derivative_seconds);
  if (r.x.size() == problem.numVariables()) {
    r.objective_terms = problem.objectiveTerms(r.x);
    decode(problem, r.x, model.numJoints(), r);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace skinbot::motion
