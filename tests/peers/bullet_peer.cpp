#include "peers/bullet_peer.h"

// Bullet is built with BT_USE_DOUBLE_PRECISION (set by CMake for this target only).
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletSoftBody/btDeformableBodySolver.h>
#include <BulletSoftBody/btDeformableGravityForce.h>
#include <BulletSoftBody/btDeformableMultiBodyConstraintSolver.h>
#include <BulletSoftBody/btDeformableMultiBodyDynamicsWorld.h>
#include <BulletSoftBody/btDeformableNeoHookeanForce.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "peers/bullet_peer_inputs.h"

static_assert(sizeof(btScalar) == sizeof(double),
              "bullet_peer must be compiled with BT_USE_DOUBLE_PRECISION against the -float64 "
              "Bullet libraries");

namespace skinbot::peers {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kBlowUpDistanceM = 10.0;  // node displacement from rest that counts as blow-up
constexpr double kBlowUpSpeedMps = 100.0;  // node or link speed that counts as blow-up
// Collision filter groups: the ground collides with the skin; link colliders collide with nothing.
constexpr int kGroupGround = 1;
constexpr int kGroupLinks = 2;
constexpr int kGroupSkin = 4;
// Half extents of the ground box (m); its top face is one contact margin below z = 0.
constexpr double kGroundHalfXY = 50.0;
constexpr double kGroundHalfZ = 0.5;
// Radius of the tiny per-link collider that hosts anchors (m).
constexpr double kAnchorColliderRadius = 0.005;

btVector3 toBt(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 toEigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
Mat3 toEigen(const btMatrix3x3& m) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  return r;
}
/// Quaternion of rotation matrix R (Bullet's x, y, z, w order).
btQuaternion quatOf(const Mat3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  return {q.x(), q.y(), q.z(), q.w()};
}

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// btDeformableBodySolver keeps its Newton and Krylov iteration limits protected; this subclass
/// only exposes them.
class PeerDeformableSolver : public btDeformableBodySolver {
 public:
  void setIterationLimits(int newton, int krylov) {
    m_maxNewtonIterations = newton;
    m_cg.m_maxIterations = krylov;
    m_cr.m_maxIterations = krylov;
  }
};

}  // namespace

struct BulletPeer::Impl {
  physics::multibody::Model model;
  BulletPeerOptions opt;
  int n_joints = 0;
  // Principal inertia frame B of each skinbot link L (Bullet's link frame): R_LB, p_LB (= COM).
  std::vector<Mat3> R_LB;
  std::vector<Vec3> p_LB;

  // Bullet objects, declared in construction order (destroyed in reverse).
  std::unique_ptr<btSoftBodyRigidBodyCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<PeerDeformableSolver> deformable_solver;
  std::unique_ptr<btDeformableMultiBodyConstraintSolver> constraint_solver;
  std::unique_ptr<btDeformableMultiBodyDynamicsWorld> world;
  std::unique_ptr<btCollisionShape> anchor_shape;
  std::unique_ptr<btCollisionShape> ground_shape;
  std::unique_ptr<btMultiBody> mb;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;  // skinbot link index
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  std::unique_ptr<btRigidBody> ground;
  std::unique_ptr<btSoftBody> skin;
  std::unique_ptr<btDeformableNeoHookeanForce> neo_hookean;
  std::unique_ptr<btDeformableGravityForce> skin_gravity;

  // Skin data for reports.
  MatX3 rest;
  MatX4i tets;
  std::vector<Mat3> Dm_inv;
  std::vector<double> tet_volume;
  VecX node_mass;
  BulletSnhParameters snh;
  std::vector<int> glue_node, glue_bullet_link;
  std::vector<btVector3> glue_local;  // anchor point in Bullet's link (COM principal) frame
  MatX3 x_prev;

  // Actuation.
  VecX tau_ff, q_target;
  double kp = 0, kd = 0;
  bool has_targets = false;

  int substeps = 1;  // Bullet steps per step()

  BulletStepReport report;
  bool blown = false;
  std::string reason;
  double t = 0;
  long steps = 0;

