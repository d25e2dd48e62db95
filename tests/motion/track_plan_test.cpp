// The check of a plan in the full coupled simulation (motion/track_plan): a standing beetle
// tracked with its rest angles keeps every scheduled measure clean, and a schedule that lies
// (a foot "in the air" that stands on the ground) is caught.
#include "motion/track_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "design/design_robot.h"
#include "core/error.h"
#include "design/to_coupled_model.h"

namespace {

using namespace skinbot;

struct Beetle {
  design::DesignedRobot d;
  physics::coupling::CoupledModel model;
  VecX q0;
};

const Beetle& beetle() {
  static const Beetle b = [] {
    Beetle x;
    design::DesignOptions o;
    o.skin_vertices = 1500;
    o.skeletal_line = false;
    o.fabrication = false;
    x.d = design::designRobot(design::loadRobot(std::filesystem::path(SKINBOT_SOURCE_DIR) /
                                                "robots" / "beetle" / "robot.toml"),
                              o);
    x.model = design::toCoupledModel(x.d);
    x.q0 = design::restConfiguration(x.d.robot);
    return x;
  }();
  return b;
}

/// Every foot in stance for `frames` frames at the model's time step, feet at rest.
motion::GaitPlan standingPlan(const design::RobotSpec& r, int frames, double dt) {
  motion::GaitPlan p;
  p.gait = "stand";
  p.timestep_s = dt;
  p.frames = frames;
  for (size_t i = 0; i < r.links.size(); ++i) {
    const auto& l = r.links[i];
    const bool last = l.kind == "leg" && std::none_of(r.links.begin(), r.links.end(), [&](const auto& c) {
                        return c.parent == static_cast<int>(i);
                      });
    if (!last) continue;
    motion::FootPlan f;
    f.leg = l.leg;
    f.foot_link = static_cast<int>(i);
    f.stance.assign(static_cast<size_t>(frames), 1);
    Vec3 e = l.endW();
    e.z() = 0;
    f.p_WSole.assign(static_cast<size_t>(frames), e);
    p.feet.push_back(f);
  }
  p.yaw_rad.assign(static_cast<size_t>(frames), 0.0);
  return p;
}

TEST(TrackPlan, StandingBeetleStaysInsideItsSchedule) {
  const Beetle& b = beetle();
  const int frames = 21;  // 0.1 s
  const motion::GaitPlan plan = standingPlan(b.d.robot, frames, b.model.timestep_s);
  ASSERT_EQ(plan.feet.size(), 4u);
  const std::vector<VecX> targets(frames, b.q0.tail(b.model.skeleton.numJoints()));
  std::vector<Vec3> root(frames, Vec3(b.q0.head<3>()));
  const motion::TrackingResult r =
      motion::trackPlan(b.model, b.q0, b.d.skinning, plan, targets, root);
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  ASSERT_EQ(static_cast<int>(r.frames.size()), frames);
  EXPECT_LT(std::abs(r.distance_m), 2e-3);
  EXPECT_LT(r.root_path_error_m, 5e-3);
  EXPECT_EQ(r.backward_slips, 0);
  EXPECT_EQ(r.unscheduled_contact_frames, 0);
  // After the first contact round the COP lies inside the four soles' polygon, with margin.
  EXPECT_EQ(r.cop_outside_frames, 0);
  EXPECT_GT(r.cop_margin_min_m, 0.01);
  for (int j = 0; j < r.saturated_fraction.size(); ++j) EXPECT_EQ(r.saturated_fraction[j], 0.0);
  EXPECT_LT(r.root_roll_range_deg, 0.5);
  EXPECT_LT(r.root_pitch_range_deg, 0.5);
  EXPECT_GT(r.frames.back().normal_force_n, 0.9 * 9.81 * 3.9);
}

TEST(TrackPlan, AFootScheduledToSwingButStandingIsUnscheduledContact) {
  const Beetle& b = beetle();
  const int frames = 6;
  motion::GaitPlan plan = standingPlan(b.d.robot, frames, b.model.timestep_s);
  for (auto& s : plan.feet[0].stance) s = 0;  // the plan says: lifted; the servos keep it down
  const std::vector<VecX> targets(frames, b.q0.tail(b.model.skeleton.numJoints()));
  const motion::TrackingResult r = motion::trackPlan(b.model, b.q0, b.d.skinning, plan, targets, {});
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  EXPECT_EQ(r.unscheduled_contact_frames, frames - 1) << "every stepped frame";
}

TEST(TrackPlan, SizeMismatchNamesWhatIsWrong) {
  const Beetle& b = beetle();
  const motion::GaitPlan plan = standingPlan(b.d.robot, 4, b.model.timestep_s);
  const std::vector<VecX> targets(4, VecX::Zero(3));
  try {
    motion::trackPlan(b.model, b.q0, b.d.skinning, plan, targets, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("target frame 0 has 3 angles"), std::string::npos)
        << e.what();
  }
}

}  // namespace
