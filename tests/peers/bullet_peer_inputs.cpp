#include "peers/bullet_peer_inputs.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/error.h"

namespace skinbot::peers {
namespace {

// Explicit step limit h <= kExplicitCfl * (smallest tet altitude) / (pressure-wave speed).
// Undamped probes (box drop, skinned pendulum) were stable up to about 0.8-1.5 h_min / c_p.
constexpr double kExplicitCfl = 0.4;

std::string str(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void validateOptions(const BulletPeerOptions& o) {
  auto bad = [](const std::string& key, double v, const std::string& want) {
    throwBadInput("BulletPeerOptions." + key + " = " + str(v) + ": expected " + want);
  };
  if (!(o.dt_s > 0) || !std::isfinite(o.dt_s)) bad("dt_s", o.dt_s, "a finite value > 0");
  if (o.substeps < 0) bad("substeps", o.substeps, ">= 0 (0 = automatic)");
  if (o.solver_iterations < 1) bad("solver_iterations", o.solver_iterations, ">= 1");
  if (o.newton_iterations < 1) bad("newton_iterations", o.newton_iterations, ">= 1");
  if (o.krylov_iterations < 1) bad("krylov_iterations", o.krylov_iterations, ">= 1");
  if (!(o.youngs_modulus_pa > 0)) bad("youngs_modulus_pa", o.youngs_modulus_pa, "> 0");
  if (!(o.poisson_ratio > -1.0 && o.poisson_ratio < 0.5))
    bad("poisson_ratio", o.poisson_ratio, "a value in (-1, 0.5)");
  if (!(o.density_kg_m3 > 0)) bad("density_kg_m3", o.density_kg_m3, "> 0");
  if (!(o.damping >= 0)) bad("damping", o.damping, ">= 0");
  if (!(o.friction >= 0)) bad("friction", o.friction, ">= 0");
  if (!(o.contact_margin_m > 0)) bad("contact_margin_m", o.contact_margin_m, "> 0");
  if (!(o.contact_erp > 0 && o.contact_erp <= 1))
    bad("contact_erp", o.contact_erp, "a value in (0, 1]");
  if (!o.gravity.allFinite()) throwBadInput("BulletPeerOptions.gravity: expected finite values");
}

void validateModel(const physics::multibody::Model& model, const VecX& q0) {
  if (model.links.empty()) throwBadInput("BulletPeer: the model has no links");
  for (int i = 0; i < model.numLinks(); ++i) {
    const auto& l = model.links[static_cast<size_t>(i)];
    const std::string name = "link " + std::to_string(i) + " '" + l.name + "'";
    if (i == 0 && l.parent != -1) throwBadInput("BulletPeer: " + name + ": root needs parent -1");
    if (i > 0 && (l.parent < 0 || l.parent >= i))
      throwBadInput("BulletPeer: " + name + ": parent " + std::to_string(l.parent) +
                    " must be in [0, " + std::to_string(i - 1) + "] (topological order)");
    if (!(l.mass_kg > 0)) throwBadInput("BulletPeer: " + name + ": mass_kg must be > 0");
    Eigen::SelfAdjointEigenSolver<Mat3> es(0.5 * (l.I_Com_L + l.I_Com_L.transpose()));
    if (!(es.eigenvalues().minCoeff() > 0))
      throwBadInput("BulletPeer: " + name + ": I_Com_L must be symmetric positive definite");
    if (i > 0 && !(l.axis_J.norm() > 0))
      throwBadInput("BulletPeer: " + name + ": axis_J must be nonzero");
  }
  if (q0.size() != model.nq())
    throwBadInput("BulletPeer: q0 has " + std::to_string(q0.size()) +
                  " entries, model.nq() = " + std::to_string(model.nq()));
  if (!q0.allFinite()) throwBadInput("BulletPeer: q0 has non-finite entries");
  if (model.floating_base && !(q0.segment<4>(3).norm() > 0))
    throwBadInput("BulletPeer: q0[3..6] (root quaternion w,x,y,z) must be nonzero");
}

Mat3 edgeMatrix(const TetMesh& m, int t) {
  Mat3 D;
  for (int k = 0; k < 3; ++k) D.col(k) = (m.V.row(m.T(t, k + 1)) - m.V.row(m.T(t, 0))).transpose();
  return D;
}

void validateSkin(const TetMesh& mesh, const std::vector<std::pair<int, int>>& glue,
                  int num_links) {
  const int nv = mesh.numVertices(), nt = mesh.numTets();
  if (nv == 0 || nt == 0) throwBadInput("BulletPeer: the skin mesh has no vertices or no tets");
  if (!mesh.V.allFinite()) throwBadInput("BulletPeer: skin.V has non-finite entries");
  std::vector<char> used(static_cast<size_t>(nv), 0);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 4; ++k) {
      const int v = mesh.T(t, k);
      if (v < 0 || v >= nv)
        throwBadInput("BulletPeer: skin tet " + std::to_string(t) + " has vertex index " +
                      std::to_string(v) + " outside [0, " + std::to_string(nv - 1) + "]");
      used[static_cast<size_t>(v)] = 1;
    }
    const double vol = edgeMatrix(mesh, t).determinant() / 6.0;
    if (!(vol > 0))
      throwBadInput("BulletPeer: skin tet " + std::to_string(t) + " has volume " + str(vol) +
                    " m³: expected positive orientation det[v1-v0, v2-v0, v3-v0] > 0");
  }
  for (int v = 0; v < nv; ++v)
    if (!used[static_cast<size_t>(v)])
      throwBadInput("BulletPeer: skin vertex " + std::to_string(v) + " belongs to no tet");
  std::vector<char> glued(static_cast<size_t>(nv), 0);
  for (const auto& [v, link] : glue) {
    if (v < 0 || v >= nv)
      throwBadInput("BulletPeer: glue vertex " + std::to_string(v) + " outside [0, " +
                    std::to_string(nv - 1) + "]");
    if (link < 0 || link >= num_links)
      throwBadInput("BulletPeer: glue vertex " + std::to_string(v) + " names link " +
                    std::to_string(link) + ", the model has " + std::to_string(num_links));
    if (glued[static_cast<size_t>(v)])
      throwBadInput("BulletPeer: glue vertex " + std::to_string(v) + " appears twice");
    glued[static_cast<size_t>(v)] = 1;
  }
}

}  // namespace