  ~Impl() {
    if (!world) return;
    if (skin) world->removeSoftBody(skin.get());
    if (ground) world->removeRigidBody(ground.get());
    for (auto& c : limits) world->removeMultiBodyConstraint(c.get());
    for (auto& c : colliders)
      if (c) world->removeCollisionObject(c.get());
    if (mb) world->removeMultiBody(mb.get());
  }

  void buildMultiBody(const VecX& q0);
  void buildSkin(const TetMesh& skin_mesh, const std::vector<std::pair<int, int>>& glue);
  void updateReport(double seconds, double presnap);
  void applyJointTorques();
  [[nodiscard]] double presnapDrift(double h) const;
  /// Cheap per-substep check: a node faster than the blow-up speed, or non-finite.
  [[nodiscard]] bool runaway() const;
  [[nodiscard]] btMultiBodyLinkCollider* collider(int link) const {
    return colliders[static_cast<size_t>(link)].get();
  }
};

void BulletPeer::Impl::buildMultiBody(const VecX& q0) {
  const int nl = model.numLinks();
  R_LB.resize(static_cast<size_t>(nl));
  p_LB.resize(static_cast<size_t>(nl));
  std::vector<btVector3> inertia_diag(static_cast<size_t>(nl));
  for (int i = 0; i < nl; ++i) {
    const auto& l = model.links[static_cast<size_t>(i)];
    Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (l.I_Com_L + l.I_Com_L.transpose()));
    Mat3 R = es.eigenvectors();
    if (R.determinant() < 0) R.col(2) *= -1.0;
    R_LB[static_cast<size_t>(i)] = R;
    p_LB[static_cast<size_t>(i)] = l.p_LCom;
    inertia_diag[static_cast<size_t>(i)] = toBt(es.eigenvalues());
  }

  const auto& root = model.links[0];
  mb = std::make_unique<btMultiBody>(nl - 1, root.mass_kg, inertia_diag[0], !model.floating_base,
                                     /*canSleep=*/false);
  Mat3 R_WR = Mat3::Identity();
  Vec3 p_WR = Vec3::Zero();
  if (model.floating_base) {
    p_WR = q0.head<3>();
    Eigen::Quaterniond quat(q0[3], q0[4], q0[5], q0[6]);
    R_WR = quat.normalized().toRotationMatrix();
  }
  const Mat3 R_WB0 = R_WR * R_LB[0];
  mb->setBasePos(toBt(p_WR + R_WR * p_LB[0]));
  mb->setWorldToBaseRot(quatOf(R_WB0).inverse());

  for (int i = 1; i < nl; ++i) {
    const auto& l = model.links[static_cast<size_t>(i)];
    const int p = l.parent;
    const Mat3& R_PBp = R_LB[static_cast<size_t>(p)];
    const Mat3& R_LBi = R_LB[static_cast<size_t>(i)];
    const Mat3 R_BpB = R_PBp.transpose() * l.R_PJ * R_LBi;  // at zero joint angle
    const Vec3 axis_B = R_LBi.transpose() * l.axis_J.normalized();
    const Vec3 parent_com_to_pivot = R_PBp.transpose() * (l.p_PJ - p_LB[static_cast<size_t>(p)]);
    const Vec3 pivot_to_com = R_LBi.transpose() * l.p_LCom;
    mb->setupRevolute(i - 1, l.mass_kg, inertia_diag[static_cast<size_t>(i)], p - 1,
                      quatOf(R_BpB.transpose()), toBt(axis_B), toBt(parent_com_to_pivot),
                      toBt(pivot_to_com), /*disableParentCollision=*/true);
  }
  mb->finalizeMultiDof();
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setUseGyroTerm(true);
  mb->setCanSleep(false);
  mb->setHasSelfCollision(false);
  world->addMultiBody(mb.get());
  for (int j = 0; j < n_joints; ++j) mb->setJointPos(j, q0[model.jointQIndex(j)]);

  // One tiny collider per link: it only hosts anchors and collides with nothing.
  anchor_shape = std::make_unique<btSphereShape>(kAnchorColliderRadius);
  colliders.resize(static_cast<size_t>(nl));
  for (int i = 0; i < nl; ++i) {
    auto c = std::make_unique<btMultiBodyLinkCollider>(mb.get(), i - 1);
    c->setCollisionShape(anchor_shape.get());
    world->addCollisionObject(c.get(), kGroupLinks, 0);
    if (i == 0)
      mb->setBaseCollider(c.get());
    else
      mb->getLink(i - 1).m_collider = c.get();
    colliders[static_cast<size_t>(i)] = std::move(c);
  }
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  world_to_local.resize(nl);
  local_origin.resize(nl);
  mb->forwardKinematics(world_to_local, local_origin);
  mb->updateCollisionObjectWorldTransforms(world_to_local, local_origin);

  // Joint limits only where the model limits the range to less than a full turn.
  for (int j = 0; j < n_joints; ++j) {
    const auto& l = model.links[static_cast<size_t>(j + 1)];
    if (l.lower_rad > -kPi + 1e-9 || l.upper_rad < kPi - 1e-9) {
      limits.push_back(
          std::make_unique<btMultiBodyJointLimitConstraint>(mb.get(), j, l.lower_rad, l.upper_rad));
      world->addMultiBodyConstraint(limits.back().get());
    }
  }
}

