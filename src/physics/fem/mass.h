#pragma once
/// Mass matrices of linear tetrahedra (density x rest volume).
///
/// Consistent mass of one tet (per coordinate direction): M_ab = rho V (1 + delta_ab) / 20, so
/// that the 16 entries sum to rho V; the 3D matrix is M_ab I3. The lumped mass gives each vertex
/// a quarter of each adjacent tet's mass: it equals the row sums of the consistent mass.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::physics::fem {

/// 4 by 4 consistent mass matrix (kg) of one tet of density rho (kg/m^3) and volume V (m^3).
[[nodiscard]] Mat4 consistentTetMass(double density_kg_m3, double volume_m3);

/// Lumped vertex masses (kg).
///   mesh           rest tet mesh (positively oriented)
///   tet_density    #T densities (kg/m^3), > 0
///   returns        #V masses, sum = total mass
/// Throws Error(kBadInput) naming the tet for a bad density or rest volume.
[[nodiscard]] VecX lumpedVertexMass(const TetMesh& mesh, const Eigen::Ref<const VecX>& tet_density);

/// Consistent mass matrix (kg), 3 #V by 3 #V, both triangles stored, dofs vertex-major (3 v + c).
/// Same inputs and checks as lumpedVertexMass().
[[nodiscard]] Eigen::SparseMatrix<double> consistentMassMatrix(
    const TetMesh& mesh, const Eigen::Ref<const VecX>& tet_density);

/// Lumped mass matrix (kg): the diagonal 3 #V by 3 #V matrix with lumpedVertexMass() repeated
/// for the three coordinates of each vertex.
[[nodiscard]] Eigen::SparseMatrix<double> lumpedMassMatrix(
    const TetMesh& mesh, const Eigen::Ref<const VecX>& tet_density);

}  // namespace skinbot::physics::fem
