#include "pipeline/plan_outputs.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/units.h"
#include "pipeline/step_recorder.h"

namespace skinbot::pipeline {
using nlohmann::json;

namespace {


std::vector<std::string> jointNames(const design::RobotSpec& robot) {
  std::vector<std::string> n;
  for (const auto& l : robot.links)
    if (l.parent >= 0) n.push_back(l.joint_name);
  return n;
}

double jointLimit(const design::RobotSpec& robot, int j) {
  const auto& l = robot.links[static_cast<size_t>(j + 1)];
  return design::jointTorqueLimit(robot, l);
}

Vec2 rollPitchDeg(const VecX& q) {
  const Mat3 R = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  return kRadToDeg * Vec2(std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)));
}

/// Range (max - min) of roll and pitch over configurations (deg).
Vec2 rollPitchRange(const std::vector<VecX>& qs) {
  Vec2 lo = Vec2::Constant(1e9), hi = Vec2::Constant(-1e9);
  for (const auto& q : qs) {
    const Vec2 rp = rollPitchDeg(q);
    lo = lo.cwiseMin(rp);
    hi = hi.cwiseMax(rp);
  }
  return qs.empty() ? Vec2::Zero() : Vec2(hi - lo);
}

json perJoint(const design::RobotSpec& robot, const VecX& v, int digits) {
  json o = json::object();
  const auto names = jointNames(robot);
  const double s = std::pow(10.0, digits);
  for (size_t j = 0; j < names.size() && static_cast<int>(j) < v.size(); ++j)
    o[names[j]] = std::round(v[static_cast<int>(j)] * s) / s;
  return o;
}

double r4(double x) { return std::isfinite(x) ? std::round(x * 1e4) / 1e4 : x; }

}  // namespace

json trackingFigures(const motion::TrackingResult& r, const design::RobotSpec& robot) {
  json j;
  j["frames"] = static_cast<int>(r.frames.size());
  j["distance_m"] = r4(r.distance_m);
  j["speed_m_s"] = r4(r.speed_m_s);
  j["torque_max_nm"] = perJoint(robot, r.torque_max_nm, 3);
  j["saturated_fraction"] = perJoint(robot, r.saturated_fraction, 3);
  j["cop_margin_min_m"] = r4(r.cop_margin_min_m);
  j["cop_outside_frames"] = r.cop_outside_frames;
  j["unscheduled_contact_frames"] = r.unscheduled_contact_frames;
  j["backward_slips"] = r.backward_slips;
  j["root_roll_range_deg"] = std::round(r.root_roll_range_deg * 100) / 100;
  j["root_pitch_range_deg"] = std::round(r.root_pitch_range_deg * 100) / 100;
  j["root_path_error_m"] = r4(r.root_path_error_m);
  j["step_time_median_s"] = r4(r.step_time_median_s);
  j["failure"] = r.failure.empty() ? json(nullptr) : json(r.failure);
  return j;
}

json bindingJson(const motion::FeasibilityVerdict& v) {
  json out = json::array();
  for (const auto& b : v.binding) {
    json j;
    j["kind"] = b.kind;
    j["name"] = b.name;
    j["frame_count"] = static_cast<int>(b.frames.size());
    if (!b.frames.empty()) {
      j["first_frame"] = b.frames.front();
      j["last_frame"] = b.frames.back();
    }
    if (b.frames.size() <= 50) j["frames"] = b.frames;
    j["amount"] = std::round(b.amount * 1e4) / 1e4;
    j["unit"] = b.unit;
    j["detail"] = b.detail;
    j["relax"] = b.relax;
    out.push_back(j);
  }
  return out;
}


json frameByFrameSummary(const motion::AlternationResult& alt) {
  std::vector<double> frame, asm_s, fac, sol, qp, step;
  int rounds_max = 0, frames = 0;
  for (const auto& r : alt.rounds) {
    if (!r.has_frames) continue;
    for (const auto& f : r.frames.frames) {
      frame.push_back(f.frame_s);
      asm_s.push_back(f.assembly_s);
      fac.push_back(f.factorization_s);
      sol.push_back(f.solve_s);
      qp.push_back(f.qp_s);
      step.push_back(f.step_s);
      rounds_max = std::max(rounds_max, f.rounds);
      ++frames;
    }
  }
  json j;
  if (frame.empty()) {
    j["per_frame_optimization_s"] = nullptr;
    j["per_frame_breakdown_s"] = nullptr;
  } else {
    j["per_frame_optimization_s"] = r4(median(frame));
    j["per_frame_breakdown_s"] = {{"assembly", r4(median(asm_s))},
                                  {"factorization", r4(median(fac))},
                                  {"condensation_solves", r4(median(sol))},
                                  {"qp_rounds", r4(median(qp))},
                                  {"coupled_step", r4(median(step))}};
  }
  j["frame_qp_rounds_max"] = rounds_max;
  j["frame_frames"] = frames;
  return j;
}

