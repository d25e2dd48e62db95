#include "pipeline/scenario.h"

#include <cctype>
#include <cmath>

#include "core/error.h"
#include "design/robot_spec.h"
#include "io/config.h"
#include "motion/motion_spec.h"
#include "pipeline/joint_targets.h"

namespace skinbot::pipeline {

namespace {

/// Reads `[motion] targets_csv` against the robot's joints and samples it at every plan frame.
/// A CSV-only motion without duration_s lasts until the CSV's last row.
void sampleTargetsCsv(const io::ConfigSection& m, const std::filesystem::path& robot_file,
                      motion::MotionSpec& spec) {
  JointTargets targets;
  try {
    const design::RobotSpec robot = design::loadRobot(robot_file, false);
    targets = readJointTargets(spec.targets_csv, robot);
  } catch (const Error& e) {
    m.fail("targets_csv", e.what());
  }
  if (spec.gait == "csv" && !m.has("duration_s")) {
    if (targets.t.back() <= 0)
      m.fail("targets_csv", "the CSV's last time_s must be above 0 (it sets the duration)");
    spec.duration_s = targets.t.back();
  }
  const int frames = motion::planFrameCount(spec);
  spec.targets_rad.resize(frames);
  for (int i = 0; i < frames; ++i) spec.targets_rad[i] = targets.at(i * spec.timestep_s);
}

}  // namespace

Scenario loadScenario(const std::filesystem::path& file) {
  return loadScenarioDoc(io::loadToml(file));
}

Scenario loadScenarioDoc(const io::ConfigDoc& doc) {
  const std::filesystem::path& file = doc.file;
  const io::ConfigSection root(doc);
  (void)root.tables("variant", true);  // validated by pipeline/variants
  Scenario s;
  s.file = file;
  const io::ConfigSection sc = root.section("scenario");
  s.name = sc.string("name");
  for (char c : s.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'))
      sc.fail("name", "use letters, digits, '_' and '-' only (it names the run directory)");
  s.description = sc.string("description", "");
  const std::string robot = sc.string("robot");
  try {
    s.robot_file = design::resolveRobotFile(robot, file.parent_path());
  } catch (const Error& e) {
    sc.fail("robot", e.what());
  }
  sc.finish();

  const io::ConfigSection m = root.section("motion", true);
  s.motion = motion::readMotionSpec(m);
  if (!s.motion.targets_csv.empty()) sampleTargetsCsv(m, s.robot_file, s.motion);
  const io::ConfigSection pl = root.section("planner", true);
  s.planner = motion::readPlannerWeights(pl);
  {
    motion::AlternationOptions& a = s.alternation;
    a.skin_model = pl.string("skin_model", a.skin_model);
    if (a.skin_model != "none" && a.skin_model != "mass" && a.skin_model != "full")
      pl.fail("skin_model", "one of \"none\" (the skeleton alone), \"mass\" (the skin as static "
                            "mass), \"full\" (the deformable skin)");
    a.max_rounds = pl.integer("rounds_max", 0, 50, a.max_rounds);
    a.joint_tol_rad =
        pl.number("converge_joint_deg", 1e-6, 90.0, a.joint_tol_rad * 180.0 / M_PI) * M_PI / 180.0;
    a.root_tol_m = pl.number("converge_root_m", 1e-6, 1.0, a.root_tol_m);
    a.follow_growth = pl.number("follow_growth", 1.0, 10.0, a.follow_growth);
    a.load_smoothing_frames = pl.integer("load_smoothing_frames", 0, 100, a.load_smoothing_frames);
    a.frame_by_frame = pl.boolean("frame_by_frame", a.frame_by_frame);
    s.torque_limit_fraction =
        pl.number("torque_limit_fraction", 0.0, 1.0, s.torque_limit_fraction);
    s.servo_compensation = pl.boolean("servo_compensation", s.servo_compensation);
    s.plan_in_run = pl.boolean("enabled", s.plan_in_run);
  }
  pl.finish();

  const io::ConfigSection o = root.section("output", true);
  s.output.renders = o.boolean("renders", s.output.renders);
  s.output.video = o.boolean("video", s.output.video);
  s.output.report = o.boolean("report", s.output.report);
  s.output.width_px = o.integer("width_px", 64, 7680, s.output.width_px);
  s.output.height_px = o.integer("height_px", 64, 4320, s.output.height_px);
  s.output.video_s = o.number("video_s", 1.0, 600.0, s.output.video_s);
  s.output.fps = o.integer("fps", 1, 120, s.output.fps);
  s.output.msaa_samples = o.integer("msaa_samples", 0, 16, s.output.msaa_samples);
  o.finish();

  const io::ConfigSection de = root.section("design", true);
  s.design.enabled = de.boolean("enabled", s.design.enabled);
  s.design.skin_vertices = de.integer("skin_vertices", 0, 200000, 0);
  if (s.design.skin_vertices > 0 && s.design.skin_vertices < 200)
    de.fail("skin_vertices", "0 (the robot's resolution) or at least 200");
  s.design.fabrication = de.boolean("fabrication", s.design.fabrication);
  de.finish();

  const io::ConfigSection sim = root.section("simulation", true);
  SimulationWish& w = s.simulation;
  w.duration_s = sim.number("duration_s", 1e-3, 600.0, w.duration_s);
  w.drive = sim.choice("drive", {"servo", "torque", "imposed"}, w.drive);
  w.targets = sim.string("targets", w.targets);
  if (w.targets != "rest") {
    w.targets_file = sim.file("targets", true);
  }
  w.skin_vertices = sim.integer("skin_vertices", 200, 200000, w.skin_vertices);
  if (sim.has("youngs_modulus_pa"))
    w.youngs_modulus_pa = sim.number("youngs_modulus_pa", 1e3, 1e11);
  w.gravity = sim.boolean("gravity", w.gravity);
  w.contact = sim.boolean("contact", w.contact);
  w.fixed_root = sim.boolean("fixed_root", w.fixed_root);
  w.friction_mu = sim.number("friction_mu", 0.0, 5.0, w.friction_mu);
  w.kp_nm_per_rad = sim.number("kp_nm_per_rad", 1e-3, 1e5, w.kp_nm_per_rad);
  w.kd_nms_per_rad = sim.number("kd_nms_per_rad", 0.0, 1e4, w.kd_nms_per_rad);
  w.skin_damping_per_s = sim.number("skin_damping_per_s", 0.0, 1e3, w.skin_damping_per_s);
  w.newton_iterations = sim.integer("newton_iterations", 1, 100, w.newton_iterations);
  w.collisions = sim.choice("collisions", {"none", "bracing", "self", "all"}, w.collisions);
  if (sim.has("initial_velocity")) {
    const auto v = sim.numbers("initial_velocity", -100, 100);
    w.initial_velocity = Eigen::Map<const VecX>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  sim.finish();
  root.finish();
  return s;
}

}  // namespace skinbot::pipeline
