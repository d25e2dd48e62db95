#pragma once
/// FemModel: the immutable description of one deformable body (rest mesh, materials, mass,
/// damping, gravity, fixed vertices) and small diagnostics on a state. Per-step state and
/// workspaces live in FemData (fem_data.h).
///
/// State vectors are vertex-major: x(3 v + c) is coordinate c of vertex v (m, world frame W),
/// v likewise (m/s). Degrees of freedom of fixed vertices never move during a step.
#include <Eigen/Core>
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"
#include "physics/fem/elastic_energy.h"
#include "physics/fem/neo_hookean.h"

namespace skinbot::physics::fem {

/// Mass discretization.
enum class MassType {
  kLumped,      ///< diagonal: each vertex gets a quarter of each adjacent tet's mass (default)
  kConsistent,  ///< the consistent linear-tet mass matrix
};

/// Options for makeFemModel(); every physical field carries its unit.
struct FemModelOptions {
  /// Rayleigh damping D = alpha M + beta K(x_n): alpha (1/s), >= 0, default 0.
  double rayleigh_alpha_per_s = 0.0;
  /// Rayleigh beta (s), >= 0, default 0. K is the PSD-projected stiffness at the step's start.
  double rayleigh_beta_s = 0.0;
  /// Gravity in the world frame (m/s^2), default (0, 0, -9.81) (z up).
  Vec3 gravity_W = Vec3(0.0, 0.0, -9.81);
  /// Dirichlet vertices (indices into the rest mesh), held at their current positions.
  std::vector<int> fixed_vertices;
  MassType mass_type = MassType::kLumped;
  /// PSD projection of the elastic Hessian used by the solvers (default analytic eigensystem).
  HessianProjection projection = HessianProjection::kAnalyticEigen;
  /// Threads for element loops: 1 or 2 (results are identical).
  int num_threads = 2;
};

struct FemModel {
  TetMesh rest;                               ///< rest mesh (m)
  std::vector<NeoHookeanMaterial> materials;  ///< >= 1 materials
  std::vector<int> material_of_tet;           ///< #T material ids
  ElasticEnergy elastic;                      ///< elements, Lamé parameters, Hessian pattern
  MassType mass_type = MassType::kLumped;
  VecX vertex_mass_kg;  ///< #V lumped masses (kg), > 0
  /// The mass matrix M (kg) on elastic.hessianPattern() (lower triangle): diagonal for kLumped.
  std::vector<double> mass_values;
  double total_mass_kg = 0.0;
  double rayleigh_alpha_per_s = 0.0;
  double rayleigh_beta_s = 0.0;
  Vec3 gravity_W = Vec3::Zero();    ///< m/s^2, world
  VecX gravity_force_W;             ///< 3 #V gravity forces M g (N), world
  std::vector<int> fixed_vertices;  ///< sorted, unique
  std::vector<char> dof_fixed;      ///< 3 #V flags: 1 for a dof of a fixed vertex
  /// Pattern positions of off-diagonal entries whose row or column is a fixed dof (zeroed in
  /// system matrices) and of the fixed dofs' diagonal entries (set to 1).
  std::vector<int> fixed_offdiagonal_slots;
  std::vector<int> fixed_diagonal_slots;
  HessianProjection projection = HessianProjection::kAnalyticEigen;

  [[nodiscard]] int numVertices() const { return rest.numVertices(); }
  [[nodiscard]] int numDofs() const { return 3 * rest.numVertices(); }
  [[nodiscard]] int numTets() const { return rest.numTets(); }
};

/// Builds a FemModel. Every vertex must belong to at least one tet.
///   rest             rest tet mesh (positively oriented)
///   materials        >= 1 materials (validated)
///   material_of_tet  #T ids into materials, or empty for materials[0] everywhere
/// Throws Error(kBadInput) naming the tet, vertex, material or option at fault.
[[nodiscard]] FemModel makeFemModel(const TetMesh& rest,
                                    const std::vector<NeoHookeanMaterial>& materials,
                                    const std::vector<int>& material_of_tet,
                                    const FemModelOptions& options = {});

/// out = M u (3 #V, kg times the unit of u).
void massTimes(const FemModel& model, const Eigen::Ref<const VecX>& u, Eigen::Ref<VecX> out);
/// Kinetic energy v^T M v / 2 (J).
[[nodiscard]] double kineticEnergy(const FemModel& model, const Eigen::Ref<const VecX>& v);
/// Same, with M v written into `Mv` (3 #V; resized only if its size differs): no allocation.
[[nodiscard]] double kineticEnergy(const FemModel& model, const Eigen::Ref<const VecX>& v,
                                   VecX& Mv);
/// Linear momentum sum_i (M v)_i (kg m/s, world).
[[nodiscard]] Vec3 linearMomentum(const FemModel& model, const Eigen::Ref<const VecX>& v);
/// Angular momentum about the world origin sum_i x_i x (M v)_i (kg m^2/s, world).
[[nodiscard]] Vec3 angularMomentum(const FemModel& model, const Eigen::Ref<const VecX>& x,
                                   const Eigen::Ref<const VecX>& v);
/// Gravitational potential energy -sum_i x_i . (M g)_i (J), zero at the world origin.
[[nodiscard]] double gravityPotential(const FemModel& model, const Eigen::Ref<const VecX>& x);

}  // namespace skinbot::physics::fem
