// skinbot plan: from a motion wish to a plan checked in the full simulation (issue "Motion
// stage, part 1"). Stages:
//   gait       motion::synthesizeGait: footfall, sole, COM and heading targets per frame
//   robot      buildSkinnedRobot at [simulation] skin_vertices (the one route: design, then
//              the coupled model); the skeleton for planning gets the skin as static mass
//   spacetime  motion::solveSpacetime (Ipopt, skeleton only, skin as static link mass)
//   baseline   motion::planKinematicOnly (kinematic terms only, no dynamics, no skin)
//   servo      the servo program (50 Hz, speed- and range-limited) and the Arduino sketch,
//              written from the same angles the check uses
//   check      motion::trackPlan for the plan and the baseline: servo targets, torque
//              saturation, skin and ground contact
//   outputs    plan/ CSVs, summary.json, report.pdf, video/plan_simulation.mp4
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/build_config.h"
#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "io/atomic_file.h"
#include "motion/alternation/alternation.h"
#include "motion/arduino_sketch.h"
#include "motion/baseline/kinematic_plan.h"
#include "motion/feasibility.h"
#include "motion/gait_synthesis.h"
#include "motion/servo_compensation.h"
#include "motion/servo_program.h"
#include "motion/spacetime/solve_spacetime.h"
#include "motion/spacetime/spacetime_feet.h"
#include "motion/track_plan.h"
#include "pipeline/commands.h"
#include "pipeline/plan_outputs.h"
#include "pipeline/plan_report.h"
#include "pipeline/robot_summary.h"
#include "pipeline/scenario.h"
#include "pipeline/simulation_outputs.h"
#include "pipeline/skinned_robot.h"
#include "pipeline/step_recorder.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;
namespace cp = physics::coupling;
using nlohmann::json;

namespace {


/// Joint angles (#frames by #joints) of a space-time result.
std::vector<VecX> jointAngles(const motion::SpacetimeResult& r, int nj) {
  std::vector<VecX> a;
  a.reserve(r.q.size());
  for (const auto& q : r.q) a.push_back(q.tail(nj));
  return a;
}

/// The servo targets the check uses: the servo program's commanded angles (50 Hz frames,
/// speed- and range-limited) interpolated to the plan's frames; passive joints keep the plan's.
std::vector<VecX> servoTargets(const motion::ServoProgram& prog, const std::vector<VecX>& plan,
                               double dt) {
  std::vector<VecX> out = plan;
  const int frames = prog.frames();
  if (frames == 0) return out;
  for (size_t i = 0; i < out.size(); ++i) {
    const double t = static_cast<double>(i) * dt;
    const double u = (t - prog.time_s.front()) * prog.frame_rate_hz;
    const int k = std::clamp(static_cast<int>(std::floor(u)), 0, frames - 1);
    const int k1 = std::min(k + 1, frames - 1);
    const double a = std::clamp(u - k, 0.0, 1.0);
    for (int s = 0; s < prog.numServos(); ++s) {
      const int j = prog.servos[static_cast<size_t>(s)].link - 1;
      const double deg = (1 - a) * prog.angle_deg(k, s) + a * prog.angle_deg(k1, s);
      out[i][j] = deg * M_PI / 180.0;
    }
  }
  return out;
}

/// The plan's commanded servo angles: the joint angles with the servo droop compensated by the
/// plan's joint torques (motion/servo_compensation.h; the end frames, which carry no inverse
/// dynamics, take their neighbours' torques), or the plain angles when `compensate` is off.
std::vector<VecX> commandedAngles(const motion::SpacetimeResult& r, int nj,
                                  const physics::coupling::CoupledModel& model, double dt,
                                  bool compensate) {
  std::vector<VecX> angles = jointAngles(r, nj);
  if (!compensate || r.joint_torques.size() < 3) return angles;
  std::vector<VecX> tau = r.joint_torques;
  tau.front() = tau[1];
  tau.back() = tau[tau.size() - 2];
  VecX limits(nj);
  for (int j = 0; j < nj; ++j) limits(j) = model.skeleton.links[j + 1].torque_limit_nm;
  return motion::compensateServoDroop(angles, tau, limits, model.servo.kp_nm_per_rad,
                                      model.servo.kd_nms_per_rad, dt);
}

std::vector<Vec3> rootPath(const motion::SpacetimeResult& r) {
  std::vector<Vec3> p;
  for (const auto& q : r.q) p.push_back(q.head<3>());
  return p;
}

}  // namespace

