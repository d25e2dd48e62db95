// SpacetimeProblem's layout, its residual and constraint groups, and their evaluation.
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/error.h"
#include "motion/spacetime/spacetime_impl.h"

namespace skinbot::motion {

const char* groupName(GroupKind kind) {
  switch (kind) {
    case GroupKind::kTorque:
      return "torque";
    case GroupKind::kSmooth:
      return "smooth";
    case GroupKind::kCom:
      return "com";
    case GroupKind::kEndEffector:
      return "end_effector";
    case GroupKind::kFollow:
      return "follow";
    case GroupKind::kOrientation:
      return "orientation";
    case GroupKind::kGround:
      return "ground";
    case GroupKind::kNoSlide:
      return "no_slide";
    case GroupKind::kRoot:
      return "root_dynamics";
    case GroupKind::kCop:
      return "cop";
    case GroupKind::kFriction:
      return "friction";
    case GroupKind::kSpeed:
      return "servo_speed";
    case GroupKind::kPeriodic:
      return "periodic";
    case GroupKind::kComPolygon:
      return "com_polygon";
    case GroupKind::kMotor:
      return "motor_torque";
  }
  return "?";
}

std::vector<int> SpacetimeProblem::Impl::frameCols(int i) const {
  std::vector<int> c(nx);
  for (int j = 0; j < nx; ++j) c[j] = frameOffset(i) + j;
  return c;
}

std::vector<int> SpacetimeProblem::Impl::stanceFeet(int i) const {
  std::vector<int> s;
  for (int k = 0; k < static_cast<int>(feet.size()); ++k)
    if (wrench_offset[i][k] >= 0) s.push_back(k);
  return s;
}

std::vector<int> SpacetimeProblem::Impl::stencilCols(int i) const {
  std::vector<int> c = frameCols(i - 1);
  const std::vector<int> c0 = frameCols(i);
  c.insert(c.end(), c0.begin(), c0.end());
  for (int k : stanceFeet(i))
    for (int j = 0; j < 6; ++j) c.push_back(wrench_offset[i][k] + j);
  const std::vector<int> cp = frameCols(i + 1);
  c.insert(c.end(), cp.begin(), cp.end());
  return c;
}

void SpacetimeProblem::Impl::buildLayout() {
  const int F = static_cast<int>(feet.size());
  frame_offset.resize(N);
  wrench_offset.assign(N, std::vector<int>(F, -1));
  int at = 0;
  for (int i = 0; i < N; ++i) {
    frame_offset[i] = at;
    at += nx;
    if (options.kinematic_only || !interior(i)) continue;
    for (int k = 0; k < F; ++k) {
      if (!stance(i, k)) continue;
      wrench_offset[i][k] = at;
      at += 6;
    }
  }
  nvar = at;
  // Support polygons from the plan's stance soles and orientation windows.
  const int window = static_cast<int>(std::lround(options.orientation_window_s / dt));
  polygons.resize(N);
  orient_active.assign(N, std::vector<char>(F, 0));
  for (int i = 0; i < N; ++i) {
    std::vector<Vec2> pts;
    for (int k = 0; k < F; ++k) {
      if (!stance(i, k)) continue;
      const Vec2 c = plan.feet[k].p_WSole[i].head<2>();
      for (const Vec2& o : feet[k].outline_m) pts.push_back(c + o);
    }
    polygons[i] = convexSupportPolygon(pts, options.cop_inset_m);
    for (int k = 0; k < F; ++k)
      for (int j = std::max(0, i - window); j <= std::min(N - 1, i + window); ++j)
        if (stance(j, k)) orient_active[i][k] = 1;
  }
}

void SpacetimeProblem::Impl::buildGroups() {
  const int F = static_cast<int>(feet.size());
  const double inf = kNlpInfinity;
  auto addR = [&](GroupKind kind, int i, int rows, std::vector<int> cols,
                  std::vector<int> fs = {}) {
    Group g;
    g.kind = kind;
    g.frame = i;
    g.rows = rows;
    g.cols = std::move(cols);
    g.feet = std::move(fs);
    g.first_row = num_residuals;
    num_residuals += rows;
    residual_groups.push_back(std::move(g));
  };
  auto addC = [&](GroupKind kind, int i, int rows, std::vector<int> cols, double lo, double hi,
                  std::vector<int> fs = {}) {
    if (rows == 0) return;
    Group g;
    g.kind = kind;
    g.frame = i;
    g.rows = rows;
    g.cols = std::move(cols);
    g.feet = std::move(fs);
    g.lower = lo;
    g.upper = hi;
    g.first_row = num_constraints;
    g.first_nnz = jac_nnz;
    num_constraints += rows;
    jac_nnz += rows * static_cast<int>(g.cols.size());
    constraint_groups.push_back(std::move(g));
  };
  auto thetaCols = [&](int i) {
    std::vector<int> c(n);
    for (int j = 0; j < n; ++j) c[j] = frameOffset(i) + 6 + j;
    return c;
  };
  const SpacetimeWeights& w = options.weights;
  std::vector<int> motor_joints;
  if (options.torque_limit_fraction > 0)
    for (int j = 0; j < n; ++j)
      if (model.links[j + 1].torque_limit_nm > 0) motor_joints.push_back(j);
  for (int i = 0; i < N; ++i) {
    // Residuals.
    if (interior(i) && !options.kinematic_only && w.torque > 0)
      addR(GroupKind::kTorque, i, n, stencilCols(i));
    if (interior(i) && w.smoothness > 0) {
      std::vector<int> c = frameCols(i - 1), c0 = frameCols(i), cp = frameCols(i + 1);
      c.insert(c.end(), c0.begin(), c0.end());
      c.insert(c.end(), cp.begin(), cp.end());
      addR(GroupKind::kSmooth, i, nx, c);
    }
    if (w.com > 0) addR(GroupKind::kCom, i, 3, frameCols(i));
    if (w.end_effector > 0) addR(GroupKind::kEndEffector, i, 3 * F, frameCols(i));
    if (!inputs.follow.empty() && w.follow > 0) addR(GroupKind::kFollow, i, nx, frameCols(i));
    std::vector<int> active, on_ground, no_slide;
    for (int k = 0; k < F; ++k) {
      if (orient_active[i][k]) active.push_back(k);
      if (stance(i, k)) on_ground.push_back(k);
      if (i > 0 && stance(i, k) && stance(i - 1, k)) no_slide.push_back(k);
    }
    if (w.orientation > 0 && !active.empty())
      addR(GroupKind::kOrientation, i, 3 * static_cast<int>(active.size()), frameCols(i), active);
    // Constraints.
    addC(GroupKind::kGround, i, static_cast<int>(on_ground.size()), frameCols(i), 0, 0, on_ground);
    if (!no_slide.empty()) {
      std::vector<int> c = frameCols(i - 1), c0 = frameCols(i);
      c.insert(c.end(), c0.begin(), c0.end());
      addC(GroupKind::kNoSlide, i, 2 * static_cast<int>(no_slide.size()), c, 0, 0, no_slide);
    }
    const int E = static_cast<int>(polygons[i].edges.size());
    if (interior(i) && !options.kinematic_only) {
      addC(GroupKind::kRoot, i, 6, stencilCols(i), 0, 0);
      const std::vector<int> st = stanceFeet(i);
      if (!st.empty()) addC(GroupKind::kCop, i, E, stencilCols(i), -inf, 0);
      std::vector<int> wc;
      for (int k : st)
        for (int j = 0; j < 6; ++j) wc.push_back(wrench_offset[i][k] + j);
      addC(GroupKind::kFriction, i, 10 * static_cast<int>(st.size()), wc, -inf, 0, st);
      if (!motor_joints.empty()) {
        // |tau_j| / (fraction U_j) <= 1 for every motor joint (DESIGN.md: torque limits).
        addC(GroupKind::kMotor, i, static_cast<int>(motor_joints.size()), stencilCols(i), -1, 1);
        constraint_groups.back().joints = motor_joints;
      }
    }
    if (options.kinematic_only && !on_ground.empty())
      addC(GroupKind::kComPolygon, i, E, frameCols(i), -inf, 0);
    if (i + 1 < N) {
      std::vector<int> c = thetaCols(i), cp = thetaCols(i + 1);
      c.insert(c.end(), cp.begin(), cp.end());
      const double s = options.max_speed_rad_s * dt;
      addC(GroupKind::kSpeed, i, n, c, -s, s);
    }
  }
  if (plan.periodic) {
    std::vector<int> c = thetaCols(0), cp = thetaCols(N - 1);
    c.insert(c.end(), cp.begin(), cp.end());
    addC(GroupKind::kPeriodic, N - 1, n, c, 0, 0);
  }
}

bool isNonlinearConstraint(GroupKind kind) {
  return kind == GroupKind::kGround || kind == GroupKind::kNoSlide || kind == GroupKind::kRoot ||
         kind == GroupKind::kMotor ||
         kind == GroupKind::kCop || kind == GroupKind::kComPolygon;
}

void SpacetimeProblem::Impl::buildHessianStructure() {
  std::unordered_map<long long, int> index;
  index.reserve(static_cast<size_t>(nvar) * 64);
  std::vector<Group*> groups;
  for (Group& g : residual_groups) groups.push_back(&g);
  if (options.constraint_curvature)
    for (Group& g : constraint_groups)
      if (isNonlinearConstraint(g.kind)) groups.push_back(&g);
  for (Group* gp : groups) {
    Group& g = *gp;
    const int c = static_cast<int>(g.cols.size());
    g.hess_index.resize(static_cast<size_t>(c) * (c + 1) / 2);
    int at = 0;
    for (int a = 0; a < c; ++a)
      for (int b = 0; b <= a; ++b) {
        const int r = std::max(g.cols[a], g.cols[b]), s = std::min(g.cols[a], g.cols[b]);
        const long long key = static_cast<long long>(r) * nvar + s;
        auto [it, fresh] = index.emplace(key, static_cast<int>(hess_rows.size()));
        if (fresh) {
          hess_rows.push_back(r);
          hess_cols.push_back(s);
        }
        g.hess_index[at++] = it->second;
      }
  }
}

void SpacetimeProblem::Impl::evaluateGroup(const Group& g, const VecX& x, VecX& value,
                                           MatX& jac) const {
  const SpacetimeWeights& w = options.weights;
  const int i = g.frame;
  const int c = static_cast<int>(g.cols.size());
  value.setZero(g.rows);
  jac.setZero(g.rows, c);
  const DerivBlock& K = kin[i];
  switch (g.kind) {
    case GroupKind::kTorque: {
      const double s = std::sqrt(w.torque);
      value = s * dyn[i].value.segment(6, n);
      jac = s * dyn[i].jac.middleRows(6, n);
      break;
    }
    case GroupKind::kSmooth: {
      const double s = std::sqrt(w.smoothness);
      value = s * (x.segment(frameOffset(i + 1), nx) - 2.0 * x.segment(frameOffset(i), nx) +
                   x.segment(frameOffset(i - 1), nx));
      for (int j = 0; j < nx; ++j) {
        jac(j, j) = s;
        jac(j, nx + j) = -2.0 * s;
        jac(j, 2 * nx + j) = s;
      }
      break;
    }
    case GroupKind::kCom: {
      const double s = std::sqrt(w.com);
      value = s * (K.value.head<3>() - plan.p_WCom[i]);
      jac = s * K.jac.topRows(3);
      break;
    }
    case GroupKind::kEndEffector: {
      const double s = std::sqrt(w.end_effector);
      for (int k = 0; k < static_cast<int>(feet.size()); ++k) {
        value.segment<3>(3 * k) = s * (K.value.segment<3>(3 + 6 * k) - plan.feet[k].p_WSole[i]);
        jac.middleRows(3 * k, 3) = s * K.jac.middleRows(3 + 6 * k, 3);
      }
      break;
    }
    case GroupKind::kFollow: {
      const double s = std::sqrt(w.follow);
      value = s * (x.segment(frameOffset(i), nx) - inputs.follow[i]);
      jac.setIdentity();
      jac *= s;
      break;
    }
    case GroupKind::kOrientation: {
      const double s = std::sqrt(w.orientation);
      for (size_t a = 0; a < g.feet.size(); ++a) {
        const int k = g.feet[a];
        value.segment<3>(3 * a) = s * (K.value.segment<3>(6 + 6 * k) - Vec3::UnitZ());
        jac.middleRows(3 * a, 3) = s * K.jac.middleRows(6 + 6 * k, 3);
      }
      break;
    }
    case GroupKind::kGround:
      for (size_t a = 0; a < g.feet.size(); ++a) {
        value(a) = K.value(3 + 6 * g.feet[a] + 2);
        jac.row(a) = K.jac.row(3 + 6 * g.feet[a] + 2);
      }
      break;
    case GroupKind::kNoSlide: {
      const DerivBlock& Km = kin[i - 1];
      for (size_t a = 0; a < g.feet.size(); ++a) {
        const int r = 3 + 6 * g.feet[a];
        value.segment<2>(2 * a) = K.value.segment<2>(r) - Km.value.segment<2>(r);
        jac.block(2 * a, 0, 2, nx) = -Km.jac.middleRows(r, 2);
        jac.block(2 * a, nx, 2, nx) = K.jac.middleRows(r, 2);
      }
      break;
    }
    case GroupKind::kRoot:
      value = dyn[i].value.head<6>();
      jac = dyn[i].jac.topRows(6);
      break;
    case GroupKind::kMotor:
      for (size_t a = 0; a < g.joints.size(); ++a) {
        const int j = g.joints[a];
        const double s =
            1.0 / (options.torque_limit_fraction * model.links[j + 1].torque_limit_nm);
        value(static_cast<int>(a)) = s * dyn[i].value(6 + j);
        jac.row(static_cast<int>(a)) = s * dyn[i].jac.row(6 + j);
      }
      break;
    case GroupKind::kCop:
      value = dyn[i].value.tail(g.rows);
      jac = dyn[i].jac.bottomRows(g.rows);
      break;
    case GroupKind::kFriction: {
      const double cf = options.friction / std::sqrt(2.0);
      for (size_t a = 0; a < g.feet.size(); ++a) {
        const double r = feet[g.feet[a]].radius_m;
        const Vec6 wr = x.segment<6>(wrench_offset[i][g.feet[a]]);
        // Rows: +-f_x, +-f_y against mu/sqrt2 f_z; +-tau_x, +-tau_y against r f_z; +-tau_z
        // against mu r f_z.
        const int comp[5] = {0, 1, 3, 4, 5};
        const double lim[5] = {cf, cf, r, r, options.friction * r};
        for (int q = 0; q < 5; ++q)
          for (int sgn = 0; sgn < 2; ++sgn) {
            const int row = static_cast<int>(10 * a) + 2 * q + sgn;
            const double sign = sgn == 0 ? 1.0 : -1.0;
            value(row) = sign * wr(comp[q]) - lim[q] * wr(2);
            jac(row, 6 * a + comp[q]) = sign;
            jac(row, 6 * a + 2) = -lim[q];
          }
      }
      break;
    }
    case GroupKind::kSpeed:
    case GroupKind::kPeriodic: {
      const int i0 = g.kind == GroupKind::kSpeed ? i : 0;
      const int i1 = g.kind == GroupKind::kSpeed ? i + 1 : N - 1;
      value = x.segment(frameOffset(i1) + 6, n) - x.segment(frameOffset(i0) + 6, n);
      jac.leftCols(n) = -MatX::Identity(n, n);
      jac.rightCols(n) = MatX::Identity(n, n);
      break;
    }
    case GroupKind::kComPolygon:
      for (int e = 0; e < g.rows; ++e) {
        const HalfPlane& h = polygons[i].edges[e];
        value(e) = h.normal.dot(K.value.head<2>()) - h.offset;
        jac.row(e) = h.normal.x() * K.jac.row(0) + h.normal.y() * K.jac.row(1);
      }
      break;
  }
}

}  // namespace skinbot::motion
