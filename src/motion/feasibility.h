#pragma once
/// Is a plan feasible? Only the full simulation can say (DESIGN.md "Checking a plan"; issue
/// "Motion stage, part 2", item 3): a plan is called feasible when its check in the coupled
/// simulation (servo targets, saturating torques, skin, ground contact) travels within
/// distance_tolerance of the plan's distance, no motor is at its limit (|tau| >= 0.99 U) on more
/// than max_saturated_fraction of the frames, the COP stays inside the scheduled support
/// polygon on every frame with ground contact, and nothing but the scheduled stance soles
/// touches the ground. Otherwise each violated rule becomes a binding constraint: its kind, the
/// joint or foot, the frames, by how much, and what would relax it, with numbers.
#include <string>
#include <vector>

#include "core/types.h"
#include "motion/gait_plan.h"
#include "motion/spacetime/solve_spacetime.h"
#include "motion/track_plan.h"

namespace skinbot::motion {

struct FeasibilityRules {
  double distance_tolerance = 0.2;       ///< |simulated - planned| <= this x planned distance
  double max_saturated_fraction = 0.05;  ///< per motor, share of frames at the limit
  double saturation_ratio = 0.99;        ///< |tau| >= ratio x U counts as at the limit
};

struct BindingConstraint {
  std::string kind;         ///< "motor", "cop", "contact", "distance", "simulation"
  std::string name;         ///< the joint (motor), "support polygon", "ground", ...
  std::vector<int> frames;  ///< the frames where it binds (empty: the whole motion)
  double amount = 0;        ///< by how much (see unit)
  std::string unit;         ///< e.g. "N·m", "m", "fraction"
  std::string detail;       ///< the numbers in words
  std::string relax;        ///< what would relax it, with numbers
};

struct FeasibilityVerdict {
  bool feasible = false;
  std::vector<BindingConstraint> binding;
};

/// joint_names and torque_limits_nm: one per joint (limit 0 = passive). `plan` may be a failed
/// solve (then its torques estimate the need where the simulation saturates).
FeasibilityVerdict assessPlan(const SpacetimeResult& plan, const TrackingResult& check,
                              const GaitPlan& gait, const std::vector<std::string>& joint_names,
                              const VecX& torque_limits_nm, const FeasibilityRules& rules = {});

}  // namespace skinbot::motion
