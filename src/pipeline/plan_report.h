#pragma once
/// The PDF report of `skinbot plan`: the plan, the kinematic-only baseline and both in the full
/// simulation side by side (figures, torque table, curves, top views of the COP against the
/// support polygon).
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "design/robot_spec.h"
#include "pipeline/scenario.h"
#include "pipeline/step_recorder.h"
#include "report/plot/line_plot.h"

namespace skinbot::pipeline {

/// Writes out_dir/report.pdf (template report_templates/plan_report.mustache) and the top-view
/// renders renders/cop_top_<k>.png of three snapshots of `rec` (the plan's tracked simulation;
/// none when it has no snapshots). `summary` is the plan command's summary.json.
void writePlanReport(const std::filesystem::path& out_dir, const nlohmann::json& summary,
                     const std::map<std::string, report::LinePlot>& plots,
                     const SimulationRecord& rec, const MatX3i& outer_faces,
                     const design::RobotSpec& robot, const Scenario& scenario);

}  // namespace skinbot::pipeline
