#pragma once
/// What one coupled step gives, measured on the state after it (world frame W, z up, ground
/// z = 0): the centre of mass with the skin, the ground normal force, the centre of pressure
/// and the support polygon of the active contacts. `skinbot simulate` records these; the
/// motion stage's check of a plan in the full simulation measures the same quantities.
#include <optional>
#include <vector>

#include "core/types.h"
#include "physics/coupling/coupled_model.h"
#include "physics/coupling/coupled_step.h"
#include "physics/multibody/data.h"

namespace skinbot::physics::coupling {

struct StepMeasures {
  Vec3 p_WCom = Vec3::Zero();  ///< centre of mass of skeleton + skin (m)
  double normal_force_n = 0;   ///< total ground normal force on the skin (N)
  std::optional<Vec2> p_WCop;  ///< centre of pressure (x, y, m) when normal_force_n > 0
  std::vector<int> contact_vertices;  ///< skin vertices in contact (stick or slide)
  std::vector<Vec2> contact_xy;       ///< their positions (x, y, m)
  std::vector<Vec2> support_polygon;  ///< their convex hull, counter-clockwise (m)
};

/// Measures the state `data` after a step. `mbd` is a workspace of model.skeleton.
StepMeasures measureStep(const CoupledModel& model, CoupledData& data, multibody::Data& mbd);

}  // namespace skinbot::physics::coupling