void validateBulletPeerInputs(const physics::multibody::Model& model, const VecX& q0,
                              const TetMesh& skin, const std::vector<std::pair<int, int>>& glue,
                              const BulletPeerOptions& options) {
  validateOptions(options);
  validateModel(model, q0);
  validateSkin(skin, glue, model.numLinks());
}

BulletSnhParameters bulletSnhParameters(double E, double nu) {
  const double mu = E / (2.0 * (1.0 + nu));
  const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  return {4.0 / 3.0 * mu, lambda + 5.0 / 6.0 * mu};
}

double bulletSnhEnergyDensity(const BulletSnhParameters& p, const Mat3& F) {
  auto psi = [&p](double trace, double J) {
    const double a = J - 1.0 - 0.75 * p.mu / p.lambda;
    return 0.5 * p.mu * (trace - 3.0) + 0.5 * p.lambda * a * a - 0.5 * p.mu * std::log(trace + 1.0);
  };
  return psi(F.squaredNorm(), F.determinant()) - psi(3.0, 1.0);
}

double bulletExplicitStableStep(const TetMesh& skin, const BulletPeerOptions& o) {
  double h_min = std::numeric_limits<double>::infinity();
  for (int t = 0; t < skin.numTets(); ++t) {
    const Mat3 D = edgeMatrix(skin, t);
    const Vec3 a = D.col(0), b = D.col(1), c = D.col(2);
    // Smallest altitude = 3 V / (largest face area); 2 x face areas below.
    const double a2_max = std::max(
        {a.cross(b).norm(), a.cross(c).norm(), b.cross(c).norm(), (b - a).cross(c - a).norm()});
    h_min = std::min(h_min, D.determinant() / a2_max);  // 3 (det / 6) / (a2_max / 2)
  }
  const double E = o.youngs_modulus_pa, nu = o.poisson_ratio;
  const double p_wave_modulus = E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const double c_p = std::sqrt(p_wave_modulus / o.density_kg_m3);
  return kExplicitCfl * h_min / c_p;
}

}  // namespace skinbot::peers
