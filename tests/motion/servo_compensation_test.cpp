// Servo droop compensation (motion/servo_compensation): the commanded angle makes the P-D servo
// produce the planned torque at the planned angle; and the 2-link toy under gravity (the
// skinned leg of the coupling tests, fixed base) reaches its target under the torque limit
// once the plan knows the load (gravity and the skin's resistance, read from the simulation as
// the alternation does), while an uncompensated servo droops and a too-weak motor stops short.
#include "motion/servo_compensation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "motion/alternation/skin_load.h"
#include "physics/coupling/coupled_step.h"
#include "physics/coupling/leg_fixture.h"
#include "physics/multibody/data.h"
#include "physics/multibody/inverse_dynamics.h"

namespace skinbot::motion {
namespace {
namespace cp = physics::coupling;
namespace mb = physics::multibody;

TEST(ServoCompensation, TheServoProducesThePlannedTorqueAtThePlannedAngle) {
  const double kp = 20, kd = 0.3, dt = 0.01;
  std::vector<VecX> angles, torques;
  for (int i = 0; i < 20; ++i) {
    angles.push_back(Eigen::Vector2d(0.3 * std::sin(0.2 * i), 0.1 * i));
    torques.push_back(Eigen::Vector2d(1.5 * std::cos(0.3 * i), 3.0));  // joint 1 over its limit
  }
  const VecX limits = Eigen::Vector2d(1.96, 1.96);
  const auto t = compensateServoDroop(angles, torques, limits, kp, kd, dt);
  for (int i = 1; i + 1 < 20; ++i) {
    const VecX rate = (angles[i + 1] - angles[i - 1]) / (2 * dt);
    const VecX servo = kp * (t[i] - angles[i]) - kd * rate;
    EXPECT_NEAR(servo(0), torques[i](0), 1e-12) << i;
    EXPECT_NEAR(servo(1), 1.96, 1e-12) << i;  // clamped to the motor limit
  }
  // A passive joint (limit 0) is left alone.
  const auto p = compensateServoDroop(angles, torques, Eigen::Vector2d(0, 1.96), kp, kd, dt);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(p[i](0), angles[i](0));
  EXPECT_THROW(compensateServoDroop(angles, torques, limits, 0, kd, dt), Error);
  EXPECT_THROW(compensateServoDroop(angles, {}, limits, kp, kd, dt), Error);
}

struct Toy {
  test::Fixture f = test::legFixture(false, true, false, 2e5);
  VecXi vertex_link;
  Toy() {
    f.model.skin.rayleigh_alpha_per_s = 5.0;
    vertex_link.resize(f.model.skin.numVertices());
    for (int i = 0; i < vertex_link.size(); ++i)
      vertex_link(i) = f.model.skin.rest.V(i, 0) < 0.1 ? 0 : 1;
  }
  /// Holds the knee servo at `command` for 1.5 s; returns the data at rest.
  cp::CoupledData settle(double command, double* tau_max, int steps = 300) const {
    cp::CoupledData d(f.model, f.q0);
    cp::Actuation act;
    act.drive = {cp::JointDrive::kServo};
    act.target_rad = VecX::Constant(1, command);
    for (int s = 0; s < steps; ++s) {
      cp::coupledStep(f.model, d, act);
      *tau_max = std::max(*tau_max, std::abs(d.tau(0)));
    }
    return d;
  }
  /// The static knee torque the plan needs at the current angle: gravity and the skin's load
  /// (read from the settled state, as the alternation reads it) by inverse dynamics.
  double neededTorque(const cp::CoupledData& d) const {
    const auto loads = skinLinkLoads(f.model, d, vertex_link, {});
    const auto wrenches = loadsAsWrenches(f.model.skeleton, d.q, loads);
    mb::Data md(f.model.skeleton);
    const VecX z = VecX::Zero(1);
    return inverseDynamics(f.model.skeleton, md, d.q, z, z, wrenches)(0);
  }
};

TEST(ServoCompensation, TwoLinkToyUnderGravityReachesItsTargetWithinTheTorqueLimit) {
  const Toy toy;
  const double target = 0.4;  // rad: lower link raised against gravity and the bent sleeve
  const double kp = toy.f.model.servo.kp_nm_per_rad;
  double tau_max = 0;
  // Uncompensated: the servo lags its target by tau / kp.
  cp::CoupledData d = toy.settle(target, &tau_max);
  const double droop = target - d.q(0);
  EXPECT_GT(droop, 0.005) << "the load is real";
  // The plan learns the load at the angle it reached and commands the compensated angle; two
  // rounds (the alternation in miniature).
  double command = target;
  for (int round = 0; round < 3; ++round) {
    const double tau = toy.neededTorque(d);
    command = compensateServoDroop({VecX::Constant(1, target)}, {VecX::Constant(1, tau)},
                                   VecX::Constant(1, 1.96), kp, 0.0, 0.01)[0](0);
    d = toy.settle(command, &tau_max);
  }
  const double error = std::abs(target - d.q(0));
  std::cout << "2-link toy: droop " << droop << " rad uncompensated, " << error
            << " rad compensated, max |tau| " << tau_max << " N·m\n";
  EXPECT_LT(error, 0.1 * droop);
  EXPECT_LT(error, 1e-3);
  EXPECT_LE(tau_max, 1.96 + 1e-12);
}

TEST(ServoCompensation, TooWeakAMotorStopsShortAndSaysSoByItsSaturation) {
  Toy toy;
  double need_max = 0;
  const cp::CoupledData ref = toy.settle(0.4, &need_max, 200);
  const double need = toy.neededTorque(ref);
  toy.f.model.skeleton.links[1].torque_limit_nm = 0.5 * std::abs(need);
  double tau_max = 0;
  const cp::CoupledData d =
      toy.settle(0.4 + need / toy.f.model.servo.kp_nm_per_rad, &tau_max, 120);
  EXPECT_NEAR(tau_max, 0.5 * std::abs(need), 1e-9);  // saturated at the limit
  EXPECT_LT(d.q(0), ref.q(0) - 0.01);                 // and short of even the drooped angle
}

}  // namespace
}  // namespace skinbot::motion
