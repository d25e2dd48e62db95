#include "motion/gait_synthesis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "core/error.h"
#include "io/config.h"

namespace skinbot::motion {
namespace {

using ::testing::HasSubstr;

const design::RobotSpec& robot(const std::string& name) {
  static std::map<std::string, design::RobotSpec> cache;
  auto it = cache.find(name);
  if (it == cache.end())
    it = cache.emplace(name, design::loadRobot(design::dataDir() / "robots" / name / "robot.toml"))
             .first;
  return it->second;
}
const design::RobotSpec& beetle() { return robot("beetle"); }

MotionSpec specOf(const std::string& motion_keys) {
  const io::ConfigDoc doc = io::parseToml("[motion]\n" + motion_keys, "scenario.toml");
  return readMotionSpec(io::ConfigSection(doc).section("motion"));
}

GaitPlan planOf(const std::string& motion_keys, const design::RobotSpec& r = beetle()) {
  return synthesizeGait(specOf(motion_keys), r);
}

const FootPlan& foot(const GaitPlan& p, const std::string& leg) {
  for (const auto& f : p.feet)
    if (f.leg == leg) return f;
  throw std::runtime_error("no foot " + leg);
}

int framesPerCycle(const GaitPlan& p) {
  return static_cast<int>(std::lround(p.cycle_s / p.timestep_s));
}

/// Fraction of one cycle's frames in which `f` stands.
double measuredDuty(const GaitPlan& p, const FootPlan& f) {
  const int n = framesPerCycle(p);
  int stand = 0;
  for (int i = 0; i < n; ++i) stand += f.stance[i];
  return static_cast<double>(stand) / n;
}

/// Stance segments [first, last] of a foot (a segment cut by the plan's ends counts too).
std::vector<std::pair<int, int>> stances(const FootPlan& f) {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < static_cast<int>(f.stance.size()); ++i) {
    if (!f.stance[i]) continue;
    if (i == 0 || !f.stance[i - 1]) out.emplace_back(i, i);
    out.back().second = i;
  }
  return out;
}

TEST(GaitSynthesis, WalkIsALateralSequenceWithThreeFeetDown) {
  const GaitPlan p = planOf("gait = \"walk\"\n");
  ASSERT_EQ(p.frames, 501);
  ASSERT_EQ(p.feet.size(), 4u);
  const int n = framesPerCycle(p);
  ASSERT_EQ(n, 500);
  for (int i = 0; i < p.frames; ++i) {
    int down = 0;
    for (const auto& f : p.feet) down += f.stance[i];
    EXPECT_GE(down, 3) << "frame " << i;
  }
  // The foot in the air at each quarter of the cycle: FL, RR, FR, RL (lateral sequence).
  const char* swinging[4] = {"front_left", "rear_right", "front_right", "rear_left"};
  for (int q = 0; q < 4; ++q) {
    const int i = n * q / 4 + n / 8;
    for (const auto& f : p.feet) EXPECT_EQ(f.stance[i] == 0, f.leg == swinging[q]) << f.leg << q;
  }
  for (const auto& f : p.feet) EXPECT_NEAR(measuredDuty(p, f), 0.75, 1.0 / n) << f.leg;
}

TEST(GaitSynthesis, PairedGaitsMoveTheirPairsTogether) {
  struct Case {
    const char* gait;
    std::pair<const char*, const char*> pair_a, pair_b;
  };
  for (const Case& c :
       {Case{"trot", {"front_left", "rear_right"}, {"front_right", "rear_left"}},
        Case{"pace", {"front_left", "rear_left"}, {"front_right", "rear_right"}},
        Case{"bound", {"front_left", "front_right"}, {"rear_left", "rear_right"}}}) {
    const GaitPlan p = planOf(std::string("gait = \"") + c.gait + "\"\n");
    const auto& a1 = foot(p, c.pair_a.first);
    const auto& a2 = foot(p, c.pair_a.second);
    const auto& b1 = foot(p, c.pair_b.first);
    const auto& b2 = foot(p, c.pair_b.second);
    EXPECT_EQ(a1.stance, a2.stance) << c.gait;
    EXPECT_EQ(b1.stance, b2.stance) << c.gait;
    for (int i = 0; i < p.frames; ++i) EXPECT_NE(a1.stance[i], b1.stance[i]) << c.gait << i;
    for (const auto& f : p.feet) EXPECT_NEAR(measuredDuty(p, f), 0.5, 1.0 / framesPerCycle(p));
  }
}

TEST(GaitSynthesis, MeasuredDutyFactorMatchesTheAskedOne) {
  for (const char* duty : {"0.3", "0.6", "0.83"}) {
    const GaitPlan p =
        planOf(std::string("gait = \"trot\"\ncycle_s = 1.0\nduty_factor = ") + duty + "\n");
    for (const auto& f : p.feet)
      EXPECT_NEAR(measuredDuty(p, f), std::stod(duty), 1.0 / framesPerCycle(p)) << duty;
  }
}

TEST(GaitSynthesis, NonPeriodicPresetsScheduleTheirFeet) {
  const GaitPlan stand = planOf("gait = \"stand\"\n");
  EXPECT_EQ(stand.cycle_s, 0.0);
  for (const auto& f : stand.feet)
    for (int i = 0; i < stand.frames; ++i) {
      EXPECT_TRUE(f.stance[i]);
      EXPECT_EQ(f.p_WSole[i], f.p_WSole[0]);
    }
  for (const char* g : {"lift_single", "lift_double"}) {
    const MotionSpec s = specOf(std::string("gait = \"") + g + "\"\nstep_height_m = 0.05\n");
    const GaitPlan p = synthesizeGait(s, beetle());
    for (const auto& f : p.feet) {
      const bool lifted =
          std::find(s.lifted_feet.begin(), s.lifted_feet.end(), f.leg) != s.lifted_feet.end();
      EXPECT_TRUE(f.stance.front() && f.stance.back()) << g << f.leg;  // back down at the end
      double top = 0;
      for (const Vec3& x : f.p_WSole) top = std::max(top, x.z());
      EXPECT_NEAR(top, lifted ? 0.05 : 0.0, 1e-4) << g << f.leg;
      EXPECT_EQ(stances(f).size(), lifted ? 2u : 1u) << g << f.leg;
      EXPECT_EQ(f.p_WSole.front(), f.p_WSole.back());
    }
  }
}

/// Distance from p to the segment [a, b] in the ground plane.
double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + t * (b - a))).norm();
}