int planCommand(const PlanArgs& args) {
  const Scenario sc = loadScenario(args.scenario);
  const fs::path out =
      args.out_dir.empty() ? fs::path("runs") / (sc.name + "_plan") : fs::path(args.out_dir);
  const int code = planScenario(sc, out, true);
  std::printf("%s\n", fs::absolute(out).lexically_normal().string().c_str());
  return code;
}

int planScenario(const Scenario& sc, const fs::path& out, bool own_log) {
  StageTimes times;
  const double t_start = nowSeconds();
  const design::RobotSpec robot = design::loadRobot(sc.robot_file);
  motion::GaitPlan gait;
  {
    ScopedStage st(times, "gait");
    gait = motion::synthesizeGait(sc.motion, robot);
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throwIo("cannot create run directory '" + out.string() + "': " + ec.message());
  if (own_log) log::setFileSink((out / "log.txt").string());
  log::info("plan '" + sc.name + "': robot '" + robot.name + "', gait " + gait.gait + ", " +
            std::to_string(gait.frames) + " frames of " + std::to_string(gait.timestep_s) + " s");

  SkinnedRobot sr = [&] {
    ScopedStage st(times, "robot");
    return buildSkinnedRobot(robot, skinnedRobotOptions(sc));
  }();
  const design::RobotSpec& designed = sr.design.robot;
  const int nj = sr.model.skeleton.numJoints();
  const std::vector<motion::SpacetimeFoot> feet = motion::feetFromDesign(sr.design, gait);

  // ---- planning models: the skeleton bare and with the skin as static link mass ----
  physics::multibody::Model with_skin = design::toMultibodyModel(designed);
  with_skin.gravity_W = Vec3(0, 0, -9.81);
  motion::addSkinMass(with_skin, sr.q0, sr.design.shell.tets, sr.design.skinning,
                      designed.skin.density_kg_m3);
  motion::SpacetimeSolveOptions so;
  so.problem.weights = sc.planner.spacetime;
  so.problem.friction = sc.simulation.friction_mu;
  so.problem.max_speed_rad_s = designed.motor.max_speed_rad_s;
  so.problem.torque_limit_fraction = sc.torque_limit_fraction;
  motion::ServoProgramOptions po;
  po.periodic = gait.periodic;
  std::vector<double> t_frames(static_cast<size_t>(gait.frames));
  for (int i = 0; i < gait.frames; ++i) t_frames[static_cast<size_t>(i)] = i * gait.timestep_s;

  // ---- kinematic-only baseline: no dynamics, no skin ----
  physics::multibody::Model bare = design::toMultibodyModel(designed);
  bare.gravity_W = Vec3(0, 0, -9.81);
  motion::KinematicPlanOptions ko;
  ko.weights = sc.planner.spacetime;
  ko.max_speed_rad_s = designed.motor.max_speed_rad_s;
  motion::SpacetimeResult baseline;
  {
    ScopedStage st(times, "baseline");
    baseline = motion::planKinematicOnly(bare, gait, feet, sr.q0, ko);
  }

  // ---- the alternation: space-time rounds, each checked in the full simulation ----
  motion::TrackingOptions to;
  to.newton_iterations = sc.simulation.newton_iterations;
  to.lead_in_s = 0.3;
  SimulationRecord rec;
  const int every =
      std::max(1, static_cast<int>(std::lround(1.0 / (sc.output.fps * gait.timestep_s))));
  physics::multibody::Data mbd(sr.model.skeleton);
  motion::AlternationInputs ai;
  ai.coupled = &sr.model;
  ai.q0 = sr.q0;
  ai.vertex_link = sr.design.skinning;
  ai.sole_groups = sr.sole_groups;
  ai.frame_options.qpcc.weights = sc.planner.frame;
  ai.frame_options.newton_iterations = sc.simulation.newton_iterations;
  ai.bare = bare;
  ai.with_skin = with_skin;
  ai.servo_targets = [&](const motion::SpacetimeResult& r) {
    const std::vector<VecX> angles =
        commandedAngles(r, nj, sr.model, gait.timestep_s, sc.servo_compensation);
    return servoTargets(motion::makeServoProgram(designed, t_frames, angles, po), angles,
                        gait.timestep_s);
  };
  ai.before_check = [&](int) {
    rec = SimulationRecord();
    startRecord(rec, designed);
  };
  ai.on_check_frame = [&](int i, cp::CoupledData& data, const cp::StepMeasures& m) {
    if (sc.output.video && (i % every == 0 || i + 1 == gait.frames))
      recordSnapshot(rec, i * gait.timestep_s, sr.model, data, mbd, designed,
                     sr.design.shell.surface_vertices, m);
  };
  ai.after_round = [&](const motion::AlternationRound& r) {
    log::info("round " + std::to_string(r.round) + ": simulated " +
              std::to_string(r.check.distance_m) + " m, " + std::to_string(r.check.backward_slips) +
              " backward slips, plan change " + std::to_string(r.max_joint_change_rad) +
              " rad / " + std::to_string(r.max_root_change_m) + " m, " + std::to_string(r.seconds) +
              " s");
  };
  motion::AlternationResult alt;
  {
    ScopedStage st(times, "alternation");
    alt = motion::alternate(gait, feet, so, to, sc.alternation, ai);
  }
  // The result: the last round whose space-time solve succeeded (or the last round).
  size_t best = alt.rounds.size() - 1;
  while (best > 0 && !alt.rounds[best].plan.success) --best;
  const motion::SpacetimeResult& plan = alt.rounds[best].plan;
  const motion::TrackingResult& sim = alt.rounds[best].check;
  std::vector<std::string> joint_names;
  VecX limits(nj);
  for (int j = 0; j < nj; ++j) {
    joint_names.push_back(sr.model.skeleton.links[j + 1].joint_name);
    limits(j) = sr.model.skeleton.links[j + 1].torque_limit_nm;
  }
  motion::FeasibilityVerdict verdict = motion::assessPlan(plan, sim, gait, joint_names, limits);
  for (const motion::MotorDemand& d : alt.motor_demand) {
    char detail[256], relax[256];
    std::snprintf(detail, sizeof detail,
                  "the space-time plan needs up to %.3g N·m of it on %d frames; the limit is %.3g N·m",
                  d.need_nm, static_cast<int>(d.frames.size()), d.limit_nm);
    std::snprintf(relax, sizeof relax,
                  "a motor of at least %.3g N·m at this joint (+25%% margin), a folding region or a "
                  "softer or thinner skin over it, or a lower speed / longer cycle",
                  1.25 * d.need_nm);
    verdict.binding.insert(verdict.binding.begin(),
                           motion::BindingConstraint{"motor", joint_names[static_cast<size_t>(d.joint)],
                                                     d.frames, d.need_nm - d.limit_nm, "N·m",
                                                     detail, relax});
  }
  if (!plan.success)
    verdict.binding.insert(verdict.binding.begin(),
                           motion::BindingConstraint{"spacetime", "Ipopt", {}, 0, "",
                                                     "the space-time solve ended with " + plan.status,
                                                     "see the rounds table"});
  verdict.feasible = verdict.binding.empty();
  double spacetime_s = 0;
  int spacetime_iterations = 0;
  for (const auto& r : alt.rounds) {
    spacetime_s += r.plan.seconds;
    spacetime_iterations += r.plan.iterations;
  }

  // ---- servo programs (the angles the last check drove) ----
  const std::vector<VecX> plan_angles =
      commandedAngles(plan, nj, sr.model, gait.timestep_s, sc.servo_compensation);
  const std::vector<VecX> base_angles = jointAngles(baseline, nj);
  motion::ServoProgram program, base_program;
  json sketch = json::object();
  {
    ScopedStage st(times, "servo_program");
    program = motion::makeServoProgram(designed, t_frames, plan_angles, po);
    base_program = motion::makeServoProgram(designed, t_frames, base_angles, po);
    motion::writeServoProgramCsv(out / "servo" / "servo_program.csv", program);
    motion::writeServoProgramJson(out / "servo" / "servo_program.json", program);
    try {
      motion::writeArduinoSketch(out / "servo" / (robot.name + "_gait") / (robot.name + "_gait.ino"),
                                 program);
      sketch = {{"path", "servo/" + robot.name + "_gait/" + robot.name + "_gait.ino"},
                {"table_bytes", motion::servoTableBytes(program)}};
    } catch (const Error& e) {
      sketch = {{"error", e.what()}};
      log::warn(std::string("no Arduino sketch: ") + e.what());
    }
  }

  // ---- the baseline in the full simulation ----
  motion::TrackingResult bsim;
  {
    ScopedStage st(times, "check_baseline");
    bsim = motion::trackPlan(sr.model, sr.q0, sr.design.skinning, gait,
                             servoTargets(base_program, base_angles, gait.timestep_s),
                             rootPath(baseline), to);
  }

  // ---- outputs ----
  io::writeFileAtomic(out / "plan" / "plan.csv", planCsv(plan, gait, designed));
  io::writeFileAtomic(out / "plan" / "baseline_plan.csv", planCsv(baseline, gait, designed));
  io::writeFileAtomic(out / "plan" / "simulation.csv", trackingCsv(sim, designed));
  io::writeFileAtomic(out / "plan" / "baseline_simulation.csv", trackingCsv(bsim, designed));
  json summary;
  summary["skinbot_version"] = build::kVersion;
  summary["scenario"] = sc.name;
  summary["robot"] = robot.name;
  summary["gait"] = gait.gait;
  summary["frames"] = gait.frames;
  summary["timestep_s"] = gait.timestep_s;
  summary["speed_asked_m_s"] = gait.speed_m_s;
  summary["skin_vertices"] = sr.model.skin.numVertices();
  summary["youngs_modulus_pa"] =
      sc.simulation.youngs_modulus_pa.value_or(designed.skin.youngs_modulus_pa);
  summary["skin_mass_kg"] = sr.model.skin.total_mass_kg;
  summary["weight_kg"] = sr.model.skeleton.totalMass() + sr.model.skin.total_mass_kg;
  summary["spacetime_s"] = spacetime_s;
  summary["spacetime_iterations"] = spacetime_iterations;
  summary["spacetime_status"] = plan.status;
  summary["skin_model"] = sc.alternation.skin_model;
  summary["converged"] = alt.converged;
  summary["rounds"] = static_cast<int>(alt.rounds.size());
  summary["alternation"] = alternationJson(alt, designed);
  summary["max_constraint_violation"] = plan.max_constraint_violation;
  summary["plan"] = planFigures(plan, gait, designed);
  summary["simulation"] = trackingFigures(sim, designed);
  summary["baseline_plan"] = planFigures(baseline, gait, designed);
  summary["baseline"] = trackingFigures(bsim, designed);
  summary["servo_program"] = {{"csv", "servo/servo_program.csv"},
                              {"json", "servo/servo_program.json"},
                              {"frames", program.frames()},
                              {"limited_frames", program.limitedFrames()},
                              {"clamped_frames", program.clampedFrames()},
                              {"arduino_sketch", sketch}};
  summary["design_warnings"] = sr.design.warnings;
  summary["feasible"] = verdict.feasible;
  summary["binding_constraints"] = bindingJson(verdict);
  summary["result_round"] = static_cast<int>(best);
  const json fbf = frameByFrameSummary(alt);
  for (const auto& [k, v] : fbf.items()) summary[k] = v;
  if (sc.output.video && !rec.frames.empty()) {
    ScopedStage st(times, "video");
    summary["gl_renderer"] =
        writeSimulationVideo(out / "video" / "plan_simulation.mp4", rec,
                             sr.design.shell.outer_faces, stressRangePa(rec),
                             9.81 * summary["weight_kg"].get<double>(), sc.output,
                             robot.title + ": planned motion simulated, skin stress");
  }
  if (sc.output.report) {
    ScopedStage st(times, "report");
    auto plots = planPlots(plan, baseline, sim, bsim, gait, designed);
    plots.merge(framePassPlots(alt, gait, designed));
    writePlanReport(out, summary, plots, rec,
                    sr.design.shell.outer_faces, designed, sc);
  }
  json timings = stageTimesJson(times);
  timings["total"] = std::round((nowSeconds() - t_start) * 1000.0) / 1000.0;
  summary["timings_s"] = timings;
  summary["schema_version"] = 1;  // docs/schemas/plan.schema.json
  io::writeFileAtomic(out / "summary.json", summary.dump(2) + "\n");
  if (own_log) log::setFileSink("");
  if (!verdict.feasible) {
    std::string why;
    for (const auto& b : verdict.binding)
      why += "\n  " + b.kind + (b.name.empty() ? "" : " (" + b.name + ")") + ": " + b.detail;
    std::fprintf(stderr, "skinbot plan: no feasible plan; binding:%s\n", why.c_str());
    return 1;
  }
  return 0;
}

}  // namespace skinbot::pipeline
