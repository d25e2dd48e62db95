#pragma once
/// Figures, CSVs and curves of a planned motion (`skinbot plan`): the space-time plan, the
/// kinematic-only baseline and both checked in the full simulation, in the same named figures
/// (summary.json `plan`, `simulation`, `baseline`).
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "design/robot_spec.h"
#include "motion/alternation/alternation.h"
#include "motion/feasibility.h"
#include "motion/gait_plan.h"
#include "motion/spacetime/solve_spacetime.h"
#include "motion/track_plan.h"
#include "report/plot/line_plot.h"

namespace skinbot::pipeline {

/// The figures of a simulated (tracked) plan: distance_m, speed_m_s, torque_max_nm and
/// saturated_fraction (objects keyed by joint name), cop_margin_min_m, cop_outside_frames,
/// unscheduled_contact_frames, backward_slips, root_roll_range_deg, root_pitch_range_deg,
/// root_path_error_m, frames, failure.
/// The alternation's rounds for summary.json: per round the space-time status, iterations and
/// time, the follow weight, the plan's change against the last round, the largest skin load
/// torque used, and the round's check (distance, slips, roll, saturation, COP margin).
nlohmann::json alternationJson(const motion::AlternationResult& alt, const design::RobotSpec& robot);

/// summary.json's binding_constraints: kind, name, frames (count, first, last, the list when
/// short), amount, unit, detail, relax.
nlohmann::json bindingJson(const motion::FeasibilityVerdict& v);

/// The frame-by-frame pass of the alternation for summary.json: per_frame_optimization_s (the
/// median over every frame of every pass; null without a pass), per_frame_breakdown_s
/// (assembly, factorization, condensation solves, QP rounds, the coupled step), frame_qp_rounds_max,
/// frame_frames (frames done over all passes).
nlohmann::json frameByFrameSummary(const motion::AlternationResult& alt);

/// The frame-by-frame pass's figures (the last round that ran it): QPCC objective per labelling
/// round at the first foot's lift-off, mid-swing and touch-down frames, and the QP's motor
/// torques with the limit lines. Empty without a pass.
std::map<std::string, report::LinePlot> framePassPlots(const motion::AlternationResult& alt,
                                                       const motion::GaitPlan& gait,
                                                       const design::RobotSpec& robot);

nlohmann::json trackingFigures(const motion::TrackingResult& r, const design::RobotSpec& robot);

/// The same figures of the plan itself (space-time or baseline result): its root path, its
/// inverse-dynamics torques against the limits, its COP against its scheduled polygon, stance
/// soles that move backwards, swing soles below the ground (unscheduled contact).
nlohmann::json planFigures(const motion::SpacetimeResult& r, const motion::GaitPlan& plan,
                           const design::RobotSpec& robot);

/// plan/*.csv text: per frame time, root pose, joint angles (rad), motor torques (N·m), sole
/// contact wrenches (N, N·m), COP and COM (m).
std::string planCsv(const motion::SpacetimeResult& r, const motion::GaitPlan& plan,
                    const design::RobotSpec& robot);

/// Per frame of a tracked simulation: time, root pose, joint angles, motor torques, COP, COP
/// margin, COM, ground normal force, unscheduled contacts.
std::string trackingCsv(const motion::TrackingResult& r, const design::RobotSpec& robot);

/// The report's curves: joint angles (front-left leg: baseline plan, baseline tracked, plan,
/// plan tracked), motor torques of the plan and of the simulation with the ±limit lines, COM
/// height, COP margin, root roll and pitch. Keys are the plot names the template uses.
std::map<std::string, report::LinePlot> planPlots(const motion::SpacetimeResult& plan,
                                                  const motion::SpacetimeResult& baseline,
                                                  const motion::TrackingResult& tracked,
                                                  const motion::TrackingResult& baseline_tracked,
                                                  const motion::GaitPlan& gait,
                                                  const design::RobotSpec& robot);

}  // namespace skinbot::pipeline
