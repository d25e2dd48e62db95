#pragma once
/// Mass, centre of mass and inertia of solids (closed triangle meshes of uniform density,
/// boxes, point masses) and their combination by the parallel axis theorem.
#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

/// Rigid-body mass properties in one frame (here always world axes at rest).
struct MassProperties {
  double mass_kg = 0;
  double volume_m3 = 0;         ///< solid volume (0 for point masses)
  Vec3 p_WCom = Vec3::Zero();   ///< centre of mass (m)
  Mat3 I_Com_W = Mat3::Zero();  ///< inertia tensor about the COM, world axes (kg·m²)
};

/// Exact mass properties of the polyhedron bounded by `mesh` (closed, outward oriented;
/// nested inner shells count as cavities) with uniform density_kg_m3 (> 0). Polyhedral
/// integrals by the divergence theorem (Eberly, "Polyhedral Mass Properties (Revisited)",
/// 2002), evaluated about the bounding box centre for accuracy. An empty mesh gives zero.
/// Throws Error(kBadInput) if the enclosed volume is negative (inward mesh).
MassProperties meshMassProperties(const TriMesh& mesh, double density_kg_m3);

/// Solid box of `mass_kg` (>= 0) and edge lengths size_m along the columns of R_WB
/// (a rotation), centred at p_WC.
MassProperties boxMassProperties(double mass_kg, const Vec3& size_m, const Mat3& R_WB,
                                 const Vec3& p_WC);

/// Point mass (zero inertia about itself).
MassProperties pointMassProperties(double mass_kg, const Vec3& p_WC);

/// Sum of two bodies rigidly joined: masses and volumes add, COM is the mass-weighted mean,
/// inertias are shifted to the common COM by the parallel axis theorem.
MassProperties combineMassProperties(const MassProperties& a, const MassProperties& b);

/// Inertia about point `p_WO` of a body: I_Com + m (|d|² 1 - d dᵀ), d = p_WCom - p_WO.
Mat3 inertiaAboutPoint(const MassProperties& body, const Vec3& p_WO);

}  // namespace skinbot::design