TEST(GaitSynthesis, LiftsMoveTheComInsideTheRemainingSupport) {
  const GaitPlan one = planOf("gait = \"lift_single\"\n");
  const int mid = one.frames / 2;
  std::vector<Vec2> tri;
  for (const auto& f : one.feet)
    if (f.stance[mid]) tri.push_back(f.p_WSole[mid].head<2>());
  ASSERT_EQ(tri.size(), 3u);
  const Vec2 c = one.p_WCom[mid].head<2>();
  // Inside: the same side of every edge as the triangle's third vertex, by at least 1 cm.
  for (int e = 0; e < 3; ++e) {
    const Vec2 a = tri[e], b = tri[(e + 1) % 3], o = tri[(e + 2) % 3];
    const auto side = [&](const Vec2& x) {
      return (b - a).x() * (x - a).y() - (b - a).y() * (x - a).x();
    };
    EXPECT_GT(side(c) * side(o), 0.0) << e;
    EXPECT_GT(segmentDistance(c, a, b), 0.01) << e;
  }
  EXPECT_NEAR((one.p_WCom.front() - one.p_WCom.back()).norm(), 0.0, 1e-12);  // shifts back
  const GaitPlan two = planOf("gait = \"lift_double\"\n");
  std::vector<Vec2> pair;
  for (const auto& f : two.feet)
    if (f.stance[mid]) pair.push_back(f.p_WSole[mid].head<2>());
  ASSERT_EQ(pair.size(), 2u);
  EXPECT_LT(segmentDistance(two.p_WCom[mid].head<2>(), pair[0], pair[1]), 1e-12);
}

