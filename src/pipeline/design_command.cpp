// skinbot design: from a robot file (body mesh + template) to a fabricable skinned robot.
//
// Order: load and validate the robot (the body mesh intake fails on meshes it cannot
// repair) and run every design stage in memory before the design directory is touched, so
// bad input writes nothing; then files are written atomically, summary.json last.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/build_config.h"
#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "design/design_robot.h"
#include "io/atomic_file.h"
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
  json files;
  {
    ScopedStage st(times, "write_files");
    io::writeFileAtomic(out / "robot.toml", io::readFile(robot.file));
    files = writeDesignFiles(d, out);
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
  json timings = stageTimesJson(times);
  timings["total"] = std::round((nowSeconds() - t_start) * 1000.0) / 1000.0;
  summary["timings_s"] = timings;
  summary["schema_version"] = 1;  // docs/schemas/design.schema.json
  io::writeFileAtomic(out / "summary.json", summary.dump(2) + "\n");
  log::info("design directory: " + fs::absolute(out).lexically_normal().string());
  log::setFileSink("");
  std::printf("%s\n", fs::absolute(out).lexically_normal().string().c_str());
  if (!d.clearance.ok() && args.strict_clearance)
    throw Error(ErrorKind::kCheckFailed, d.warnings.empty() ? "clearance not met" : d.warnings[0]);
  return 0;
}

}  // namespace skinbot::pipeline
