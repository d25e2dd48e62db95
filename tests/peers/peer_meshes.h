#pragma once
/// Small structured tetrahedral meshes for the peer-simulation tests and benchmarks (a box and a
/// hollow cylinder "sleeve"). Independent of skinbot's own mesh generators.
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"
#include "physics/multibody/model.h"

namespace skinbot::peers {

/// Axis-aligned box [origin, origin + size] split into nx by ny by nz cells, 6 tets per cell
/// (Freudenthal/Kuhn split along each cell's main diagonal, conforming across cells).
///   nx, ny, nz >= 1; size (m) > 0 componentwise.
/// Returns (nx+1)(ny+1)(nz+1) vertices, vertex (i, j, k) at index i + (nx+1) (j + (ny+1) k),
/// and 6 nx ny nz positively oriented tets. Throws skinbot::Error on bad sizes.
TetMesh makeTetBox(int nx, int ny, int nz, const Vec3& size, const Vec3& origin);

/// A hollow cylinder around the segment p_start -> p_end (world, m).
struct SleeveSpec {
  Vec3 p_start = Vec3::Zero();
  Vec3 p_end = Vec3(0, 0, -0.1);
  double inner_radius_m = 0.01;  ///< > 0
  double outer_radius_m = 0.02;  ///< > inner_radius_m
  int n_around = 16;             ///< cells around, >= 3
  int n_radial = 2;              ///< cells through the wall, >= 1
  int n_along = 10;              ///< cells along the axis, >= 1
};

/// Tet mesh of the sleeve: vertex (a, r, s) (around, radial, along) at index
/// a + n_around (r + (n_radial+1) s); 6 positively oriented tets per cell.
/// Vertices with r = 0 lie on the inner surface (natural glue candidates).
/// Throws skinbot::Error on bad specs.
TetMesh makeSleeve(const SleeveSpec& spec);

/// Indices of the sleeve's inner-surface vertices whose axial parameter s / n_along lies in
/// [from, to] (0 = p_start, 1 = p_end).
std::vector<int> sleeveInnerVertices(const SleeveSpec& spec, double from, double to);

/// Fixed-base two-link leg shared by the peer tests and the side-by-side benchmarks: the hip at
/// (0, 0, hip_z_m), thigh and shin 0.2 m each along -z at zero angles, revolute about y,
/// 0.5 kg and 0.3 kg, 20 N·m motors.
physics::multibody::Model fixedTwoLinkLeg(double hip_z_m);

}  // namespace skinbot::peers
