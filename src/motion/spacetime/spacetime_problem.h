#pragma once
/// The space-time optimization of a gait (DESIGN.md, "Space-time optimization"; seed paper) as a
/// sparse NlpProblem, and its kinematic-only variant (the baseline).
///
/// Variables, frame-major. Per frame i (nx = 6 + n):
///   x_i = [p_WR (3, m, W), r_i (3, rad), theta (n, rad)],  R_WR,i = R_ref,i exp([r_i]x)
/// a rotation vector about a per-frame reference orientation (a minimal parametrization; the
/// references come from the plan's yaw or the previous solution, so r stays small). Then, per
/// interior frame i (1 .. N-2) and per foot scheduled in stance at i, a contact wrench at the
/// sole centre: [f (3, N, W), tau (3, N·m, W)].
/// Finite differences (dt = plan.timestep_s) give velocities and accelerations: central ones for
/// positions and joints; the angular velocity from w_+ = vee(asym(R_i^T R_i+1)) / dt and
/// w_- = -vee(asym(R_i^T R_i-1)) / dt in the root frame, w = (w_+ + w_-) / 2,
/// wdot = (w_+ - w_-) / dt.
///
/// Objective (least squares, f = sum of weight x |residual|^2 over frames):
///   a_t |tau_joints,i|^2  interior frames; inverse dynamics with the contact wrenches and the
///                         optional external link forces lambda_i
///   a_s |x_i+1 - 2 x_i + x_i-1|^2  interior frames (orientation: of r, references vary slowly)
///   a_c |COM_i - g_i|^2, a_e |p_sole,k,i - e_k,i|^2 (every foot, every frame)
///   a_f |x_i - xtilde_i|^2 when follow targets are given (off in the first call)
///   a_o |R_foot,k,i e_z - e_z|^2 in stance frames and swing frames within
///        orientation_window_s of a touch-down or lift-off (flat soles)
/// Constraints:
///   scheduled stance soles at z = 0; no sliding (x, y equal to the previous stance frame's);
///   root rows of the inverse dynamics = 0 (momentum, interior frames);
///   COP in the support polygon (the convex hull of the plan's stance sole outlines), as
///     n_e . (COP Fz) - b_e Fz <= 0 per edge, COP Fz written with the actual sole positions;
///   friction pyramid |f_x|, |f_y| <= mu / sqrt(2) f_z, f_z >= 0 (bound);
///   contact torque |tau_x|, |tau_y| <= r f_z, |tau_z| <= mu r f_z (r: the sole's radius);
///   joint limits (bounds); servo speed |theta_i+1 - theta_i| <= max_speed dt;
///   motor torques |tau_j| <= torque_limit_fraction U_j (interior frames, motor joints);
///   periodicity theta_N-1 = theta_0 when plan.periodic.
/// Kinematic-only mode (Megaro et al. 2015 baseline): no wrench variables, no a_t term, no
/// dynamics rows; instead the COM's ground projection stays in the support polygon.
///
/// Derivatives: exact, by forward-mode automatic differentiation of frame-local blocks
/// (kinematics over x_i, dynamics over the stencil x_i-1, x_i, x_i+1, wrenches_i), assembled
/// sparse. Hessian: Gauss-Newton of the least-squares objective, 2 sigma J_r^T J_r, with the
/// constraints' curvature left out by default (positive semi-definite; Ipopt's inertia
/// correction regularizes it). Optionally (options.constraint_curvature) the positive part of
/// a partitioned SR1 quasi-Newton estimate of sum lambda_j d2g_j/dx2 per nonlinear constraint
/// block (Griewank-Toint) is added, updated at every hessianValues call from the change of
/// J_block^T lambda (zero at first, so the first iteration is pure Gauss-Newton).
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"
#include "motion/gait_plan.h"
#include "motion/nlp_problem.h"
#include "motion/spacetime/support_polygon.h"
#include "physics/multibody/external_forces.h"
#include "motion/motion_spec.h"
#include "physics/multibody/model.h"

