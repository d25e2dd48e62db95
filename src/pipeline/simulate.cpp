// skinbot simulate: the coupled skeleton + neo-Hookean skin with ground contact, replaying
// servo targets, torques or imposed angles; frames as CSV, skin positions as a binary series,
// an MP4 with skin stress, contact forces, COP and support polygon, and a physics report.
//
// Stages: the robot designed at the simulation's resolution and turned into the coupled model
// (buildSkinnedRobot: the one route, design::designRobot -> design::toCoupledModel), the
// stepping loop (step_recorder measures and records), then the outputs (simulation_outputs).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "core/build_config.h"
#include "core/error.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/timer.h"
#include "design/robot_spec.h"
#include "io/atomic_file.h"
#include "physics/coupling/coupled_step.h"
#include "pipeline/commands.h"
#include "pipeline/joint_targets.h"
#include "pipeline/robot_summary.h"
#include "pipeline/scenario.h"
#include "pipeline/simulation_outputs.h"
#include "pipeline/skin_collisions.h"
#include "pipeline/skinned_robot.h"
#include "pipeline/step_recorder.h"
#include "pipeline/variants.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;
namespace cp = physics::coupling;
namespace mb = physics::multibody;
using nlohmann::json;

namespace {


/// What the stepping loop leaves: the record, the steps done and the failure if one stopped it.
struct LoopResult {
  SimulationRecord rec;
  int steps_requested = 0;
  std::string failure;
  /// targets.csv: per step the servo targets / imposed angles (rad); empty for torque drive.
  std::ostringstream targets_csv;
};

LoopResult runSteps(const Scenario& sc, const SkinnedRobot& sr, cp::CoupledData& data,
                    const std::optional<JointTargets>& table) {
  const SimulationWish& w = sc.simulation;
  const cp::CoupledModel& model = sr.model;
  const design::RobotSpec& robot = sr.design.robot;
  const int nj = model.skeleton.numJoints();
  LoopResult out;
  out.steps_requested = static_cast<int>(std::lround(w.duration_s / model.timestep_s));
  const int every =
      std::max(1, static_cast<int>(std::lround(1.0 / (sc.output.fps * model.timestep_s))));
  cp::Actuation act;
  const cp::JointDrive drive = w.drive == "servo"     ? cp::JointDrive::kServo
                               : w.drive == "imposed" ? cp::JointDrive::kImposed
                                                      : cp::JointDrive::kTorque;
  act.drive.assign(static_cast<size_t>(nj), drive);
  const VecX rest_angles = sr.q0.tail(nj);
  physics::fem::NewtonOptions newton;
  newton.max_iterations = w.newton_iterations;
  mb::Data mbd(model.skeleton);
  startRecord(out.rec, robot);
  if (drive != cp::JointDrive::kTorque) {
    out.targets_csv << "time_s";
    for (const auto& l : robot.links)
      if (l.parent >= 0) out.targets_csv << "," << l.joint_name << "_target_rad";
    out.targets_csv << "\n";
  }
  Progress progress("simulate: steps", out.steps_requested);
  for (int s = 0; s < out.steps_requested; ++s, progress.step()) {
    const double t_next = (s + 1) * model.timestep_s;
    if (drive == cp::JointDrive::kTorque)
      act.torque_nm = table ? table->at(t_next) : VecX::Zero(nj);
    else
      act.target_rad = table ? table->at(t_next) : rest_angles;
    if (drive != cp::JointDrive::kTorque) {
      out.targets_csv << t_next;
      for (Eigen::Index j = 0; j < act.target_rad.size(); ++j)
        out.targets_csv << "," << act.target_rad[j];
      out.targets_csv << "\n";
    }
    cp::CoupledStepReport rep;
    try {
      rep = cp::coupledStep(model, data, act, newton);
    } catch (const Error& e) {
      out.failure =
          "step " + std::to_string(s) + " (t = " + std::to_string(t_next) + " s): " + e.what();
      log::error("simulation stopped: " + out.failure + "; keeping the " + std::to_string(s) +
                 " steps done");
      break;
    }
    if (w.fixed_root) {  // [simulation] fixed_root: the torso held at its rest pose
      data.q.head<7>() = sr.q0.head<7>();
      data.v.head<6>().setZero();
    }
    const StepMeasures m = cp::measureStep(model, data, mbd);
    recordStep(out.rec, t_next, data, rep, m);
    if (s % every == 0 || s + 1 == out.steps_requested)
      recordSnapshot(out.rec, t_next, model, data, mbd, robot, sr.design.shell.surface_vertices, m);
    if (s % 50 == 0)
      log::info("t = " + std::to_string(t_next) + " s: step " + std::to_string(rep.total_s) +
                " s, " + std::to_string(rep.newton_iterations) + " Newton iterations, contact " +
                std::to_string(rep.stick_contacts) + " stick / " +
                std::to_string(rep.slide_contacts) + " slide");
  }
  return out;
}

json simulationSummary(const Scenario& sc, const SkinnedRobot& sr, cp::CoupledData& data,
                       const LoopResult& loop, double e0, const Vec3& p0, double stress_hi) {
  const cp::CoupledModel& model = sr.model;
  const SimulationRecord& rec = loop.rec;
  const design::RobotSpec& robot = sr.design.robot;
  json s;
  s["skinbot_version"] = build::kVersion;
  s["scenario"] = sc.name;
  s["robot"] = robot.name;
  s["joints"] = robot.numMotorJoints();
  s["skin_vertices"] = model.skin.numVertices();
  s["skin_tets"] = model.skin.numTets();
  s["glue_vertices"] = static_cast<int>(model.glue.size());
  s["sole_patches"] = static_cast<int>(sr.sole_groups.size());
  s["contact_candidates"] = static_cast<int>(model.contact.candidates.size());
  s["skin_mass_kg"] = model.skin.total_mass_kg;
  s["skeleton_mass_kg"] = model.skeleton.totalMass();
  s["weight_kg"] = model.skeleton.totalMass() + model.skin.total_mass_kg;
  s["youngs_modulus_pa"] = sc.simulation.youngs_modulus_pa.value_or(robot.skin.youngs_modulus_pa);
  s["steps"] = static_cast<int>(rec.t_s.size());
  s["steps_requested"] = loop.steps_requested;
  s["timestep_s"] = model.timestep_s;
  s["drive"] = sc.simulation.drive;
  s["step_time_ms_median"] = std::round(median(rec.step_s) * 1e6) / 1e3;
  s["glue_violation_max_m"] = rec.glue_max_m;
  s["penetration_max_m"] = rec.penetration_max_m;
  s["collisions"] = sc.simulation.collisions;
  s["capsules"] = static_cast<int>(model.collision.capsules.size());
  s["capsule_contacts_max"] = rec.capsule_contacts_max;
  s["self_contacts_max"] = rec.self_contacts_max;
  s["energy_j"] = rec.energy_j.empty() ? e0 : rec.energy_j.back();
  s["energy_initial_j"] = e0;
  s["torque_max_nm"] = rec.torque_max_nm;
  s["torque_limit_nm"] = robot.motor.torque_limit_nm;
  s["steps_with_saturated_torque"] = rec.saturated_steps;
  s["steps_newton_not_converged"] = rec.unconverged_steps;
  s["contact_normal_force_final_n"] = rec.normal_force_n.empty() ? 0.0 : rec.normal_force_n.back();
  s["weight_n"] = 9.81 * s["weight_kg"].get<double>();
  s["skin_stress_p99_pa"] = stress_hi;
  s["root_drift_m"] = (data.q.head<3>() - sr.q0.head<3>()).norm();
  s["root_drop_m"] = sr.q0[2] - data.q[2];
  s["fixed_root"] = sc.simulation.fixed_root;
  s["contact"] = sc.simulation.contact;
  s["gravity"] = sc.simulation.gravity;
  if (!sc.simulation.gravity && !sc.simulation.contact) {
    Vec3 p1, L1;
    cp::totalMomentum(model, data, p1, L1);
    s["momentum_drift_rel"] = p0.norm() > 1e-12 ? (p1 - p0).norm() / p0.norm() : (p1 - p0).norm();
  }
  s["design_warnings"] = sr.design.warnings;
  s["failure"] = loop.failure.empty() ? json(nullptr) : json(loop.failure);
  s["outputs"] = {{"frames_csv", "frames.csv"},
                  {"skin_positions", "skin_positions.bin"},
                  {"snapshots_csv", "snapshots.csv"},
                  {"targets_csv", "targets.csv"},
                  {"video", "video/simulation.mp4"},
                  {"report", "report.pdf"}};
  return s;
}

/// snapshots.csv: per video snapshot the joint targets (rad; the rest angles when the targets
/// are "rest"), the peak von Mises stress of the outer skin (Pa), where it is (m) and the motor
/// joint nearest to it. `skinbot compare` reads it.
std::string snapshotsCsv(const SimulationRecord& rec, const design::RobotSpec& robot,
                         const std::optional<JointTargets>& table, const VecX& rest_angles) {
  std::ostringstream csv;
  csv.precision(9);
  std::vector<std::string> motor_names;
  csv << "time_s";
  for (const auto& l : robot.links)
    if (l.parent >= 0) csv << "," << l.joint_name << "_target_rad";
  for (const auto& l : robot.links)
    if (l.motor) motor_names.push_back(l.joint_name);
  csv << ",stress_max_pa,stress_peak_x_m,stress_peak_y_m,stress_peak_z_m,stress_peak_near\n";
  for (const FrameSnapshot& f : rec.frames) {
    csv << f.t_s;
    const VecX target = table ? table->at(f.t_s) : rest_angles;
    for (Eigen::Index j = 0; j < target.size(); ++j) csv << "," << target[j];
    Eigen::Index peak = 0;
    const double smax = f.stress_pa.size() ? f.stress_pa.maxCoeff(&peak) : 0.0;
    const Vec3 p = f.stress_pa.size() ? Vec3(f.outer.row(peak).transpose()) : Vec3::Zero();
    std::string near = "-";
    double best = 1e300;
    for (size_t k = 0; k < f.joints.size() && k < motor_names.size(); ++k)
      if ((f.joints[k] - p).norm() < best) {
        best = (f.joints[k] - p).norm();
        near = motor_names[k];
      }
    csv << "," << smax << "," << p.x() << "," << p.y() << "," << p.z() << "," << near << "\n";
  }
  return csv.str();
}

}  // namespace

