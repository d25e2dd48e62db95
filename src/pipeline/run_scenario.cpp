// skinbot run: every stage that exists, into one run directory.
//
// Order: validate everything (scenario, robot, body mesh) before the run directory is
// touched, so bad input writes nothing; then stages write their files atomically, and
// summary.json is written last (also when a later stage fails, with the failure named).
#include <optional>
#include <map>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>

#include "core/build_config.h"
#include "core/error.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/timer.h"
#include "design/design_robot.h"
#include "design/robot_spec.h"
#include "design/urdf_geometry.h"
#include "pipeline/design_report.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "io/vtk_writer.h"
#include "mesh/mesh_check.h"
#include "motion/gait_synthesis.h"
#include "pipeline/commands.h"
#include "pipeline/robot_summary.h"
#include "pipeline/run_motion.h"
#include "pipeline/scenario.h"
#include "pipeline/variants.h"
#include "report/format_quantity.h"
#include "report/image.h"
#include "report/pdf/pdf_writer.h"
#include "report/render/renderer.h"
#include "report/video/panel_label.h"
#include "report/video/video_writer.h"
#include "scenes/design_scenes.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct View {
  const char* name;
  const char* caption;
  report::render::CameraPreset preset;
};
constexpr View kViews[] = {
    {"perspective",
     "Three-quarter view: the printed parts, servos and bracing units inside the translucent "
     "skin.",
     report::render::CameraPreset::kPerspective},
    {"front", "Front view (orthographic).", report::render::CameraPreset::kFront},
    {"side", "Side view from the robot's right (orthographic).",
     report::render::CameraPreset::kSide},
    {"top", "Top view (orthographic).", report::render::CameraPreset::kTop},
};

/// Turntable camera: orbit at the perspective preset's distance and elevation.
report::render::Camera orbitCamera(const report::render::Camera& base, double angle_rad) {
  report::render::Camera c = base;
  const Vec3 d = base.eye_W - base.target_W;
  const double r = std::hypot(d.x(), d.y());
  const double a0 = std::atan2(d.y(), d.x());
  c.eye_W = base.target_W + Vec3(r * std::cos(a0 + angle_rad), r * std::sin(a0 + angle_rad), d.z());
  return c;
}

}  // namespace

int runCommand(const RunArgs& args) {
  // A scenario with [[variant]] tables runs each variant (pipeline/variants.h): simulated when
  // it has a [simulation] table, else as below.
  if (scenarioHasVariants(args.scenario))
    return runVariants(args.scenario, args.out_dir, VariantStage::kAuto);
  const Scenario sc = loadScenario(args.scenario);
  return runScenario(sc, args.out_dir.empty() ? fs::path("runs") / sc.name : fs::path(args.out_dir));
}