TEST(GaitSynthesis, AnkleFoldDrivesTheFrontLeftAnkleToSeventyDegrees) {
  const GaitPlan p = planOf("gait = \"ankle_fold\"\n");
  ASSERT_EQ(static_cast<int>(p.joint_targets_rad.size()), p.frames);
  for (const auto& f : p.feet)
    for (char s : f.stance) EXPECT_TRUE(s);
  int ankle = -1, j = 0;
  for (const auto& l : beetle().links) {
    if (l.parent < 0) continue;
    if (l.joint_name == "front_left_ankle") ankle = j;
    ++j;
  }
  ASSERT_GE(ankle, 0);
  const double deg70 = 70.0 * std::numbers::pi / 180.0;
  double hi = 0, lo = 0;
  for (const VecX& q : p.joint_targets_rad) {
    ASSERT_EQ(q.size(), j);
    for (int k = 0; k < j; ++k)
      if (k != ankle) EXPECT_EQ(q[k], 0.0);
    hi = std::max(hi, q[ankle]);
    lo = std::min(lo, q[ankle]);
  }
  EXPECT_NEAR(hi, deg70, 1e-9);
  EXPECT_NEAR(lo, -deg70, 1e-9);
  EXPECT_NEAR(p.joint_targets_rad.back()[ankle], 0.0, 1e-9);
}

TEST(GaitSynthesis, StanceFeetDoNotMoveAndSwingsReachTheStepHeight) {
  for (const char* curve : {"cycloid", "sine", "bezier"})
    for (const char* gait : {"walk", "trot", "pace", "bound"}) {
      const GaitPlan p = planOf(
          std::string("gait = \"") + gait +
          "\"\nturn_rate_rad_s = 0.2\nstep_height_m = 0.04\nswing_curve = \"" + curve + "\"\n");
      for (const auto& f : p.feet) {
        for (int i = 1; i < p.frames; ++i)
          if (f.stance[i] && f.stance[i - 1]) ASSERT_EQ(f.p_WSole[i], f.p_WSole[i - 1]) << i;
        for (int i = 0; i < p.frames; ++i)
          if (f.stance[i]) ASSERT_EQ(f.p_WSole[i].z(), 0.0);
        // Every whole swing (between two stances) peaks at the step height.
        const auto st = stances(f);
        for (size_t s = 0; s + 1 < st.size(); ++s) {
          double top = 0;
          for (int i = st[s].second + 1; i < st[s + 1].first; ++i)
            top = std::max(top, f.p_WSole[i].z());
          EXPECT_LE(top, 0.04 + 1e-12);
          EXPECT_NEAR(top, 0.04, 0.04 * 2e-3) << gait << curve << f.leg;
        }
      }
    }
}

TEST(GaitSynthesis, StrideIsSpeedTimesCycleAndStancesCentreOnTheHip) {
  const GaitPlan p = planOf("gait = \"walk\"\nspeed_m_s = 0.08\ncycle_s = 2.0\ncycles = 3\n");
  const double stride = 0.08 * 2.0;
  for (size_t k = 0; k < p.feet.size(); ++k) {
    const auto& f = p.feet[k];
    const auto st = stances(f);
    ASSERT_GE(st.size(), 3u);
    Vec3 rest = beetle().links[f.foot_link].endW();
    rest.z() = 0;
    for (size_t s = 0; s + 1 < st.size(); ++s) {
      const Vec3 d = f.p_WSole[st[s + 1].first] - f.p_WSole[st[s].first];
      EXPECT_NEAR(d.x(), stride, 1e-12);
      EXPECT_NEAR(d.y(), 0.0, 1e-12);
    }
    // A whole stance (not cut by the plan's ends): at its middle the foot is under its rest
    // position relative to the body (COM moved by speed * t), to within one frame of travel.
    const auto& [a, b] = st[1];
    const double t_mid = 0.5 * (a + b) * p.timestep_s;
    EXPECT_NEAR(f.p_WSole[a].x() - 0.08 * t_mid, rest.x(), 0.08 * p.timestep_s) << f.leg;
    EXPECT_NEAR(f.p_WSole[a].y(), rest.y(), 1e-12);
  }
}