namespace skinbot::motion {

/// Objective weights: motion::SpacetimeWeights (motion_spec.h, [planner.spacetime_weights]).

/// One foot of the problem: where its sole is and how big.
struct SpacetimeFoot {
  int link = -1;                ///< model link carrying the sole (the leg's last link)
  Vec3 p_LSole = Vec3::Zero();  ///< sole centre in the link frame (m)
  double radius_m = 0.02;       ///< sole circumradius (m, > 0): contact-torque bound
  /// Sole outline around the sole centre (m, W xy offsets, >= 3 points) for the support
  /// polygon; empty = a circle of radius_m (8 points).
  std::vector<Vec2> outline_m;
};

struct SpacetimeOptions {
  SpacetimeWeights weights;
  double friction = 0.8;               ///< mu, (0, 2]
  double max_speed_rad_s = 7.5;        ///< servo speed limit (rad/s, > 0)
  double orientation_window_s = 0.06;  ///< a_o acts this long (s, >= 0) around switches
  double cop_inset_m = 0.0;            ///< support polygon shrunk by this (m, >= 0)
  bool kinematic_only = false;         ///< the baseline: no dynamics, no wrenches
  /// Motor torque limits as constraints: |tau_j| <= torque_limit_fraction x U_j on every
  /// interior frame for every joint with a limit (model links' torque_limit_nm > 0); the joint
  /// torques are the inverse dynamics with the contact wrenches and the external link forces
  /// (the skin's, from the last pass). In (0, 1]; 0 = no torque constraints.
  double torque_limit_fraction = 1.0;
  /// Add a partitioned SR1 estimate of the nonlinear constraints' curvature (per frame block,
  /// from the change of J_block^T lambda between Hessian evaluations) to the Gauss-Newton
  /// Hessian (only its positive part: an indefinite estimate makes Ipopt regularize heavily);
  /// false = pure Gauss-Newton. Measured on 26-frame plans: beetle trot 39 iterations instead
  /// of 70, but the lizard walk no longer converges in 300; so off by default.
  bool constraint_curvature = false;
};

/// What changes between rounds (all optional).
struct SpacetimeInputs {
  std::vector<Mat3> R_ref;   ///< #frames reference orientations; empty = Rz(plan.yaw_rad[i])
  std::vector<VecX> follow;  ///< #frames targets xtilde_i (nx); empty = no follow term
  /// #frames, each empty or one LinkWrench per model link: external link forces lambda_i
  /// (e.g. the skin's coupling forces); empty = none.
  std::vector<std::vector<physics::multibody::LinkWrench>> external;
  VecX x0;  ///< starting point (numVariables); empty = initialGuess()
};

/// Per-frame quantities decoded from a point x.
struct SpacetimeFrame {
  VecX q;                     ///< nq: model configuration (root quaternion w, x, y, z)
  VecX tau;                   ///< nv: inverse dynamics (interior frames; else empty)
  Vec3 com = Vec3::Zero();    ///< m, W
  std::vector<Vec3> p_WSole;  ///< #feet sole centres (m, W)
  std::vector<Vec6> wrench;   ///< #feet [f; tau] (zero when not a variable)
  Vec2 cop = Vec2::Zero();    ///< COP (m, W xy); valid when total f_z > 0
  double total_fz = 0;        ///< N
};

class SpacetimeProblem final : public NlpProblem {
 public:
  /// Throws Error(kBadInput) naming what is wrong: plan sizes, a foot link out of range, bad
  /// options, inputs with the wrong number of frames or sizes, a stencil too large for the AD.
  SpacetimeProblem(const physics::multibody::Model& model, const GaitPlan& plan,
                   std::vector<SpacetimeFoot> feet, const SpacetimeOptions& options,
                   SpacetimeInputs inputs = {});
  ~SpacetimeProblem() override;

  // ---- layout ----
  [[nodiscard]] int frames() const;
  [[nodiscard]] int frameSize() const;                        ///< nx = 6 + n
  [[nodiscard]] int frameOffset(int frame) const;             ///< index of x_frame in x
  [[nodiscard]] int wrenchOffset(int frame, int foot) const;  ///< -1 when not a variable
  [[nodiscard]] int numVariables() const;
  [[nodiscard]] const SupportPolygon& supportPolygon(int frame) const;
  /// The default start: the rest pose moved along the COM target (root at
  /// q_rest root + g_i - COM_rest, reference orientation, rest joints) and the weight shared by
  /// the stance feet. `q_rest` is nq with the root at the rest position.
  [[nodiscard]] VecX initialGuess(const VecX& q_rest) const;

  // ---- evaluation helpers ----
  /// Frame i decoded at x.
  [[nodiscard]] SpacetimeFrame frame(const VecX& x, int i) const;
  /// Each objective term's value at x: "torque", "smooth", "com", "end_effector", "follow",
  /// "orientation" (weighted).
  [[nodiscard]] std::vector<std::pair<std::string, double>> objectiveTerms(const VecX& x);
  /// Rows of g: the name of the constraint family of row j (for reports and tests).
  [[nodiscard]] std::string constraintName(int row) const;
  /// Residual vector r (objective = |r|^2) and its sparse Jacobian as triplets, at x.
  void residuals(const VecX& x, VecX& r, std::vector<int>& rows, std::vector<int>& cols,
                 std::vector<double>& values);

  // ---- NlpProblem ----
  [[nodiscard]] NlpSizes sizes() const override;
  void bounds(Eigen::Ref<VecX> x_l, Eigen::Ref<VecX> x_u, Eigen::Ref<VecX> g_l,
              Eigen::Ref<VecX> g_u) const override;
  void initialPoint(Eigen::Ref<VecX> x0) const override;
  bool objective(const Eigen::Ref<const VecX>& x, bool new_x, double& f) override;
  bool gradient(const Eigen::Ref<const VecX>& x, bool new_x, Eigen::Ref<VecX> grad) override;
  bool constraints(const Eigen::Ref<const VecX>& x, bool new_x, Eigen::Ref<VecX> g) override;
  void jacobianStructure(std::vector<int>& rows, std::vector<int>& cols) const override;
  bool jacobianValues(const Eigen::Ref<const VecX>& x, bool new_x,
                      Eigen::Ref<VecX> values) override;
  void hessianStructure(std::vector<int>& rows, std::vector<int>& cols) const override;
  bool hessianValues(const Eigen::Ref<const VecX>& x, bool new_x, double sigma_f,
                     const Eigen::Ref<const VecX>& lambda, Eigen::Ref<VecX> values) override;

  /// Seconds spent in derivative evaluation (AD blocks, their assembly and the Gauss-Newton
  /// Hessian) since construction.
  [[nodiscard]] double derivativeSeconds() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace skinbot::motion