void BulletPeer::Impl::buildSkin(const TetMesh& mesh,
                                 const std::vector<std::pair<int, int>>& glue) {
  // Inputs were validated (bullet_peer_inputs.h): indices in range, positive tets, no loose
  // vertices, glue well formed.
  const int nv = mesh.numVertices();
  const int nt = mesh.numTets();
  rest = mesh.V;
  tets = mesh.T;
  node_mass = VecX::Zero(nv);
  Dm_inv.resize(static_cast<size_t>(nt));
  tet_volume.resize(static_cast<size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    Mat3 Dm;
    for (int k = 0; k < 3; ++k)
      Dm.col(k) = (rest.row(tets(t, k + 1)) - rest.row(tets(t, 0))).transpose();
    const double vol = Dm.determinant() / 6.0;
    Dm_inv[static_cast<size_t>(t)] = Dm.inverse();
    tet_volume[static_cast<size_t>(t)] = vol;
    for (int k = 0; k < 4; ++k) node_mass[tets(t, k)] += opt.density_kg_m3 * vol / 4.0;
  }
  snh = bulletSnhParameters(opt.youngs_modulus_pa, opt.poisson_ratio);

  std::vector<btVector3> x(static_cast<size_t>(nv));
  std::vector<btScalar> m(static_cast<size_t>(nv));
  for (int v = 0; v < nv; ++v) {
    x[static_cast<size_t>(v)] = toBt(rest.row(v).transpose());
    m[static_cast<size_t>(v)] = node_mass[v];
  }
  skin = std::make_unique<btSoftBody>(&world->getWorldInfo(), nv, x.data(), m.data());
  for (int t = 0; t < nt; ++t) skin->appendTetra(tets(t, 0), tets(t, 1), tets(t, 2), tets(t, 3));
  // Tet edges as (force-free) links: Bullet builds its node bounding-volume tree bottom-up from
  // link adjacency and never finishes without them. Deduplicated here because Bullet's own check
  // is linear per link.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(static_cast<size_t>(6 * nt));
  for (int t = 0; t < nt; ++t)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        edges.emplace_back(std::min(tets(t, a), tets(t, b)), std::max(tets(t, a), tets(t, b)));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& [a, b] : edges) skin->appendLink(a, b, nullptr, false);
  skin->initializeDmInverse();
  skin->m_tetraScratches.resize(nt);
  skin->m_tetraScratchesTn.resize(nt);
  btSoftBodyHelpers::generateBoundaryFaces(skin.get());

  skin->getCollisionShape()->setMargin(opt.contact_margin_m);
  skin->m_cfg.kKHR = 1.0;  // full contact hardness against static/kinematic objects (the ground)
  skin->m_cfg.kCHR = 1.0;  // ... and against dynamic ones
  skin->m_cfg.kDF = 1.0;   // contact friction = kDF * ground friction = options.friction
  skin->m_cfg.kDP = 0.0;   // no extra velocity damping
  skin->m_cfg.drag = 0.0;
  // Rigid-vs-deformable contact by signed distance (SDF_RD); in 3.24 node contacts also need
  // SDF_RDN (without it nothing touches the ground). Soft-soft vertex-face handling (VF_DD) is on
  // as in Bullet's deformable demos, but self-collision stays off.
  skin->m_cfg.collisions = btSoftBody::fCollision::SDF_RD | btSoftBody::fCollision::SDF_RDN |
                           btSoftBody::fCollision::VF_DD;
  skin->setSelfCollision(false);
  skin->m_sleepingThreshold = 0;
  skin->setActivationState(DISABLE_DEACTIVATION);
  world->addSoftBody(skin.get(), kGroupSkin, kGroupGround);

  neo_hookean = std::make_unique<btDeformableNeoHookeanForce>(snh.mu, snh.lambda, opt.damping);
  world->addForce(skin.get(), neo_hookean.get());
  skin_gravity = std::make_unique<btDeformableGravityForce>(toBt(opt.gravity));
  world->addForce(skin.get(), skin_gravity.get());

  // Anchors.
  for (const auto& [v, link] : glue) {
    btMultiBodyLinkCollider* c = collider(link);
    skin->appendDeformableAnchor(v, c);
    glue_node.push_back(v);
    glue_bullet_link.push_back(link - 1);
    glue_local.push_back(c->getWorldTransform().invXform(x[static_cast<size_t>(v)]));
  }
}

