// The coupled step's driver and its first and last stages (predict; commit and report), plus
// the energy, momentum and glue read-outs. The assembly, Newton and contact stages are in
// coupled_system.cpp, coupled_newton.cpp and contact_rounds.cpp (coupled_stages.h).
#include "physics/coupling/coupled_step.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/timer.h"
#include "physics/coupling/coupled_stages.h"
#include "physics/multibody/bias_forces.h"
#include "physics/multibody/energy.h"
#include "physics/multibody/forward_kinematics.h"
#include "physics/multibody/integrate.h"
#include "physics/multibody/link_jacobian.h"
#include "physics/multibody/mass_matrix.h"
#include "physics/multibody/momentum.h"

namespace skinbot::physics::coupling {
namespace mb = physics::multibody;

namespace {

/// Glue points R(q) r + t(q) at configuration q into out (3 #glue, m); d.mb is left at q.
void gluePointsInto(const CoupledModel& model, CoupledData& data, const Eigen::Ref<const VecX>& q,
                    VecX& out) {
  mb::forwardKinematics(model.skeleton, data.mb, q);
  for (size_t i = 0; i < model.glue.size(); ++i) {
    const GlueVertex& g = model.glue[i];
    out.segment<3>(3 * static_cast<int>(i)) = data.mb.p_WL[g.link] + data.mb.R_WL[g.link] * g.p_LP;
  }
}

}  // namespace

VecX gluePoints(const CoupledModel& model, CoupledData& data, const Eigen::Ref<const VecX>& q) {
  VecX out(3 * static_cast<int>(model.glue.size()));
  gluePointsInto(model, data, q, out);
  return out;
}

double totalEnergy(const CoupledModel& model, CoupledData& data) {
  double e = mb::kineticEnergy(model.skeleton, data.mb, data.q, data.v) +
             mb::potentialEnergy(model.skeleton, data.mb, data.q);
  e += fem::kineticEnergy(model.skin, data.fem.v, data.fem.scratch) +
       model.skin.elastic.value(data.fem.x) + fem::gravityPotential(model.skin, data.fem.x);
  if (collisionsEnabled(model.collision)) {
    mb::forwardKinematics(model.skeleton, data.mb, data.q);
    e += skinCollisionPenalty(model.collision, model.skeleton, data.mb, data.collision, data.fem.x,
                              {}, nullptr);
  }
  return e;
}

void totalMomentum(const CoupledModel& model, CoupledData& data, Vec3& linear, Vec3& angular) {
  const mb::Momentum m = mb::momentum(model.skeleton, data.mb, data.q, data.v);
  linear = m.linear_W + fem::linearMomentum(model.skin, data.fem.v);
  angular = m.angular_W + fem::angularMomentum(model.skin, data.fem.x, data.fem.v);
}

namespace stages {
namespace {

/// Throws Error(kBadInput) naming the step and the actuation entry whose size is wrong.
void checkActuation(const StepContext& c, const Actuation& act) {
  const auto what = [&] { return stepName(c.d.step_index); };
  if (!act.drive.empty() && static_cast<int>(act.drive.size()) != c.nj)
    throwBadInput(what() + ": actuation has " + std::to_string(act.drive.size()) +
                  " drives, expected " + std::to_string(c.nj));
  if (act.torque_nm.size() != 0 && act.torque_nm.size() != c.nj)
    throwBadInput(what() + ": actuation torque has " + std::to_string(act.torque_nm.size()) +
                  " entries, expected " + std::to_string(c.nj));
  if (act.target_rad.size() != 0 && act.target_rad.size() != c.nj)
    throwBadInput(what() + ": actuation target has " + std::to_string(act.target_rad.size()) +
                  " entries, expected " + std::to_string(c.nj));
  if (act.skin_force_n.size() != 0 && act.skin_force_n.size() != c.nx)
    throwBadInput(what() + ": skin_force_n has " + std::to_string(act.skin_force_n.size()) +
                  " entries, expected 3 #V = " + std::to_string(c.nx));
  if (act.target_rad.size() == 0)
    for (const JointDrive drive : act.drive)
      if (drive != JointDrive::kTorque)
        throwBadInput(what() + ": servo or imposed joints need target angles");
  // NaN guard on the inputs: the first non-finite entry stops the step before it starts.
  const auto joint = [&](Eigen::Index j) {
    return "joint " + std::to_string(j) + " '" +
           c.m.skeleton.links[static_cast<size_t>(j + 1)].joint_name + "'";
  };
  for (Eigen::Index j = 0; j < act.torque_nm.size(); ++j)
    if (!std::isfinite(act.torque_nm[j]))
      throwNumerical(what() + ", stage actuation: torque_nm of " + joint(j) + " is not finite");
  for (Eigen::Index j = 0; j < act.target_rad.size(); ++j)
    if (!std::isfinite(act.target_rad[j]))
      throwNumerical(what() + ", stage actuation: target_rad of " + joint(j) + " is not finite");
  for (Eigen::Index k = 0; k < act.skin_force_n.size(); ++k)
    if (!std::isfinite(act.skin_force_n[k]))
      throwNumerical(what() + ", stage actuation: skin_force_n of skin vertex " +
                     std::to_string(k / 3) + " is not finite");
}

/// The name and first index of the first non-finite quantity of the step's result, or "".
std::string firstNonFiniteResult(const CoupledData& d) {
  const std::pair<const char*, const VecX*> quantities[] = {{"joint positions q", &d.ws.q_next},
                                                            {"joint velocities v", &d.ws.v_next},
                                                            {"skin positions x", &d.y},
                                                            {"skin velocities", &d.ws.xd_next}};
  for (const auto& [name, value] : quantities)
    for (Eigen::Index i = 0; i < value->size(); ++i)
      if (!std::isfinite((*value)[i]))
        return std::string(name) + " (entry " + std::to_string(i) + ")";
  return "";
}

}  // namespace

void saveStartState(CoupledData& d) {
  d.ws.q_start = d.q;
  d.ws.v_start = d.v;
  d.ws.x_start = d.fem.x;
  d.ws.xd_start = d.fem.v;
}

namespace {

void restoreStartState(CoupledData& d) {
  d.q = d.ws.q_start;
  d.v = d.ws.v_start;
  d.fem.x = d.ws.x_start;
  d.fem.v = d.ws.xd_start;
}

/// Skeleton terms at the start of the step: M(q), h(q, v), glue points and Jacobian at q.
void predictSkeleton(const StepContext& c, CoupledStepReport& rep) {
  const auto& sk = c.m.skeleton;
  CoupledData& d = c.d;
  const double t0 = nowSeconds();
  mb::massMatrix(sk, d.mb, d.q);
  mb::biasForces(sk, d.mb, d.q, d.v);
  mb::forwardKinematics(sk, d.mb, d.q);
  for (int i = 0; i < c.ng; ++i) {
    const GlueVertex& g = c.m.glue[static_cast<size_t>(i)];
    d.phi0.segment<3>(3 * i) = d.mb.p_WL[g.link] + d.mb.R_WL[g.link] * g.p_LP;
    const MatX& J = mb::linkJacobian(sk, d.mb, g.link, g.p_LP);
    d.Jg.middleRows<3>(3 * i) = J.topRows<3>();
  }
  rep.skeleton_s += nowSeconds() - t0;
}

/// The joint drives of the step from the actuation (torques clamped to the motor limits).
void setJointDrives(const StepContext& c, const Actuation& act) {
  const auto& sk = c.m.skeleton;
  JointSetup& js = c.d.ws.joints;
  for (int j = 0; j < c.nj; ++j) {
    const size_t jj = static_cast<size_t>(j);
    const JointDrive drv = act.drive.empty() ? JointDrive::kTorque : act.drive[jj];
    js.drive[jj] = drv;
    js.torque_nm[j] = 0.0;
    js.target_step_rad[j] = 0.0;
    if (drv == JointDrive::kTorque)
      js.torque_nm[j] = act.torque_nm.size() ? act.torque_nm[j] : 0.0;
    else
      js.target_step_rad[j] = act.target_rad[j] - c.d.q[sk.jointQIndex(j)];
  }
  if (c.m.saturate_torques)
    for (int j = 0; j < c.nj; ++j) {
      const double limit = torqueLimit(c.m, j);
      if (js.drive[static_cast<size_t>(j)] == JointDrive::kTorque && limit > 0)
        js.torque_nm[j] = std::clamp(js.torque_nm[j], -limit, limit);
    }
}

}  // namespace

void predict(const StepContext& c, const Actuation& act, CoupledStepReport& rep) {
  const CoupledModel& m = c.m;
  CoupledData& d = c.d;
  predictSkeleton(c, rep);
  setJointDrives(c, act);
  setSkinStepTerms(m, d, c.dt);
  const fem::IncrementalPotentialTerms& T = d.fem.terms;
  if (m.collision.self_collision) {
    const double tc = nowSeconds();
    updateSelfCollisionCandidates(m.collision, d.collision, d.fem.x, T.x_hat);
    rep.collision_s += nowSeconds() - tc;
    rep.assembly_s += nowSeconds() - tc;
  }
  d.ws.base_force = m.skin.gravity_force_W;
  if (act.skin_force_n.size() != 0) d.ws.base_force += act.skin_force_n;
  initialActiveSet(m, d, c.solver.warm_start_contacts);
  d.w = c.dt * d.v;
  d.y = d.collision.self_pairs.empty() ? T.x_hat : d.fem.x;
  d.ws.factor_in_step = false;  // no chord step on an earlier step's factor (PCG may use it)
}

namespace {

/// Commit: q+ = q (+) w, v+ = w / dt, x+ = y, skin velocity (x+ - x) / dt, the glue forces and
/// the applied joint torques. Throws Error(kNumerical) (state restored) on non-finite values.
void commit(const StepContext& c, CoupledStepReport& rep) {
  const CoupledModel& m = c.m;
  CoupledData& d = c.d;
  CoupledStepWorkspace& ws = d.ws;
  mb::integrate(m.skeleton, d.q, d.w, ws.q_next);
  ws.v_next = d.w / c.dt;
  // The glue dofs were set from q (+) w exactly: the violation is the round-off of the FK.
  gluePointsInto(m, d, ws.q_next, ws.glue_exact);
  rep.glue_violation_max_m = 0.0;
  for (int i = 0; i < c.ng; ++i)
    rep.glue_violation_max_m = std::max(rep.glue_violation_max_m,
                                        (d.y.segment<3>(3 * m.glue[static_cast<size_t>(i)].vertex) -
                                         ws.glue_exact.segment<3>(3 * i))
                                            .norm());
  ws.xd_next = (d.y - ws.x_start) / c.dt;
  if (const std::string bad = firstNonFiniteResult(d); !bad.empty()) {
    restoreStartState(d);
    throwNumerical(stepName(d.step_index) + ", stage solve: " + bad +
                   " is not finite; the previous state is kept");
  }
  for (int i = 0; i < c.ng; ++i)
    d.glue_force.segment<3>(3 * i) = d.grad.segment<3>(3 * m.glue[static_cast<size_t>(i)].vertex);
  d.tau.setZero();
  const JointSetup& js = ws.joints;
  const double kp = m.servo.kp_nm_per_rad, kd = m.servo.kd_nms_per_rad;
  for (int j = 0; j < c.nj; ++j) {
    const int k = c.base + j;
    const JointDrive drive = js.drive[static_cast<size_t>(j)];
    if (drive == JointDrive::kTorque)
      d.tau[k] = js.torque_nm[j];
    else if (drive == JointDrive::kServo)
      d.tau[k] = kp * (js.target_step_rad[j] - d.w[k]) - kd * d.w[k] / c.dt;
    else
      d.tau[k] = d.g_w[k];
  }
  d.q = ws.q_next;
  d.v = ws.v_next;
  d.fem.x = d.y;
  d.fem.v = ws.xd_next;
  ++d.step_index;
  ++d.fem.step_index;
}

/// Report figures after the commit: penetration, contact counts and force, collision
/// statistics, total energy.
void reportStep(const StepContext& c, CoupledStepReport& rep) {
  const CoupledModel& m = c.m;
  CoupledData& d = c.d;
  const double gz = m.contact.ground_z_m;
  double pen = 0;
  for (int i = 0; i < m.skin.numVertices(); ++i) pen = std::max(pen, gz - d.fem.x[3 * i + 2]);
  rep.penetration_max_m = m.contact.enabled ? pen : 0.0;
  for (size_t k = 0; k < d.candidates.size(); ++k) {
    if (d.contact_mode[k] == ContactMode::kStick) ++rep.stick_contacts;
    if (d.contact_mode[k] == ContactMode::kSlide) ++rep.slide_contacts;
    rep.contact_normal_force_n += d.contact_force[k].z();
  }
  rep.capsule_contacts = d.collision_stats.capsule_active;
  rep.self_contacts = d.collision_stats.self_active;
  rep.self_candidates = static_cast<int>(d.collision.self_pairs.size());
  rep.capsule_depth_max_m = d.collision_stats.capsule_depth_max_m;
  rep.self_gap_min_m = d.collision_stats.self_gap_min_m;
  rep.energy_j = totalEnergy(m, d);
}

}  // namespace
}  // namespace stages

CoupledStepReport coupledStep(const CoupledModel& m, CoupledData& d, const Actuation& act,
                              const fem::NewtonOptions& newton,
                              const CoupledSolverOptions& solver) {
  namespace st = stages;
  const double t_start = nowSeconds();
  const st::StepContext c = st::makeContext(m, d, solver);
  st::checkActuation(c, act);
  CoupledStepReport rep;
  rep.step_index = d.step_index;
  st::saveStartState(d);
  st::predict(c, act, rep);
  try {
    st::runContactRounds(c, newton, rep);
  } catch (const Error&) {
    st::restoreStartState(d);
    throw;
  }
  st::commit(c, rep);
  st::reportStep(c, rep);
  rep.total_s = nowSeconds() - t_start;
  d.last = rep;
  return rep;
}

}  // namespace skinbot::physics::coupling