json alternationJson(const motion::AlternationResult& alt, const design::RobotSpec& robot) {
  json rounds = json::array();
  for (const motion::AlternationRound& r : alt.rounds) {
    json j;
    j["round"] = r.round;
    j["spacetime_status"] = r.plan.status;
    j["spacetime_iterations"] = r.plan.iterations;
    j["spacetime_s"] = r4(r.plan.seconds);
    j["follow_weight"] = r4(r.follow_weight);
    j["max_joint_change_deg"] = std::round(r.max_joint_change_rad * 180.0 / M_PI * 1000) / 1000;
    j["max_root_change_m"] = r4(r.max_root_change_m);
    j["max_skin_torque_nm"] = r4(r.max_skin_torque_nm);
    j["seconds"] = r4(r.seconds);
    j["simulation"] = trackingFigures(r.check, robot);
    if (r.has_frames) {
      const auto& fb = r.frames;
      json f;
      f["frames_done"] = static_cast<int>(fb.frames.size());
      f["failure"] = fb.failure.empty() ? json(nullptr) : json(fb.failure);
      f["torque_max_nm"] = perJoint(robot, fb.torque_max_nm, 3);
      f["force_diff_max_n"] = r4(fb.force_diff_max_n);
      f["cop_margin_min_m"] = r4(fb.cop_margin_min_m);
      f["median_frame_s"] = r4(fb.median_frame_s);
      f["median_step_s"] = r4(fb.median_step_s);
      int unconverged = 0;
      for (const auto& fr : fb.frames) unconverged += fr.converged ? 0 : 1;
      f["unconverged_frames"] = unconverged;
      j["frame_by_frame"] = f;
    }
    rounds.push_back(j);
  }
  return {{"rounds", rounds}, {"converged", alt.converged}, {"stop_reason", alt.stop_reason}};
}

json planFigures(const motion::SpacetimeResult& r, const motion::GaitPlan& plan,
                 const design::RobotSpec& robot) {
  json j;
  const int n = static_cast<int>(r.q.size());
  j["frames"] = n;
  const double yaw0 = plan.yaw_rad.empty() ? 0.0 : plan.yaw_rad.front();
  const Vec2 heading(std::cos(yaw0), std::sin(yaw0));
  const double distance = n > 0 ? (r.q.back().head<2>() - r.q.front().head<2>()).dot(heading) : 0;
  const double duration = (n - 1) * plan.timestep_s;
  j["distance_m"] = r4(distance);
  j["speed_m_s"] = r4(duration > 0 ? distance / duration : 0.0);
  const int nj = r.joint_torques.empty() ? 0 : static_cast<int>(r.joint_torques.front().size());
  VecX tmax = VecX::Zero(nj), sat = VecX::Zero(nj);
  for (const auto& t : r.joint_torques)
    for (int k = 0; k < nj; ++k) {
      tmax[k] = std::max(tmax[k], std::abs(t[k]));
      const double lim = jointLimit(robot, k);
      if (lim > 0 && std::abs(t[k]) >= 0.99 * lim) sat[k] += 1;
    }
  if (n > 0) sat /= n;
  j["torque_max_nm"] = perJoint(robot, tmax, 3);
  j["saturated_fraction"] = perJoint(robot, sat, 3);
  double margin = std::numeric_limits<double>::infinity();
  int outside = 0;
  for (size_t i = 0; i < r.cop_margin_m.size(); ++i) {
    // The end frames carry no inverse dynamics (no wrenches): their COP is the COM projection.
    margin = std::min(margin, r.cop_margin_m[i]);
    outside += r.cop_margin_m[i] < 0;
  }
  j["cop_margin_min_m"] = r4(std::isfinite(margin) ? margin : -1.0);
  j["cop_outside_frames"] = outside;
  int swing_below = 0, slips = 0;
  for (size_t f = 0; f < plan.feet.size(); ++f) {
    double start = 0;
    bool in = false, counted = false;
    for (int i = 0; i < n && i < static_cast<int>(r.p_WSole.size()); ++i) {
      const Vec3& p = r.p_WSole[static_cast<size_t>(i)][f];
      const bool st = plan.feet[f].stance[static_cast<size_t>(i)] != 0;
      if (!st && p.z() < -1e-3) ++swing_below;
      if (!st) {
        in = false;
        continue;
      }
      const double s = p.head<2>().dot(heading);
      if (!in) in = true, start = s, counted = false;
      else if (!counted && start - s > 0.005) ++slips, counted = true;
    }
  }
  j["unscheduled_contact_frames"] = swing_below;
  j["backward_slips"] = slips;
  const Vec2 rp = rollPitchRange(r.q);
  j["root_roll_range_deg"] = std::round(rp.x() * 100) / 100;
  j["root_pitch_range_deg"] = std::round(rp.y() * 100) / 100;
  j["status"] = r.status;
  j["success"] = r.success;
  j["iterations"] = r.iterations;
  j["seconds"] = r4(r.seconds);
  j["max_constraint_violation"] = r.max_constraint_violation;
  j["max_root_residual"] = r.max_root_residual;
  json terms = json::object();
  for (const auto& [k, v] : r.objective_terms) terms[k] = v;
  j["objective_terms"] = terms;
  return j;
}