BulletPeer::BulletPeer(const physics::multibody::Model& model, const VecX& q0, const TetMesh& skin,
                       const std::vector<std::pair<int, int>>& glue,
                       const BulletPeerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validateBulletPeerInputs(model, q0, skin, glue, options);
  Impl& m = *impl_;
  m.model = model;
  m.opt = options;
  m.n_joints = model.numJoints();
  m.tau_ff = VecX::Zero(m.n_joints);
  m.q_target = VecX::Zero(m.n_joints);

  m.config = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
  m.dispatcher = std::make_unique<btCollisionDispatcher>(m.config.get());
  m.broadphase = std::make_unique<btDbvtBroadphase>();
  m.deformable_solver = std::make_unique<PeerDeformableSolver>();
  m.deformable_solver->setIterationLimits(options.newton_iterations, options.krylov_iterations);
  m.constraint_solver = std::make_unique<btDeformableMultiBodyConstraintSolver>();
  m.constraint_solver->setDeformableSolver(m.deformable_solver.get());
  m.world = std::make_unique<btDeformableMultiBodyDynamicsWorld>(
      m.dispatcher.get(), m.broadphase.get(), m.constraint_solver.get(), m.config.get(),
      m.deformable_solver.get());
  m.world->setGravity(toBt(options.gravity));
  btSoftBodyWorldInfo& wi = m.world->getWorldInfo();
  wi.m_gravity = toBt(options.gravity);
  wi.air_density = 0;
  wi.water_density = 0;
  wi.m_sparsesdf.setDefaultVoxelsz(0.005);
  wi.m_sparsesdf.Reset();
  m.world->setImplicit(options.implicit);
  m.world->setLineSearch(options.line_search);
  m.world->setUseProjection(options.use_projection);
  btContactSolverInfo& si = m.world->getSolverInfo();
  si.m_numIterations = options.solver_iterations;
  si.m_deformable_erp = options.contact_erp;
  si.m_deformable_cfm = 0.0;
  si.m_deformable_maxErrorReduction = 1.0;  // m/s: cap of the split-impulse correction speed
  si.m_splitImpulse = true;                 // contact position correction without added momentum
  // The anchor residual is |v_rel|^4 and the contact residual (dn)^2 (SI, squared speeds): a tiny
  // threshold makes every sweep count instead of stopping at |v_rel| ~ 0.2 m/s.
  si.m_leastSquaresResidualThreshold = 1e-16;

  if (options.ground) {
    m.ground_shape =
        std::make_unique<btBoxShape>(btVector3(kGroundHalfXY, kGroundHalfXY, kGroundHalfZ));
    btTransform tr;
    tr.setIdentity();
    // Bullet keeps skin nodes one contact margin away from rigid surfaces, so the box top sits
    // that margin below z = 0 and nodes come to rest on the plane z = 0.
    tr.setOrigin(btVector3(0, 0, -kGroundHalfZ - options.contact_margin_m));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, m.ground_shape.get(),
                                                  btVector3(0, 0, 0));
    info.m_startWorldTransform = tr;
    info.m_friction = options.friction;
    m.ground = std::make_unique<btRigidBody>(info);
    m.world->addRigidBody(m.ground.get(), kGroupGround, kGroupSkin);
  }
  m.buildMultiBody(q0);
  m.buildSkin(skin, glue);
  m.x_prev = m.rest;
  if (options.substeps > 0) {
    m.substeps = options.substeps;
  } else if (!options.implicit) {
    // Enough Bullet steps to keep the explicit elastic update stable.
    const double h = bulletExplicitStableStep(skin, options);
    m.substeps = std::max(1, static_cast<int>(std::ceil(options.dt_s / h - 1e-9)));
  }
  m.updateReport(0.0, 0.0);
}

