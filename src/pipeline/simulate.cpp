// skinbot simulate: the coupled skeleton + neo-Hookean skin with ground contact, replaying
// servo targets, torques or imposed angles; frames as CSV, skin positions as a binary series,
// an MP4 with skin stress, contact forces, COP and support polygon, and a physics report.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/build_config.h"
#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "design/robot_spec.h"
#include "io/atomic_file.h"
#include "io/config.h"
#include "physics/coupling/coupled_step.h"
#include "physics/fem/skin_stress.h"
#include "physics/multibody/center_of_mass.h"
#include "physics/multibody/forward_kinematics.h"
#include "pipeline/commands.h"
#include "pipeline/robot_summary.h"
#include "pipeline/scenario.h"
#include "pipeline/skin_collisions.h"
#include "pipeline/skinned_robot.h"
#include "report/pdf/pdf_writer.h"
#include "report/plot/line_plot.h"
#include "report/render/renderer.h"
#include "report/video/video_writer.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;
namespace cp = physics::coupling;
namespace mb = physics::multibody;
using nlohmann::json;

namespace {

/// Joint targets over time: rows of (time, value per joint), linearly interpolated.
struct TargetTable {
  std::vector<double> t;
  std::vector<VecX> values;
  VecX at(double time) const {
    if (t.size() == 1 || time <= t.front()) return values.front();
    if (time >= t.back()) return values.back();
    const size_t k = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
    const double a = (time - t[k - 1]) / (t[k] - t[k - 1]);
    return (1 - a) * values[k - 1] + a * values[k];
  }
};

TargetTable readTargets(const fs::path& file, const design::RobotSpec& robot) {
  std::ifstream in(file);
  if (!in) throwBadInput("targets file '" + file.string() + "' cannot be read");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cols.push_back(c);
  }
  if (cols.empty() || cols[0] != "time_s")
    throwBadInput(file.string() + ": line 1 must start with 'time_s'");
  std::vector<int> joint_of_col(cols.size(), -1);
  int j = 0;
  std::map<std::string, int> joint_index;
  for (const auto& l : robot.links)
    if (l.parent >= 0) joint_index[l.joint_name] = j++;
  for (size_t c = 1; c < cols.size(); ++c) {
    auto it = joint_index.find(cols[c]);
    if (it == joint_index.end())
      throwBadInput(file.string() + ": column '" + cols[c] + "' is not a joint of robot '" +
                    robot.name + "'");
    joint_of_col[c] = it->second;
  }
  TargetTable tt;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string cell;
    VecX v = VecX::Zero(j);
    double time = 0;
    for (size_t c = 0; c < cols.size(); ++c) {
      if (!std::getline(ss, cell, ','))
        throwBadInput(file.string() + " line " + std::to_string(row) + ": expected " +
                      std::to_string(cols.size()) + " values");
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || !std::isfinite(x))
        throwBadInput(file.string() + " line " + std::to_string(row) + ", column '" + cols[c] +
                      "': not a number");
      if (c == 0)
        time = x;
      else
        v[joint_of_col[c]] = x;
    }
    if (!tt.t.empty() && time <= tt.t.back())
      throwBadInput(file.string() + " line " + std::to_string(row) + ": time_s must increase");
    tt.t.push_back(time);
    tt.values.push_back(v);
  }
  if (tt.t.empty()) throwBadInput(file.string() + ": no rows");
  return tt;
}

/// Convex hull (counter-clockwise) of 2D points, monotone chain.
std::vector<Vec2> convexHull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