std::string planCsv(const motion::SpacetimeResult& r, const motion::GaitPlan& plan,
                    const design::RobotSpec& robot) {
  std::ostringstream s;
  s.precision(9);
  const auto names = jointNames(robot);
  s << "time_s,root_x_m,root_y_m,root_z_m,quat_w,quat_x,quat_y,quat_z";
  for (const auto& n : names) s << "," << n << "_rad";
  for (const auto& n : names) s << "," << n << "_torque_nm";
  for (const auto& f : plan.feet)
    for (const char* c : {"fx_n", "fy_n", "fz_n", "tx_nm", "ty_nm", "tz_nm"})
      s << "," << f.leg << "_" << c;
  s << ",cop_x_m,cop_y_m,cop_margin_m,com_x_m,com_y_m,com_z_m\n";
  for (size_t i = 0; i < r.q.size(); ++i) {
    s << i * plan.timestep_s;
    for (int k = 0; k < r.q[i].size(); ++k) s << "," << r.q[i][k];
    for (int k = 0; k < static_cast<int>(names.size()); ++k)
      s << "," << (i < r.joint_torques.size() ? r.joint_torques[i][k] : 0.0);
    for (size_t f = 0; f < plan.feet.size(); ++f)
      for (int c = 0; c < 6; ++c)
        s << "," << (i < r.wrenches.size() && f < r.wrenches[i].size() ? r.wrenches[i][f][c] : 0.0);
    s << "," << r.cop[i].x() << "," << r.cop[i].y() << "," << r.cop_margin_m[i] << ","
      << r.com[i].x() << "," << r.com[i].y() << "," << r.com[i].z() << "\n";
  }
  return s.str();
}

std::string trackingCsv(const motion::TrackingResult& r, const design::RobotSpec& robot) {
  std::ostringstream s;
  s.precision(9);
  const auto names = jointNames(robot);
  s << "time_s,root_x_m,root_y_m,root_z_m,quat_w,quat_x,quat_y,quat_z";
  for (const auto& n : names) s << "," << n << "_rad";
  for (const auto& n : names) s << "," << n << "_torque_nm";
  s << ",cop_x_m,cop_y_m,cop_margin_m,com_x_m,com_y_m,com_z_m,normal_force_n,"
       "unscheduled_contacts\n";
  for (const auto& f : r.frames) {
    s << f.t_s;
    for (int k = 0; k < f.q.size(); ++k) s << "," << f.q[k];
    for (int k = 0; k < f.tau_nm.size(); ++k) s << "," << f.tau_nm[k];
    if (f.has_cop)
      s << "," << f.p_WCop.x() << "," << f.p_WCop.y() << "," << f.cop_margin_m;
    else
      s << ",,,";
    s << "," << f.p_WCom.x() << "," << f.p_WCom.y() << "," << f.p_WCom.z() << ","
      << f.normal_force_n << "," << f.unscheduled_contacts << "\n";
  }
  return s.str();
}

