#include "physics/fem/fem_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "physics/fem/mass.h"

namespace skinbot::physics::fem {

FemModel makeFemModel(const TetMesh& rest, const std::vector<NeoHookeanMaterial>& materials,
                      const std::vector<int>& material_of_tet, const FemModelOptions& options) {
  if (!(options.rayleigh_alpha_per_s >= 0.0) || !std::isfinite(options.rayleigh_alpha_per_s)) {
    throwBadInput("makeFemModel: rayleigh_alpha_per_s = " +
                  std::to_string(options.rayleigh_alpha_per_s) + ", expected a finite value >= 0");
  }
  if (!(options.rayleigh_beta_s >= 0.0) || !std::isfinite(options.rayleigh_beta_s)) {
    throwBadInput("makeFemModel: rayleigh_beta_s = " + std::to_string(options.rayleigh_beta_s) +
                  ", expected a finite value >= 0");
  }
  if (!options.gravity_W.allFinite()) throwBadInput("makeFemModel: gravity_W is not finite");

  FemModel m;
  m.rest = rest;
  m.materials = materials;
  m.elastic = ElasticEnergy(rest, materials, material_of_tet, options.num_threads);
  m.material_of_tet =
      material_of_tet.empty() ? std::vector<int>(rest.numTets(), 0) : material_of_tet;
  m.mass_type = options.mass_type;
  m.projection = options.projection;
  m.rayleigh_alpha_per_s = options.rayleigh_alpha_per_s;
  m.rayleigh_beta_s = options.rayleigh_beta_s;
  m.gravity_W = options.gravity_W;

  const int nv = rest.numVertices(), nt = rest.numTets();
  VecX density(nt);
  for (int t = 0; t < nt; ++t) density(t) = materials[m.material_of_tet[t]].density_kg_m3;
  m.vertex_mass_kg = lumpedVertexMass(rest, density);
  m.total_mass_kg = m.vertex_mass_kg.sum();
  for (int v = 0; v < nv; ++v) {
    if (!(m.vertex_mass_kg(v) > 0.0)) {
      throwBadInput("makeFemModel: vertex " + std::to_string(v) +
                    " belongs to no tet (zero mass); remove unused vertices");
    }
  }
  const TetHessianPattern& pattern = m.elastic.hessianPattern();
  m.mass_values.assign(pattern.nonZeros(), 0.0);
  if (m.mass_type == MassType::kLumped) {
    for (int i = 0; i < 3 * nv; ++i)
      m.mass_values[pattern.diagonalSlot(i)] = m.vertex_mass_kg(i / 3);
  } else {
    const VecX& vol = m.elastic.elements().rest_volume;
    for (int t = 0; t < nt; ++t) {
      pattern.addElementScalarMatrix(t, consistentTetMass(density(t), vol(t)),
                                     m.mass_values.data());
    }
  }
  m.gravity_force_W.resize(3 * nv);
  for (int v = 0; v < nv; ++v) {
    m.gravity_force_W.segment<3>(3 * v) = m.vertex_mass_kg(v) * m.gravity_W;
  }

  m.fixed_vertices = options.fixed_vertices;
  std::sort(m.fixed_vertices.begin(), m.fixed_vertices.end());
  m.fixed_vertices.erase(std::unique(m.fixed_vertices.begin(), m.fixed_vertices.end()),
                         m.fixed_vertices.end());
  m.dof_fixed.assign(3 * nv, 0);
  for (int v : m.fixed_vertices) {
    if (v < 0 || v >= nv) {
      throwBadInput("makeFemModel: fixed vertex " + std::to_string(v) +
                    " is out of range, expected 0 <= index < " + std::to_string(nv));
    }
    for (int c = 0; c < 3; ++c) m.dof_fixed[3 * v + c] = 1;
  }
  const Eigen::SparseMatrix<double>& P = pattern.pattern();
  for (int j = 0; j < P.outerSize(); ++j) {
    for (int k = P.outerIndexPtr()[j]; k < P.outerIndexPtr()[j + 1]; ++k) {
      const int i = P.innerIndexPtr()[k];
      if (i == j) {
        if (m.dof_fixed[j]) m.fixed_diagonal_slots.push_back(k);
      } else if (m.dof_fixed[i] || m.dof_fixed[j]) {
        m.fixed_offdiagonal_slots.push_back(k);
      }
    }
  }
  return m;
}

void massTimes(const FemModel& model, const Eigen::Ref<const VecX>& u, Eigen::Ref<VecX> out) {
  if (model.mass_type == MassType::kLumped) {
    for (int i = 0; i < model.numDofs(); ++i) out[i] = model.vertex_mass_kg(i / 3) * u[i];
  } else {
    model.elastic.hessianPattern().multiplySymmetric(model.mass_values.data(), u, out);
  }
}

double kineticEnergy(const FemModel& model, const Eigen::Ref<const VecX>& v) {
  VecX Mv(v.size());
  return kineticEnergy(model, v, Mv);
}

double kineticEnergy(const FemModel& model, const Eigen::Ref<const VecX>& v, VecX& Mv) {
  if (Mv.size() != v.size()) Mv.resize(v.size());
  massTimes(model, v, Mv);
  return 0.5 * v.dot(Mv);
}

Vec3 linearMomentum(const FemModel& model, const Eigen::Ref<const VecX>& v) {
  VecX Mv(v.size());
  massTimes(model, v, Mv);
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < model.numVertices(); ++i) p += Mv.segment<3>(3 * i);
  return p;
}

Vec3 angularMomentum(const FemModel& model, const Eigen::Ref<const VecX>& x,
                     const Eigen::Ref<const VecX>& v) {
  VecX Mv(v.size());
  massTimes(model, v, Mv);
  Vec3 L = Vec3::Zero();
  for (int i = 0; i < model.numVertices(); ++i) {
    L += Vec3(x.segment<3>(3 * i)).cross(Vec3(Mv.segment<3>(3 * i)));
  }
  return L;
}

double gravityPotential(const FemModel& model, const Eigen::Ref<const VecX>& x) {
  return -model.gravity_force_W.dot(x);
}

}  // namespace skinbot::physics::fem