/// What is drawn of one video frame (kept until the stress range of the whole run is known).
struct FrameSnapshot {
  MatX3 outer;
  VecX stress;
  std::vector<std::pair<Vec3, Vec3>> links;
  std::vector<Vec3> joints;
  std::vector<std::pair<Vec3, Vec3>> forces;  // point, force (N)
  std::vector<Vec2> support;
  std::optional<Vec3> cop;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int simulateCommand(const SimulateArgs& args) {
  StageTimes times;
  const Scenario sc = loadScenario(args.scenario);
  const design::RobotSpec robot = design::loadRobot(sc.robot_file);
  const SimulationWish& w = sc.simulation;
  std::optional<TargetTable> table;
  if (w.targets != "rest") table = readTargets(w.targets_file, robot);
  const fs::path out =
      args.out_dir.empty() ? fs::path("runs") / (sc.name + "_sim") : fs::path(args.out_dir);

  SkinnedRobotOptions so;
  so.skin_vertices = w.skin_vertices;
  so.youngs_modulus_pa = w.youngs_modulus_pa;
  so.gravity = w.gravity;
  so.contact = w.contact;
  so.friction_mu = w.friction_mu;
  so.timestep_s = sc.motion.timestep_s;
  so.kp_nm_per_rad = w.kp_nm_per_rad;
  so.kd_nms_per_rad = w.kd_nms_per_rad;
  so.rayleigh_alpha_per_s = w.skin_damping_per_s;
  SkinnedRobot sr = [&] {
    ScopedStage st(times, "skin_and_glue");
    SkinnedRobot built = buildSkinnedRobot(robot, so);
    addSkinCollisions(built, robot, parseSkinCollisions(w.collisions, "simulation.collisions"));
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

  const int nj = model.skeleton.numJoints();
  const int steps = static_cast<int>(std::lround(w.duration_s / model.timestep_s));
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

  Vec3 p0, L0;
  cp::totalMomentum(model, data, p0, L0);
  const double e0 = cp::totalEnergy(model, data);
  const double weight_n = 9.81 * (model.skeleton.totalMass() + model.skin.total_mass_kg);

  std::ostringstream csv;
  csv << "time_s,root_x_m,root_y_m,root_z_m,quat_w,quat_x,quat_y,quat_z";
  for (const auto& l : robot.links)
    if (l.parent >= 0) csv << "," << l.joint_name << "_rad";
  for (const auto& l : robot.links)
    if (l.parent >= 0) csv << "," << l.joint_name << "_torque_nm";
  csv << ",contact_normal_force_n,stick_contacts,slide_contacts,cop_x_m,cop_y_m,com_x_m,com_y_m,"
         "com_z_m,"
         "glue_violation_m,penetration_m,energy_j,newton_iterations,contact_rounds,step_time_s\n";

  std::vector<FrameSnapshot> frames;
  std::vector<double> step_times, t_series, energy, fn_series, glue_series, pen_series, comz_series;
  std::vector<std::vector<double>> torque_series(static_cast<size_t>(nj));
  double glue_max = 0, pen_max = 0, tau_max = 0;
  int capsule_contacts_max = 0, self_contacts_max = 0;
  int saturated_steps = 0, unconverged = 0;
  std::string failure;
  mb::Data mbd(model.skeleton);
  const int nouter = sr.shell.surface_vertices;
  std::vector<float> positions_bin;
  int bin_frames = 0;
  {
    ScopedStage st(times, "simulation");
    for (int s = 0; s < steps; ++s) {
      const double t_next = (s + 1) * model.timestep_s;

      if (drive == cp::JointDrive::kTorque)
        act.torque_nm = table ? table->at(t_next) : VecX::Zero(nj);
      else
        act.target_rad = table ? table->at(t_next) : rest_angles;
      cp::CoupledStepReport rep;
      try {
        rep = cp::coupledStep(model, data, act, newton);
      } catch (const Error& e) {
        failure =
            "step " + std::to_string(s) + " (t = " + std::to_string(t_next) + " s): " + e.what();
        log::error("simulation stopped: " + failure + "; keeping the " + std::to_string(s) +
                   " steps done");
        break;
      }
      step_times.push_back(rep.total_s);
      glue_max = std::max(glue_max, rep.glue_violation_max_m);
      pen_max = std::max(pen_max, rep.penetration_max_m);
      saturated_steps += rep.saturated_joints > 0;
      capsule_contacts_max = std::max(capsule_contacts_max, rep.capsule_contacts);
      self_contacts_max = std::max(self_contacts_max, rep.self_contacts);
      unconverged += !rep.newton_converged;
      // COM (skeleton + skin) and COP.
      const Vec3 com_sk = mb::centerOfMass(model.skeleton, mbd, data.q);
      Vec3 skin_mc = Vec3::Zero();
      for (int v = 0; v < model.skin.numVertices(); ++v)
        skin_mc += model.skin.vertex_mass_kg[v] * data.fem.x.segment<3>(3 * v);
      const double mtot = model.skeleton.totalMass() + model.skin.total_mass_kg;
      const Vec3 com = (com_sk * model.skeleton.totalMass() + skin_mc) / mtot;
      double fz = 0;
      Vec2 cop = Vec2::Zero();
      std::vector<Vec2> contact_pts;
      for (size_t k = 0; k < data.candidates.size(); ++k) {
        if (data.contact_mode[k] == cp::ContactMode::kFree) continue;
        const Vec3 p = data.fem.x.segment<3>(3 * data.candidates[k]);
        contact_pts.push_back(p.head<2>());
        fz += data.contact_force[k].z();
        cop += data.contact_force[k].z() * p.head<2>();
      }
      const bool has_cop = fz > 1e-9;
      if (has_cop) cop /= fz;
      csv << t_next;
      for (int k = 0; k < 7; ++k) csv << "," << data.q[k];
      for (int j = 0; j < nj; ++j) csv << "," << data.q[7 + j];
      for (int j = 0; j < nj; ++j) {
        csv << "," << data.tau[6 + j];
        torque_series[static_cast<size_t>(j)].push_back(data.tau[6 + j]);
        tau_max = std::max(tau_max, std::abs(data.tau[6 + j]));
      }
      csv << "," << rep.contact_normal_force_n << "," << rep.stick_contacts << ","
          << rep.slide_contacts << ",";
      if (has_cop)
        csv << cop.x() << "," << cop.y();
      else
        csv << ",";
      csv << "," << com.x() << "," << com.y() << "," << com.z() << "," << rep.glue_violation_max_m
          << "," << rep.penetration_max_m << "," << rep.energy_j << "," << rep.newton_iterations
          << "," << rep.contact_rounds << "," << rep.total_s << "\n";
      t_series.push_back(t_next);
      energy.push_back(rep.energy_j);
      fn_series.push_back(rep.contact_normal_force_n);
      glue_series.push_back(rep.glue_violation_max_m);
      pen_series.push_back(rep.penetration_max_m);
      comz_series.push_back(com.z());
      if (s % every == 0 || s + 1 == steps) {
        FrameSnapshot f;
        f.outer.resize(nouter, 3);
        for (int v = 0; v < nouter; ++v) f.outer.row(v) = data.fem.x.segment<3>(3 * v).transpose();
        f.stress = physics::fem::vertexVonMisesPa(model.skin, data.fem.x).head(nouter);
        mb::forwardKinematics(model.skeleton, mbd, data.q);
        for (size_t i = 0; i < robot.links.size(); ++i) {
          const auto& l = robot.links[i];
          auto world = [&](const Vec3& p_rest) {
            return Vec3(mbd.p_WL[i] + mbd.R_WL[i] * (p_rest - l.p_WJ));
          };
          f.links.push_back({world(l.startW()), world(l.endW())});
          if (l.motor) f.joints.push_back(mbd.p_WL[i]);
        }
        for (size_t k = 0; k < data.candidates.size(); ++k)
          if (data.contact_mode[k] != cp::ContactMode::kFree)
            f.forces.push_back(
                {data.fem.x.segment<3>(3 * data.candidates[k]), data.contact_force[k]});
        f.support = convexHull(contact_pts);
        if (has_cop) f.cop = Vec3(cop.x(), cop.y(), 0.0);
        frames.push_back(std::move(f));
        for (int v = 0; v < model.skin.numVertices(); ++v)
          for (int c = 0; c < 3; ++c)
            positions_bin.push_back(static_cast<float>(data.fem.x[3 * v + c]));
        ++bin_frames;
      }
      if (s % 50 == 0)
        log::info("t = " + std::to_string(t_next) + " s: step " + std::to_string(rep.total_s) +
                  " s, " + std::to_string(rep.newton_iterations) + " Newton iterations, contact " +
                  std::to_string(rep.stick_contacts) + " stick / " +
                  std::to_string(rep.slide_contacts) + " slide");
    }
  }
  const int done = static_cast<int>(step_times.size());
  io::writeFileAtomic(out / "frames.csv", csv.str());
  {
    // Skin positions at the video frames: header (magic, vertices, frames) then float32 x y z.
    std::string bin = "SKBPOS01";
    const int32_t header[2] = {model.skin.numVertices(), bin_frames};
    bin.append(reinterpret_cast<const char*>(header), sizeof header);
    bin.append(reinterpret_cast<const char*>(positions_bin.data()),
               positions_bin.size() * sizeof(float));
    io::writeFileAtomic(out / "skin_positions.bin", bin);
  }

  // ---- video with a global stress range ----
  json summary;
  double stress_hi = 0;
  {
    std::vector<double> all;
    for (const auto& f : frames)
      for (int v = 0; v < f.stress.size(); ++v) all.push_back(f.stress[v]);
    if (!all.empty()) {
      const size_t k =
          std::min(all.size() - 1, static_cast<size_t>(0.99 * static_cast<double>(all.size())));
      std::nth_element(all.begin(), all.begin() + static_cast<long>(k), all.end());
      stress_hi = std::max(all[k], 1.0);
    }
  }
  if (sc.output.video && !frames.empty()) {
    ScopedStage st(times, "video");
    report::render::RenderOptions ro;
    ro.width = sc.output.width_px;
    ro.height = sc.output.height_px;
    ro.msaa_samples = sc.output.msaa_samples;
    report::render::Renderer renderer(ro);
    summary["gl_renderer"] = renderer.glRenderer();
    auto mesh = std::make_shared<TriMesh>();
    mesh->F = sr.outer_faces;
    report::video::VideoWriter writer;
    writer.open(out / "video" / "simulation.mp4", ro.width, ro.height, sc.output.fps);
    std::optional<report::render::Camera> cam;
    for (const FrameSnapshot& f : frames) {
      report::render::Scene scene;
      auto m = std::make_shared<TriMesh>();
      m->V = f.outer;
      m->F = sr.outer_faces;
      report::render::SceneMesh sm;
      sm.mesh = m;
      sm.vertex_scalar = f.stress;
      sm.scalar_min = 0;
      sm.scalar_max = stress_hi;
      sm.color_map = report::render::ColorMap::kInferno;
      sm.opacity = 0.75;
      scene.meshes.push_back(sm);
      for (const auto& [a, b] : f.links) {
        report::render::Capsule c;
        c.p0_W = a;
        c.p1_W = b;
        c.radius_m = 0.008;
        scene.links.push_back(c);
      }
      for (const auto& j : f.joints) {
        report::render::Sphere s;
        s.center_W = j;
        s.radius_m = 0.011;
        scene.joints.push_back(s);
      }
      for (const auto& [p, force] : f.forces) {
        if (force.norm() < 1e-6) continue;
        report::render::Arrow a;
        a.start_W = p;
        a.vector = force;
        a.scale = 0.15 / std::max(weight_n / 20.0, 1e-3);  // a twentieth of the weight draws 15 cm
        a.radius_m = 0.002;
        scene.arrows.push_back(a);
      }
      if (f.support.size() >= 3) {
        report::render::FilledPolygon poly;
        poly.points_W.resize(static_cast<int>(f.support.size()), 3);
        for (size_t i = 0; i < f.support.size(); ++i)
          poly.points_W.row(static_cast<int>(i)) << f.support[i].x(), f.support[i].y(), 0.0;
        poly.outline_radius_m = 0.002;
        scene.polygons.push_back(poly);
      }
      if (f.cop) {
        report::render::Sphere s;
        s.center_W = *f.cop;
        s.radius_m = 0.01;
        s.color = Vec3(0.1, 0.45, 0.85);
        scene.points.push_back(s);
      }
      scene.color_bar.enabled = true;
      const Vec3 lo = f.outer.colwise().minCoeff().transpose(),
                 hi = f.outer.colwise().maxCoeff().transpose();
      scene.ground.center_m = Vec2(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()));
      scene.ground.half_size_m = std::max(1.5 * (hi - lo).maxCoeff(), 0.5);
      scene.ground.spacing_m = 0.05;
      if (!cam)
        cam = report::render::cameraPreset(report::render::CameraPreset::kPerspective,
                                           report::render::sceneBounds(scene),
                                           static_cast<double>(ro.width) / ro.height);
      writer.addFrame(renderer.render(scene, *cam));
    }
    writer.close();
  }

  Vec3 p1, L1;
  cp::totalMomentum(model, data, p1, L1);
  summary["skinbot_version"] = build::kVersion;
  summary["scenario"] = sc.name;
  summary["robot"] = robot.name;
  summary["joints"] = robot.numMotorJoints();
  summary["skin_vertices"] = model.skin.numVertices();
  summary["skin_tets"] = model.skin.numTets();
  summary["glue_vertices"] = static_cast<int>(model.glue.size());
  summary["contact_candidates"] = static_cast<int>(model.contact.candidates.size());
  summary["steps"] = done;
  summary["steps_requested"] = steps;
  summary["timestep_s"] = model.timestep_s;
  summary["drive"] = w.drive;
  summary["step_time_ms_median"] = std::round(median(step_times) * 1e6) / 1e3;
  summary["glue_violation_max_m"] = glue_max;
  summary["penetration_max_m"] = pen_max;
  summary["collisions"] = w.collisions;
  summary["capsules"] = static_cast<int>(model.collision.capsules.size());
  summary["capsule_contacts_max"] = capsule_contacts_max;
  summary["self_contacts_max"] = self_contacts_max;
  summary["energy_j"] = energy.empty() ? e0 : energy.back();
  summary["energy_initial_j"] = e0;
  summary["torque_max_nm"] = tau_max;
  summary["torque_limit_nm"] = robot.motor.torque_limit_nm;
  summary["steps_with_saturated_torque"] = saturated_steps;
  summary["steps_newton_not_converged"] = unconverged;
  summary["contact_normal_force_final_n"] = fn_series.empty() ? 0.0 : fn_series.back();
  summary["weight_n"] = weight_n;
  summary["skin_stress_p99_pa"] = stress_hi;
  summary["root_drift_m"] = (data.q.head<3>() - sr.q0.head<3>()).norm();
  if (!w.gravity && !w.contact)
    summary["momentum_drift_rel"] =
        p0.norm() > 1e-12 ? (p1 - p0).norm() / p0.norm() : (p1 - p0).norm();
  summary["failure"] = failure.empty() ? json(nullptr) : json(failure);
  summary["outputs"] = {{"frames_csv", "frames.csv"},
                        {"skin_positions", "skin_positions.bin"},
                        {"video", "video/simulation.mp4"},
                        {"report", "report.pdf"}};

  // ---- report ----
  if (sc.output.report && done > 0) {
    ScopedStage st(times, "report");
    std::map<std::string, report::LinePlot> plots;
    auto series = [&](const std::string& name, const std::vector<double>& y) {
      report::Series s;
      s.name = name;
      s.x = t_series;
      s.y = y;
      return s;
    };
    report::LinePlot pe;
    pe.title = "Total mechanical energy";
    pe.x_label = "time (s)";
    pe.y_label = "energy (J)";
    pe.series.push_back(series("skeleton + skin", energy));
    plots["energy"] = pe;
    report::LinePlot pf;
    pf.title = "Ground normal force";
    pf.x_label = "time (s)";
    pf.y_label = "force (N)";
    pf.series.push_back(series("contact normal force", fn_series));
    report::HLine hl;
    hl.y = weight_n;
    hl.label = "robot weight";
    pf.hlines.push_back(hl);
    plots["contact"] = pf;
    report::LinePlot pt;
    pt.title = "Joint torques";
    pt.x_label = "time (s)";
    pt.y_label = "torque (N·m)";
    int j = 0;
    for (const auto& l : robot.links)
      if (l.parent >= 0)
        pt.series.push_back(series(l.joint_name, torque_series[static_cast<size_t>(j++)]));
    pt.legend = false;
    report::HLine up, lo;
    up.y = robot.motor.torque_limit_nm;
    up.label = "+limit";
    lo.y = -robot.motor.torque_limit_nm;
    lo.label = "-limit";
    pt.hlines = {up, lo};
    plots["torques"] = pt;
    report::LinePlot pc;
    pc.title = "Constraint violation and penetration";
    pc.x_label = "time (s)";
    pc.y_label = "distance (m)";
    pc.series.push_back(series("glue violation", glue_series));
    pc.series.push_back(series("penetration", pen_series));
    plots["constraints"] = pc;
    json data_json = summary;
    // Four significant digits are plenty on paper (summary.json keeps full precision).
    for (auto& [k, v] : data_json.items())
      if (v.is_number_float()) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
        v = std::stod(buf);
      }
    data_json["date"] = "";
    data_json["description"] = sc.description;
    data_json["duration_s"] = done * model.timestep_s;
    data_json["stress_range"] = "0 to " + std::to_string(static_cast<long long>(stress_hi)) + " Pa";
    data_json["plots"] = json::array(
        {{{"name", "torques"},
          {"caption", "Joint torques with the ±" +
                          std::to_string(robot.motor.torque_limit_nm).substr(0, 4) +
                          " N·m motor limits."}},
         {{"name", "contact"},
          {"caption", "Total ground normal force against the robot's weight."}},
         {{"name", "energy"},
          {"caption", "Total mechanical energy (backward Euler on the skin dissipates)."}},
         {{"name", "constraints"},
          {"caption", "Glue constraint violation and ground penetration per step."}}});
    report::PdfOptions po;
    po.title = robot.title + " — simulation report";
    report::writeReportPdf(design::dataDir() / "report_templates" / "simulation_report.mustache",
                           data_json, plots, out, out / "report.pdf", po);
  }
  json timings = stageTimesJson(times);
  summary["timings_s"] = timings;
  io::writeFileAtomic(out / "summary.json", summary.dump(2) + "\n");
  log::setFileSink("");
  std::printf("%s\n", fs::absolute(out).lexically_normal().string().c_str());
  if (!failure.empty())
    throwNumerical("simulation failed at " + failure + " (the run directory keeps the steps done)");
  return 0;
}

}  // namespace skinbot::pipeline