namespace {

report::Series series(const std::string& name, const std::vector<double>& x,
                      const std::vector<double>& y, bool dashed = false) {
  report::Series s;
  s.name = name;
  s.x = x;
  s.y = y;
  s.dashed = dashed;
  return s;
}

std::vector<double> planTimes(size_t n, double dt) {
  std::vector<double> t(n);
  for (size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * dt;
  return t;
}

std::vector<double> trackTimes(const motion::TrackingResult& r) {
  std::vector<double> t;
  for (const auto& f : r.frames) t.push_back(f.t_s);
  return t;
}

void torqueLimits(report::LinePlot& p, double limit) {
  report::HLine up, lo;
  up.y = limit;
  up.label = "+limit";
  lo.y = -limit;
  lo.label = "-limit";
  p.hlines = {up, lo};
}

}  // namespace

std::map<std::string, report::LinePlot> planPlots(const motion::SpacetimeResult& plan,
                                                  const motion::SpacetimeResult& base,
                                                  const motion::TrackingResult& sim,
                                                  const motion::TrackingResult& bsim,
                                                  const motion::GaitPlan& gait,
                                                  const design::RobotSpec& robot) {
  std::map<std::string, report::LinePlot> plots;
  const auto names = jointNames(robot);
  const std::vector<double> tp = planTimes(plan.q.size(), gait.timestep_s);
  const std::vector<double> tb = planTimes(base.q.size(), gait.timestep_s);
  const std::vector<double> ts = trackTimes(sim), tbs = trackTimes(bsim);
  // Joint angles of the front-left leg (the first leg in link order).
  int shown = 0;
  for (size_t j = 0; j < names.size() && shown < 3; ++j) {
    const auto& l = robot.links[j + 1];
    if (l.kind != "leg" || l.leg != robot.links[1].leg) continue;
    const int k = 7 + static_cast<int>(j);
    auto angle = [&](const auto& qs) {
      std::vector<double> y;
      for (const auto& q : qs) y.push_back(kRadToDeg * q[k]);
      return y;
    };
    std::vector<double> ys, ybs;
    for (const auto& f : sim.frames) ys.push_back(kRadToDeg * f.q[k]);
    for (const auto& f : bsim.frames) ybs.push_back(kRadToDeg * f.q[k]);
    report::LinePlot p;
    p.title = "Joint angle: " + names[j];
    p.x_label = "time (s)";
    p.y_label = "angle (°)";
    p.series.push_back(series("kinematic-only plan", tb, angle(base.q), true));
    if (!ybs.empty()) p.series.push_back(series("kinematic-only, simulated", tbs, ybs));
    p.series.push_back(series("optimized plan", tp, angle(plan.q), true));
    if (!ys.empty()) p.series.push_back(series("optimized, simulated", ts, ys));
    plots["angle_" + std::to_string(shown++)] = p;
  }
  report::LinePlot pt;
  pt.title = "Motor torques of the plan (inverse dynamics)";
  pt.x_label = "time (s)";
  pt.y_label = "torque (N·m)";
  pt.legend = false;
  report::LinePlot ps = pt;
  ps.title = "Motor torques in the simulation (servos tracking the plan)";
  for (size_t j = 0; j < names.size(); ++j) {
    std::vector<double> y, ysim;
    for (const auto& t : plan.joint_torques) y.push_back(t[static_cast<int>(j)]);
    for (const auto& f : sim.frames) ysim.push_back(f.tau_nm[static_cast<int>(j)]);
    if (!y.empty()) pt.series.push_back(series(names[j], tp, y));
    if (!ysim.empty()) ps.series.push_back(series(names[j], ts, ysim));
  }
  torqueLimits(pt, robot.motor.torque_limit_nm);
  torqueLimits(ps, robot.motor.torque_limit_nm);
  if (!pt.series.empty()) plots["torques_plan"] = pt;
  if (!ps.series.empty()) plots["torques_sim"] = ps;
  auto trackSeries = [](const motion::TrackingResult& r, auto f) {
    std::vector<double> y;
    for (const auto& fr : r.frames) y.push_back(f(fr));
    return y;
  };
  report::LinePlot pc;
  pc.title = "Centre of mass height";
  pc.x_label = "time (s)";
  pc.y_label = "height (m)";
  {
    std::vector<double> y;
    for (const auto& c : plan.com) y.push_back(c.z());
    pc.series.push_back(series("optimized plan", tp, y, true));
  }
  if (!sim.frames.empty())
    pc.series.push_back(series("optimized, simulated", ts,
                               trackSeries(sim, [](const auto& f) { return f.p_WCom.z(); })));
  if (!bsim.frames.empty())
    pc.series.push_back(series("kinematic-only, simulated", tbs,
                               trackSeries(bsim, [](const auto& f) { return f.p_WCom.z(); })));
  plots["com_height"] = pc;
  report::LinePlot pm;
  pm.title = "COP margin to the scheduled support polygon (positive inside)";
  pm.x_label = "time (s)";
  pm.y_label = "margin (m)";
  {
    std::vector<double> x, y;
    for (size_t i = 0; i < plan.cop_margin_m.size(); ++i)
      if (std::isfinite(plan.cop_margin_m[i])) x.push_back(tp[i]), y.push_back(plan.cop_margin_m[i]);
    if (!y.empty()) pm.series.push_back(series("optimized plan", x, y, true));
  }
  auto marginSeries = [&](const motion::TrackingResult& r, const std::string& name) {
    std::vector<double> x, y;
    for (const auto& f : r.frames)
      if (f.has_cop) x.push_back(f.t_s), y.push_back(f.cop_margin_m);
    if (!y.empty()) pm.series.push_back(series(name, x, y));
  };
  marginSeries(sim, "optimized, simulated");
  marginSeries(bsim, "kinematic-only, simulated");
  report::HLine zero;
  zero.y = 0;
  zero.label = "polygon edge";
  pm.hlines = {zero};
  if (!pm.series.empty()) plots["cop_margin"] = pm;
  report::LinePlot pr;
  pr.title = "Root roll in the simulation";
  pr.x_label = "time (s)";
  pr.y_label = "roll (°)";
  if (!sim.frames.empty())
    pr.series.push_back(series("optimized, simulated", ts, trackSeries(sim, [](const auto& f) {
                                 return rollPitchDeg(f.q).x();
                               })));
  if (!bsim.frames.empty())
    pr.series.push_back(series("kinematic-only, simulated", tbs, trackSeries(bsim, [](const auto& f) {
                                 return rollPitchDeg(f.q).x();
                               })));
  if (!pr.series.empty()) plots["root_roll"] = pr;
  return plots;
}

}  // namespace skinbot::pipeline

