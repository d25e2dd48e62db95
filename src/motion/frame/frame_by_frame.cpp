// The frame-by-frame pass (frame_by_frame.h): condense -> QPCC -> torque-driven coupled step,
// frame after frame, with the QP's prediction recorded next to the step's outcome.
#include "motion/frame/frame_by_frame.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/progress.h"
#include "core/timer.h"
#include "physics/contact/support_polygon.h"
#include "physics/coupling/coupled_data.h"
#include "physics/coupling/coupled_step.h"
#include "physics/coupling/step_measures.h"
#include "physics/multibody/data.h"
#include "physics/multibody/integrate.h"

namespace skinbot::motion {
namespace cp = physics::coupling;

namespace {

void checkInputs(const cp::CoupledModel& model, const VecX& q0, const VecXi& vertex_link,
                 const std::vector<cp::ContactGroup>& groups, const GaitPlan& plan,
                 const std::vector<VecX>& qbar, const FrameByFrameOptions& opt) {
  const std::string w = "runFrameByFrame: ";
  const int nq = model.skeleton.nq(), nj = model.skeleton.numJoints();
  if (plan.frames < 2) throwBadInput(w + "the plan has fewer than 2 frames");
  if (std::abs(plan.timestep_s - model.timestep_s) > 1e-12)
    throwBadInput(w + "plan time step " + std::to_string(plan.timestep_s) +
                  " s differs from the simulation's " + std::to_string(model.timestep_s) + " s");
  if (q0.size() != nq)
    throwBadInput(w + "q0 has " + std::to_string(q0.size()) + " entries, expected " +
                  std::to_string(nq));
  if (static_cast<int>(qbar.size()) != plan.frames)
    throwBadInput(w + std::to_string(qbar.size()) + " plan configurations for " +
                  std::to_string(plan.frames) + " frames");
  for (size_t i = 0; i < qbar.size(); ++i)
    if (qbar[i].size() != nq)
      throwBadInput(w + "plan configuration of frame " + std::to_string(i) + " has " +
                    std::to_string(qbar[i].size()) + " entries, expected " + std::to_string(nq));
  if (vertex_link.size() != model.skin.numVertices())
    throwBadInput(w + "vertex_link has " + std::to_string(vertex_link.size()) + " entries for " +
                  std::to_string(model.skin.numVertices()) + " skin vertices");
  for (const FootPlan& f : plan.feet)
    if (static_cast<int>(f.stance.size()) != plan.frames)
      throwBadInput(w + "foot " + f.leg + " has a stance schedule of " +
                    std::to_string(f.stance.size()) + " frames, expected " +
                    std::to_string(plan.frames));
  if (groups.empty()) throwBadInput(w + "no contact groups (sole patches)");
  for (size_t k = 0; k < groups.size(); ++k) {
    if (groups[k].vertices.empty())
      throwBadInput(w + "contact group " + std::to_string(k) + " is empty");
    for (int v : groups[k].vertices)
      if (v < 0 || v >= model.skin.numVertices())
        throwBadInput(w + "contact group " + std::to_string(k) + ": vertex " + std::to_string(v) +
                      " out of range");
  }
  if (opt.tau_initial.size() != 0 && opt.tau_initial.size() != nj)
    throwBadInput(w + "tau_initial has " + std::to_string(opt.tau_initial.size()) +
                  " entries, expected " + std::to_string(nj));
  if (opt.newton_iterations < 1 || !(opt.touch_tolerance_m >= 0))
    throwBadInput(w + "options: newton_iterations >= 1 and touch_tolerance_m >= 0 expected");
}

/// Normalised weights of a group (empty = uniform).
std::vector<double> groupWeights(const cp::ContactGroup& g) {
  std::vector<double> w = g.weights;
  if (w.empty()) w.assign(g.vertices.size(), 1.0 / static_cast<double>(g.vertices.size()));
  double s = 0;
  for (double x : w) s += x;
  for (double& x : w) x = s > 0 ? x / s : 1.0 / static_cast<double>(w.size());
  return w;
}

Vec3 patchPosition(const cp::ContactGroup& g, const std::vector<double>& w, const VecX& x) {
  Vec3 p = Vec3::Zero();
  for (size_t i = 0; i < g.vertices.size(); ++i) p += w[i] * x.segment<3>(3 * g.vertices[i]);
  return p;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

FrameByFrameResult runFrameByFrame(const cp::CoupledModel& model, const VecX& q0,
                                   const VecXi& vertex_link,
                                   const std::vector<cp::ContactGroup>& groups,
                                   const GaitPlan& plan, const std::vector<VecX>& qbar,
                                   const FrameByFrameOptions& opt) {
  checkInputs(model, q0, vertex_link, groups, plan, qbar, opt);
  const physics::multibody::Model& sk = model.skeleton;
  const int nj = sk.numJoints(), nv = sk.nv(), np = static_cast<int>(groups.size());
  const double dt = model.timestep_s, gz = model.contact.ground_z_m;

  // Patches: foot, weights, rows of the selected vertices.
  std::vector<int> foot(static_cast<size_t>(np), -1);
  std::vector<std::vector<double>> weights;
  std::vector<int> selected;
  FrameQpccInput in;
  in.patches.resize(static_cast<size_t>(np));
  for (int k = 0; k < np; ++k) {
    const cp::ContactGroup& g = groups[static_cast<size_t>(k)];
    const int link = vertex_link[g.vertices.front()];
    for (size_t f = 0; f < plan.feet.size(); ++f)
      if (plan.feet[f].foot_link == link) foot[static_cast<size_t>(k)] = static_cast<int>(f);
    weights.push_back(groupWeights(g));
    QpccPatch& p = in.patches[static_cast<size_t>(k)];
    p.foot = foot[static_cast<size_t>(k)];
    p.weights = weights.back();
    for (int v : g.vertices) {
      p.rows.push_back(static_cast<int>(selected.size()));
      selected.push_back(v);
    }
  }
  in.torque_limit_nm = VecX::Zero(nj);
  for (int j = 0; j < nj; ++j)
    in.torque_limit_nm[j] = sk.links[static_cast<size_t>(j + 1)].torque_limit_nm;
  in.friction_mu = model.contact.friction_mu;
  in.timestep_s = dt;
  // The candidate index of each skin vertex (for the step's contact forces).
  std::vector<int> cand_of(static_cast<size_t>(model.skin.numVertices()), -1);

  FrameByFrameResult res;
  res.torque_max_nm = VecX::Zero(nj);
  res.cop_margin_min_m = std::numeric_limits<double>::infinity();
  cp::CoupledData data(model, q0);
  for (size_t c = 0; c < data.candidates.size(); ++c)
    cand_of[static_cast<size_t>(data.candidates[c])] = static_cast<int>(c);
  physics::multibody::Data mbd(sk);
  // Flatness targets: each patch's height above its foot's patch mean at q0.
  {
    std::vector<double> sum(plan.feet.size(), 0.0);
    std::vector<int> cnt(plan.feet.size(), 0);
    std::vector<double> h(static_cast<size_t>(np));
    for (int k = 0; k < np; ++k) {
      h[static_cast<size_t>(k)] =
          patchPosition(groups[static_cast<size_t>(k)], weights[static_cast<size_t>(k)], data.fem.x)
              .z();
      if (foot[static_cast<size_t>(k)] >= 0) {
        sum[static_cast<size_t>(foot[static_cast<size_t>(k)])] += h[static_cast<size_t>(k)];
        ++cnt[static_cast<size_t>(foot[static_cast<size_t>(k)])];
      }
    }
    for (int k = 0; k < np; ++k) {
      const int f = foot[static_cast<size_t>(k)];
      if (f >= 0)
        in.patches[static_cast<size_t>(k)].flat_offset_m =
            h[static_cast<size_t>(k)] - sum[static_cast<size_t>(f)] / cnt[static_cast<size_t>(f)];
    }
  }
  cp::Actuation act;
  act.drive.assign(static_cast<size_t>(nj), cp::JointDrive::kTorque);
  physics::fem::NewtonOptions newton;
  newton.max_iterations = opt.newton_iterations;
  VecX dq_prev = dt * data.v;
  VecX tau_prev = opt.tau_initial.size() ? opt.tau_initial : VecX::Zero(nj);
  in.dq_target = VecX::Zero(nv);
  std::vector<double> t_frame, t_asm, t_fac, t_sol, t_cond, t_qp, t_step;

  Progress progress("plan: frame-by-frame frames", plan.frames - 1);
  for (int i = 0; i + 1 < plan.frames; ++i, progress.step()) {
    FrameRecord rec;
    rec.frame = i;
    rec.t_s = (i + 1) * dt;
    // ---- this frame's patches and support polygon ----
    std::vector<Vec2> stance_xy;
    for (int k = 0; k < np; ++k) {
      const cp::ContactGroup& g = groups[static_cast<size_t>(k)];
      QpccPatch& p = in.patches[static_cast<size_t>(k)];
      p.p_start = patchPosition(g, weights[static_cast<size_t>(k)], data.fem.x);
      double zmin = std::numeric_limits<double>::infinity();
      for (int v : g.vertices) zmin = std::min(zmin, data.fem.x[3 * v + 2]);
      p.ground_height_m = gz + (p.p_start.z() - zmin);
      const int f = foot[static_cast<size_t>(k)];
      p.stance = f >= 0 && plan.feet[static_cast<size_t>(f)].stance[static_cast<size_t>(i + 1)] &&
                 zmin <= gz + opt.touch_tolerance_m;
      if (p.stance)
        for (int v : g.vertices) stance_xy.push_back(data.fem.x.segment<2>(3 * v));
    }
    in.support_polygon = physics::contact::supportPolygon(stance_xy);
    rec.support_polygon = in.support_polygon;
    physics::multibody::difference(sk, data.q, qbar[static_cast<size_t>(i + 1)], in.dq_target);
    if (!in.dq_target.allFinite()) {  // NaN guard: a non-finite plan stops the pass here
      Eigen::Index k = 0;
      while (k < in.dq_target.size() && std::isfinite(in.dq_target[k])) ++k;
      res.failure = "frame " + std::to_string(i) +
                    ", stage targets: the plan's joint positions "
                    "for frame " +
                    std::to_string(i + 1) + " give a non-finite step (entry " + std::to_string(k) +
                    "); frames before it are kept";
      res.failed_frame = i;
      break;
    }
    in.dq_prev = dq_prev;
    in.tau_prev = tau_prev;
    // ---- condense and solve ----
    FrameQpccResult qr;
    try {
      const cp::CondensedFrame cf = cp::condenseFrame(model, data, groups, selected);
      qr = solveFrameQpcc(cf, in, opt.qpcc);
    } catch (const Error& e) {
      res.failure = "frame " + std::to_string(i) + ": condensation: " + e.what();
      res.failed_frame = i;
      break;
    }
    if (!qr.ok) {
      res.failure = "frame " + std::to_string(i) + ": " + qr.failure;
      res.failed_frame = i;
      res.failed_status = qr.status;
      break;
    }
    // ---- the torque-driven step ----
    const VecX q_before = data.q;
    act.torque_nm = qr.tau;
    try {
      const cp::CoupledStepReport rep = cp::coupledStep(model, data, act, newton);
      rec.step_s = rep.total_s;
      rec.step_stick = rep.stick_contacts;
      rec.step_slide = rep.slide_contacts;
      rec.step_saturated = rep.saturated_joints;
    } catch (const Error& e) {
      res.failure = "frame " + std::to_string(i) + ": coupled step: " + e.what();
      res.failed_frame = i;
      break;
    }
    if (!data.q.allFinite() || !data.fem.x.allFinite()) {
      res.failure = "frame " + std::to_string(i) + ", stage coupled step: " +
                    (data.q.allFinite() ? "skin positions x" : "joint positions q") +
                    " are not finite; frames before it are kept";
      res.failed_frame = i;
      break;
    }
    // ---- record ----
    rec.q = data.q;
    rec.tau_nm = qr.tau;
    rec.qp_patch_force = qr.patch_force;
    Vec3 qp_sum = Vec3::Zero(), step_sum = Vec3::Zero();
    for (int k = 0; k < np; ++k) {
      Vec3 f = Vec3::Zero();
      for (int v : groups[static_cast<size_t>(k)].vertices) {
        const int c = cand_of[static_cast<size_t>(v)];
        if (c >= 0 && data.contact_mode[static_cast<size_t>(c)] != cp::ContactMode::kFree)
          f += data.contact_force[static_cast<size_t>(c)];
      }
      rec.step_patch_force.push_back(f);
      rec.force_diff_max_n =
          std::max(rec.force_diff_max_n, (f - qr.patch_force[static_cast<size_t>(k)]).norm());
      qp_sum += qr.patch_force[static_cast<size_t>(k)];
      step_sum += f;
    }
    rec.total_force_diff_n = (qp_sum - step_sum).norm();
    rec.qp_normal_force_n = qp_sum.z();
    rec.step_normal_force_n = step_sum.z();
    rec.has_cop = qr.has_cop;
    rec.cop = qr.cop;
    rec.cop_margin_m = qr.cop_margin_m;
    const cp::StepMeasures sm = cp::measureStep(model, data, mbd);
    if (sm.p_WCop) {
      rec.step_has_cop = true;
      rec.step_cop = *sm.p_WCop;
      if (!rec.support_polygon.empty())
        rec.step_cop_margin_m =
            physics::contact::signedDistanceToPolygon(rec.step_cop, rec.support_polygon);
    }
    for (PatchLabel l : qr.labels) rec.labels.push_back(patchLabelLetter(l));
    rec.rounds = static_cast<int>(qr.rounds.size());
    rec.round_log = qr.rounds;
    rec.converged = qr.converged;
    rec.slack_total = qr.slack_total;
    rec.objective = qr.objective;
    rec.assembly_s = qr.assembly_s;
    rec.factorization_s = qr.factorization_s;
    rec.solve_s = qr.solve_s;
    rec.condense_s = qr.condense_s;
    rec.qp_s = qr.qp_s;
    rec.frame_s = qr.condense_s + qr.qp_s;
    for (int j = 0; j < nj; ++j)
      res.torque_max_nm[j] = std::max(res.torque_max_nm[j], std::abs(qr.tau[j]));
    res.force_diff_max_n = std::max(res.force_diff_max_n, rec.force_diff_max_n);
    if (rec.has_cop && !rec.support_polygon.empty())
      res.cop_margin_min_m = std::min(res.cop_margin_min_m, rec.cop_margin_m);
    t_frame.push_back(rec.frame_s);
    t_asm.push_back(rec.assembly_s);
    t_fac.push_back(rec.factorization_s);
    t_sol.push_back(rec.solve_s);
    t_cond.push_back(rec.condense_s);
    t_qp.push_back(rec.qp_s);
    t_step.push_back(rec.step_s);
    physics::multibody::difference(sk, q_before, data.q, dq_prev);
    tau_prev = qr.tau;
    res.frames.push_back(std::move(rec));
    if (opt.on_step) opt.on_step(i + 1, data);
  }
  if (!std::isfinite(res.cop_margin_min_m)) res.cop_margin_min_m = 0;
  res.median_frame_s = median(t_frame);
  res.median_assembly_s = median(t_asm);
  res.median_factorization_s = median(t_fac);
  res.median_solve_s = median(t_sol);
  res.median_condense_s = median(t_cond);
  res.median_qp_s = median(t_qp);
  res.median_step_s = median(t_step);
  return res;
}

}  // namespace skinbot::motion