TEST(GaitSynthesis, TheBodyMovesSpeedTimesDuration) {
  const GaitPlan p = planOf("gait = \"trot\"\nspeed_m_s = 0.1\ncycle_s = 1.0\ncycles = 2\n");
  const double duration = (p.frames - 1) * p.timestep_s;
  EXPECT_NEAR(duration, 2.0, 1e-12);
  const Vec3 d = p.p_WCom.back() - p.p_WCom.front();
  EXPECT_NEAR(d.x(), 0.1 * duration, 1e-12);
  EXPECT_NEAR(d.y(), 0.0, 1e-12);
  EXPECT_NEAR(d.z(), 0.0, 1e-12);
  EXPECT_NEAR(p.p_WCom.front().z(), restCom(beetle()).z(), 1e-12);
  EXPECT_EQ(planOf("com_height_m = 0.1\n").p_WCom[7].z(), 0.1);
  for (double yaw : p.yaw_rad) EXPECT_EQ(yaw, 0.0);
}

TEST(GaitSynthesis, TurnRateRotatesTheHeadingAndPutsFeetOnArcs) {
  const double v = 0.05, w = 0.3;
  const GaitPlan p =
      planOf("gait = \"walk\"\nspeed_m_s = 0.05\nturn_rate_rad_s = 0.3\ncycles = 2\n");
  const double duration = (p.frames - 1) * p.timestep_s;
  EXPECT_NEAR(p.yaw_rad.back(), w * duration, 1e-12);
  // The COM travels along the heading.
  for (int i = 1; i + 1 < p.frames; i += 50) {
    const Vec3 vel = p.p_WCom[i + 1] - p.p_WCom[i - 1];
    EXPECT_NEAR(std::atan2(vel.y(), vel.x()), p.yaw_rad[i], 1e-4) << i;
  }
  // Every stance of a foot lies on one circle about the turning centre c0 + (0, v / w).
  const Vec2 centre = restCom(beetle()).head<2>() + Vec2(0.0, v / w);
  for (const auto& f : p.feet) {
    const auto st = stances(f);
    ASSERT_GE(st.size(), 2u);
    const double r0 = (f.p_WSole[st[0].first].head<2>() - centre).norm();
    for (const auto& s : st)
      EXPECT_NEAR((f.p_WSole[s.first].head<2>() - centre).norm(), r0, 1e-12) << f.leg;
  }
  // Turning in place: the COM does not travel, the heading turns.
  const GaitPlan spin = planOf("gait = \"trot\"\nspeed_m_s = 0.0\nturn_rate_rad_s = 0.5\n");
  for (const Vec3& c : spin.p_WCom) EXPECT_LT((c - spin.p_WCom.front()).norm(), 1e-15);
  EXPECT_NEAR(spin.yaw_rad.back(), 0.5 * 2.5, 1e-12);
}

