#include "motion/motion_spec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "io/config.h"

namespace skinbot::motion {
namespace {

using ::testing::HasSubstr;

/// Reads the [motion] table of `toml` (a scenario fragment).
MotionSpec motionSpecOf(const std::string& toml) {
  const io::ConfigDoc doc = io::parseToml(toml, "scenario.toml");
  return readMotionSpec(io::ConfigSection(doc).section("motion", true));
}

/// The error message readMotionSpec throws for `toml`, or "" if it accepts it.
std::string errorOf(const std::string& toml) {
  try {
    motionSpecOf(toml);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    return e.what();
  }
  return "";
}

TEST(MotionSpec, AbsentTableIsTheDefaultWalk) {
  const MotionSpec s = motionSpecOf("");
  EXPECT_EQ(s.gait, "walk");
  EXPECT_DOUBLE_EQ(s.duty_factor, 0.75);
  EXPECT_DOUBLE_EQ(s.timestep_s, 0.005);
  EXPECT_DOUBLE_EQ(s.stride_m, s.speed_m_s * s.cycle_s);
  EXPECT_TRUE(s.periodic);
  EXPECT_FALSE(s.com_height_m.has_value());
  EXPECT_EQ(planFrameCount(s), 501);  // 2.5 s at 5 ms, one cycle, both ends
}

TEST(MotionSpec, PresetsGiveTheirDutyFactorAndPhaseOffsets) {
  struct Want {
    const char* gait;
    double duty;
    std::array<double, 4> phases;  // front_left, front_right, rear_left, rear_right
  };
  for (const Want& w :
       {Want{"walk", 0.75, {0.25, 0.75, 0.0, 0.5}}, Want{"trot", 0.5, {0.0, 0.5, 0.5, 0.0}},
        Want{"pace", 0.5, {0.0, 0.5, 0.0, 0.5}}, Want{"bound", 0.5, {0.0, 0.0, 0.5, 0.5}}}) {
    const MotionSpec s = motionSpecOf(std::string("[motion]\ngait = \"") + w.gait + "\"\n");
    EXPECT_DOUBLE_EQ(s.duty_factor, w.duty) << w.gait;
    EXPECT_EQ(s.phase_offsets, w.phases) << w.gait;
    EXPECT_TRUE(s.periodic) << w.gait;
    EXPECT_TRUE(isLocomotionGait(s.gait));
  }
  for (const char* g : {"stand", "lift_single", "lift_double", "ankle_fold"}) {
    const MotionSpec s = motionSpecOf(std::string("[motion]\ngait = \"") + g + "\"\n");
    EXPECT_EQ(s.speed_m_s, 0.0) << g;
    EXPECT_FALSE(s.periodic) << g;
    EXPECT_EQ(planFrameCount(s), 401) << g;  // duration 2 s
  }
  EXPECT_EQ(motionSpecOf("[motion]\ngait = \"lift_single\"\n").lifted_feet,
            std::vector<std::string>{"front_left"});
  EXPECT_EQ(motionSpecOf("[motion]\ngait = \"lift_double\"\n").lifted_feet,
            (std::vector<std::string>{"front_left", "rear_right"}));
}

TEST(MotionSpec, KeysOverrideThePreset) {
  const MotionSpec s = motionSpecOf(
      "[motion]\ngait = \"trot\"\nduty_factor = 0.6\nphase_offsets = [0.1, 0.6, 0.6, 0.1]\n"
      "cycle_s = 1.0\ncycles = 3\ntimestep_s = 0.01\nspeed_m_s = 0.2\nturn_rate_rad_s = -0.3\n"
      "com_height_m = 0.12\nsway_m = 0.01\nstep_height_m = 0.04\nswing_curve = \"bezier\"\n"
      "periodic = false\n");
  EXPECT_DOUBLE_EQ(s.duty_factor, 0.6);
  EXPECT_DOUBLE_EQ(s.phase_offsets[1], 0.6);
  EXPECT_DOUBLE_EQ(s.stride_m, 0.2);
  EXPECT_DOUBLE_EQ(s.turn_rate_rad_s, -0.3);
  EXPECT_DOUBLE_EQ(*s.com_height_m, 0.12);
  EXPECT_EQ(s.swing_curve, "bezier");
  EXPECT_FALSE(s.periodic);
  EXPECT_EQ(planFrameCount(s), 301);
}

TEST(MotionSpec, StrideAloneSetsTheSpeedAndAgreeingBothAreAccepted) {
  const MotionSpec a = motionSpecOf("[motion]\ncycle_s = 2.0\nstride_m = 0.1\n");
  EXPECT_DOUBLE_EQ(a.speed_m_s, 0.05);
  const MotionSpec b = motionSpecOf("[motion]\ncycle_s = 2.0\nstride_m = 0.1\nspeed_m_s = 0.05\n");
  EXPECT_DOUBLE_EQ(b.stride_m, 0.1);
}

TEST(MotionSpec, BadInputNamesTheKey) {
  EXPECT_THAT(errorOf("[motion]\nspeed_m_s = -0.1\n"), HasSubstr("key 'motion.speed_m_s'"));
  for (const char* duty : {"0.0", "1.0", "1.5", "-0.2"})
    EXPECT_THAT(errorOf(std::string("[motion]\nduty_factor = ") + duty + "\n"),
                HasSubstr("key 'motion.duty_factor'"))
        << duty;
  const std::string stride = errorOf("[motion]\nspeed_m_s = 0.05\ncycle_s = 2.0\nstride_m = 0.2\n");
  EXPECT_THAT(stride, HasSubstr("key 'motion.stride_m'"));
  EXPECT_THAT(stride, HasSubstr("speed_m_s"));
  EXPECT_THAT(errorOf("[motion]\ngait = \"gallop\"\n"), HasSubstr("key 'motion.gait'"));
  const std::string three = errorOf("[motion]\nphase_offsets = [0.0, 0.5, 0.25]\n");
  EXPECT_THAT(three, HasSubstr("key 'motion.phase_offsets'"));
  EXPECT_THAT(three, HasSubstr("expected 4 values"));
  EXPECT_THAT(errorOf("[motion]\nphase_offsets = [0.0, 0.5, 1.0, 0.25]\n"),
              HasSubstr("key 'motion.phase_offsets'"));
  EXPECT_THAT(errorOf("[motion]\nspeed = 0.1\n"), HasSubstr("unknown key"));
  EXPECT_THAT(errorOf("[motion]\nswing_curve = \"spline\"\n"), HasSubstr("motion.swing_curve"));
  EXPECT_THAT(errorOf("[motion]\ncycle_s = 1.0025\n"), HasSubstr("key 'motion.cycle_s'"));
  EXPECT_THAT(errorOf("[motion]\nstep_height_m = 0.0\n"), HasSubstr("key 'motion.step_height_m'"));
  EXPECT_THAT(errorOf("[motion]\ncycle_s = 0.01\nduty_factor = 0.9\n"),
              HasSubstr("key 'motion.duty_factor'"));  // swing shorter than a frame
  EXPECT_THAT(errorOf("[motion]\ntimestep_s = 0.0001\ncycle_s = 60\ncycles = 100\n"),
              HasSubstr("key 'motion.timestep_s'"));
}

TEST(MotionSpec, KeysThatDoNotFitTheGaitAreErrors) {
  EXPECT_THAT(errorOf("[motion]\ngait = \"stand\"\nspeed_m_s = 0.1\n"),
              HasSubstr("key 'motion.speed_m_s'"));
  EXPECT_EQ(errorOf("[motion]\ngait = \"stand\"\nspeed_m_s = 0.0\n"), "");
  EXPECT_THAT(errorOf("[motion]\ngait = \"stand\"\nduty_factor = 0.5\n"),
              HasSubstr("key 'motion.duty_factor'"));
  EXPECT_THAT(errorOf("[motion]\ngait = \"walk\"\nlifted_feet = [\"front_left\"]\n"),
              HasSubstr("key 'motion.lifted_feet'"));
  EXPECT_THAT(errorOf("[motion]\ngait = \"lift_single\"\nlifted_feet = [\"front_left\", "
                      "\"rear_left\"]\n"),
              HasSubstr("lifts 1 feet"));
  EXPECT_THAT(errorOf("[motion]\ngait = \"lift_double\"\nlifted_feet = [\"front_left\", "
                      "\"middle_left\"]\n"),
              HasSubstr("\"middle_left\" is not a foot"));
  EXPECT_THAT(errorOf("[motion]\ngait = \"lift_double\"\nlifted_feet = [\"rear_left\", "
                      "\"rear_left\"]\n"),
              HasSubstr("listed twice"));
}

TEST(MotionSpec, PlannerWeightsDefaultToTheSeedAndOverride) {
  const io::ConfigDoc doc = io::parseToml(
      "[planner.spacetime_weights]\ntorque = 0.02\n[planner.frame_weights]\nno_sliding = 5\n",
      "scenario.toml");
  const io::ConfigSection planner = io::ConfigSection(doc).section("planner");
  const PlannerWeights w = readPlannerWeights(planner);
  EXPECT_DOUBLE_EQ(w.spacetime.torque, 0.02);
  EXPECT_DOUBLE_EQ(w.spacetime.smoothness, 0.5);
  EXPECT_DOUBLE_EQ(w.spacetime.orientation, 10.0);
  EXPECT_DOUBLE_EQ(w.frame.follow, 10.0);
  EXPECT_DOUBLE_EQ(w.frame.no_sliding, 5.0);
  const SpacetimeWeights d;
  const FrameWeights f;
  EXPECT_EQ((std::array<double, 6>{d.torque, d.smoothness, d.com, d.end_effector, d.follow,
                                   d.orientation}),
            (std::array<double, 6>{1e-2, 0.5, 1, 1, 1, 10}));
  EXPECT_EQ((std::array<double, 5>{f.smoothness, f.follow, f.orientation, f.torque_smoothness,
                                   f.no_sliding}),
            (std::array<double, 5>{1, 10, 2, 0.5, 10}));

  const io::ConfigDoc bad =
      io::parseToml("[planner.spacetime_weights]\ntorq = 1.0\n", "scenario.toml");
  try {
    readPlannerWeights(io::ConfigSection(bad).section("planner"));
    ADD_FAILURE() << "a misspelt weight was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("planner.spacetime_weights.torq"));
  }
}

}  // namespace
}  // namespace skinbot::motion
