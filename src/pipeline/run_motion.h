#pragma once
// The motion stage inside `skinbot run` (pipeline/run_scenario.cpp): the plan stage writes its
// own directory (motion/: summary.json, report.pdf, video, servo program, as `skinbot plan`);
// these turn its summary into the run summary's `motion` object and the run report's section.
#include <nlohmann/json_fwd.hpp>

namespace skinbot::pipeline {

/// The run summary's `motion` object from the plan stage's summary.json (plan.schema.json):
/// the verdict (`feasible`, `binding_constraints`), the alternation (`rounds`, `converged`),
/// the sizes (`gait`, `frames`, `timestep_s`, `skin_vertices`, `youngs_modulus_pa`), the
/// times (`spacetime_s`, `per_frame_optimization_s`) and the `plan`, `simulation` and
/// `baseline` figures as the plan summary has them.
nlohmann::json runMotionFigures(const nlohmann::json& plan_summary);

/// The run report's motion section (report_templates/design_report.mustache, `motion`): the
/// verdict sentence, one table row per figure with plan / simulated plan / simulated baseline
/// written with units and 3 significant digits, and the binding constraints.
nlohmann::json runMotionReportData(const nlohmann::json& motion);

}  // namespace skinbot::pipeline
