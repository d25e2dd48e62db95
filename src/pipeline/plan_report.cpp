#include "pipeline/plan_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "pipeline/robot_summary.h"
#include "pipeline/simulation_outputs.h"
#include "pipeline/simulation_scene.h"
#include "report/image.h"
#include "report/pdf/pdf_writer.h"
#include "report/render/renderer.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string num(const json& v, const char* fmt = "%.3g") {
  if (v.is_null()) return "n/a";
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer()) return std::to_string(v.get<long long>());
  if (!v.is_number()) return v.is_string() ? v.get<std::string>() : v.dump();
  char b[64];
  std::snprintf(b, sizeof b, fmt, v.get<double>());
  return b;
}

std::string percent(const json& v) {
  if (!v.is_number()) return "n/a";
  char b[32];
  std::snprintf(b, sizeof b, "%.0f %%", 100.0 * v.get<double>());
  return b;
}

/// One row per figure, one column per result.
json figureRows(const json& s) {
  const std::pair<const char*, const char*> rows[] = {
      {"distance_m", "distance (m)"},
      {"speed_m_s", "speed (m/s)"},
      {"root_roll_range_deg", "root roll range (°)"},
      {"root_pitch_range_deg", "root pitch range (°)"},
      {"backward_slips", "backward slips (> 5 mm in a stance)"},
      {"cop_margin_min_m", "smallest COP margin (m)"},
      {"cop_outside_frames", "frames with the COP outside"},
      {"unscheduled_contact_frames", "frames with unscheduled contact"},
      {"root_path_error_m", "largest root path error vs its plan (m)"}};
  json out = json::array();
  for (const auto& [k, label] : rows) {
    json r;
    r["figure"] = label;
    r["plan"] = num(s["plan"].value(k, json(nullptr)));
    r["simulation"] = num(s["simulation"].value(k, json(nullptr)));
    r["baseline_plan"] = num(s["baseline_plan"].value(k, json(nullptr)));
    r["baseline"] = num(s["baseline"].value(k, json(nullptr)));
    out.push_back(r);
  }
  return out;
}

json torqueRows(const json& s, const design::RobotSpec& robot) {
  json out = json::array();
  for (const auto& l : robot.links) {
    if (l.parent < 0 || !l.motor) continue;
    const std::string& j = l.joint_name;
    auto get = [&](const char* which, const char* key) {
      const json& o = s[which][key];
      return o.contains(j) ? o[j] : json(nullptr);
    };
    json r;
    r["joint"] = j;
    r["plan"] = num(get("plan", "torque_max_nm"));
    r["simulation"] = num(get("simulation", "torque_max_nm"));
    r["saturated"] = percent(get("simulation", "saturated_fraction"));
    r["baseline"] = num(get("baseline", "torque_max_nm"));
    r["baseline_saturated"] = percent(get("baseline", "saturated_fraction"));
    out.push_back(r);
  }
  return out;
}

/// The plan's verdicts against the baseline in the simulation (issue: the plan must beat the
/// tracked baseline on roll range, backward slips and distance error).
json verdicts(const json& s) {
  json v = json::array();
  const json& a = s["simulation"];
  const json& b = s["baseline"];
  const double asked = s["plan"].value("distance_m", 0.0);
  auto line = [&](const std::string& what, bool ok, const std::string& detail) {
    v.push_back({{"what", what}, {"verdict", ok ? "better" : "NOT better"}, {"detail", detail}});
  };
  line("root roll range", a.value("root_roll_range_deg", 1e9) < b.value("root_roll_range_deg", 0.0),
       num(a["root_roll_range_deg"]) + "° vs " + num(b["root_roll_range_deg"]) + "°");
  line("backward slips", a.value("backward_slips", 1 << 30) <= b.value("backward_slips", 0),
       num(a["backward_slips"]) + " vs " + num(b["backward_slips"]));
  const double ea = std::abs(a.value("distance_m", 0.0) - asked);
  const double eb = std::abs(b.value("distance_m", 0.0) - asked);
  line("distance error against the plan", ea < eb, num(json(ea)) + " m vs " + num(json(eb)) + " m");
  return v;
}