int runScenario(const Scenario& sc, const fs::path& out) {
  StageTimes times;
  const double t_start = nowSeconds();

  // ---- validate all input before writing anything ----
  const design::RobotSpec robot = design::loadRobot(sc.robot_file);
  const mesh::MeshReport body_report = mesh::checkMesh(robot.body_mesh);
  if (!body_report.watertight()) {
    std::string why;
    for (const auto& p : body_report.problems()) why += (why.empty() ? "" : "; ") + p;
    throwBadInput("body mesh '" + robot.body.mesh.string() + "' of robot '" + robot.name +
                  "' is not watertight: " + why);
  }
  if (sc.plan_in_run) (void)motion::synthesizeGait(sc.motion, robot);  // a bad wish writes nothing
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throwIo("cannot create run directory '" + out.string() + "': " + ec.message());
  const fs::path log_path = out / "log.txt";
  fs::remove(log_path, ec);
  log::setFileSink(log_path.string());
  log::info("skinbot " + std::string(build::kVersion) + ": scenario '" + sc.name + "' (" +
            sc.file.string() + "), robot '" + robot.name + "' (" + robot.file.string() + ")");

  json summary;
  summary["skinbot_version"] = build::kVersion;
  summary["scenario"] = sc.name;
  summary["scenario_file"] = fs::absolute(sc.file).lexically_normal().string();
  summary["robot_file"] = fs::absolute(robot.file).lexically_normal().string();
  summary.update(robotSummary(robot, body_report));
  summary["motion_wish"] = {{"gait", sc.motion.gait},
                            {"speed_m_s", sc.motion.speed_m_s},
                            {"cycle_s", sc.motion.cycle_s},
                            {"cycles", sc.motion.cycles},
                            {"step_height_m", sc.motion.step_height_m},
                            {"timestep_s", sc.motion.timestep_s}};
  json stages_run = json::array(), stages_missing = json::array();
  json outputs = json::object();

  io::writeFileAtomic(out / "scenario.toml", io::readFile(sc.file));

  // ---- design: the run's one skin and the parts' masses (the route every later stage
  // takes: design::designRobot, then design::toCoupledModel). With [design] enabled = false
  // the design still makes the skin and the masses, but writes no parts, molds or section.
  design::DesignOptions dopt;
  if (sc.design.skin_vertices > 0) dopt.skin_vertices = sc.design.skin_vertices;
  dopt.fabrication = sc.design.enabled && sc.design.fabrication;
  dopt.skeletal_line = sc.design.enabled;
  design::DesignedRobot d;
  {
    ScopedStage st(times, "design");
    d = design::designRobot(robot, dopt);
  }
  for (const auto& w : d.warnings) log::warn("design: " + w);
  std::optional<pipeline::DesignReportSection> design_section;
  {
    ScopedStage st(times, "design_files");
    json ds = designSummary(d);
    // The one skin and the one mass budget of the run, at the top.
    for (const char* k :
         {"skin_vertices", "skin_tets", "glue_vertices", "sole_patches", "skin_volume_m3",
          "skin_mass_kg", "skin_mass_method", "weight_kg", "mass_breakdown_kg",
          "min_dihedral_deg", "max_dihedral_deg", "inverted_tets", "skin_thickness_range_m",
          "dihedral_histogram_10deg"})
      if (ds.contains(k)) summary[k] = ds[k];
    if (sc.design.enabled) {
      ds["files"] = writeDesignFiles(d, out);
      if (sc.output.report) design_section = renderDesignSection(d, ds, out);
      ds["timings_s"] = stageTimesJson(d.times);
      json keep = json::object();
      for (const char* k :
           {"joints", "skin_vertices", "skin_tets", "glue_vertices", "glue_vertices_per_link",
            "weight_kg", "skin_mass_kg", "skeleton_mass_kg", "payload_kg", "mass_breakdown_kg",
            "min_clearance_m", "min_clearance_at", "required_clearance_m", "clearance_ok",
            "min_dihedral_deg", "inverted_tets", "sole_patches", "skin_pieces", "mold_parts",
            "links_without_skin", "trimmed_parts", "warnings", "files", "timings_s", "bom"})
        if (ds.contains(k)) keep[k] = ds[k];
      summary["design"] = keep;
      outputs["design_files"] = ds["files"];
      stages_run.push_back("design");
    } else {
      // Only what the robot needs to be loaded elsewhere: the URDF (the parts' masses, meshes),
      // the body surface and the tetrahedral skin.
      design::writeRobotUrdf(d, out / "robot");  // with the parts as visual meshes
      io::writeMesh(out / "robot" / "body.stl", robot.body_mesh);
      VecXi glue_link = VecXi::Constant(d.shell.tets.numVertices(), -1);
      for (const auto& g : d.glue.vertices) glue_link[g.skin_vertex] = g.link;
      io::writeFileAtomic(out / "robot" / "skin.vtk",
                          io::tetMeshToVtk(d.shell.tets, {{"region", d.shell.tet_region}},
                                           {{"glue_link", glue_link.cast<double>()}},
                                           robot.name + " skin"));
    }
    outputs["urdf"] = "robot/" + robot.name + ".urdf";
    outputs["body_stl"] = "robot/body.stl";
    outputs["skin_vtk"] = "robot/skin.vtk";
    stages_run.push_back("robot");
    stages_run.push_back("skin");
  }

  // ---- renders ----
  const auto skin_outer = std::make_shared<const TriMesh>(d.outer_surface);
  const report::render::Scene scene = scenes::partsScene(d, skin_outer);
  std::unique_ptr<report::render::Renderer> renderer;
  json views = json::array();
  if (sc.output.renders || sc.output.video || sc.output.report) {
    ScopedStage st(times, "render");
    report::render::RenderOptions ro;
    ro.width = sc.output.width_px;
    ro.height = sc.output.height_px;
    ro.msaa_samples = sc.output.msaa_samples;
    renderer = std::make_unique<report::render::Renderer>(ro);
    summary["gl_renderer"] = renderer->glRenderer();
    summary["gl_version"] = renderer->glVersion();
    const double aspect = static_cast<double>(ro.width) / ro.height;
    const auto bounds = report::render::sceneBounds(scene);
    for (const View& v : kViews) {
      const auto cam = report::render::cameraPreset(v.preset, bounds, aspect);
      const report::Image img = renderer->render(scene, cam);
      const std::string rel = std::string("renders/") + v.name + ".png";
      report::writePng(out / rel, img);
      views.push_back({{"name", v.name}, {"path", rel}, {"caption", v.caption}});
      log::info("rendered " + rel + " in " + std::to_string(renderer->lastStats().seconds) + " s");
    }
    outputs["renders"] = views;
    stages_run.push_back("render");
  }

  // ---- video: a turntable of the robot until motion exists ----
  if (sc.output.video) {
    ScopedStage st(times, "video");
    const double aspect = static_cast<double>(sc.output.width_px) / sc.output.height_px;
    const auto base = report::render::cameraPreset(report::render::CameraPreset::kPerspective,
                                                   report::render::sceneBounds(scene), aspect);
    const int frames = static_cast<int>(std::lround(sc.output.video_s * sc.output.fps));
    report::video::VideoWriter writer;
    const fs::path rel = "video/turntable.mp4";
    writer.open(out / rel, sc.output.width_px, sc.output.height_px, sc.output.fps);
    Progress progress("video turntable.mp4: frames", frames);
    for (int f = 0; f < frames; ++f, progress.step()) {
      const double angle = 2.0 * std::numbers::pi * f / frames;
      report::Image frame = renderer->render(scene, orbitCamera(base, angle));
      report::video::labelPanel(&frame, robot.title + ": designed robot, turntable",
                                static_cast<double>(f) / sc.output.fps);
      writer.addFrame(frame);
    }
    writer.close();
    outputs["video"] = rel.string();
    summary["video_frames"] = frames;
    summary["video_fps"] = sc.output.fps;
    stages_run.push_back("video");
  }

  // ---- motion: the plan stage of `skinbot plan` into motion/ (its own summary, report and
  // video), its verdict and key figures in this run's summary and report ----
  int exit_code = 0;
  json motion = nullptr;
  if (sc.plan_in_run) {
    ScopedStage st(times, "motion");
    try {
      exit_code = planScenario(sc, out / "motion", false);
      const json ms = json::parse(io::readFile(out / "motion" / "summary.json"));
      motion = runMotionFigures(ms);
      for (const auto& [key, rel] : {std::pair{"motion_summary", "motion/summary.json"},
                                     std::pair{"motion_report", "motion/report.pdf"},
                                     std::pair{"motion_video", "motion/video/plan_simulation.mp4"},
                                     std::pair{"servo_program", "motion/servo/servo_program.csv"}})
        if (fs::exists(out / rel)) outputs[key] = rel;
      stages_run.push_back("physics");
      stages_run.push_back("motion");
    } catch (const Error& e) {
      // What the run made before the plan stage is kept; the summary says why it stopped.
      log::error(std::string("motion: ") + e.what());
      motion = {{"error", e.what()}};
      exit_code = 2;
    }
    summary["motion"] = motion;
    if (motion.contains("per_frame_optimization_s"))
      summary["per_frame_optimization_s"] = motion["per_frame_optimization_s"];
  }

  // Stages that do not exist yet are listed, not faked.
  if (!sc.design.enabled)
    stages_missing.push_back(
        {{"stage", "design"},
         {"sentence", "parts, molds and the bill of materials: turned off in the scenario "
                      "([design] enabled = false); `skinbot design " +
                          robot.name + "` runs them"}});
  if (!sc.plan_in_run)
    stages_missing.push_back(
        {{"stage", "motion"},
         {"sentence", "the plan of the " + sc.motion.gait + " and its check in the full coupled "
                      "simulation: turned off in the scenario ([planner] enabled = false); "
                      "`skinbot plan` runs it"}});

  // ---- report ----
  if (sc.output.report) {
    ScopedStage st(times, "report");
    json data = summary;
    data["date"] = reportDate();
    data["scenario_description"] = sc.description;
    data["views"] = views;
    json view_rows = json::array();
    for (size_t i = 0; i < views.size(); i += 2) {
      json row = json::array({views[i]});
      if (i + 1 < views.size()) row.push_back(views[i + 1]);
      view_rows.push_back({{"images", row}});
    }
    data["view_rows"] = view_rows;
    data["joint_table"] = jointTable(robot);
    data["link_table"] = linkTable(robot);
    data["missing_stages"] = stages_missing;
    if (!motion.is_null()) data["motion"] = runMotionReportData(motion);
    if (summary["per_frame_optimization_s"].is_number())
      data["frame_time_s"] =
          report::formatQuantity(summary["per_frame_optimization_s"].get<double>(), "s");
    data["cover_image"] = "renders/perspective.png";
    data["run_dir"] = fs::absolute(out).lexically_normal().string();
    data["stage_times"] = stageTimesTable(times);
    json mass_rows = json::array();
    const std::pair<const char*, const char*> parts[] = {
        {"printed_parts", "printed parts (resin)"},
        {"servos", "servos"},
        {"bracing_units", "bracing units"},
        {"screws", "screws"},
        {"payload", "payload (controller, battery)"},
        {"skin", "skin (tetrahedral shell)"}};
    for (const auto& [key, label] : parts)
      if (summary["mass_breakdown_kg"].contains(key))
        mass_rows.push_back({{"part", label}, {"mass_kg", summary["mass_breakdown_kg"][key]}});
    data["mass_table"] = mass_rows;
    const fs::path tpl = design::dataDir() / "report_templates" / "design_report.mustache";
    report::PdfOptions po;
    po.title = robot.title + " — design report";
    std::map<std::string, report::LinePlot> plots;
    if (design_section) {
      data["design"] = design_section->data;
      plots["tet_quality"] = design_section->tet_quality;
    }
    report::writeReportPdf(tpl, data, plots, out, out / "report.pdf", po);
    outputs["report"] = "report.pdf";
    stages_run.push_back("report");
  }

  summary["stages_run"] = stages_run;
  summary["stages_not_yet_available"] = stages_missing;
  summary["outputs"] = outputs;
  json timings = stageTimesJson(times);
  timings["total"] = std::round((nowSeconds() - t_start) * 1000.0) / 1000.0;
  summary["timings_s"] = timings;
  summary["schema_version"] = 1;  // docs/schemas/run.schema.json
  io::writeFileAtomic(out / "summary.json", summary.dump(2) + "\n");
  log::info("run directory: " + fs::absolute(out).lexically_normal().string());
  log::setFileSink("");
  std::printf("%s\n", fs::absolute(out).lexically_normal().string().c_str());
  return exit_code;
}

}  // namespace skinbot::pipeline
