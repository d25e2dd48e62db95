#pragma once
/// The skinbot commands as library functions (src/cli only parses arguments).
/// Each returns the process exit code: 0 ok, 1 a requested check failed, and throws
/// skinbot::Error for bad input or failures (the CLI maps those to 2).
#include <filesystem>
#include <string>
#include <vector>

namespace skinbot::pipeline {

struct Scenario;  // pipeline/scenario.h

struct RunArgs {
  std::string scenario;  ///< scenario TOML
  std::string out_dir;   ///< run directory; empty: runs/<scenario name>
};
/// Runs every stage that exists for the scenario and writes the run directory.
int runCommand(const RunArgs& args);

struct SimulateArgs {
  std::string scenario;  ///< scenario TOML with a [simulation] table
  std::string out_dir;   ///< empty: runs/<scenario name>_sim
};
/// Simulates the coupled skinned robot and writes frames, skin positions, an MP4 and a report.
int simulateCommand(const SimulateArgs& args);

struct PlanArgs {
  std::string scenario;  ///< scenario TOML with a [motion] table
  std::string out_dir;   ///< empty: runs/<scenario name>_plan
};
/// Plans the motion of the scenario (gait synthesis, space-time optimization with the skin as
/// static mass, the kinematic-only baseline), checks the plan and the baseline in the full
/// coupled simulation and writes plan CSVs, the servo program, the Arduino sketch, summary.json,
/// the report and the video of the tracked simulation.
int planCommand(const PlanArgs& args);
/// The plan stage of `skinbot plan` and `skinbot run` on a loaded scenario, into `out`
/// (summary.json, plan/, servo/, report.pdf, video/). With `own_log` the stage logs to
/// out/log.txt (else to the caller's log). Returns 0 for a feasible plan, 1 for "no feasible
/// plan" (everything written, the binding constraints on stderr and in summary.json).
int planScenario(const Scenario& sc, const std::filesystem::path& out, bool own_log);

struct DesignArgs {
  std::string robot;              ///< robot.toml, its folder, or a built-in robot name
  std::string out_dir;            ///< design directory; empty: runs/<robot name>_design
  int skin_vertices = 0;          ///< > 0 overrides [skin] tet_mesh_vertices
  double clearance_m = -1;        ///< >= 0 overrides [design] clearance_m
  bool no_fabrication = false;    ///< skip skin pieces and molds
  bool no_report = false;         ///< skip renders and the PDF
  bool strict_clearance = false;  ///< exit 1 when the clearance is not met
};
/// Designs the skinned robot (skeletal line, embedding, skin with folding regions, tets,
/// glue vertices, parts, mass properties, clearance, skin pieces and molds, BOM, report)
/// and writes the design directory.
int designCommand(const DesignArgs& args);
struct ShapeArgs {
  std::string robot;     ///< robot.toml, folder or built-in name
  std::string out_mesh;  ///< empty: the robot's [body] mesh path
};
/// Meshes the robot's implicit body shape; refuses to write a mesh that is not watertight.
int shapeCommand(const ShapeArgs& args);

struct CheckMeshArgs {
  std::string mesh;
  double scale = 1.0;
};
/// Prints a mesh report; returns 1 if the mesh is not watertight.
int checkMeshCommand(const CheckMeshArgs& args);

struct UrdfArgs {
  std::string robot;
  std::string out;  ///< empty: stdout
};
int urdfCommand(const UrdfArgs& args);

struct ImgdiffArgs {
  std::string expected, actual, tolerance, out_dir;
  bool update = false;  ///< directory mode: copy ACTUAL's changed or new images into EXPECTED
};
int imgdiffCommand(const ImgdiffArgs& args);

struct CompareArgs {
  std::vector<std::string> run_dirs;  ///< earlier run directories (skinbot simulate / variants)
  std::string out_dir;                ///< where comparison.pdf and comparison.mp4 go
};
/// Writes the comparison report of earlier runs (pipeline/compare.h).
int compareCommand(const CompareArgs& args);

}  // namespace skinbot::pipeline