TEST(GaitSynthesis, PeriodicPlansRepeatInTheBodyFrame) {
  for (const char* keys : {"gait = \"walk\"\ncycles = 2\nsway_m = 0.01\n",
                           "gait = \"trot\"\ncycles = 2\nturn_rate_rad_s = 0.4\n"}) {
    const GaitPlan p = planOf(keys);
    EXPECT_TRUE(p.periodic);
    const int n = framesPerCycle(p);
    ASSERT_EQ(p.frames, 2 * n + 1);
    const auto toBody = [&](const Vec3& x, int i) {
      const Vec3 d = x - p.p_WCom[i];
      const double c = std::cos(p.yaw_rad[i]), s = std::sin(p.yaw_rad[i]);
      return Vec3(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
    };
    for (int i = 0; i + n < p.frames; ++i)
      for (const auto& f : p.feet) {
        ASSERT_EQ(f.stance[i], f.stance[i + n]) << keys << i;
        EXPECT_LT((toBody(f.p_WSole[i], i) - toBody(f.p_WSole[i + n], i + n)).norm(), 1e-12);
      }
  }
}

TEST(GaitSynthesis, SwayLeansTowardsTheSupport) {
  const GaitPlan p = planOf("gait = \"walk\"\nsway_m = 0.015\n");
  const GaitPlan flat = planOf("gait = \"walk\"\n");
  const int n = framesPerCycle(p);
  double most = 0;
  for (int i = 0; i < p.frames; ++i) {
    const double y = p.p_WCom[i].y() - flat.p_WCom[i].y();
    most = std::max(most, std::abs(y));
    for (const auto& f : p.feet)
      if (!f.stance[i] && (i % (n / 4)) == n / 8)            // the middle of a swing
        EXPECT_LT(y * f.p_WSole[i].y(), 0.0) << f.leg << i;  // away from the lifted foot
  }
  EXPECT_NEAR(most, 0.015, 1e-6);
  // A trot's diagonal swings are laterally balanced: no sway.
  const GaitPlan trot = planOf("gait = \"trot\"\nsway_m = 0.015\n");
  const GaitPlan trot0 = planOf("gait = \"trot\"\n");
  for (int i = 0; i < trot.frames; ++i) EXPECT_EQ(trot.p_WCom[i], trot0.p_WCom[i]);
}

TEST(GaitSynthesis, TheBuiltInRobotsSynthesizeAWalk) {
  for (const char* name : {"beetle", "monster", "lizard"}) {
    const GaitPlan p = planOf("gait = \"walk\"\n", robot(name));
    EXPECT_EQ(p.frames, 501) << name;
    ASSERT_EQ(p.feet.size(), 4u) << name;
    for (const auto& f : p.feet) {
      EXPECT_EQ(robot(name).links[f.foot_link].leg, f.leg);
      EXPECT_EQ(static_cast<int>(f.stance.size()), p.frames);
      for (int i = 0; i < p.frames; ++i) {
        ASSERT_TRUE(f.p_WSole[i].allFinite());
        EXPECT_GE(f.p_WSole[i].z(), 0.0);
      }
    }
    const double h = p.p_WCom[0].z();
    EXPECT_GT(h, 0.0) << name;
    EXPECT_LT(h, robot(name).root_height_m + 0.2) << name;
  }
}

TEST(GaitSynthesis, RobotsThatDoNotFitTheSpecAreErrorsNamingTheKey) {
  design::RobotSpec six = beetle();
  for (auto& l : six.links)
    if (l.leg == "rear_left") l.leg = "middle_left";
  try {
    planOf("gait = \"walk\"\n", six);
    ADD_FAILURE() << "a robot without a rear_left leg walked";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("key 'motion.phase_offsets'"));
    EXPECT_THAT(e.what(), HasSubstr("middle_left"));
  }
  EXPECT_NO_THROW(planOf("gait = \"stand\"\n", six));  // standing needs no leg names
  MotionSpec built;  // built in code, not read: the same checks apply
  built.duty_factor = 1.0;
  try {
    synthesizeGait(built, beetle());
    ADD_FAILURE() << "duty factor 1 was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("key 'motion.duty_factor'"));
  }
  MotionSpec s = specOf("gait = \"stand\"\n");
  s.targets_csv = "t.csv";
  s.targets_rad.assign(3, VecX::Zero(12));
  try {
    synthesizeGait(s, beetle());
    ADD_FAILURE() << "3 target rows for 401 frames were accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("key 'motion.targets_csv'"));
  }
}

}  // namespace
}  // namespace skinbot::motion
