#pragma once
/// Machine-readable figures of a robot (summary.json's robot part and the report's tables).
#include <nlohmann/json.hpp>

#include "core/timer.h"
#include "design/robot_spec.h"
#include "mesh/mesh_check.h"

namespace skinbot::pipeline {

/// Today as YYYY-MM-DD (UTC) for report covers; SOURCE_DATE_EPOCH (reproducible builds)
/// fixes it so that reports are deterministic.
std::string reportDate();

/// Stage times as summary.json's timings_s: {stage: seconds, rounded to 1 ms}.
nlohmann::json stageTimesJson(const StageTimes& times);

/// Figures named plainly: robot, joints (motor joints), links, body surface figures, the
/// declared weight (weight_target_kg), motor, skin material. The masses themselves are the
/// design's (designSummary). Figures of stages that have not run
/// (skin_vertices, glue_vertices, per_frame_optimization_s) are null, never guessed.
nlohmann::json robotSummary(const design::RobotSpec& robot, const mesh::MeshReport& body);

/// One row per motor joint: joint, link, axis (world, at rest), limits (deg), motor, limit (N·m).
nlohmann::json jointTable(const design::RobotSpec& robot);

/// One row per link: link, parent, mass breakdown (kg), COM (m).
nlohmann::json linkTable(const design::RobotSpec& robot);

}  // namespace skinbot::pipeline
