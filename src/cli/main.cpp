// The skinbot command: argument parsing and calls into the library, nothing else.
// Exit codes: 0 ok, 1 a requested check failed (e.g. image diff), 2 bad input or error.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "cli/git_revision.h"
#include "core/build_config.h"
#include "core/data_dir.h"
#include "core/error.h"
#include "core/log.h"
#include "pipeline/commands.h"
#include "report/render/render_backend.h"

namespace {

/// `skinbot --version`: the version, the git revision it was configured from, the GL
/// renderer the reports and videos would use (an OSMesa context is created to ask) and the
/// data directory (built-in robots, report templates, fonts) it would read.
std::string versionText() {
  using namespace skinbot;
  std::string gl;
  try {
    auto backend = report::render::createOsMesaBackend();
    backend->makeCurrent(1, 1);
    gl = backend->rendererString() + ", OpenGL " + backend->versionString();
  } catch (const std::exception& e) {
    gl = std::string("unavailable (") + e.what() + ")";
  }
  return "skinbot " + std::string(build::kVersion) + "\ngit revision: " + build::kGitRevision +
         "\nGL renderer: " + gl + "\ndata directory: " + dataDir().string();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace skinbot;
  // One OpenMP thread unless OMP_NUM_THREADS says otherwise. With libgomp's default (one per
  // core) Ipopt's linear solver and CHOLMOD sum in thread order, so a plan differs from run to
  // run (README, "Deterministic output"); one thread was also faster on 2 cores (the demo: 157 s
  // against 227-248 s wall).
  if (std::getenv("OMP_NUM_THREADS") == nullptr) omp_set_num_threads(1);
  CLI::App app{
      "skinbot: computational design of skinned quadruped robots.\n"
      "Input is files, output is files; see README.md."};
  app.set_version_flag("--version", versionText,
                       "print the version, git revision, GL renderer and data directory");
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "debug logging");

  pipeline::RunArgs run;
  auto* run_cmd =
      app.add_subcommand("run", "run every available stage of a scenario into a run directory");
  run_cmd->add_option("scenario", run.scenario, "scenario TOML (e.g. examples/beetle_walk.toml)")
      ->required();
  run_cmd->add_option("--out", run.out_dir,
                      "run directory to write (default: runs/<scenario name>)");

  pipeline::SimulateArgs sim;
  auto* sim_cmd = app.add_subcommand(
      "simulate", "simulate the skinned robot (skeleton + FEM skin + ground contact)");
  sim_cmd->add_option("scenario", sim.scenario, "scenario TOML with a [simulation] table")
      ->required();
  sim_cmd->add_option("--out", sim.out_dir, "run directory (default: runs/<scenario name>_sim)");

  pipeline::PlanArgs plan;
  auto* plan_cmd = app.add_subcommand(
      "plan", "plan the motion (space-time, kinematic-only baseline), check both in the full "
              "simulation, write the servo program, Arduino sketch, report and video");
  plan_cmd->add_option("scenario", plan.scenario, "scenario TOML with a [motion] table")
      ->required();
  plan_cmd->add_option("--out", plan.out_dir, "run directory (default: runs/<scenario name>_plan)");

  pipeline::DesignArgs design;
  auto* design_cmd = app.add_subcommand(
      "design", "design the skeleton, skin, parts and molds of a robot into a design directory");
  design_cmd->add_option("robot", design.robot, "robot.toml, its folder, or a built-in robot name")
      ->required();
  design_cmd->add_option("--out", design.out_dir,
                         "design directory (default: runs/<robot name>_design)");
  design_cmd->add_option("--skin-vertices", design.skin_vertices,
                         "target vertex count of the tetrahedral skin (default: the robot's)");
  design_cmd->add_option("--clearance", design.clearance_m,
                         "required skeleton-to-skin clearance in metres (default: the robot's)");
  design_cmd->add_flag("--no-fabrication", design.no_fabrication, "skip skin pieces and molds");
  design_cmd->add_flag("--no-report", design.no_report, "skip renders and the PDF report");
  design_cmd->add_flag("--strict-clearance", design.strict_clearance,
                       "exit 1 when the skeleton does not keep the required clearance");

