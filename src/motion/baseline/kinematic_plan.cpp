#include "motion/baseline/kinematic_plan.h"

namespace skinbot::motion {

SpacetimeResult planKinematicOnly(const physics::multibody::Model& model, const GaitPlan& plan,
                                  const std::vector<SpacetimeFoot>& feet, const VecX& q_rest,
                                  const KinematicPlanOptions& options) {
  SpacetimeSolveOptions s;
  s.problem.kinematic_only = true;
  s.problem.weights = options.weights;
  s.problem.weights.torque = 0.0;
  s.problem.max_speed_rad_s = options.max_speed_rad_s;
  s.problem.orientation_window_s = options.orientation_window_s;
  s.problem.cop_inset_m = options.com_inset_m;
  s.ipopt = options.ipopt;
  return solveSpacetime(model, plan, feet, q_rest, s);
}

}  // namespace skinbot::motion
