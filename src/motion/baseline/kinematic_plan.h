#pragma once
/// The kinematic-only baseline (DESIGN.md; the seed paper's comparison with Megaro et al. 2015):
/// the same frames and variables as the space-time plan but only the kinematic terms (COM, end
/// effectors, smoothness, sole orientation), with the stance feet on the ground and not
/// sliding and the COM's ground projection inside the support polygon. No dynamics, no contact
/// forces, no skin.
#include <vector>

#include "core/types.h"
#include "motion/gait_plan.h"
#include "motion/spacetime/solve_spacetime.h"

namespace skinbot::motion {

struct KinematicPlanOptions {
  SpacetimeWeights weights;            ///< the torque weight is not used
  double max_speed_rad_s = 7.5;        ///< servo speed limit (rad/s, > 0)
  double orientation_window_s = 0.06;  ///< see SpacetimeOptions
  double com_inset_m = 0.0;            ///< support polygon shrunk by this (m, >= 0)
  IpoptOptions ipopt = SpacetimeSolveOptions::defaultIpopt();
};

/// Plans the baseline motion. Inputs as solveSpacetime (model: the bare skeleton). The result's
/// wrenches and torques are zero, `cop` holds the COM's ground projection and `cop_margin_m`
/// its margin in the support polygon (m, > 0 inside).
SpacetimeResult planKinematicOnly(const physics::multibody::Model& model, const GaitPlan& plan,
                                  const std::vector<SpacetimeFoot>& feet, const VecX& q_rest,
                                  const KinematicPlanOptions& options = {});

}  // namespace skinbot::motion
