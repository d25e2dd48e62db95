#include "motion/gait_synthesis.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "core/error.h"

namespace skinbot::motion {

namespace {

constexpr double kPi = std::numbers::pi;

/// The body's rigid motion in the ground plane after time tau: rotation by theta = w tau about
/// the turning centre o + (0, v / w), written without dividing by w so that w -> 0 is the
/// translation v tau along x. The point o (the rest COM's ground projection) moves at speed v
/// along the heading. The motions form a group: M(a) M(b) = M(a + b).
struct BodyMotion {
  double v = 0;           ///< forward speed (m/s)
  double w = 0;           ///< yaw rate (rad/s)
  Vec2 o = Vec2::Zero();  ///< the point that travels along the heading (m, W)

  /// M(tau) p for a point p (m, W); z is kept.
  [[nodiscard]] Vec3 apply(double tau, const Vec3& p) const {
    const double th = w * tau;
    // sin(th) / th and (1 - cos(th)) / th, by series near 0.
    const double s = std::abs(th) < 1e-6 ? 1.0 - th * th / 6.0 : std::sin(th) / th;
    const double c = std::abs(th) < 1e-6 ? th / 2.0 : 2.0 * std::pow(std::sin(th / 2), 2) / th;
    const double ct = std::cos(th), st = std::sin(th);
    const double x = p.x() - o.x(), y = p.y() - o.y();
    return Vec3(o.x() + ct * x - st * y + v * tau * s, o.y() + st * x + ct * y + v * tau * c,
                p.z());
  }
  /// The body's lateral (left) unit vector after tau.
  [[nodiscard]] Vec3 left(double tau) const {
    return Vec3(-std::sin(w * tau), std::cos(w * tau), 0.0);
  }
};

/// Quintic smoothstep: 0 -> 1 on [0, 1] with zero first and second derivatives at both ends.
double smoothStep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
}

[[noreturn]] void failKey(const MotionSpec& spec, const std::string& key, const std::string& what) {
  throwBadInput(spec.source + ": key 'motion." + key + "': " + what);
}

/// Index of `leg` in kFootOrder, -1 if it is not a standard leg name.
int footOrderIndex(const std::string& leg) {
  for (size_t k = 0; k < kFootOrder.size(); ++k)
    if (leg == kFootOrder[k]) return static_cast<int>(k);
  return -1;
}

/// Step 0: the invariants readMotionSpec guarantees, checked again for specs built in code.
void checkSpec(const MotionSpec& spec) {
  if (!(spec.timestep_s > 0)) failKey(spec, "timestep_s", "expected a time step above 0 s");
  if (std::find(gaitPresets().begin(), gaitPresets().end(), spec.gait) == gaitPresets().end() &&
      spec.gait != "csv")
    failKey(spec, "gait", "\"" + spec.gait + "\" is not a gait preset");
  if (planFrameCount(spec) < 2) failKey(spec, "duration_s", "the motion needs at least 2 frames");
  if (!isLocomotionGait(spec.gait)) return;
  const double n = spec.cycle_s / spec.timestep_s;
  if (!(n >= 2) || std::abs(n - std::round(n)) > 1e-6 * n)
    failKey(spec, "cycle_s", "expected a whole number (>= 2) of timestep_s");
  if (!(spec.duty_factor > 0 && spec.duty_factor < 1))
    failKey(spec, "duty_factor", "expected a value strictly inside (0, 1)");
  for (double phi : spec.phase_offsets)
    if (!(phi >= 0 && phi < 1)) failKey(spec, "phase_offsets", "expected values in [0, 1)");
}

/// Step 1: one FootPlan per leg (its last link), in link order, with the rest soles.
std::vector<FootPlan> makeFeet(const design::RobotSpec& robot, std::vector<Vec3>& rest_soles) {
  std::map<std::string, int> last_link;
  for (int i = 0; i < static_cast<int>(robot.links.size()); ++i) {
    const auto& l = robot.links[i];
    if (l.kind != "leg" || l.leg.empty()) continue;
    auto it = last_link.find(l.leg);
    if (it == last_link.end() || robot.links[it->second].leg_link_index < l.leg_link_index)
      last_link[l.leg] = i;
  }
  std::vector<std::pair<int, std::string>> by_link;
  for (const auto& [leg, link] : last_link) by_link.emplace_back(link, leg);
  std::sort(by_link.begin(), by_link.end());
  std::vector<FootPlan> feet;
  rest_soles.clear();
  for (const auto& [link, leg] : by_link) {
    FootPlan f;
    f.leg = leg;
    f.foot_link = link;
    feet.push_back(f);
    Vec3 p = robot.links[link].endW();
    p.z() = 0.0;
    rest_soles.push_back(p);
  }
  if (feet.empty()) throwBadInput("robot '" + robot.name + "' has no legs to plan a motion for");
  return feet;
}

/// Step 2: feet named by the spec (footfall pattern, lifts, ankle fold) must be the standard
/// four legs; returns for each foot its index in kFootOrder.
std::vector<int> checkLegNames(const MotionSpec& spec, const design::RobotSpec& robot,
                               const std::vector<FootPlan>& feet, const std::string& key) {
  std::vector<int> order;
  std::vector<bool> seen(kFootOrder.size(), false);
  for (const auto& f : feet) {
    const int k = footOrderIndex(f.leg);
    if (k < 0)
      failKey(spec, key,
              "robot '" + robot.name + "' has leg '" + f.leg +
                  "', expected only front_left, front_right, rear_left, rear_right");
    seen[k] = true;
    order.push_back(k);
  }
  for (size_t k = 0; k < kFootOrder.size(); ++k)
    if (!seen[k])
      failKey(spec, key, "robot '" + robot.name + "' has no leg '" + kFootOrder[k] + "'");
  return order;
}

void resizePlan(GaitPlan& plan, int frames) {
  plan.frames = frames;
  for (auto& f : plan.feet) {
    f.stance.assign(frames, 1);
    f.p_WSole.assign(frames, Vec3::Zero());
  }
  plan.p_WCom.assign(frames, Vec3::Zero());
  plan.yaw_rad.assign(frames, 0.0);
}

/// Lateral COM sway of a locomotion gait per frame of one cycle (m, towards the stance side):
/// sway_m times the unit first harmonic of L(i) = -sum over swinging feet of sign(y_k).
std::vector<double> lateralSway(const GaitPlan& plan, const std::vector<Vec3>& rest_soles,
                                int per_cycle, double sway_m) {
  std::vector<double> side(per_cycle, 0.0);
  for (size_t k = 0; k < plan.feet.size(); ++k) {
    const double y = rest_soles[k].y();
    const double sign = std::abs(y) < 1e-9 ? 0.0 : (y > 0 ? 1.0 : -1.0);
    for (int i = 0; i < per_cycle; ++i)
      if (!plan.feet[k].stance[i]) side[i] -= sign;
  }
  double a = 0, b = 0;
  for (int i = 0; i < per_cycle; ++i) {
    a += side[i] * std::cos(2 * kPi * i / per_cycle);
    b += side[i] * std::sin(2 * kPi * i / per_cycle);
  }
  const double amp = std::hypot(a, b) * 2.0 / per_cycle;
  std::vector<double> sway(per_cycle, 0.0);
  if (sway_m == 0.0 || amp < 1e-9) return sway;
  const double scale = sway_m / std::hypot(a, b);
  for (int i = 0; i < per_cycle; ++i)
    sway[i] =
        scale * (a * std::cos(2 * kPi * i / per_cycle) + b * std::sin(2 * kPi * i / per_cycle));
  return sway;
}

/// Step 3a: walk, trot, pace, bound: footfall, sole targets, COM and heading per frame.
void planLocomotion(const MotionSpec& spec, const std::vector<int>& order,
                    const std::vector<Vec3>& rest_soles, const Vec3& com0, double com_h,
                    GaitPlan& plan) {
  const int per_cycle = static_cast<int>(std::lround(spec.cycle_s / spec.timestep_s));
  const double T = per_cycle * spec.timestep_s;  // the cycle, exactly per_cycle frames
  const double beta = spec.duty_factor, H = spec.step_height_m;
  const BodyMotion body{spec.speed_m_s, spec.turn_rate_rad_s, com0.head<2>()};
  // Phases within kSnap of a boundary count as past it, so that frames one cycle apart (whose
  // phases differ by rounding only) always get the same schedule.
  constexpr double kSnap = 1e-9;
  for (size_t k = 0; k < plan.feet.size(); ++k) {
    const double phi = spec.phase_offsets[order[k]];
    FootPlan& f = plan.feet[k];
    for (int i = 0; i < plan.frames; ++i) {
      const double x = static_cast<double>(i) / per_cycle - phi;
      const double j = std::floor(x + kSnap);
      const double s = std::max(0.0, x - j);  // the foot's phase in [0, 1): stance on [0, beta)
      const Vec3 p_stance = body.apply((j + phi + beta / 2) * T, rest_soles[k]);
      if (s < beta - kSnap) {
        f.stance[i] = 1;
        f.p_WSole[i] = p_stance;
        continue;
      }
      const Vec2 gh = swingCurve(spec.swing_curve, (s - beta) / (1 - beta));
      f.stance[i] = 0;
      f.p_WSole[i] = body.apply(gh.x() * T, p_stance);
      f.p_WSole[i].z() = H * gh.y();
    }
  }
  const std::vector<double> sway = lateralSway(plan, rest_soles, per_cycle, spec.sway_m);
  const Vec3 c0(com0.x(), com0.y(), 0.0);
  for (int i = 0; i < plan.frames; ++i) {
    const double t = i * spec.timestep_s;
    plan.p_WCom[i] = body.apply(t, c0) + sway[i % per_cycle] * body.left(t);
    plan.p_WCom[i].z() = com_h;
    plan.yaw_rad[i] = spec.turn_rate_rad_s * t;
  }
  plan.cycle_s = T;
}

/// Step 3b: every foot stands at its rest sole, the COM over its rest projection.
void planStanding(const std::vector<Vec3>& rest_soles, const Vec3& com0, double com_h,
                  GaitPlan& plan) {
  for (size_t k = 0; k < plan.feet.size(); ++k)
    std::fill(plan.feet[k].p_WSole.begin(), plan.feet[k].p_WSole.end(), rest_soles[k]);
  std::fill(plan.p_WCom.begin(), plan.p_WCom.end(), Vec3(com0.x(), com0.y(), com_h));
}

/// Step 3c: lift_single / lift_double on top of planStanding.
void planLift(const MotionSpec& spec, const std::vector<int>& order,
              const std::vector<Vec3>& rest_soles, const Vec3& com0, double com_h, GaitPlan& plan) {
  std::vector<bool> lifted(plan.feet.size(), false);
  Vec3 support = Vec3::Zero();
  int n_support = 0;
  for (size_t k = 0; k < plan.feet.size(); ++k) {
    const std::string leg = kFootOrder[order[k]];
    lifted[k] =
        std::find(spec.lifted_feet.begin(), spec.lifted_feet.end(), leg) != spec.lifted_feet.end();
    if (!lifted[k]) {
      support += rest_soles[k];
      ++n_support;
    }
  }
  support /= n_support;
  const double D = (plan.frames - 1) * spec.timestep_s;
  const double t_up = 0.3 * D, t_down = 0.7 * D;
  for (int i = 0; i < plan.frames; ++i) {
    const double t = i * spec.timestep_s;
    const double shift = t <= t_up ? smoothStep(t / t_up) : smoothStep((D - t) / (D - t_down));
    Vec3 c = Vec3(com0.x(), com0.y(), 0.0) + shift * (support - Vec3(com0.x(), com0.y(), 0.0));
    c.z() = com_h;
    plan.p_WCom[i] = c;
    if (t <= t_up || t >= t_down) continue;
    const double h = swingCurve(spec.swing_curve, (t - t_up) / (t_down - t_up)).y();
    for (size_t k = 0; k < plan.feet.size(); ++k) {
      if (!lifted[k]) continue;
      plan.feet[k].stance[i] = 0;
      plan.feet[k].p_WSole[i].z() = spec.step_height_m * h;
    }
  }
}

/// The links that carry a joint (parent >= 0), in the robot's joint order.
std::vector<int> jointLinks(const design::RobotSpec& robot) {
  std::vector<int> links;
  for (int i = 0; i < static_cast<int>(robot.links.size()); ++i)
    if (robot.links[i].parent >= 0) links.push_back(i);
  return links;
}

/// Step 3d: ankle_fold's joint targets (front-left ankle, the others 0).
void planAnkleFold(const MotionSpec& spec, const design::RobotSpec& robot, GaitPlan& plan) {
  const std::vector<int> links = jointLinks(robot);
  int joint = -1;
  for (size_t j = 0; j < links.size() && joint < 0; ++j) {
    const auto& l = robot.links[links[j]];
    if (l.leg == "front_left" && l.joint_kind == "ankle") joint = static_cast<int>(j);
  }
  for (size_t j = 0; j < links.size() && joint < 0; ++j)
    for (const auto& f : plan.feet)
      if (f.leg == "front_left" && f.foot_link == links[j]) joint = static_cast<int>(j);
  if (joint < 0) failKey(spec, "gait", "robot '" + robot.name + "' has no front-left ankle joint");
  const auto& l = robot.links[links[joint]];
  const double a_up = std::min(70.0 * kPi / 180.0, l.upper_rad);
  const double a_down = std::min(70.0 * kPi / 180.0, -l.lower_rad);
  const double D = (plan.frames - 1) * spec.timestep_s;
  plan.joint_targets_rad.assign(plan.frames, VecX::Zero(static_cast<Eigen::Index>(links.size())));
  for (int i = 0; i < plan.frames; ++i) {
    const double s = std::sin(2 * kPi * i * spec.timestep_s / D);
    plan.joint_targets_rad[i][joint] = s >= 0 ? a_up * s : a_down * s;
  }
}

/// Step 4: explicit joint targets (targets_csv, sampled per frame by the scenario loader).
void copyCsvTargets(const MotionSpec& spec, const design::RobotSpec& robot, GaitPlan& plan) {
  const auto n_joints = static_cast<Eigen::Index>(jointLinks(robot).size());
  if (static_cast<int>(spec.targets_rad.size()) != plan.frames)
    failKey(spec, "targets_csv",
            std::to_string(spec.targets_rad.size()) + " target rows for " +
                std::to_string(plan.frames) +
                " frames (the scenario loader samples the CSV per frame)");
  for (const VecX& row : spec.targets_rad)
    if (row.size() != n_joints)
      failKey(spec, "targets_csv",
              "target rows hold " + std::to_string(row.size()) + " joints, robot '" + robot.name +
                  "' has " + std::to_string(n_joints));
  plan.joint_targets_rad = spec.targets_rad;
}

}  // namespace

