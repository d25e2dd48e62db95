// SpacetimeProblem's frame-local evaluations: kinematics of one frame and the dynamics stencil,
// both by forward-mode automatic differentiation, and the groups built from them.
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "motion/spacetime/spacetime_impl.h"
#include "physics/multibody/autodiff_scalar.h"
#include "physics/multibody/inverse_dynamics_t.h"

namespace skinbot::motion {
namespace mb = physics::multibody;
using mb::AdScalar;
template <class T>
using V3 = mb::Vec3T<T>;
template <class T>
using M3 = mb::Mat3T<T>;
template <class T>
using VX = mb::VecXT<T>;

namespace {

/// vee of the antisymmetric part: for R = exp([w]x), sin|w| w / |w|.
template <class T>
V3<T> veeAsym(const M3<T>& R) {
  return V3<T>(0.5 * (R(2, 1) - R(1, 2)), 0.5 * (R(0, 2) - R(2, 0)), 0.5 * (R(1, 0) - R(0, 1)));
}

/// Seeds x.segment(offset, count) as AD variables local_first .. local_first + count - 1.
void seed(const VecX& x, int offset, int count, int total, int local_first, VX<AdScalar>& out) {
  out.resize(count);
  for (int j = 0; j < count; ++j) out(j) = mb::adVariable(x(offset + j), total, local_first + j);
}

void copyOut(const VX<AdScalar>& y, int total, DerivBlock& out) {
  out.value.resize(y.size());
  out.jac.setZero(y.size(), total);
  for (int r = 0; r < y.size(); ++r) {
    out.value(r) = y(r).value();
    if (y(r).derivatives().size() == total) out.jac.row(r) = y(r).derivatives().transpose();
  }
}

}  // namespace

void SpacetimeProblem::Impl::evaluateKinematics(const VecX& x, int i, DerivBlock& out) const {
  const int F = static_cast<int>(feet.size());
  VX<AdScalar> xi;
  seed(x, frameOffset(i), nx, nx, 0, xi);
  const M3<AdScalar> R = reference(i).cast<AdScalar>() *
                         mb::rotationFromVectorT<AdScalar>(V3<AdScalar>(xi.segment<3>(3)));
  mb::KinematicsT<AdScalar> k(model);
  mb::forwardPosesT<AdScalar>(model, V3<AdScalar>(xi.head<3>()), R, VX<AdScalar>(xi.tail(n)), k);
  VX<AdScalar> y(3 + 6 * F);
  y.head<3>() = mb::centerOfMassT<AdScalar>(model, k);
  for (int f = 0; f < F; ++f) {
    const int L = feet[f].link;
    y.segment<3>(3 + 6 * f) = k.p_WL[L] + k.R_WL[L] * feet[f].p_LSole.cast<AdScalar>();
    y.segment<3>(6 + 6 * f) = k.R_WL[L].col(2);
  }
  out.cols = frameCols(i);
  copyOut(y, nx, out);
}

void SpacetimeProblem::Impl::evaluateDynamics(const VecX& x, int i, DerivBlock& out) const {
  const std::vector<int> st = stanceFeet(i);
  const int ns = static_cast<int>(st.size());
  const int total = 3 * nx + 6 * ns;
  // Step 1: seed x_i-1, x_i, wrenches_i, x_i+1 in the order of stencilCols.
  VX<AdScalar> xm, x0, xp, w;
  seed(x, frameOffset(i - 1), nx, total, 0, xm);
  seed(x, frameOffset(i), nx, total, nx, x0);
  seed(x, ns > 0 ? wrench_offset[i][st[0]] : 0, 6 * ns, total, 2 * nx, w);
  seed(x, frameOffset(i + 1), nx, total, 2 * nx + 6 * ns, xp);
  // Step 2: finite-difference velocities and accelerations.
  auto rot = [&](const VX<AdScalar>& xj, int j) {
    return M3<AdScalar>(reference(j).cast<AdScalar>() *
                        mb::rotationFromVectorT<AdScalar>(V3<AdScalar>(xj.segment<3>(3))));
  };
  const M3<AdScalar> Rm = rot(xm, i - 1), R0 = rot(x0, i), Rp = rot(xp, i + 1);
  const V3<AdScalar> w_plus = veeAsym<AdScalar>(M3<AdScalar>(R0.transpose() * Rp)) / dt;
  const V3<AdScalar> w_minus = -veeAsym<AdScalar>(M3<AdScalar>(R0.transpose() * Rm)) / dt;
  VX<AdScalar> v(6 + n), a(6 + n);
  v.head<3>() = (xp.head<3>() - xm.head<3>()) / (2 * dt);
  a.head<3>() = (xp.head<3>() - 2.0 * x0.head<3>() + xm.head<3>()) / (dt * dt);
  v.segment<3>(3) = 0.5 * (w_plus + w_minus);
  a.segment<3>(3) = (w_plus - w_minus) / dt;
  v.tail(n) = (xp.tail(n) - xm.tail(n)) / (2 * dt);
  a.tail(n) = (xp.tail(n) - 2.0 * x0.tail(n) + xm.tail(n)) / (dt * dt);
  // Step 3: wrenches (contact at the sole centres, then the fixed external link forces).
  std::vector<mb::LinkWrenchT<AdScalar>> wr(ns);
  for (int s = 0; s < ns; ++s) {
    wr[s].link = feet[st[s]].link;
    wr[s].p_LP = feet[st[s]].p_LSole;
    wr[s].force_W = w.segment<3>(6 * s);
    wr[s].torque_W = w.segment<3>(6 * s + 3);
  }
  if (!inputs.external.empty() && !inputs.external[i].empty()) {
    for (int L = 0; L < model.numLinks(); ++L) {
      const mb::LinkWrench& e = inputs.external[i][L];
      if (e.force_W.isZero(0) && e.torque_W.isZero(0)) continue;
      mb::LinkWrenchT<AdScalar> c;
      c.link = L;
      c.p_LP = e.p_LP;
      c.force_W = e.force_W.cast<AdScalar>();
      c.torque_W = e.torque_W.cast<AdScalar>();
      wr.push_back(c);
    }
  }
  // Step 4: inverse dynamics, then the COP rows with the actual sole positions.
  mb::KinematicsT<AdScalar> k(model);
  VX<AdScalar> tau;
  mb::inverseDynamicsT<AdScalar>(model, V3<AdScalar>(x0.head<3>()), R0, VX<AdScalar>(x0.tail(n)), v,
                                 a, wr, k, tau);
  const SupportPolygon& poly = polygons[i];
  const int E = ns > 0 ? static_cast<int>(poly.edges.size()) : 0;
  VX<AdScalar> y(6 + n + E);
  y.head(6 + n) = tau;
  AdScalar cx_fz(0.0), cy_fz(0.0), fz(0.0);
  for (int s = 0; s < ns; ++s) {
    const int L = feet[st[s]].link;
    const V3<AdScalar> p = k.p_WL[L] + k.R_WL[L] * feet[st[s]].p_LSole.cast<AdScalar>();
    const V3<AdScalar> f = w.segment<3>(6 * s), t = w.segment<3>(6 * s + 3);
    cx_fz += p.x() * f.z() - p.z() * f.x() - t.y();
    cy_fz += p.y() * f.z() - p.z() * f.y() + t.x();
    fz += f.z();
  }
  for (int e = 0; e < E; ++e) {
    const HalfPlane& h = poly.edges[e];
    y(6 + n + e) = h.normal.x() * cx_fz + h.normal.y() * cy_fz - h.offset * fz;
  }
  out.cols = stencilCols(i);
  copyOut(y, total, out);
}

void SpacetimeProblem::Impl::update(const VecX& x, bool force) {
  if (!force && have_cache && x_cached.size() == x.size() && x_cached == x) return;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < N; ++i) evaluateKinematics(x, i, kin[i]);
  if (!options.kinematic_only) {
    for (int i = 1; i < N - 1; ++i) evaluateDynamics(x, i, dyn[i]);
  }
  const size_t G = residual_groups.size() + constraint_groups.size();
  group_values.resize(G);
  group_jacs.resize(G);
  for (size_t g = 0; g < G; ++g) {
    const Group& grp = g < residual_groups.size() ? residual_groups[g]
                                                  : constraint_groups[g - residual_groups.size()];
    evaluateGroup(grp, x, group_values[g], group_jacs[g]);
    if (!group_values[g].allFinite() || !group_jacs[g].allFinite()) {
      have_cache = false;
      throwNumerical(std::string("spacetime: non-finite ") + groupName(grp.kind) +
                     " value or derivative at frame " + std::to_string(grp.frame));
    }
  }
  x_cached = x;
  have_cache = true;
  derivative_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace skinbot::motion
