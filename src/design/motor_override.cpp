// [[motor_override]] tables of a robot file (design/robot_spec.h): one joint's motor limit.
#include <set>
#include <string>

#include "core/error.h"
#include "design/robot_spec.h"

namespace skinbot::design {

double jointTorqueLimit(const RobotSpec& robot, const SkeletonLink& l) {
  if (!l.motor) return 0.0;
  return l.torque_limit_override_nm > 0 ? l.torque_limit_override_nm : robot.motor.torque_limit_nm;
}

void readMotorOverrides(const io::ConfigSection& root, RobotSpec& robot) {
  std::set<std::string> seen;
  for (const io::ConfigSection& t : root.tables("motor_override", true)) {
    const std::string joint = t.string("joint");
    SkeletonLink* link = nullptr;
    for (SkeletonLink& l : robot.links)
      if (l.parent >= 0 && l.joint_name == joint) link = &l;
    if (link == nullptr) {
      std::string names;
      for (const SkeletonLink& l : robot.links)
        if (l.parent >= 0 && l.motor) names += (names.empty() ? "" : ", ") + l.joint_name;
      t.fail("joint", "'" + joint + "' is not a joint of this robot (its motor joints: " + names + ")");
    }
    if (!link->motor) t.fail("joint", "'" + joint + "' has no motor to override");
    if (!seen.insert(joint).second) t.fail("joint", "'" + joint + "' is overridden twice");
    link->torque_limit_override_nm = t.number("torque_limit_nm", 1e-3, 100.0);
    t.finish();
  }
}

}  // namespace skinbot::design
