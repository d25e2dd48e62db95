// skinbot design: from a robot file (body mesh + template) to a fabricable skinned robot.
//
// Order: load and validate the robot (the body mesh intake fails on meshes it cannot
// repair) and run every design stage in memory before the design directory is touched, so
// bad input writes nothing; then files are written atomically, summary.json last.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "core/build_config.h"
#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "design/design_robot.h"
#include "design/fabrication/skin_fabrication_writer.h"
#include "design/parts/fabrication_parts.h"
#include "design/skin_cross_section.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "io/msh_writer.h"
#include "io/urdf_writer.h"
#include "io/vtk_writer.h"
#include "mesh/mesh_check.h"
#include "pipeline/commands.h"
#include "pipeline/design_report.h"
#include "pipeline/robot_summary.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

int designCommand(const DesignArgs& args) {
  const double t_start = nowSeconds();
  const fs::path robot_file = design::resolveRobotFile(args.robot, fs::current_path());
  const design::RobotSpec robot = design::loadRobot(robot_file);
  design::DesignOptions opt;
  if (args.skin_vertices > 0) opt.skin_vertices = args.skin_vertices;
  if (args.clearance_m >= 0) opt.clearance_m = args.clearance_m;
  opt.fabrication = !args.no_fabrication;
  const design::DesignedRobot d = design::designRobot(robot, opt);

  const fs::path out =
      args.out_dir.empty() ? fs::path("runs") / (robot.name + "_design") : fs::path(args.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throwIo("cannot create design directory '" + out.string() + "': " + ec.message());
  const fs::path log_path = out / "log.txt";
  fs::remove(log_path, ec);
  log::setFileSink(log_path.string());
  log::info("skinbot " + std::string(build::kVersion) + " design of robot '" + robot.name + "' (" +
            robot.file.string() + ")");
  for (const auto& w : d.warnings) log::warn(w);

  StageTimes times = d.times;
  json files = json::array();
  auto file = [&](const std::string& rel, const std::string& what) {
    files.push_back({{"path", rel}, {"what", what}});
  };
  {
    ScopedStage st(times, "write_files");
    io::writeFileAtomic(out / "robot.toml", io::readFile(robot.file));
    const auto model = design::toMultibodyModel(d.robot);
    io::writeFileAtomic(out / "robot" / (robot.name + ".urdf"), io::toUrdf(model, robot.name));
    file("robot/" + robot.name + ".urdf", "skeleton with the parts' masses and inertias (URDF)");
    io::writeMesh(out / "robot" / "body.stl", robot.body_mesh);
    file("robot/body.stl", "body surface after intake, metres, robot frame");
    io::writeMesh(out / "robot" / "skin_outer.stl", d.outer_surface);
    file("robot/skin_outer.stl", "skin outer surface with folding regions");
    VecXi glue_link = VecXi::Constant(d.shell.tets.numVertices(), -1);
    for (const auto& g : d.glue.vertices) glue_link[g.skin_vertex] = g.link;
    io::writeFileAtomic(out / "robot" / "skin.vtk",
                        io::tetMeshToVtk(d.shell.tets, {{"region", d.shell.tet_region}},
                                         {{"glue_link", glue_link.cast<double>()},
                                          {"link", d.skinning.cast<double>()}},
                                         robot.name + " skin"));
    file("robot/skin.vtk",
         "tetrahedral skin (ParaView): region per tet, glue link and skinning per vertex");
    io::writeMsh(out / "robot" / "skin.msh", d.shell.tets, d.shell.tet_region);
    file("robot/skin.msh", "tetrahedral skin (Gmsh MSH), regions as physical groups");
    const auto paths = design::writeFabricationParts(
        out / "parts",
        [&] {
          std::vector<design::LinkPart> v;
          for (const auto& l : d.links) v.push_back(l.part);
          return v;
        }(),
        [&] {
          std::vector<design::BracingUnit> v;
          for (const auto& l : d.links)
            if (l.bracing) v.push_back(*l.bracing);
          return v;
        }());
    file("parts/", std::to_string(paths.size()) +
                       " STL files: printed links (motor bays, pilot holes) and bracing units");
    design::writeBomCsv(out / "parts" / "bom.csv", d.bom);
    file("parts/bom.csv", "bill of materials");
    if (!d.pieces.empty()) {
      design::fabrication::writeSkinFabrication(out / "skin", d.pieces, d.molds);
      file("skin/", std::to_string(d.pieces.size()) + " skin pieces and " +
                        std::to_string(3 * d.molds.size()) +
                        " mold parts (two halves and a core per piece) as STL");
    }
  }

  json summary = designSummary(d);
  summary["skinbot_version"] = build::kVersion;
  summary["robot_file"] = fs::absolute(robot.file).lexically_normal().string();
  summary["files"] = files;
  if (!args.no_report) {
    ScopedStage st(times, "report");
    writeDesignReport(d, summary, out, out / "report.pdf", times);
    summary["outputs"]["report"] = "report.pdf";
  }
  json timings = json::object();
  for (const auto& [k, v] : times.all()) timings[k] = std::round(v * 1000.0) / 1000.0;
  timings["total"] = std::round((nowSeconds() - t_start) * 1000.0) / 1000.0;
  summary["timings_s"] = timings;
  io::writeFileAtomic(out / "summary.json", summary.dump(2) + "\n");
  log::info("design directory: " + fs::absolute(out).lexically_normal().string());
  log::setFileSink("");
  std::printf("%s\n", fs::absolute(out).lexically_normal().string().c_str());
  if (!d.clearance.ok() && args.strict_clearance)
    throw Error(ErrorKind::kCheckFailed, d.warnings.empty() ? "clearance not met" : d.warnings[0]);
  return 0;
}

}  // namespace skinbot::pipeline
