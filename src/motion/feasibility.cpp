#include "motion/feasibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace skinbot::motion {

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

double planDistance(const SpacetimeResult& plan, const GaitPlan& gait) {
  if (plan.q.size() < 2) return 0;
  const double yaw0 = gait.yaw_rad.empty() ? 0.0 : gait.yaw_rad.front();
  const Vec2 heading(std::cos(yaw0), std::sin(yaw0));
  return (plan.q.back().head<2>() - plan.q.front().head<2>()).dot(heading);
}

}  // namespace

FeasibilityVerdict assessPlan(const SpacetimeResult& plan, const TrackingResult& check,
                              const GaitPlan& gait, const std::vector<std::string>& joint_names,
                              const VecX& limits, const FeasibilityRules& rules) {
  const int nj = static_cast<int>(joint_names.size());
  if (limits.size() != nj)
    throwBadInput("assessPlan: " + std::to_string(limits.size()) + " torque limits for " +
                  std::to_string(nj) + " joints");
  FeasibilityVerdict v;
  const int N = static_cast<int>(check.frames.size());
  if (!check.failure.empty())
    v.binding.push_back({"simulation", "coupled step", {N}, 0, "", check.failure,
                         "the check stopped at frame " + std::to_string(N) +
                             "; see the log for the failing step"});
  // Motors: frames at the limit, and what the plan asks of the motor there.
  for (int j = 0; j < nj; ++j) {
    if (limits(j) <= 0) continue;
    BindingConstraint b;
    for (int i = 0; i < N; ++i)
      if (check.frames[i].tau_nm.size() == nj &&
          std::abs(check.frames[i].tau_nm(j)) >= rules.saturation_ratio * limits(j))
        b.frames.push_back(i);
    const double share = N > 0 ? static_cast<double>(b.frames.size()) / N : 0.0;
    if (share <= rules.max_saturated_fraction) continue;
    double need = 0;
    for (const VecX& t : plan.joint_torques)
      if (t.size() == nj) need = std::max(need, std::abs(t(j)));
    b.kind = "motor";
    b.name = joint_names[j];
    b.amount = share;
    b.unit = "fraction of frames";
    b.detail = fmt("at its %.3g N·m limit on %.0f%% of the frames (at most %.0f%% allowed)",
                   limits(j), 100 * share, 100 * rules.max_saturated_fraction);
    b.relax = fmt("the plan asks up to %.3g N·m of it: a motor of %.3g N·m or more at this joint, "
                  "a folding region or a softer or thinner skin over it, or a lower speed / "
                  "longer cycle",
                  need, std::max(need, limits(j)) * 1.25);
    v.binding.push_back(std::move(b));
  }
  // COP against the scheduled support polygon.
  {
    BindingConstraint b;
    double worst = 0;
    for (int i = 0; i < N; ++i) {
      const TrackedFrame& f = check.frames[i];
      if (f.normal_force_n <= 0) continue;
      if (!f.has_cop || f.cop_margin_m < 0) {
        b.frames.push_back(i);
        if (f.has_cop) worst = std::min(worst, f.cop_margin_m);
      }
    }
    if (!b.frames.empty()) {
      b.kind = "cop";
      b.name = "support polygon";
      b.amount = -worst;
      b.unit = "m";
      b.detail = fmt("the COP leaves the scheduled support polygon on %.0f frames, by up to %.3g m",
                     static_cast<double>(b.frames.size()), -worst);
      b.relax = fmt("a longer cycle or lower speed (asked %.3g m/s), more sway towards the "
                    "support, a lower COM, or a wider stance by %.3g m",
                    gait.speed_m_s, -worst);
      v.binding.push_back(std::move(b));
    }
  }
  // Contact outside the scheduled stance soles.
  {
    BindingConstraint b;
    int most = 0;
    for (int i = 0; i < N; ++i)
      if (check.frames[i].unscheduled_contacts > 0) {
        b.frames.push_back(i);
        most = std::max(most, check.frames[i].unscheduled_contacts);
      }
    if (!b.frames.empty()) {
      b.kind = "contact";
      b.name = "ground";
      b.amount = most;
      b.unit = "skin vertices";
      b.detail = fmt("skin outside the scheduled stance soles touches the ground on %.0f frames "
                     "(up to %.0f vertices)",
                     static_cast<double>(b.frames.size()), most);
      b.relax = "a higher step (swing feet), a higher COM (belly, knees), or motors that hold the "
                "planned angles (see the motor constraints)";
      v.binding.push_back(std::move(b));
    }
  }
  // Distance.
  const double want = planDistance(plan, gait);
  if (std::abs(want) > 1e-6) {
    const double err = std::abs(check.distance_m - want) / std::abs(want);
    if (err > rules.distance_tolerance) {
      BindingConstraint b;
      b.kind = "distance";
      b.name = "travel";
      b.amount = err;
      b.unit = "fraction of the planned distance";
      b.detail = fmt("the simulation travels %.3g m of the plan's %.3g m (%.0f%% off)",
                     check.distance_m, want, 100 * err);
      b.relax = "follows from the constraints above (slips, saturated motors); otherwise a "
                "higher friction sole or a shorter stride";
      v.binding.push_back(std::move(b));
    }
  }
  v.feasible = v.binding.empty();
  return v;
}

}  // namespace skinbot::motion
