#pragma once
// The walking beetle of the speed work (issue 12): the beetle's designed skin at a given vertex
// count, servo-driven through a scripted trot (diagonal leg pairs; shoulders swing sinusoidally,
// the swing pair's knees bend the way that lifts the ankle), so feet lift off and touch down.
// Shared by tests/bench/bench_walk.cpp (BM_CoupledStep_beetleWalk_skinbot) and the accuracy
// accuracy tests of the fast paths (tests/physics/coupling/coupled_newton_test.cpp,
// coupled_pcg_test.cpp).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "design/design_robot.h"
#include "design/robot_spec.h"
#include "design/to_coupled_model.h"
#include "physics/coupling/coupled_step.h"
#include "physics/multibody/data.h"
#include "physics/multibody/forward_kinematics.h"

namespace skinbot::test {
namespace cp = skinbot::physics::coupling;

struct BeetleWalk {
  design::DesignedRobot design;
  cp::CoupledModel model;
  VecX q0;
  VecX rest_angles;                 ///< nj (rad)
  std::vector<double> swing_phase;  ///< per joint: 0 or pi (trot pair), -1 if not a leg joint
  std::vector<int> kind;            ///< per joint: 0 shoulder, 1 knee, 2 other
  std::vector<double> lift_sign;    ///< per joint: +1 / -1 (knee bend that raises the ankle)
  double period_s = 0.4;            ///< gait period (s)
  double shoulder_amp_rad = 0.25;   ///< shoulder swing amplitude (rad)
  double knee_amp_rad = 0.35;       ///< knee lift in swing (rad)
  double ramp_s = 0.1;              ///< amplitude ramp-in (s)
};

/// The beetle at `vertices` skin vertices (E override `youngs_pa` if > 0) with its gait.
inline BeetleWalk makeBeetleWalk(int vertices, double youngs_pa = 0) {
  BeetleWalk b;
  design::DesignOptions o;
  o.skin_vertices = vertices;
  o.skeletal_line = false;
  o.fabrication = false;
  b.design = design::designRobot(design::loadRobot(std::filesystem::path(SKINBOT_SOURCE_DIR) /
                                                   "robots" / "beetle" / "robot.toml"),
                                 o);
  design::CoupledModelOptions mo;
  if (youngs_pa > 0) mo.youngs_modulus_pa = youngs_pa;
  b.model = design::toCoupledModel(b.design, mo);
  b.q0 = design::restConfiguration(b.design.robot);
  const int nj = b.model.skeleton.numJoints();
  b.rest_angles = b.q0.tail(nj);
  b.swing_phase.assign(static_cast<size_t>(nj), -1.0);
  b.kind.assign(static_cast<size_t>(nj), 2);
  b.lift_sign.assign(static_cast<size_t>(nj), 1.0);
  const auto& links = b.design.robot.links;
  physics::multibody::Data mbd(b.model.skeleton);
  for (int j = 0; j < nj; ++j) {
    const auto& l = links[static_cast<size_t>(j + 1)];
    if (l.kind != "leg") continue;
    const bool front = l.leg.find("front") != std::string::npos;
    const bool left = l.leg.find("left") != std::string::npos;
    b.swing_phase[static_cast<size_t>(j)] = (front == left) ? 0.0 : M_PI;
    b.kind[static_cast<size_t>(j)] = l.joint_kind == "shoulder" ? 0
                                     : l.joint_kind == "knee"   ? 1
                                                                : 2;
    if (b.kind[static_cast<size_t>(j)] != 1) continue;
    // The child link of this knee (its origin is the next joint): which bend raises it?
    int child = -1;
    for (size_t c = 0; c < links.size(); ++c)
      if (links[c].parent == j + 1) child = static_cast<int>(c);
    if (child < 0) continue;
    double z[2];
    for (int s = 0; s < 2; ++s) {
      VecX q = b.q0;
      q[7 + j] += s == 0 ? 0.2 : -0.2;
      physics::multibody::forwardKinematics(b.model.skeleton, mbd, q);
      z[s] = mbd.p_WL[static_cast<size_t>(child)].z();
    }
    b.lift_sign[static_cast<size_t>(j)] = z[0] > z[1] ? 1.0 : -1.0;
  }
  return b;
}

/// Servo targets (nj, rad) of the gait at time t (s).
inline VecX walkTargets(const BeetleWalk& b, double t) {
  VecX tgt = b.rest_angles;
  const double u = std::clamp(t / b.ramp_s, 0.0, 1.0), ramp = u * u * (3 - 2 * u);
  for (int j = 0; j < tgt.size(); ++j) {
    const double ph = b.swing_phase[static_cast<size_t>(j)];
    if (ph < 0) continue;
    const double a = 2 * M_PI * t / b.period_s + ph;
    if (b.kind[static_cast<size_t>(j)] == 0)
      tgt[j] += ramp * b.shoulder_amp_rad * std::sin(a);
    else if (b.kind[static_cast<size_t>(j)] == 1)
      tgt[j] +=
          ramp * b.lift_sign[static_cast<size_t>(j)] * b.knee_amp_rad * std::max(0.0, std::cos(a));
  }
  return tgt;
}

/// The servo actuation of step `step` (targets at the end of the step).
inline cp::Actuation walkActuation(const BeetleWalk& b, int step) {
  cp::Actuation act;
  act.drive.assign(static_cast<size_t>(b.model.skeleton.numJoints()), cp::JointDrive::kServo);
  act.target_rad = walkTargets(b, (step + 1) * b.model.timestep_s);
  return act;
}

/// One recorded state of a walk, for comparing two runs.
struct WalkSample {
  Vec3 root;    ///< root position (m)
  VecX joints;  ///< joint angles (rad)
  VecX skin;    ///< skin positions (m)
};

/// Largest differences between two runs, over every sample.
struct WalkDifference {
  double root_m = 0, joint_rad = 0, skin_m = 0;
};

inline WalkDifference compareWalks(const std::vector<WalkSample>& a,
                                   const std::vector<WalkSample>& b) {
  WalkDifference d;
  const size_t n = std::min(a.size(), b.size());
  for (size_t i = 0; i < n; ++i) {
    d.root_m = std::max(d.root_m, (a[i].root - b[i].root).norm());
    d.joint_rad = std::max(d.joint_rad, (a[i].joints - b[i].joints).cwiseAbs().maxCoeff());
    const VecX dx = a[i].skin - b[i].skin;
    for (int v = 0; v < dx.size() / 3; ++v)
      d.skin_m = std::max(d.skin_m, dx.segment<3>(3 * v).norm());
  }
  return d;
}

/// Sums of the step reports of a walk (walkFor).
struct WalkCounts {
  int factorizations = 0, newton_iterations = 0, unconverged_steps = 0;
  int cg_iterations = 0, pcg_directions = 0, pcg_abandoned = 0;
};

/// The walk's states for `steps` steps from rest with the solver `so` and the motion checks'
/// Newton budget (motion/track_plan.cpp: 8 iterations); its counts added to `counts` if given.
inline std::vector<WalkSample> walkFor(const BeetleWalk& b, int steps,
                                       const cp::CoupledSolverOptions& so,
                                       WalkCounts* counts = nullptr) {
  physics::fem::NewtonOptions newton;
  newton.max_iterations = 8;
  cp::CoupledData d(b.model, b.q0);
  std::vector<WalkSample> out;
  const int nj = b.model.skeleton.numJoints();
  for (int s = 0; s < steps; ++s) {
    const cp::CoupledStepReport r = cp::coupledStep(b.model, d, walkActuation(b, s), newton, so);
    if (counts) {
      counts->factorizations += r.factorizations;
      counts->newton_iterations += r.newton_iterations;
      if (!(r.newton_converged && r.contact_converged)) ++counts->unconverged_steps;
      counts->cg_iterations += r.cg_iterations;
      counts->pcg_directions += r.pcg_directions;
      counts->pcg_abandoned += r.pcg_abandoned;
    }
    out.push_back({d.q.head<3>(), d.q.tail(nj), d.fem.x});
  }
  return out;
}

}  // namespace skinbot::test
