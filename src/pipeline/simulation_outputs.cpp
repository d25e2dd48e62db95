#include "pipeline/simulation_outputs.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>

#include "core/progress.h"
#include "io/atomic_file.h"
#include "pipeline/simulation_scene.h"
#include "report/format_quantity.h"
#include "report/pdf/pdf_writer.h"
#include "report/plot/line_plot.h"
#include "report/render/renderer.h"
#include "report/video/panel_label.h"
#include "report/video/video_writer.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

double stressRangePa(const SimulationRecord& rec) {
  std::vector<double> all;
  for (const auto& f : rec.frames)
    for (int v = 0; v < f.stress_pa.size(); ++v) all.push_back(f.stress_pa[v]);
  if (all.empty()) return 1.0;
  const size_t k =
      std::min(all.size() - 1, static_cast<size_t>(0.99 * static_cast<double>(all.size())));
  std::nth_element(all.begin(), all.begin() + static_cast<long>(k), all.end());
  return std::max(all[k], 1.0);
}

void writeSkinPositions(const fs::path& file, const SimulationRecord& rec, int skin_vertices) {
  std::string bin = "SKBPOS01";
  const int32_t header[2] = {skin_vertices, static_cast<int32_t>(rec.frames.size())};
  bin.append(reinterpret_cast<const char*>(header), sizeof header);
  bin.append(reinterpret_cast<const char*>(rec.positions.data()),
             rec.positions.size() * sizeof(float));
  io::writeFileAtomic(file, bin);
}

std::string writeSimulationVideo(const fs::path& file, const SimulationRecord& rec,
                                 const MatX3i& faces, double stress_hi, double weight_n,
                                 const OutputWish& output, const std::string& title) {
  report::render::RenderOptions ro;
  ro.width = output.width_px;
  ro.height = output.height_px;
  ro.msaa_samples = output.msaa_samples;
  report::render::Renderer renderer(ro);
  report::video::VideoWriter writer;
  writer.open(file, ro.width, ro.height, output.fps);
  std::optional<report::render::Camera> cam;
  Progress progress("video " + file.filename().string() + ": frames",
                    static_cast<int>(rec.frames.size()));
  for (const FrameSnapshot& f : rec.frames) {
    progress.step();
    const report::render::Scene scene = simulationScene(f, faces, stress_hi, weight_n);
    if (!cam)
      cam = report::render::cameraPreset(report::render::CameraPreset::kPerspective,
                                         report::render::sceneBounds(scene),
                                         static_cast<double>(ro.width) / ro.height);
    report::Image frame = renderer.render(scene, *cam);
    report::video::labelPanel(&frame, title, f.t_s);
    writer.addFrame(frame);
  }
  writer.close();
  return renderer.glRenderer();
}

namespace {

report::Series series(const SimulationRecord& rec, const std::string& name,
                      const std::vector<double>& y) {
  report::Series s;
  s.name = name;
  s.x = rec.t_s;
  s.y = y;
  return s;
}

std::map<std::string, report::LinePlot> simulationPlots(const SimulationRecord& rec,
                                                        const design::RobotSpec& robot,
                                                        double weight_n) {
  std::map<std::string, report::LinePlot> plots;
  report::LinePlot pe;
  pe.title = "Total mechanical energy";
  pe.x_label = "time (s)";
  pe.y_label = "energy (J)";
  pe.series.push_back(series(rec, "skeleton + skin", rec.energy_j));
  plots["energy"] = pe;
  report::LinePlot pf;
  pf.title = "Ground normal force";
  pf.x_label = "time (s)";
  pf.y_label = "force (N)";
  pf.series.push_back(series(rec, "contact normal force", rec.normal_force_n));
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
    if (l.parent >= 0) pt.series.push_back(series(rec, l.joint_name, rec.torque_nm[j++]));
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
  pc.series.push_back(series(rec, "glue violation", rec.glue_m));
  pc.series.push_back(series(rec, "penetration", rec.penetration_m));
  plots["constraints"] = pc;
  return plots;
}

}  // namespace

void writeSimulationReport(const fs::path& out, const SimulationRecord& rec, const json& summary,
                           const design::RobotSpec& robot, const std::string& description,
                           double weight_n, double stress_hi) {
  json data = summary;  // the template prints numbers to 3 significant digits with units
  const std::string limit = report::formatQuantity(robot.motor.torque_limit_nm, "N·m");
  const std::string range = "0 to " + report::formatQuantity(stress_hi, "Pa");
  data["date"] = "";
  data["description"] = description;
  data["duration_s"] = rec.t_s.empty() ? 0.0 : rec.t_s.back();
  data["stress_range"] = range;
  data["plots"] = json::array(
      {{{"name", "torques"},
        {"caption", "Joint torques with the ±" + limit + " motor limits."}},
       {{"name", "contact"}, {"caption", "Total ground normal force against the robot's weight."}},
       {{"name", "energy"},
        {"caption", "Total mechanical energy (backward Euler on the skin dissipates)."}},
       {{"name", "constraints"},
        {"caption", "Glue constraint violation and ground penetration per step."}}});
  report::PdfOptions po;
  po.title = robot.title + " — simulation report";
  report::writeReportPdf(design::dataDir() / "report_templates" / "simulation_report.mustache",
                         data, simulationPlots(rec, robot, weight_n), out, out / "report.pdf", po);
}

}  // namespace skinbot::pipeline
