#pragma once
/// The files of a simulation run from its record: the skin positions series, the stress
/// video and the physics report (`skinbot simulate`).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "design/robot_spec.h"
#include "pipeline/scenario.h"
#include "pipeline/step_recorder.h"

namespace skinbot::pipeline {

/// The 99th percentile of the snapshots' vertex stresses (Pa, at least 1): the colour range.
double stressRangePa(const SimulationRecord& rec);

/// skin_positions.bin: "SKBPOS01", int32 vertex and frame counts, then float32 x y z per
/// vertex per snapshot. Written atomically.
void writeSkinPositions(const std::filesystem::path& file, const SimulationRecord& rec,
                        int skin_vertices);

/// The MP4 of the snapshots (outer faces `faces`) at the output wish's size and rate, stress
/// on [0, stress_max_pa]; the camera is fixed by the first frame. Every frame carries `title`
/// and its time (report/video/panel_label.h). Returns the GL renderer name.
std::string writeSimulationVideo(const std::filesystem::path& file, const SimulationRecord& rec,
                                 const MatX3i& faces, double stress_max_pa, double weight_n,
                                 const OutputWish& output, const std::string& title);

/// report.pdf from report_templates/simulation_report.mustache: the summary's figures (to
/// four significant digits), torque curves with the motor limits, ground force against the
/// weight, energy, glue violation and penetration.
void writeSimulationReport(const std::filesystem::path& out_dir, const SimulationRecord& rec,
                           const nlohmann::json& summary, const design::RobotSpec& robot,
                           const std::string& description, double weight_n, double stress_hi_pa);

}  // namespace skinbot::pipeline