/// One row per alternation round: the space-time solve and the round's check.
json roundRows(const json& s) {
  json out = json::array();
  if (!s.contains("alternation")) return out;
  for (const json& r : s["alternation"]["rounds"]) {
    const json& sim = r["simulation"];
    double sat = 0;
    for (const auto& [joint, v] : sim["saturated_fraction"].items())
      sat = std::max(sat, v.get<double>());
    json row;
    row["round"] = r["round"];
    const std::string status = r["spacetime_status"].get<std::string>();
    row["status_note"] = status == "Solve_Succeeded" ? std::string() : " (" + status + ")";
    row["iterations"] = r["spacetime_iterations"];
    row["skin_torque"] = num(r["max_skin_torque_nm"]);
    row["change_deg"] = num(r["max_joint_change_deg"]);
    row["change_m"] = num(r["max_root_change_m"]);
    row["distance"] = num(sim["distance_m"]);
    row["slips"] = num(sim["backward_slips"]);
    row["roll"] = num(sim["root_roll_range_deg"]);
    row["saturated"] = percent(json(sat));
    out.push_back(row);
  }
  return out;
}

}  // namespace

void writePlanReport(const fs::path& out, const json& summary,
                     const std::map<std::string, report::LinePlot>& plots,
                     const SimulationRecord& rec, const MatX3i& faces,
                     const design::RobotSpec& robot, const Scenario& sc) {
  json data = summary;
  data["date"] = reportDate();
  data["description"] = sc.description;
  data["robot_title"] = robot.title;
  data["figure_rows"] = figureRows(summary);
  data["torque_rows"] = torqueRows(summary, robot);
  data["verdicts"] = verdicts(summary);
  data["round_rows"] = roundRows(summary);
  if (summary.value("per_frame_optimization_s", json()).is_number())
    data["per_frame_optimization_s"] = num(summary["per_frame_optimization_s"]);
  data["converged_text"] = summary.value("converged", false) ? "yes" : "no";
  json binding_rows = json::array();
  for (const json& b : summary.value("binding_constraints", json::array())) {
    json row = b;
    const int n = b.value("frame_count", 0);
    row["frames"] = n == 0 ? std::string("all")
                           : std::to_string(n) + " (" + std::to_string(b.value("first_frame", 0)) +
                                 "–" + std::to_string(b.value("last_frame", 0)) + ")";
    binding_rows.push_back(row);
  }
  data["binding_rows"] = binding_rows;
  data["youngs_modulus_mpa"] = num(json(summary["youngs_modulus_pa"].get<double>() / 1e6));
  data["torque_limit_nm"] = num(json(robot.motor.torque_limit_nm));
  data["spacetime_s"] = num(summary["spacetime_s"]);
  data["max_constraint_violation"] = num(summary["max_constraint_violation"]);
  json images = json::array();
  if (!rec.frames.empty()) {
    report::render::RenderOptions ro;
    ro.width = 640;
    ro.height = 480;
    report::render::Renderer renderer(ro);
    const double stress = stressRangePa(rec);
    const double weight = 9.81 * summary["weight_kg"].get<double>();
    for (int k = 1; k <= 3; ++k) {
      const auto& f = rec.frames[std::min(rec.frames.size() - 1, k * rec.frames.size() / 4)];
      auto scene = simulationScene(f, faces, stress, weight);
      // Seen from above the skin would hide the COP on the ground: make it faint.
      for (auto& m : scene.meshes) m.opacity = 0.25;
      for (auto& p : scene.points) p.radius_m = 0.015;
      const auto cam = report::render::cameraPreset(report::render::CameraPreset::kTop,
                                                    report::render::sceneBounds(scene), 4.0 / 3.0);
      const std::string rel = "renders/cop_top_" + std::to_string(k) + ".png";
      report::writePng(out / rel, renderer.render(scene, cam));
      char cap[96];
      std::snprintf(cap, sizeof cap, "t = %.2f s: COP (blue) and support polygon (green), top view",
                    f.t_s);
      images.push_back({{"path", rel}, {"caption", cap}});
    }
  }
  data["images"] = images;
  json plot_list = json::array();
  for (const auto& [name, p] : plots) plot_list.push_back({{"name", name}, {"caption", p.title}});
  data["plots"] = plot_list;
  report::PdfOptions po;
  po.title = robot.title + " — motion plan";
  report::writeReportPdf(design::dataDir() / "report_templates" / "plan_report.mustache", data,
                         plots, out, out / "report.pdf", po);
}

}  // namespace skinbot::pipeline