namespace skinbot::pipeline {

std::map<std::string, report::LinePlot> framePassPlots(const motion::AlternationResult& alt,
                                                       const motion::GaitPlan& gait,
                                                       const design::RobotSpec& robot) {
  std::map<std::string, report::LinePlot> plots;
  const motion::AlternationRound* pass = nullptr;
  for (const auto& r : alt.rounds)
    if (r.has_frames && !r.frames.frames.empty()) pass = &r;
  if (pass == nullptr || gait.feet.empty()) return plots;
  const auto& frames = pass->frames.frames;
  // Frames at the first foot's lift-off, mid-swing and touch-down (QP frame i goes to i + 1).
  const std::vector<char>& st = gait.feet.front().stance;
  int lift = -1, touch = -1;
  for (size_t i = 1; i < st.size(); ++i) {
    if (lift < 0 && st[i - 1] && !st[i]) lift = static_cast<int>(i) - 1;
    if (lift >= 0 && touch < 0 && !st[i - 1] && st[i]) touch = static_cast<int>(i) - 1;
  }
  std::vector<std::pair<std::string, int>> picks;
  if (lift >= 0) picks.push_back({"lift-off", lift});
  if (lift >= 0 && touch > lift) picks.push_back({"mid-swing", (lift + touch) / 2});
  if (touch >= 0) picks.push_back({"touch-down", touch});
  report::LinePlot pq;
  pq.title = "QPCC rounds (round " + std::to_string(pass->round) + "): objective per labelling round";
  pq.x_label = "labelling round";
  pq.y_label = "objective / final objective";
  for (const auto& [name, i] : picks) {
    if (i < 0 || i >= static_cast<int>(frames.size())) continue;
    const auto& log = frames[static_cast<size_t>(i)].round_log;
    if (log.empty()) continue;
    const double last = std::abs(log.back().objective) > 0 ? std::abs(log.back().objective) : 1.0;
    std::vector<double> x, y;
    for (size_t k = 0; k < log.size(); ++k) {
      x.push_back(static_cast<double>(k));
      y.push_back(log[k].objective / last);
    }
    char label[96];
    std::snprintf(label, sizeof label, "%s (frame %d, %zu rounds)", name.c_str(), i, log.size());
    pq.series.push_back(series(label, x, y));
  }
  if (!pq.series.empty()) plots["qpcc_rounds"] = pq;
  report::LinePlot pt;
  pt.title = "Motor torques of the frame-by-frame QPCC (round " + std::to_string(pass->round) + ")";
  pt.x_label = "time (s)";
  pt.y_label = "torque (N·m)";
  pt.legend = false;
  const std::vector<std::string> names = jointNames(robot);
  for (size_t j = 0; j < names.size(); ++j) {
    std::vector<double> x, y;
    for (const auto& f : frames) {
      x.push_back(f.t_s);
      y.push_back(f.tau_nm[static_cast<int>(j)]);
    }
    pt.series.push_back(series(names[j], x, y));
  }
  torqueLimits(pt, robot.motor.torque_limit_nm);
  if (!pt.series.empty()) plots["torques_frame"] = pt;
  return plots;
}

}  // namespace skinbot::pipeline
