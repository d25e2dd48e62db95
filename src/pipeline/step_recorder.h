#pragma once
/// Per-step measurements of the coupled simulation (COM with the skin, COP, support polygon,
/// contact forces) and their record over a run: the CSV rows, the curves of the report and
/// the snapshots the video draws. `skinbot simulate` records with it; the motion stage's
/// check in the full simulation measures the same quantities.
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "core/types.h"
#include "design/robot_spec.h"
#include "physics/coupling/coupled_model.h"
#include "physics/coupling/coupled_step.h"
#include "physics/coupling/step_measures.h"
#include "physics/multibody/data.h"

namespace skinbot::pipeline {

using physics::coupling::StepMeasures;

/// What one video frame draws (kept until the stress range of the whole run is known).
struct FrameSnapshot {
  double t_s = 0;
  MatX3 outer;                                ///< outer skin vertices (m, world)
  VecX stress_pa;                             ///< von Mises stress per outer vertex (Pa)
  std::vector<std::pair<Vec3, Vec3>> links;   ///< link segments (m, world)
  std::vector<Vec3> joints;                   ///< motor joints (m, world)
  std::vector<std::pair<Vec3, Vec3>> forces;  ///< contact point (m), ground force (N)
  std::vector<Vec2> support;                  ///< support polygon (m)
  std::optional<Vec3> cop;                    ///< COP on the ground (m)
};

/// The record of a run: CSV rows, per-step series and video snapshots.
struct SimulationRecord {
  std::ostringstream csv;  ///< frames.csv (header written by startRecord)
  std::vector<double> t_s, step_s, energy_j, normal_force_n, glue_m, penetration_m, com_z_m;
  std::vector<std::vector<double>> torque_nm;  ///< per joint, per step
  std::vector<FrameSnapshot> frames;
  std::vector<float> positions;  ///< skin positions per snapshot (float32 x y z per vertex)
  double glue_max_m = 0, penetration_max_m = 0, torque_max_nm = 0;
  int capsule_contacts_max = 0, self_contacts_max = 0;
  int saturated_steps = 0, unconverged_steps = 0;
};

/// Writes the CSV header (joint names from `robot`) and sizes the per-joint series.
void startRecord(SimulationRecord& rec, const design::RobotSpec& robot);

/// Appends one step at time t_s (the end of the step).
void recordStep(SimulationRecord& rec, double t_s, const physics::coupling::CoupledData& data,
                const physics::coupling::CoupledStepReport& report, const StepMeasures& m);

/// Appends a video snapshot of the state: outer skin (first `outer_vertices` skin vertices),
/// stress, links and joints of `robot` posed by data.q, contact forces, support polygon, COP.
void recordSnapshot(SimulationRecord& rec, double t_s, const physics::coupling::CoupledModel& model,
                    physics::coupling::CoupledData& data, physics::multibody::Data& mbd,
                    const design::RobotSpec& robot, int outer_vertices, const StepMeasures& m);

/// Median of a series (0 when empty).
double median(std::vector<double> v);

}  // namespace skinbot::pipeline
