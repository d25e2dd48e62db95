#include "physics/fem/skin_stress.h"

#include <Eigen/LU>

#include "physics/fem/neo_hookean.h"

namespace skinbot::physics::fem {

VecX tetVonMisesPa(const FemModel& model, const Eigen::Ref<const VecX>& x) {
  const auto& el = model.elastic.elements();
  const auto& T = model.rest.T;
  VecX out(model.numTets());
  for (int t = 0; t < model.numTets(); ++t) {
    Mat3 Ds;
    const Vec3 x0 = x.segment<3>(3 * T(t, 0));
    for (int k = 0; k < 3; ++k) Ds.col(k) = x.segment<3>(3 * T(t, k + 1)) - x0;
    const Mat3 F = Ds * el.Dm_inv[static_cast<size_t>(t)];
    if (F.determinant() <= 0) {
      out[t] = 0.0;  // inverted: no meaningful stress (the solvers never leave one)
      continue;
    }
    const NeoHookean mat = model.elastic.tetMaterial(t);
    out[t] = vonMises(cauchyStress(mat.firstPiola(F), F));
  }
  return out;
}

VecX vertexVonMisesPa(const FemModel& model, const Eigen::Ref<const VecX>& x) {
  const VecX s = tetVonMisesPa(model, x);
  const auto& el = model.elastic.elements();
  VecX acc = VecX::Zero(model.numVertices()), w = VecX::Zero(model.numVertices());
  for (int t = 0; t < model.numTets(); ++t)
    for (int k = 0; k < 4; ++k) {
      acc[model.rest.T(t, k)] += el.rest_volume[t] * s[t];
      w[model.rest.T(t, k)] += el.rest_volume[t];
    }
  for (int v = 0; v < model.numVertices(); ++v) acc[v] = w[v] > 0 ? acc[v] / w[v] : 0.0;
  return acc;
}

}  // namespace skinbot::physics::fem