int simulateCommand(const SimulateArgs& args) {
  if (scenarioHasVariants(args.scenario))
    return runVariants(args.scenario, args.out_dir, VariantStage::kSimulate);
  const Scenario sc = loadScenario(args.scenario);
  const fs::path out =
      args.out_dir.empty() ? fs::path("runs") / (sc.name + "_sim") : fs::path(args.out_dir);
  return simulateScenario(sc, out);
}

int simulateScenario(const Scenario& sc, const fs::path& out) {
  StageTimes times;
  const design::RobotSpec robot = design::loadRobot(sc.robot_file);
  const SimulationWish& w = sc.simulation;
  std::optional<JointTargets> table;
  if (w.targets != "rest") table = readJointTargets(w.targets_file, robot);

  SkinnedRobot sr = [&] {
    ScopedStage st(times, "skin_and_glue");
    SkinnedRobot built = buildSkinnedRobot(robot, skinnedRobotOptions(sc));
    addSkinCollisions(built, built.design.robot,
                      parseSkinCollisions(w.collisions, "simulation.collisions"));
    return built;
  }();
  const cp::CoupledModel& model = sr.model;
  cp::CoupledData data(model, sr.q0);
  if (w.initial_velocity.size()) {
    if (w.initial_velocity.size() != model.skeleton.nv())
      throwBadInput(sc.file.string() + ": simulation.initial_velocity has " +
                    std::to_string(w.initial_velocity.size()) +
                    " entries, expected nv = " + std::to_string(model.skeleton.nv()));
    data.v = w.initial_velocity;
  }

  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throwIo("cannot create run directory '" + out.string() + "': " + ec.message());
  log::setFileSink((out / "log.txt").string());
  log::info("simulate '" + sc.name + "': robot '" + robot.name + "', " +
            std::to_string(w.duration_s) + " s at dt = " + std::to_string(model.timestep_s) +
            " s, drive " + w.drive);

  Vec3 p0, L0;
  cp::totalMomentum(model, data, p0, L0);
  const double e0 = cp::totalEnergy(model, data);
  const double weight_n = 9.81 * (model.skeleton.totalMass() + model.skin.total_mass_kg);
  LoopResult loop;
  {
    ScopedStage st(times, "simulation");
    loop = runSteps(sc, sr, data, table);
  }
  const SimulationRecord& rec = loop.rec;
  io::writeFileAtomic(out / "frames.csv", rec.csv.str());
  writeSkinPositions(out / "skin_positions.bin", rec, model.skin.numVertices());
  if (sc.simulation.drive != "torque")
    io::writeFileAtomic(out / "targets.csv", loop.targets_csv.str());
  io::writeFileAtomic(out / "snapshots.csv",
                      snapshotsCsv(rec, robot, table, sr.q0.tail(model.skeleton.numJoints())));

  const double stress_hi = stressRangePa(rec);
  json summary = simulationSummary(sc, sr, data, loop, e0, p0, stress_hi);
  if (sc.output.video && !rec.frames.empty()) {
    ScopedStage st(times, "video");
    summary["gl_renderer"] = writeSimulationVideo(
        out / "video" / "simulation.mp4", rec, sr.design.shell.outer_faces, stress_hi, weight_n,
        sc.output, sr.design.robot.title + ": simulation, skin stress");
  }
  if (sc.output.report && !rec.t_s.empty()) {
    ScopedStage st(times, "report");
    writeSimulationReport(out, rec, summary, sr.design.robot, sc.description, weight_n, stress_hi);
  }
  summary["timings_s"] = stageTimesJson(times);
  summary["schema_version"] = 1;  // docs/schemas/simulate.schema.json
  io::writeFileAtomic(out / "summary.json", summary.dump(2) + "\n");
  log::setFileSink("");
  std::printf("%s\n", fs::absolute(out).lexically_normal().string().c_str());
  if (!loop.failure.empty())
    throwNumerical("simulation failed at " + loop.failure +
                   " (the run directory keeps the steps done)");
  return 0;
}

}  // namespace skinbot::pipeline
