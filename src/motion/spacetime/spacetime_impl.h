#pragma once
/// Internals of SpacetimeProblem shared by its .cpp files (not a public header): the variable
/// layout, the frame-local derivative blocks and the residual / constraint groups.
#include <string>
#include <vector>

#include "core/types.h"
#include "motion/spacetime/spacetime_problem.h"

namespace skinbot::motion {

/// A value block with its dense Jacobian over a list of variable columns.
struct DerivBlock {
  std::vector<int> cols;  ///< global variable indices, ascending
  VecX value;             ///< rows
  MatX jac;               ///< rows x cols.size()
};

/// The residual and constraint families.
enum class GroupKind {
  // residuals
  kTorque,
  kSmooth,
  kCom,
  kEndEffector,
  kFollow,
  kOrientation,
  // constraints
  kGround,
  kNoSlide,
  kRoot,
  kCop,
  kFriction,
  kSpeed,
  kPeriodic,
  kComPolygon,
  kMotor,
};

const char* groupName(GroupKind kind);

/// One group of rows sharing a column set.
struct Group {
  GroupKind kind = GroupKind::kTorque;
  int frame = 0;
  int rows = 0;
  std::vector<int> cols;  ///< global variable indices, ascending
  std::vector<int> feet;  ///< the feet the rows concern (ground, no-slide, orientation, friction)
  double lower = 0, upper = 0;  ///< row bounds (constraints; all rows alike except speed)
  std::vector<int> joints;       ///< kMotor: the motor joints of the rows
  int first_row = 0;            ///< first row in g or r
  int first_nnz = 0;            ///< first Jacobian entry (constraints: in g's Jacobian)
  std::vector<int> hess_index;  ///< lower-triangle pairs (a >= b) -> Hessian entry
  /// Nonlinear constraints: partitioned SR1 estimate of sum_rows lambda_r d2g_r / dx2 over
  /// `cols`, and the point and Jacobian of its last update.
  MatX curvature;
  VecX x_prev;
  MatX jac_prev;
};

/// True for the constraint families whose curvature the SR1 update estimates.
bool isNonlinearConstraint(GroupKind kind);

struct SpacetimeProblem::Impl {
  Impl(const physics::multibody::Model& model, const GaitPlan& plan,
       std::vector<SpacetimeFoot> feet, const SpacetimeOptions& options, SpacetimeInputs inputs);

  // ---- fixed description ----
  physics::multibody::Model model;
  GaitPlan plan;
  std::vector<SpacetimeFoot> feet;
  SpacetimeOptions options;
  SpacetimeInputs inputs;
  int N = 0, n = 0, nx = 0, nvar = 0;
  double dt = 0;
  std::vector<int> frame_offset;                 ///< per frame: index of x_i
  std::vector<std::vector<int>> wrench_offset;   ///< [frame][foot] or -1
  std::vector<SupportPolygon> polygons;          ///< per frame
  std::vector<std::vector<char>> orient_active;  ///< [frame][foot]
  std::vector<Group> residual_groups, constraint_groups;
  int num_residuals = 0, num_constraints = 0, jac_nnz = 0;
  std::vector<int> hess_rows, hess_cols;

  // ---- caches at the last x ----
  VecX x_cached;
  bool have_cache = false;
  std::vector<DerivBlock> kin;     ///< per frame: [com (3), per foot sole (3) and normal (3)]
  std::vector<DerivBlock> dyn;     ///< per interior frame: [tau (nv), cop rows (edges)]
  std::vector<VecX> group_values;  ///< per residual group, then per constraint group
  std::vector<MatX> group_jacs;
  double derivative_s = 0;

  // ---- layout helpers ----
  [[nodiscard]] int frameOffset(int i) const { return frame_offset[i]; }
  [[nodiscard]] bool stance(int i, int k) const { return plan.feet[k].stance[i] != 0; }
  [[nodiscard]] bool interior(int i) const { return i > 0 && i < N - 1; }
  [[nodiscard]] Mat3 reference(int i) const;
  [[nodiscard]] std::vector<int> frameCols(int i) const;
  /// x_i-1, x_i, wrenches_i (stance feet in foot order), x_i+1: ascending (the layout is
  /// frame-major with each frame's wrenches after its x_i).
  [[nodiscard]] std::vector<int> stencilCols(int i) const;
  [[nodiscard]] std::vector<int> stanceFeet(int i) const;

  // ---- construction steps (spacetime_groups.cpp) ----
  void buildLayout();
  void buildGroups();
  void buildHessianStructure();

  // ---- evaluation (spacetime_frame_eval.cpp) ----
  void evaluateKinematics(const VecX& x, int i, DerivBlock& out) const;
  void evaluateDynamics(const VecX& x, int i, DerivBlock& out) const;
  /// Value and Jacobian of group g from the caches.
  void evaluateGroup(const Group& g, const VecX& x, VecX& value, MatX& jac) const;
  /// Refreshes every cache at x when it differs from the cached point (or `force`).
  void update(const VecX& x, bool force);
};

}  // namespace skinbot::motion