Vec2 swingCurve(const std::string& curve, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (curve == "cycloid")
    return Vec2(u - std::sin(2 * kPi * u) / (2 * kPi), 0.5 * (1 - std::cos(2 * kPi * u)));
  if (curve == "sine") return Vec2(0.5 * (1 - std::cos(kPi * u)), std::sin(kPi * u));
  if (curve == "bezier") return Vec2(smoothStep(u), 16.0 * u * u * (1 - u) * (1 - u));
  throwBadInput("swing curve \"" + curve + "\" is not one of \"cycloid\", \"sine\", \"bezier\"");
}

Vec3 restCom(const design::RobotSpec& robot) {
  Vec3 moment = Vec3::Zero();
  double mass = 0;
  for (const auto& l : robot.links) {
    moment += l.mass_kg * l.p_WCom;
    mass += l.mass_kg;
  }
  const TriMesh& m = robot.body_mesh;
  if (robot.skin_mass_estimate_kg > 0 && m.numFaces() > 0) {
    Vec3 c = Vec3::Zero();
    double area = 0;
    for (int f = 0; f < m.numFaces(); ++f) {
      const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), d = m.V.row(m.F(f, 2));
      const double af = 0.5 * (b - a).cross(d - a).norm();
      c += af * (a + b + d) / 3.0;
      area += af;
    }
    if (area > 0) {
      moment += robot.skin_mass_estimate_kg * c / area;
      mass += robot.skin_mass_estimate_kg;
    }
  }
  if (mass <= 0) throwBadInput("robot '" + robot.name + "' has no mass to place a COM");
  return moment / mass;
}