BulletPeer::~BulletPeer() = default;

void BulletPeer::setJointTorques(const VecX& tau_nm) {
  if (tau_nm.size() != impl_->n_joints || !tau_nm.allFinite())
    throwBadInput("BulletPeer::setJointTorques: expected " + std::to_string(impl_->n_joints) +
                  " finite torques, got " + std::to_string(tau_nm.size()));
  impl_->tau_ff = tau_nm;
}

void BulletPeer::setJointTargets(const VecX& q_target_rad, double kp, double kd) {
  if (q_target_rad.size() != impl_->n_joints || !q_target_rad.allFinite())
    throwBadInput("BulletPeer::setJointTargets: expected " + std::to_string(impl_->n_joints) +
                  " finite targets, got " + std::to_string(q_target_rad.size()));
  if (!(kp >= 0) || !(kd >= 0))
    throwBadInput("BulletPeer::setJointTargets: gains kp = " + str(kp) + ", kd = " + str(kd) +
                  ": expected >= 0");
  impl_->q_target = q_target_rad;
  impl_->kp = kp;
  impl_->kd = kd;
  impl_->has_targets = true;
}

void BulletPeer::step() {
  Impl& m = *impl_;
  if (m.blown) return;
  const auto start = std::chrono::steady_clock::now();
  const double h = m.opt.dt_s / m.substeps;
  double presnap = 0;
  for (int sub = 0; sub < m.substeps; ++sub) {
    for (int v = 0; v < m.skin->m_nodes.size(); ++v)
      m.x_prev.row(v) = toEigen(m.skin->m_nodes[v].m_x);
    m.applyJointTorques();
    // maxSubSteps = 0: exactly one internal Bullet step of h (no interpolation).
    m.world->stepSimulation(h, 0);
    presnap = std::max(presnap, m.presnapDrift(h));
    if (!(presnap < kBlowUpDistanceM) || m.runaway()) break;  // updateReport says why
  }
  m.t += m.opt.dt_s;
  ++m.steps;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m.updateReport(seconds, presnap);
}

void BulletPeer::Impl::applyJointTorques() {
  for (int j = 0; j < n_joints; ++j) {
    const auto& l = model.links[static_cast<size_t>(j + 1)];
    const double q = mb->getJointPos(j), qd = mb->getJointVel(j);
    double tau = tau_ff[j];
    if (has_targets) tau += kp * (q_target[j] - q) - kd * qd;
    tau = l.torque_limit_nm > 0 ? std::clamp(tau, -l.torque_limit_nm, l.torque_limit_nm) : 0.0;
    tau -= l.damping_nms * qd;  // passive joint damping, explicit
    mb->addJointTorque(j, tau);
  }
}

bool BulletPeer::Impl::runaway() const {
  for (int v = 0; v < skin->m_nodes.size(); ++v) {
    const double s2 = skin->m_nodes[v].m_v.length2();
    if (!(s2 <= kBlowUpSpeedMps * kBlowUpSpeedMps)) return true;  // also NaN
  }
  return false;
}

double BulletPeer::Impl::presnapDrift(double h) const {
  double presnap = 0;
  for (size_t a = 0; a < glue_node.size(); ++a) {
    const btSoftBody::Node& n = skin->m_nodes[glue_node[a]];
    const Vec3 p = toEigen(mb->localPosToWorld(glue_bullet_link[a], glue_local[a]));
    const Vec3 x_pre = x_prev.row(glue_node[a]).transpose() + h * toEigen(n.m_v + n.m_splitv);
    const double d = (x_pre - p).norm();
    presnap = std::isfinite(d) ? std::max(presnap, d) : std::numeric_limits<double>::infinity();
  }
  return presnap;
}

