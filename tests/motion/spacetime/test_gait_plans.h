#pragma once
/// Test fixture: small GaitPlans built by hand (until motion/gait_synthesis lands): feet at their
/// rest sole positions, a trot or walk schedule, feet moving forward during swing along a sine
/// arc, the COM moving forward at constant speed.
#include <cmath>
#include <string>
#include <vector>

#include "design/robot_spec.h"
#include "design/sole_patches.h"
#include "motion/gait_plan.h"
#include "motion/spacetime/spacetime_feet.h"
#include "physics/multibody/inverse_dynamics_t.h"

namespace skinbot::motion::test {

struct TestGait {
  std::string gait = "trot";  ///< "trot", "walk" or "stand"
  int frames = 26;
  double timestep_s = 0.02;
  double cycle_s = 0.5;
  double speed_m_s = 0.05;
  double step_height_m = 0.015;
};


inline GaitPlan makeTestPlan(const design::RobotSpec& robot, const TestGait& t) {
  GaitPlan plan;
  plan.gait = t.gait;
  plan.timestep_s = t.timestep_s;
  plan.frames = t.frames;
  plan.cycle_s = t.cycle_s;
  plan.speed_m_s = t.speed_m_s;
  const double duty = t.gait == "walk" ? 0.75 : (t.gait == "trot" ? 0.6 : 1.0);
  // Rest COM and soles.
  const physics::multibody::Model model = design::toMultibodyModel(robot);
  physics::multibody::KinematicsT<double> kin(model);
  const VecX q = design::restConfiguration(robot);
  physics::multibody::forwardPosesT<double>(model, Vec3(q.head<3>()), Mat3::Identity(),
                                            VecX(q.tail(model.numJoints())), kin);
  const Vec3 com0 = physics::multibody::centerOfMassT<double>(model, kin);
  for (int link : design::footLinks(robot)) {  // the legs' last links, in link order
    FootPlan fp;
    fp.leg = robot.links[link].leg;
    fp.foot_link = link;
    plan.feet.push_back(fp);
  }
  const std::vector<SpacetimeFoot> soles = feetFromRobot(robot, plan);
  for (size_t k = 0; k < plan.feet.size(); ++k) {
    FootPlan& fp = plan.feet[k];
    const bool front = fp.leg.find("front") != std::string::npos;
    const bool left = fp.leg.find("left") != std::string::npos;
    double offset = 0;
    if (t.gait == "trot") offset = (front == left) ? 0.0 : 0.5;
    if (t.gait == "walk") offset = front ? (left ? 0.25 : 0.75) : (left ? 0.0 : 0.5);
    const Vec3 rest = robot.links[fp.foot_link].p_WJ + soles[k].p_LSole;
    auto stancePos = [&](double c) {  // foot position during stance number c
      const double t_mid = (c + duty / 2 - offset) * t.cycle_s;
      return Vec3(rest.x() + t.speed_m_s * t_mid, rest.y(), 0.0);
    };
    for (int i = 0; i < t.frames; ++i) {
      const double u = i * t.timestep_s / t.cycle_s + offset;
      const double c = std::floor(u), phi = u - c;
      if (phi < duty || duty >= 1.0) {
        fp.stance.push_back(1);
        fp.p_WSole.push_back(duty >= 1.0 ? Vec3(rest.x(), rest.y(), 0.0) : stancePos(c));
      } else {
        fp.stance.push_back(0);
        const double s = (phi - duty) / (1.0 - duty);
        const Vec3 a = stancePos(c), b = stancePos(c + 1);
        Vec3 p = a + (b - a) * (0.5 - 0.5 * std::cos(M_PI * s));
        p.z() = t.step_height_m * std::sin(M_PI * s);
        fp.p_WSole.push_back(p);
      }
    }
  }
  for (int i = 0; i < t.frames; ++i) {
    plan.p_WCom.push_back(com0 + Vec3(t.speed_m_s * i * t.timestep_s, 0, 0));
    plan.yaw_rad.push_back(0.0);
  }
  return plan;
}

}  // namespace skinbot::motion::test
