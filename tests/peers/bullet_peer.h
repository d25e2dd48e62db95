#pragma once
/// An independent peer simulation of a skinned skeleton in Bullet 3.24 (double precision), used
/// only by tests and benchmarks to compare against skinbot's own coupled step. Never linked into
/// the skinbot library.
///
/// What it simulates: the multibody::Model as a Featherstone btMultiBody (floating or fixed base,
/// revolute joints), a tetrahedral skin as a btSoftBody with Bullet's stable neo-Hookean force
/// (Smith et al. 2018) and gravity, the skin anchored to links at glue vertices
/// (btSoftBody::appendDeformableAnchor), and frictional contact of skin nodes with a static ground
/// box whose top face is the plane z = 0. Links carry tiny colliders that exist only to host the
/// anchors: they collide with nothing (neither the ground nor the skin).
///
/// Bullet headers are included only in bullet_peer.cpp (pimpl).
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"
#include "physics/multibody/model.h"

namespace skinbot::peers {

/// Settings of the Bullet peer. Units SI. The defaults are the configuration that ran in the
/// probes (tests/physics/bullet_peer_test.cpp prints the table): explicit elastic forces with
/// automatic substeps, contacts and anchors as projections, no Bullet damping. What failed:
///   - implicit with use_projection = false (Bullet's default) freezes: 3.24 never initializes
///     the KKT preconditioner on the implicit path, so the solve returns dv = 0 (a pendulum with
///     anchors blows up instead at E >= 1e6 Pa);
///   - implicit with use_projection = true blows up as soon as the skin touches the ground
///     (E = 1e5 ... 9e7 Pa at dt = 5 ms), with anchors on the two-link sleeve leg already at
///     E = 1e5 Pa, and on a one-link pendulum at 9e7 Pa even at dt = 0.5 ms;
///   - explicit without substeps blows up outside the CFL bound; Bullet damping >= dt / 2 hides
///     that for a free body, but anchored skin still gains energy (1e5 Pa at damping dt / 2,
///     1e7 Pa even at 10 dt): the "energy through anchors" of the first probe. That damping
///     also damps rigid rotation (see damping).
struct BulletPeerOptions {
  double dt_s = 0.005;  ///< time step of step() (s), > 0
  /// Bullet's implicit (backward Euler, Newton) instead of explicit elastic forces.
  bool implicit = false;
  /// Bullet steps per step() (each dt_s / substeps), >= 0; 0 = automatic: 1 if implicit, else
  /// enough to keep the explicit elastic update stable (bulletExplicitStableStep, a CFL bound from
  /// the smallest tet altitude and the pressure-wave speed; it grows as sqrt(E)).
  int substeps = 0;
  /// Constraint-solver sweeps per Bullet step over contacts and anchors (m_numIterations), >= 1.
  /// The sweeps stop early once |v_rel| of every anchor is below about 1e-4 m/s.
  int solver_iterations = 100;
  /// Newton iterations of the implicit solve (Bullet's default is 1), >= 1; unused if explicit.
  int newton_iterations = 1;
  /// Backtracking line search on the implicit Newton step (Bullet setLineSearch); unused if
  /// explicit.
  bool line_search = false;
  /// Krylov (CG/CR) iterations per linear solve (Bullet's default is 300), >= 1.
  int krylov_iterations = 300;
  /// Contacts and anchors as velocity projections in the momentum solve (Baraff-Witkin, CG) if
  /// true, or as Lagrange multipliers (conjugate residual, KKT preconditioner) if false.
  bool use_projection = true;
  double youngs_modulus_pa = 1e5;  ///< small-strain Young's modulus E (Pa), > 0
  double poisson_ratio = 0.45;     ///< small-strain Poisson ratio nu, in (-1, 0.5)
  double density_kg_m3 = 1100.0;   ///< skin density (kg/m³), > 0; lumped to nodes by tet volume
  /// Bullet's neo-Hookean damping coefficient (s), >= 0: damping Lamé parameters are this times
  /// the elastic ones, applied to sym(grad_X v) (stiffness-proportional Rayleigh damping). Bullet
  /// uses the material velocity gradient without removing rotation, so it also damps rigid
  /// rotation of a skin turned away from its rest orientation (a swinging leg loses energy);
  /// keep 0 unless the skin does not rotate. Any value > 0 also costs Krylov iterations.
  double damping = 0.0;
  double friction = 0.8;                 ///< Coulomb friction coefficient skin–ground, >= 0
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  ///< m/s², world frame; used for links and skin
  bool ground = true;                    ///< add the ground (top face at z = 0)
  /// Speculative contact distance of skin nodes (m), > 0 (Bullet's soft-body collision margin).
  double contact_margin_m = 0.002;
  /// Bullet split-impulse position correction for contacts (fraction per step, in (0, 1]).
  double contact_erp = 0.2;
};

/// What one step did. Energies are totals over links and skin, world frame, ground at z = 0.
struct BulletStepReport {
  double seconds = 0.0;  ///< wall-clock time of the step (s)
  /// Max over glue vertices of |x_node - p_W(anchor)| after the step (m). Bullet 3.24 snaps
  /// anchored nodes onto their anchor points at the end of each step, so this is round-off.
  double glue_drift_max_m = 0.0;
  /// Max over glue vertices and substeps of the anchor error Bullet's velocity solve left before
  /// that snap: |x_prev + h (v + v_split) - p_W(anchor)| (m). This is the honest constraint error.
  double glue_presnap_drift_max_m = 0.0;
  double penetration_max_m = 0.0;  ///< max(0, max over skin nodes of -z) (m)
  double kinetic_energy_j = 0.0;   ///< links (Bullet's velocities) + skin (lumped masses) (J)
  /// Gravity (links and skin, relative to z = 0) + skin elastic energy with Bullet's density,
  /// zero at rest shape (J).
  double potential_energy_j = 0.0;
  double elastic_energy_j = 0.0;    ///< the elastic part of potential_energy_j (J)
  double max_node_speed_mps = 0.0;  ///< max skin node speed after the step (m/s)
  bool finite = true;               ///< every position and velocity is finite
};

/// A skinned skeleton simulated by Bullet 3.24.
class BulletPeer {
 public:
  /// Builds the Bullet world.
  ///   model   kinematic tree (multibody/model.h); every link needs mass_kg > 0 and SPD inertia.
  ///           A fixed-base model's root frame is the world frame.
  ///   q0      nq() generalized coordinates (floating: p_WR (m), quaternion w,x,y,z, angles (rad)).
  ///           The system starts at rest.
  ///   skin    rest tetrahedral mesh in world coordinates at q0 (m), positively oriented tets,
  ///           every vertex in at least one tet.
  ///   glue    (skin vertex, link index) pairs: the vertex is anchored to that link at its rest
  ///           position; each vertex at most once.
  /// Throws skinbot::Error (kBadInput) naming the offending option, link, vertex or tet.
  BulletPeer(const physics::multibody::Model& model, const VecX& q0, const TetMesh& skin,
             const std::vector<std::pair<int, int>>& glue, const BulletPeerOptions& options);
  ~BulletPeer();
  BulletPeer(const BulletPeer&) = delete;
  BulletPeer& operator=(const BulletPeer&) = delete;