void BulletPeer::Impl::updateReport(double seconds, double presnap) {
  BulletStepReport r;
  r.seconds = seconds;
  const Vec3 g = opt.gravity;
  std::ostringstream why;
  auto flag = [&](const std::string& what) {
    if (!blown && why.tellp() == 0) why << "step " << steps << " (t = " << t << " s): " << what;
  };

  // Skin nodes.
  double ke = 0, pe = 0, vmax = 0, pen = 0;
  const int nv = skin->m_nodes.size();
  for (int v = 0; v < nv; ++v) {
    const btSoftBody::Node& n = skin->m_nodes[v];
    const Vec3 x = toEigen(n.m_x), vel = toEigen(n.m_v);
    if (!x.allFinite() || !vel.allFinite()) {
      r.finite = false;
      flag("skin node " + std::to_string(v) + " is not finite");
      continue;
    }
    const double speed = vel.norm();
    vmax = std::max(vmax, speed);
    ke += 0.5 * node_mass[v] * speed * speed;
    pe -= node_mass[v] * g.dot(x);
    pen = std::max(pen, -x.z());
    if ((x - rest.row(v).transpose()).norm() > kBlowUpDistanceM)
      flag("skin node " + std::to_string(v) + " moved " +
           str((x - rest.row(v).transpose()).norm()) + " m from rest (> 10 m)");
    if (speed > kBlowUpSpeedMps)
      flag("skin node " + std::to_string(v) + " speed " + str(speed) + " m/s (> 100 m/s)");
  }
  r.max_node_speed_mps = vmax;
  r.penetration_max_m = opt.ground ? pen : 0.0;

  // Elastic energy with Bullet's density, zero at the rest shape.
  double elastic = 0;
  for (int t4 = 0; t4 < tets.rows(); ++t4) {
    Mat3 Ds;
    const Vec3 x0 = toEigen(skin->m_nodes[tets(t4, 0)].m_x);
    for (int k = 0; k < 3; ++k) Ds.col(k) = toEigen(skin->m_nodes[tets(t4, k + 1)].m_x) - x0;
    const Mat3 F = Ds * Dm_inv[static_cast<size_t>(t4)];
    elastic += tet_volume[static_cast<size_t>(t4)] * bulletSnhEnergyDensity(snh, F);
  }
  if (!std::isfinite(elastic)) {
    r.finite = false;
    flag("skin elastic energy is not finite (inverted tets)");
  }
  r.elastic_energy_j = elastic;

  // Links: velocities in Bullet's local COM principal frames; index 0 is the base.
  const int nl = model.numLinks();
  std::vector<btVector3> omega(static_cast<size_t>(nl)), vel(static_cast<size_t>(nl));
  mb->compTreeLinkVelocities(omega.data(), vel.data());
  for (int i = 0; i < nl; ++i) {
    const btVector3 I = i == 0 ? mb->getBaseInertia() : mb->getLinkInertia(i - 1);
    const double mass = i == 0 ? mb->getBaseMass() : mb->getLinkMass(i - 1);
    const btVector3& w = omega[static_cast<size_t>(i)];
    const btVector3& v = vel[static_cast<size_t>(i)];
    const Vec3 p = i == 0 ? toEigen(mb->getBasePos())
                          : toEigen(mb->localPosToWorld(i - 1, btVector3(0, 0, 0)));
    if (!p.allFinite() || !toEigen(w).allFinite() || !toEigen(v).allFinite()) {
      r.finite = false;
      flag("link " + std::to_string(i) + " state is not finite");
      continue;
    }
    if (v.length() > kBlowUpSpeedMps)
      flag("link " + std::to_string(i) + " speed " + str(v.length()) + " m/s (> 100 m/s)");
    ke += 0.5 * mass * v.length2() +
          0.5 * (I.x() * w.x() * w.x() + I.y() * w.y() * w.y() + I.z() * w.z() * w.z());
    pe -= mass * g.dot(p);
  }
  r.kinetic_energy_j = ke;
  r.potential_energy_j = pe + elastic;

  // Glue: anchor points from the multibody state (after Bullet's end-of-step snap).
  double drift = 0;
  for (size_t a = 0; a < glue_node.size(); ++a) {
    const Vec3 p = toEigen(mb->localPosToWorld(glue_bullet_link[a], glue_local[a]));
    drift = std::max(drift, (toEigen(skin->m_nodes[glue_node[a]].m_x) - p).norm());
  }
  r.glue_drift_max_m = drift;
  r.glue_presnap_drift_max_m = presnap;
  if (!std::isfinite(drift) || !std::isfinite(presnap)) {
    r.finite = false;
    flag("glue drift is not finite");
  }
  if (!blown && why.tellp() > 0) {
    blown = true;
    reason = why.str();
  }
  report = r;
}

