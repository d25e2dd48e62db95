// Contact stage of the coupled step: the active-set rounds of the seed paper. Stick vertices
// are held (x, y at their anchor, z on the ground), sliding ones held in z with Coulomb
// friction mu f_n against the slip, breaking ones released; servo and imposed joints whose
// torque exceeds the motor limit fall back to the saturated torque (coupled_stages.h).
#include <algorithm>
#include <cmath>

#include "physics/coupling/coupled_stages.h"

namespace skinbot::physics::coupling::stages {
namespace {

/// This round's constraints: glue dofs, stick dofs (x, y, z) and sliding dofs (z) are fixed in
/// d.y; sliding vertices get their friction force in the skin's external force.
void applyRoundConstraints(const StepContext& c) {
  const CoupledModel& m = c.m;
  CoupledData& d = c.d;
  fem::IncrementalPotentialTerms& T = d.fem.terms;
  const double gz = m.contact.ground_z_m;
  d.constrained_dof = d.glue_dof;
  T.force = d.ws.base_force;
  for (size_t k = 0; k < d.candidates.size(); ++k) {
    const int vtx = d.candidates[k];
    if (d.contact_mode[k] == ContactMode::kStick) {
      for (int a = 0; a < 3; ++a) d.constrained_dof[static_cast<size_t>(3 * vtx + a)] = 1;
      d.y.segment<2>(3 * vtx) = d.contact_anchor[k];
      d.y[3 * vtx + 2] = gz;
    } else if (d.contact_mode[k] == ContactMode::kSlide) {
      d.constrained_dof[static_cast<size_t>(3 * vtx + 2)] = 1;
      d.y[3 * vtx + 2] = gz;
      const double fn = std::max(d.contact_force[k].z(), 0.0);
      T.force.segment<2>(3 * vtx) -= m.contact.friction_mu * fn * d.ws.slide_dir[k];
    }
  }
}

/// Servo and imposed joints whose torque after the solve exceeds the motor limit become
/// torque-driven at the limit. Returns true if any did.
bool saturateDrives(const StepContext& c, JointSetup& js, CoupledStepReport& rep) {
  const CoupledModel& m = c.m;
  const CoupledData& d = c.d;
  const double kp = m.servo.kp_nm_per_rad, kd = m.servo.kd_nms_per_rad;
  bool changed = false;
  for (int j = 0; j < c.nj; ++j) {
    const int k = c.base + j;
    const JointDrive drive = js.drive[static_cast<size_t>(j)];
    double tj = 0;
    if (drive == JointDrive::kServo)
      tj = kp * (js.target_step_rad[j] - d.w[k]) - kd * d.w[k] / c.dt;
    else if (drive == JointDrive::kImposed)
      tj = d.g_w[k];  // the torque the motion needs
    else
      continue;
    const double limit = torqueLimit(m, j);
    if (m.saturate_torques && limit > 0 && std::abs(tj) > limit) {
      js.drive[static_cast<size_t>(j)] = JointDrive::kTorque;
      js.torque_nm[j] = std::copysign(limit, tj);
      ++rep.saturated_joints;
      changed = true;
    }
  }
  return changed;
}

/// Contact forces of the solve and the new labels: a free vertex below the ground (beyond the
/// tolerance) sticks; a held vertex the ground would have to pull breaks; a stick vertex whose
/// holding force leaves the friction cone slides; a sliding vertex that does not move along its
/// slip direction sticks. Returns true if any label changed.
bool labelContacts(const StepContext& c) {
  const CoupledModel& m = c.m;
  CoupledData& d = c.d;
  const double gz = m.contact.ground_z_m, mu = m.contact.friction_mu;
  bool changed = false;
  for (size_t k = 0; k < d.candidates.size(); ++k) {
    const int vtx = d.candidates[k];
    const ContactMode mode = d.contact_mode[k];
    if (mode == ContactMode::kFree) {
      d.contact_force[k].setZero();
      if (d.y[3 * vtx + 2] < gz - m.contact.penetration_tolerance_m) {
        d.contact_mode[k] = ContactMode::kStick;
        d.contact_anchor[k] = d.ws.x_start.segment<2>(3 * vtx);
        changed = true;
      }
      continue;
    }
    Vec3 f = d.grad.segment<3>(3 * vtx);  // ground force on the skin
    if (mode == ContactMode::kSlide) f.head<2>() = -mu * std::max(f.z(), 0.0) * d.ws.slide_dir[k];
    d.contact_force[k] = f;
    if (f.z() <= 0) {  // breaking: the ground would have to pull
      d.contact_mode[k] = ContactMode::kFree;
      d.contact_force[k].setZero();
      changed = true;
    } else if (mode == ContactMode::kStick && f.head<2>().norm() > mu * f.z() * (1 + 1e-9)) {
      d.contact_mode[k] = ContactMode::kSlide;
      d.ws.slide_dir[k] = -f.head<2>().normalized();  // it slips against the holding force
      changed = true;
    } else if (mode == ContactMode::kSlide) {
      // Sliding needs motion along the assumed slip direction; otherwise friction holds it.
      const Vec2 slip = d.y.segment<2>(3 * vtx) - d.contact_anchor[k];
      if (slip.dot(d.ws.slide_dir[k]) <= 0) {
        d.contact_mode[k] = ContactMode::kStick;
        changed = true;
      }
    }
  }
  return changed;
}

}  // namespace

void initialActiveSet(const CoupledModel& m, CoupledData& d, bool warm) {
  const fem::IncrementalPotentialTerms& T = d.fem.terms;
  const double gz = m.contact.ground_z_m;
  if (!m.contact.enabled) {
    std::fill(d.contact_mode.begin(), d.contact_mode.end(), ContactMode::kFree);
    return;
  }
  for (size_t k = 0; k < d.candidates.size(); ++k) {
    const int vtx = d.candidates[k];
    if (d.contact_mode[k] == ContactMode::kFree && T.x_hat[3 * vtx + 2] < gz) {
      d.contact_mode[k] = ContactMode::kStick;
      d.contact_anchor[k] = d.fem.x.segment<2>(3 * vtx);
    } else if (warm && d.contact_mode[k] == ContactMode::kSlide) {
      // Warm start: it slid at the end of the last step; the rounds stop it where the slip
      // reverses (labelContacts). Its normal force (d.contact_force) and slip direction
      // (d.ws.slide_dir) are the last step's.
      d.contact_anchor[k] = d.fem.x.segment<2>(3 * vtx);
    } else if (d.contact_mode[k] != ContactMode::kFree) {
      // Every step starts from static friction; the rounds switch to sliding where the holding
      // force leaves the friction cone.
      d.contact_mode[k] = ContactMode::kStick;
      d.contact_anchor[k] = d.fem.x.segment<2>(3 * vtx);
    }
  }
}

void runContactRounds(const StepContext& c, const fem::NewtonOptions& newton,
                      CoupledStepReport& rep) {
  const CoupledModel& m = c.m;
  CoupledData& d = c.d;
  if (!c.solver.warm_start_contacts)
    std::fill(d.ws.slide_dir.begin(), d.ws.slide_dir.end(), Vec2::Zero());
  // Inexact rounds (CoupledSolverOptions::inexact_round_iterations) while the labels change;
  // the round that confirms them is always solved to tolerance. The confirming solves do not
  // count against max_rounds.
  const bool inexact = c.solver.inexact_round_iterations > 0;
  fem::NewtonOptions loose = newton;
  loose.max_iterations = std::min(newton.max_iterations, c.solver.inexact_round_iterations);
  bool exact = !inexact;
  for (int label_rounds = 0; label_rounds < m.contact.max_rounds;) {
    ++rep.contact_rounds;
    applyRoundConstraints(c);
    const NewtonResult nr = solveRound(c, d.ws.joints, exact ? newton : loose, rep);
    rep.newton_iterations += nr.iterations;
    if (exact) rep.newton_converged = rep.newton_converged && nr.converged;
    rep.residual_n = nr.residual;
    // Both checks run every round (no short-circuit): saturation, then the contact labels.
    bool changed = saturateDrives(c, d.ws.joints, rep);
    if (m.contact.enabled && labelContacts(c)) changed = true;
    if (!changed) {
      if (exact) break;
      exact = true;  // confirm these labels with a converged solve
      continue;
    }
    exact = !inexact;
    ++label_rounds;
    if (label_rounds == m.contact.max_rounds) rep.contact_converged = false;
  }
}

}  // namespace skinbot::physics::coupling::stages