GaitPlan synthesizeGait(const MotionSpec& spec, const design::RobotSpec& robot) {
  checkSpec(spec);
  GaitPlan plan;
  plan.gait = spec.gait;
  plan.timestep_s = spec.timestep_s;
  plan.periodic = spec.periodic;
  plan.speed_m_s = spec.speed_m_s;
  plan.turn_rate_rad_s = spec.turn_rate_rad_s;
  std::vector<Vec3> rest_soles;
  plan.feet = makeFeet(robot, rest_soles);
  resizePlan(plan, planFrameCount(spec));
  const Vec3 com0 = restCom(robot);
  const double com_h = spec.com_height_m.value_or(com0.z());

  const bool locomotion = isLocomotionGait(spec.gait);
  const bool lift = spec.gait == "lift_single" || spec.gait == "lift_double";
  std::vector<int> order;
  if (locomotion || lift || spec.gait == "ankle_fold")
    order = checkLegNames(spec, robot, plan.feet,
                          locomotion ? "phase_offsets" : (lift ? "lifted_feet" : "gait"));
  planStanding(rest_soles, com0, com_h, plan);
  if (locomotion) planLocomotion(spec, order, rest_soles, com0, com_h, plan);
  if (lift) planLift(spec, order, rest_soles, com0, com_h, plan);
  if (spec.gait == "ankle_fold") planAnkleFold(spec, robot, plan);
  if (!spec.targets_csv.empty()) copyCsvTargets(spec, robot, plan);
  return plan;
}

}  // namespace skinbot::motion
