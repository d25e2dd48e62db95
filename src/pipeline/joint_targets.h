#pragma once
/// Joint targets over time from a CSV file (`time_s,<joint names...>`): servo targets or
/// imposed angles (rad) or torques (N·m), linearly interpolated in time.
#include <filesystem>
#include <vector>

#include "core/types.h"
#include "design/robot_spec.h"

namespace skinbot::pipeline {

/// Rows of (time, one value per joint in the robot's joint order), time strictly increasing.
struct JointTargets {
  std::vector<double> t;     ///< s
  std::vector<VecX> values;  ///< #joints each; joints missing from the file stay 0
  /// Linear interpolation; constant before the first and after the last row.
  [[nodiscard]] VecX at(double time_s) const;
};

/// Reads `file`. Throws Error(kBadInput) naming the file, line and column: a header that does
/// not start with time_s, a column that is not a joint of `robot`, a missing or non-numeric
/// value, time not increasing, no rows.
JointTargets readJointTargets(const std::filesystem::path& file, const design::RobotSpec& robot);

}  // namespace skinbot::pipeline