const BulletStepReport& BulletPeer::lastReport() const { return impl_->report; }

MatX3 BulletPeer::skinPositions() const {
  MatX3 X(impl_->skin->m_nodes.size(), 3);
  for (int v = 0; v < X.rows(); ++v) X.row(v) = toEigen(impl_->skin->m_nodes[v].m_x);
  return X;
}

MatX3 BulletPeer::skinVelocities() const {
  MatX3 X(impl_->skin->m_nodes.size(), 3);
  for (int v = 0; v < X.rows(); ++v) X.row(v) = toEigen(impl_->skin->m_nodes[v].m_v);
  return X;
}

VecX BulletPeer::jointAngles() const {
  VecX q(impl_->n_joints);
  for (int j = 0; j < impl_->n_joints; ++j) q[j] = impl_->mb->getJointPos(j);
  return q;
}

VecX BulletPeer::jointRates() const {
  VecX qd(impl_->n_joints);
  for (int j = 0; j < impl_->n_joints; ++j) qd[j] = impl_->mb->getJointVel(j);
  return qd;
}

void BulletPeer::linkPose(int link, Mat3* R_WL, Vec3* p_WL) const {
  const Impl& m = *impl_;
  if (link < 0 || link >= m.model.numLinks())
    throwBadInput("BulletPeer::linkPose: link " + std::to_string(link) + " outside [0, " +
                  std::to_string(m.model.numLinks() - 1) + "]");
  // Bullet's link frame B is the COM principal frame; L = B * inverse(X_LB).
  Mat3 R_WB;
  Vec3 p_WB;
  if (link == 0) {
    R_WB = toEigen(btMatrix3x3(m.mb->getWorldToBaseRot().inverse()));
    p_WB = toEigen(m.mb->getBasePos());
  } else {
    const btVector3 o = m.mb->localPosToWorld(link - 1, btVector3(0, 0, 0));
    for (int k = 0; k < 3; ++k) {
      btVector3 e(0, 0, 0);
      e[k] = 1.0;
      R_WB.col(k) = toEigen(m.mb->localDirToWorld(link - 1, e));
    }
    p_WB = toEigen(o);
  }
  const Mat3 R = R_WB * m.R_LB[static_cast<size_t>(link)].transpose();
  if (R_WL) *R_WL = R;
  if (p_WL) *p_WL = p_WB - R * m.p_LB[static_cast<size_t>(link)];
}

VecX BulletPeer::generalizedPositions() const {
  const Impl& m = *impl_;
  VecX q(m.model.nq());
  if (m.model.floating_base) {
    Mat3 R;
    Vec3 p;
    linkPose(0, &R, &p);
    Eigen::Quaterniond quat(R);
    quat.normalize();
    q.head<3>() = p;
    q[3] = quat.w();
    q[4] = quat.x();
    q[5] = quat.y();
    q[6] = quat.z();
  }
  for (int j = 0; j < m.n_joints; ++j) q[m.model.jointQIndex(j)] = m.mb->getJointPos(j);
  return q;
}

bool BulletPeer::blewUp() const { return impl_->blown; }
const std::string& BulletPeer::blowUpReason() const { return impl_->reason; }
double BulletPeer::time() const { return impl_->t; }
int BulletPeer::numSkinNodes() const { return impl_->skin->m_nodes.size(); }
int BulletPeer::substeps() const { return impl_->substeps; }

}  // namespace skinbot::peers