  /// Feed-forward joint torques tau (numJoints(), N·m) applied at every following step (added to
  /// the PD term of setJointTargets). Joints with torque_limit_nm = 0 are passive and get none;
  /// others are clamped to |tau| <= torque_limit_nm.
  void setJointTorques(const VecX& tau_nm);
  /// PD joint servo toward q_target (numJoints(), rad): tau = kp (q* - q) - kd qdot, evaluated at
  /// the start of every step. kp (N·m/rad) >= 0, kd (N·m·s/rad) >= 0.
  void setJointTargets(const VecX& q_target_rad, double kp, double kd);

  /// Advances one dt_s. After blewUp() it does nothing (the state stays as it was).
  void step();

  [[nodiscard]] const BulletStepReport& lastReport() const;
  /// Skin node positions (#V by 3, m, world) and velocities (#V by 3, m/s).
  [[nodiscard]] MatX3 skinPositions() const;
  [[nodiscard]] MatX3 skinVelocities() const;
  /// Joint angles (numJoints(), rad) and rates (rad/s) in skinbot's sign convention.
  [[nodiscard]] VecX jointAngles() const;
  [[nodiscard]] VecX jointRates() const;
  /// Generalized coordinates q (nq(), skinbot convention) of the current state.
  [[nodiscard]] VecX generalizedPositions() const;
  /// World pose of skinbot link frame L: rotation R_WL and origin p_WL (m).
  void linkPose(int link, Mat3* R_WL, Vec3* p_WL) const;
  /// True once any state became non-finite, a skin node moved > 10 m from its rest position, or a
  /// node or link point moved faster than 100 m/s (sticky).
  [[nodiscard]] bool blewUp() const;
  /// Why blewUp() turned true (empty while it has not), with the step index.
  [[nodiscard]] const std::string& blowUpReason() const;
  [[nodiscard]] double time() const;  ///< simulated time (s)
  [[nodiscard]] int numSkinNodes() const;
  /// Bullet steps taken per step() (options.substeps, or the automatic choice).
  [[nodiscard]] int substeps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skinbot::peers
