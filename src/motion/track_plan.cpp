#include "motion/track_plan.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/units.h"
#include "physics/contact/support_polygon.h"
#include "physics/coupling/coupled_step.h"

namespace skinbot::motion {
namespace cp = physics::coupling;

namespace {


void checkInputs(const cp::CoupledModel& model, const VecX& q0, const VecXi& vertex_link,
                 const GaitPlan& plan, const std::vector<VecX>& targets,
                 const std::vector<Vec3>& root) {
  const int nj = model.skeleton.numJoints();
  if (plan.frames < 2) throwBadInput("trackPlan: the plan has fewer than 2 frames");
  if (std::abs(plan.timestep_s - model.timestep_s) > 1e-12)
    throwBadInput("trackPlan: plan time step " + std::to_string(plan.timestep_s) +
                  " s differs from the simulation's " + std::to_string(model.timestep_s) + " s");
  if (static_cast<int>(targets.size()) != plan.frames)
    throwBadInput("trackPlan: " + std::to_string(targets.size()) + " target frames for a plan of " +
                  std::to_string(plan.frames));
  for (size_t i = 0; i < targets.size(); ++i)
    if (targets[i].size() != nj)
      throwBadInput("trackPlan: target frame " + std::to_string(i) + " has " +
                    std::to_string(targets[i].size()) + " angles, expected " + std::to_string(nj));
  if (q0.size() != model.skeleton.nq()) throwBadInput("trackPlan: q0 has the wrong size");
  if (vertex_link.size() != model.skin.numVertices())
    throwBadInput("trackPlan: vertex_link has " + std::to_string(vertex_link.size()) +
                  " entries for " + std::to_string(model.skin.numVertices()) + " skin vertices");
  if (!root.empty() && static_cast<int>(root.size()) != plan.frames)
    throwBadInput("trackPlan: planned root path has the wrong number of frames");
}

/// Roll and pitch (rad) of the root quaternion (w, x, y, z at q[3..6]).
Vec2 rollPitch(const VecX& q) {
  const Eigen::Quaterniond Q(q[3], q[4], q[5], q[6]);
  const Mat3 R = Q.normalized().toRotationMatrix();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  return {roll, pitch};
}

/// Per frame: which foot (index into plan.feet) each skin vertex belongs to, or -1.
std::vector<int> footOfVertex(const VecXi& vertex_link, const GaitPlan& plan) {
  std::vector<int> foot(static_cast<size_t>(vertex_link.size()), -1);
  for (int v = 0; v < vertex_link.size(); ++v)
    for (size_t f = 0; f < plan.feet.size(); ++f)
      if (vertex_link[v] == plan.feet[f].foot_link) foot[static_cast<size_t>(v)] = static_cast<int>(f);
  return foot;
}

/// Tracks stance intervals per foot and counts backward slips along the heading.
struct SlipCounter {
  std::vector<bool> in_stance;
  std::vector<double> start_s, worst_back_m;
  std::vector<bool> counted;
  int slips = 0;
  explicit SlipCounter(size_t feet)
      : in_stance(feet, false), start_s(feet, 0), worst_back_m(feet, 0), counted(feet, false) {}
  void update(size_t f, bool stance, double s_along_m, double threshold_m) {
    if (!stance) {
      in_stance[f] = false;
      return;
    }
    if (!in_stance[f]) {
      in_stance[f] = true;
      start_s[f] = s_along_m;
      counted[f] = false;
      return;
    }
    if (!counted[f] && start_s[f] - s_along_m > threshold_m) {
      ++slips;
      counted[f] = true;
    }
  }
};

}  // namespace

TrackingResult trackPlan(const cp::CoupledModel& model, const VecX& q0, const VecXi& vertex_link,
                         const GaitPlan& plan, const std::vector<VecX>& targets,
                         const std::vector<Vec3>& planned_root, const TrackingOptions& opt,
                         const TrackingObserver& on_frame) {
  checkInputs(model, q0, vertex_link, plan, targets, planned_root);
  const int nj = model.skeleton.numJoints();
  const std::vector<int> foot_of = footOfVertex(vertex_link, plan);
  // Candidate vertices of each foot (their current positions give the scheduled polygon).
  std::vector<std::vector<int>> foot_vertices(plan.feet.size());
  for (int v : model.contact.candidates)
    if (foot_of[static_cast<size_t>(v)] >= 0) foot_vertices[static_cast<size_t>(foot_of[v])].push_back(v);
  const double yaw0 = plan.yaw_rad.empty() ? 0.0 : plan.yaw_rad.front();
  const Vec2 heading(std::cos(yaw0), std::sin(yaw0));

  TrackingResult res;
  cp::CoupledData data(model, q0);
  physics::multibody::Data mbd(model.skeleton);
  cp::Actuation act;
  act.drive.assign(static_cast<size_t>(nj), cp::JointDrive::kServo);
  physics::fem::NewtonOptions newton;
  newton.max_iterations = opt.newton_iterations;
  res.torque_max_nm = VecX::Zero(nj);
  res.saturated_fraction = VecX::Zero(nj);
  SlipCounter slips(plan.feet.size());
  std::vector<double> step_s;
  Vec2 rp_lo = Vec2::Constant(1e9), rp_hi = Vec2::Constant(-1e9);
  res.cop_margin_min_m = 1e9;
  const int lead_steps = static_cast<int>(std::lround(opt.lead_in_s / plan.timestep_s));
  const VecX rest_angles = q0.tail(nj);
  for (int s = 1; s <= lead_steps; ++s) {
    const double u = static_cast<double>(s) / lead_steps, w = u * u * (3 - 2 * u);
    act.target_rad = (1 - w) * rest_angles + w * targets.front();
    try {
      cp::coupledStep(model, data, act, newton);
    } catch (const Error& e) {
      res.failure = "lead-in step " + std::to_string(s) + ": " + e.what();
      log::warn("tracking stopped: " + res.failure);
      return res;
    }
  }
  const VecX q_start = data.q;
  Progress progress("plan: check frames", plan.frames);
  for (int i = 0; i < plan.frames; ++i, progress.step()) {
    cp::StepMeasures m;
    if (i > 0) {
      act.target_rad = targets[static_cast<size_t>(i)];
      try {
        const cp::CoupledStepReport rep = cp::coupledStep(model, data, act, newton);
        step_s.push_back(rep.total_s);
      } catch (const Error& e) {
        res.failure = "frame " + std::to_string(i) + " (t = " + std::to_string(i * plan.timestep_s) +
                      " s): " + e.what();
        log::warn("tracking stopped: " + res.failure);
        break;
      }
    }
    m = cp::measureStep(model, data, mbd);
    if (on_frame) on_frame(i, data, m);
    TrackedFrame fr;
    fr.t_s = i * plan.timestep_s;
    fr.q = data.q;
    fr.tau_nm = data.tau.tail(nj);
    fr.p_WCom = m.p_WCom;
    fr.normal_force_n = m.normal_force_n;
    // The scheduled support polygon: the stance feet's sole candidates where they are now.
    std::vector<Vec2> scheduled;
    for (size_t f = 0; f < plan.feet.size(); ++f)
      if (plan.feet[f].stance[static_cast<size_t>(i)])
        for (int v : foot_vertices[f]) scheduled.push_back(data.fem.x.segment<2>(3 * v));
    const std::vector<Vec2> poly = physics::contact::supportPolygon(scheduled);
    if (m.p_WCop) {
      fr.has_cop = true;
      fr.p_WCop = *m.p_WCop;
      // No scheduled sole (all feet scheduled to swing) leaves no inside: a metre outside.
      fr.cop_margin_m =
          poly.empty() ? -1.0 : physics::contact::signedDistanceToPolygon(*m.p_WCop, poly);
      res.cop_margin_min_m = std::min(res.cop_margin_min_m, fr.cop_margin_m);
    }
    // The start state has no contact forces yet; a flight phase (no foot scheduled) has no COP.
    if (i > 0 && !(scheduled.empty() && !fr.has_cop) && (!fr.has_cop || fr.cop_margin_m < 0))
      ++res.cop_outside_frames;
    for (int v : m.contact_vertices) {
      const int f = foot_of[static_cast<size_t>(v)];
      if (f < 0 || !plan.feet[static_cast<size_t>(f)].stance[static_cast<size_t>(i)]) ++fr.unscheduled_contacts;
    }
    res.unscheduled_contact_frames += fr.unscheduled_contacts > 0;
    for (size_t f = 0; f < plan.feet.size(); ++f) {
      Vec2 c = Vec2::Zero();
      for (int v : foot_vertices[f]) c += data.fem.x.segment<2>(3 * v);
      if (!foot_vertices[f].empty()) c /= static_cast<double>(foot_vertices[f].size());
      slips.update(f, plan.feet[f].stance[static_cast<size_t>(i)] != 0, c.dot(heading),
                   opt.backward_slip_m);
    }
    if (i > 0)
      for (int j = 0; j < nj; ++j) {
        const double a = std::abs(fr.tau_nm[j]);
        res.torque_max_nm[j] = std::max(res.torque_max_nm[j], a);
        const double limit = model.skeleton.links[static_cast<size_t>(j + 1)].torque_limit_nm;
        if (limit > 0 && a >= opt.saturation_ratio * limit) res.saturated_fraction[j] += 1;
      }
    const Vec2 rp = rollPitch(data.q);
    rp_lo = rp_lo.cwiseMin(rp);
    rp_hi = rp_hi.cwiseMax(rp);
    if (!planned_root.empty())
      res.root_path_error_m = std::max(res.root_path_error_m,
                                       (data.q.head<3>() - planned_root[static_cast<size_t>(i)]).norm());
    res.frames.push_back(std::move(fr));
  }
  if (res.frames.empty()) return res;
  const int steps = static_cast<int>(res.frames.size()) - 1;
  if (steps > 0) res.saturated_fraction /= steps;
  if (res.cop_margin_min_m > 1e8) res.cop_margin_min_m = 0;
  res.backward_slips = slips.slips;
  const Vec2 d = (res.frames.back().q.head<2>() - q_start.head<2>());
  res.distance_m = d.dot(heading);
  const double duration = res.frames.back().t_s;
  res.speed_m_s = duration > 0 ? res.distance_m / duration : 0.0;
  res.root_roll_range_deg = kRadToDeg * (rp_hi.x() - rp_lo.x());
  res.root_pitch_range_deg = kRadToDeg * (rp_hi.y() - rp_lo.y());
  if (!step_s.empty()) {
    std::nth_element(step_s.begin(), step_s.begin() + static_cast<long>(step_s.size() / 2), step_s.end());
    res.step_time_median_s = step_s[step_s.size() / 2];
  }
  return res;
}

}  // namespace skinbot::motion
