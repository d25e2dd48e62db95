#include "motion/alternation/alternation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/log.h"
#include "core/progress.h"
#include "core/timer.h"

namespace skinbot::motion {

void validateAlternationOptions(const AlternationOptions& o) {
  if (o.skin_model != "none" && o.skin_model != "mass" && o.skin_model != "full")
    throwBadInput("alternation: skin_model '" + o.skin_model +
                  "' is not one of \"none\", \"mass\", \"full\"");
  if (o.max_rounds < 0 || o.max_rounds > 50)
    throwBadInput("alternation: max_rounds must be in [0, 50]");
  if (!(o.joint_tol_rad > 0)) throwBadInput("alternation: joint_tol_rad must be > 0");
  if (!(o.root_tol_m > 0)) throwBadInput("alternation: root_tol_m must be > 0");
  if (!(o.follow_growth >= 1)) throwBadInput("alternation: follow_growth must be >= 1");
  if (o.load_smoothing_frames < 0)
    throwBadInput("alternation: load_smoothing_frames must be >= 0");
}

std::pair<double, double> planChange(const SpacetimeResult& a, const SpacetimeResult& b, int nj) {
  if (a.q.size() != b.q.size())
    throwBadInput("planChange: plans of " + std::to_string(a.q.size()) + " and " +
                  std::to_string(b.q.size()) + " frames");
  double dj = 0, dr = 0;
  for (size_t i = 0; i < a.q.size(); ++i) {
    dj = std::max(dj, (a.q[i].tail(nj) - b.q[i].tail(nj)).lpNorm<Eigen::Infinity>());
    dr = std::max(dr, (a.q[i].head<3>() - b.q[i].head<3>()).norm());
  }
  return {dj, dr};
}

namespace {

std::vector<Vec3> rootPath(const SpacetimeResult& r) {
  std::vector<Vec3> p;
  p.reserve(r.q.size());
  for (const VecX& q : r.q) p.push_back(q.head<3>());
  return p;
}

/// The previous solution's frame variables as follow targets (same layout and references).
std::vector<VecX> followTargets(const physics::multibody::Model& model, const GaitPlan& plan,
                                const std::vector<SpacetimeFoot>& feet,
                                const SpacetimeOptions& options, const SpacetimeResult& prev) {
  const SpacetimeProblem layout(model, plan, feet, options);
  if (prev.x.size() != layout.numVariables())
    throwBadInput("alternation: the previous plan has " + std::to_string(prev.x.size()) +
                  " variables, the problem " + std::to_string(layout.numVariables()));
  std::vector<VecX> t;
  t.reserve(static_cast<size_t>(plan.frames));
  for (int i = 0; i < plan.frames; ++i)
    t.push_back(prev.x.segment(layout.frameOffset(i), layout.frameSize()));
  return t;
}

/// A configuration q (nq: root position, quaternion w x y z, joints) as the space-time frame
/// variables [p, r, theta] about the reference orientation R_ref (R = R_ref exp([r]x)).
VecX frameVariables(const VecX& q, const Mat3& R_ref) {
  const int n = static_cast<int>(q.size()) - 7;
  VecX x(6 + n);
  x.head<3>() = q.head<3>();
  const Eigen::Quaterniond Q(q(3), q(4), q(5), q(6));
  const Eigen::AngleAxisd aa(R_ref.transpose() * Q.normalized().toRotationMatrix());
  x.segment<3>(3) = aa.angle() * aa.axis();
  x.tail(n) = q.tail(n);
  return x;
}

}  // namespace

AlternationResult alternate(const GaitPlan& plan, const std::vector<SpacetimeFoot>& feet,
                            const SpacetimeSolveOptions& spacetime,
                            const TrackingOptions& tracking, const AlternationOptions& options,
                            const AlternationInputs& in) {
  validateAlternationOptions(options);
  if (in.coupled == nullptr) throwBadInput("alternation: no coupled model");
  if (!in.servo_targets) throwBadInput("alternation: no servo_targets function");
  const physics::coupling::CoupledModel& model = *in.coupled;
  const int nj = model.skeleton.numJoints();
  if (in.bare.numJoints() != nj || in.with_skin.numJoints() != nj)
    throwBadInput("alternation: the planning models and the coupled model differ in joints");
  const physics::multibody::Model& planning =
      options.skin_model == "none" ? in.bare : in.with_skin;
  const std::vector<LumpedSkin> lumped = lumpedSkin(in.with_skin, in.bare);
  const int rounds = options.skin_model == "full" ? options.max_rounds : 0;

  AlternationResult out;
  std::vector<std::vector<LinkLoad>> loads;  // per frame of the last skin pass
  std::vector<VecX> pass_q;                  // per frame of the last frame pass (or empty)
  const bool frame_pass = options.skin_model == "full" && options.frame_by_frame &&
                          !in.sole_groups.empty() && rounds > 0;
  SpacetimeSolveOptions so = spacetime;
  Progress progress("plan: alternation rounds", rounds + 1);
  for (int r = 0; r <= rounds; ++r, progress.step()) {
    const double t0 = nowSeconds();
    AlternationRound round;
    round.round = r;
    SpacetimeInputs si;
    const SpacetimeResult* warm = nullptr;
    if (r > 0) {
      const SpacetimeResult& prev = out.rounds.back().plan;
      warm = &prev;
      so.problem.weights.follow = spacetime.problem.weights.follow * std::pow(options.follow_growth, r - 1);
      round.follow_weight = so.problem.weights.follow;
      si.follow = followTargets(planning, plan, feet, so.problem, prev);
      for (size_t i = 0; i < pass_q.size() && i < si.follow.size(); ++i)
        if (pass_q[i].size() == planning.nq()) si.follow[i] = frameVariables(pass_q[i], prev.R_ref[i]);
      const auto smooth = smoothLoads(loads, options.load_smoothing_frames);
      si.external.resize(static_cast<size_t>(plan.frames));
      for (int i = 0; i < plan.frames; ++i) {
        si.external[i] = loadsAsWrenches(planning, prev.q[i], smooth[i]);
        for (const LinkLoad& l : smooth[i])
          round.max_skin_torque_nm = std::max(round.max_skin_torque_nm, l.torque_L.norm());
      }
    } else {
      so.problem.weights.follow = 0;
    }
    round.plan = solveSpacetime(planning, plan, feet, in.q0, so, si, warm);
    log::info("alternation round " + std::to_string(r) + ": space-time " + round.plan.status +
              ", " + std::to_string(round.plan.iterations) + " iterations, " +
              std::to_string(round.plan.seconds) + " s");
    if (r > 0) {
      const auto [dj, dr] = planChange(round.plan, out.rounds.back().plan, nj);
      round.max_joint_change_rad = dj;
      round.max_root_change_m = dr;
    }
    // The frame-by-frame pass (the skin's full dynamics along the plan), then the check.
    loads.assign(static_cast<size_t>(plan.frames), {});
    std::vector<std::vector<LinkLoad>> pass_loads(static_cast<size_t>(plan.frames));
    pass_q.clear();
    if (frame_pass && r < rounds) {
      FrameByFrameOptions fo = in.frame_options;
      fo.on_step = [&](int i, physics::coupling::CoupledData& data) {
        pass_loads[static_cast<size_t>(i)] = skinLinkLoads(model, data, in.vertex_link, lumped);
      };
      round.frames = runFrameByFrame(model, in.q0, in.vertex_link, in.sole_groups, plan,
                                     round.plan.q, fo);
      round.has_frames = true;
      pass_q.assign(static_cast<size_t>(plan.frames), VecX());
      pass_q[0] = in.q0;
      for (const FrameRecord& f : round.frames.frames)
        pass_q[static_cast<size_t>(f.frame + 1)] = f.q;
      log::info("alternation round " + std::to_string(r) + ": frame-by-frame " +
                std::to_string(round.frames.frames.size()) + " of " +
                std::to_string(plan.frames - 1) + " frames, median " +
                std::to_string(round.frames.median_frame_s) + " s per frame" +
                (round.frames.failure.empty() ? "" : " (" + round.frames.failure + ")"));
    }
    if (in.before_check) in.before_check(r);
    const TrackingObserver observe = [&](int i, physics::coupling::CoupledData& data,
                                         const physics::coupling::StepMeasures& m) {
      loads[static_cast<size_t>(i)] = skinLinkLoads(model, data, in.vertex_link, lumped);
      if (in.on_check_frame) in.on_check_frame(i, data, m);
    };
    round.check = trackPlan(model, in.q0, in.vertex_link, plan, in.servo_targets(round.plan),
                            rootPath(round.plan), tracking, observe);
    // The frame pass's loads where it got to (frame 0 is the rest state: the check's).
    for (size_t i = 1; i < loads.size(); ++i)
      if (!pass_loads[i].empty()) loads[i] = pass_loads[i];
    round.seconds = nowSeconds() - t0;
    const bool solved = round.plan.success;
    const bool checked = round.check.failure.empty();
    const bool agreed = r > 0 && round.max_joint_change_rad <= options.joint_tol_rad &&
                        round.max_root_change_m <= options.root_tol_m;
    out.rounds.push_back(std::move(round));
    if (in.after_round) in.after_round(out.rounds.back());
    if (!solved && so.problem.torque_limit_fraction > 0) {
      // Which motor? The same problem without the torque constraints.
      SpacetimeSolveOptions relaxed = so;
      relaxed.problem.torque_limit_fraction = 0;
      const SpacetimeResult* last = r > 0 ? &out.rounds[static_cast<size_t>(r) - 1].plan : nullptr;
      const SpacetimeResult free = solveSpacetime(planning, plan, feet, in.q0, relaxed, si, last);
      out.diagnosed = true;
      for (int j = 0; j < nj; ++j) {
        const double U = model.skeleton.links[j + 1].torque_limit_nm;
        if (U <= 0) continue;
        MotorDemand d;
        d.joint = j;
        d.limit_nm = so.problem.torque_limit_fraction * U;
        for (size_t i = 0; i < free.joint_torques.size(); ++i) {
          const double t = std::abs(free.joint_torques[i](j));
          d.need_nm = std::max(d.need_nm, t);
          if (t > d.limit_nm * (1 + 1e-6)) d.frames.push_back(static_cast<int>(i));
        }
        if (!d.frames.empty()) out.motor_demand.push_back(std::move(d));
      }
      log::info("alternation: diagnostic solve without torque constraints: " + free.status + ", " +
                std::to_string(out.motor_demand.size()) + " motors over their limit");
    }
    if (!solved) {
      out.stop_reason = "round " + std::to_string(r) + ": the space-time solve ended with " +
                        out.rounds.back().plan.status;
      return out;
    }
    if (!checked) {
      out.stop_reason = "round " + std::to_string(r) + ": the check in simulation failed (" +
                        out.rounds.back().check.failure + ")";
      return out;
    }
    if (rounds == 0) {
      out.converged = true;
      out.stop_reason = "one round (skin model \"" + options.skin_model + "\")";
      return out;
    }
    if (agreed) {
      out.converged = true;
      out.stop_reason = "rounds " + std::to_string(r - 1) + " and " + std::to_string(r) +
                        " agree within the tolerances";
      return out;
    }
    // Loads for frames the check did not reach (a failed step keeps the frames so far).
    if (loads[0].empty()) loads[0].assign(static_cast<size_t>(model.skeleton.numLinks()), {});
    for (size_t i = 1; i < loads.size(); ++i)
      if (loads[i].empty()) loads[i] = loads[i - 1];
  }
  out.stop_reason = "the maximum of " + std::to_string(rounds) + " rounds was reached";
  return out;
}

}  // namespace skinbot::motion
