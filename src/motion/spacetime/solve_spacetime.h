#pragma once
/// One space-time solve (DESIGN.md "Space-time optimization"): builds the SpacetimeProblem,
/// runs Ipopt and decodes the plan frame by frame.
#include <string>
#include <utility>
#include <vector>

#include "core/types.h"
#include "motion/gait_plan.h"
#include "motion/ipopt_solver.h"
#include "motion/spacetime/spacetime_problem.h"
#include "physics/multibody/model.h"

namespace skinbot::motion {

struct SpacetimeSolveOptions {
  SpacetimeOptions problem;
  IpoptOptions ipopt = defaultIpopt();
  /// Ipopt settings for the space-time problem: 300 iterations, tol 1e-6, constraint
  /// violation 1e-7 (the root rows of the inverse dynamics are N and N·m).
  static IpoptOptions defaultIpopt() {
    IpoptOptions o;
    o.max_iter = 300;
    o.tol = 1e-6;
    o.constr_viol_tol = 1e-7;
    o.acceptable_tol = 1e-4;
    return o;
  }
};

/// The plan, per frame (N = plan.frames).
struct SpacetimeResult {
  std::vector<VecX> q;                      ///< N x nq configurations (root quaternion)
  std::vector<VecX> joint_torques;          ///< N x n motor torques (N·m); zero at both ends
  std::vector<Vec6> root_residual;          ///< N root rows of the inverse dynamics (N, N·m)
  std::vector<std::vector<Vec6>> wrenches;  ///< N x feet [f (N); tau (N·m)] at the sole centres, W
  std::vector<std::vector<Vec3>> p_WSole;   ///< N x feet sole centres (m, W)
  std::vector<Vec3> com;                    ///< N centres of mass (m, W)
  std::vector<Vec2> cop;                    ///< N COP (m, W xy); the COM projection without forces
  std::vector<double> cop_margin_m;         ///< N margin of the COP in the plan's support
                                            ///< polygon (m, > 0 inside; -inf without support)
  std::vector<std::pair<std::string, double>> objective_terms;  ///< weighted term values
  double objective = 0;
  int iterations = 0;
  double seconds = 0;             ///< whole solve (s)
  double ipopt_seconds = 0;       ///< Ipopt's time minus derivative evaluation (s)
  double derivative_seconds = 0;  ///< derivative evaluation (s)
  double max_constraint_violation = 0;
  double max_root_residual = 0;  ///< largest |root row| over interior frames (N, N·m)
  std::string status;            ///< Ipopt's status
  bool success = false;
  // For warm starts of a later round.
  VecX x;  ///< the solution in the problem's variables
  NlpMultipliers multipliers;
  std::vector<Mat3> R_ref;  ///< the reference orientations x was expressed against
};

/// Solves the space-time problem.
///   model    the skeleton (with the skin's static mass for the first call, see addSkinMass)
///   plan     the kinematic wish (frames, stance schedule, targets)
///   feet     one sole per plan foot (feetFromRobot / feetFromDesign)
///   q_rest   nq rest configuration for the initial guess (rest pose moved along the COM target)
///   inputs   follow targets, external link forces (x0 and R_ref are overwritten by `warm`)
///   warm     a previous result on the same plan and feet: its point, multipliers and references
/// Throws Error(kBadInput) for inconsistent inputs; an unconverged solve is reported in
/// `status` / `success`, not thrown.
SpacetimeResult solveSpacetime(const physics::multibody::Model& model, const GaitPlan& plan,
                               const std::vector<SpacetimeFoot>& feet, const VecX& q_rest,
                               const SpacetimeSolveOptions& options = {},
                               SpacetimeInputs inputs = {}, const SpacetimeResult* warm = nullptr);

}  // namespace skinbot::motion