  pipeline::ShapeArgs shape;
  auto* shape_cmd =
      app.add_subcommand("shape", "mesh a robot's implicit body shape into its body mesh file");
  shape_cmd->add_option("robot", shape.robot, "robot.toml, its folder, or a built-in robot name")
      ->required();
  shape_cmd->add_option("--out", shape.out_mesh,
                        "mesh file to write (default: the robot's [body] mesh)");

  pipeline::CheckMeshArgs check;
  auto* check_cmd = app.add_subcommand(
      "check-mesh", "report whether a surface mesh is closed, manifold and oriented");
  check_cmd->add_option("mesh", check.mesh, "OBJ, STL, PLY or OFF file")->required();
  check_cmd->add_option("--scale", check.scale, "metres per mesh unit")->default_val(1.0);

  pipeline::UrdfArgs urdf;
  auto* urdf_cmd = app.add_subcommand("urdf", "write the URDF of a robot's skeleton");
  urdf_cmd->add_option("robot", urdf.robot, "robot.toml, its folder, or a built-in robot name")
      ->required();
  urdf_cmd->add_option("--out", urdf.out, "URDF file to write (default: stdout)");

  pipeline::ImgdiffArgs diff;
  auto* diff_cmd = app.add_subcommand(
      "imgdiff",
      "compare two images, or two directories of images matched by relative path: exit 0 "
      "within tolerance, 1 a difference (or a missing or extra image), 2 on error");
  diff_cmd->add_option("expected", diff.expected, "expected (golden) image or directory")
      ->required();
  diff_cmd->add_option("actual", diff.actual, "actual image or directory")->required();
  diff_cmd->add_option("--tolerance", diff.tolerance,
                       "e.g. 0.001 (fraction of pixels), 0.5%, ssim:0.995, blob:5, "
                       "px:0.001,ssim:0.99,threshold:0.1,blob:off; directories: per-file "
                       "tolerances in EXPECTED/imgdiff_tolerance.txt");
  diff_cmd->add_option("--out", diff.out_dir,
                       "files: write expected/actual/diff PNGs and index.html here on failure; "
                       "directories: write the HTML triage page here");
  diff_cmd->add_flag("--update", diff.update,
                     "directories: copy ACTUAL's new or changed images into EXPECTED (refresh "
                     "the goldens) instead of comparing");

  pipeline::CompareArgs cmp;
  auto* cmp_cmd = app.add_subcommand(
      "compare", "compare earlier runs side by side: comparison.pdf (curves on shared axes, "
                 "figures with differences) and comparison.mp4 (videos side by side)");
  cmp_cmd->add_option("run_dirs", cmp.run_dirs, "run directories (e.g. of skinbot simulate)")
      ->required();
  cmp_cmd->add_option("--out", cmp.out_dir, "directory to write (default: runs/comparison)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (verbose) log::setLevel(log::Level::kDebug);
  try {
    if (*run_cmd) return pipeline::runCommand(run);
    if (*sim_cmd) return pipeline::simulateCommand(sim);
    if (*plan_cmd) return pipeline::planCommand(plan);
    if (*design_cmd) return pipeline::designCommand(design);
    if (*shape_cmd) return pipeline::shapeCommand(shape);
    if (*check_cmd) return pipeline::checkMeshCommand(check);
    if (*urdf_cmd) return pipeline::urdfCommand(urdf);
    if (*diff_cmd) return pipeline::imgdiffCommand(diff);
    if (*cmp_cmd) return pipeline::compareCommand(cmp);
  } catch (const Error& e) {
    std::fprintf(stderr, "skinbot: error: %s\n", e.what());
    return e.kind() == ErrorKind::kCheckFailed ? 1 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "skinbot: internal error: %s\n", e.what());
    return 2;
  }
  return 2;
}
