#pragma once
/// The skin's simulation mesh: a prism shell under the body surface, split into tetrahedra.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/types.h"
#include "design/robot_spec.h"
#include "mesh/implicit_shape.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

struct SkinShellOptions {
  int layers = 1;                   ///< tetrahedral prism layers through the thickness, 1 or 2
  int normal_smoothing_rounds = 2;  ///< Laplacian smoothing rounds of the offset directions, >= 0
  /// Width (m, >= 0) of the smooth (C1 smoothstep) transition from foot_thickness_m below
  /// foot_zone_height_m to thickness_m above it, centred on foot_zone_height_m.
  double foot_blend_m = 0.006;
  /// At sharp edges (the sole rim) the offset is lengthened so that the inner surface stays
  /// `thickness` away from every adjacent face plane; at most this factor (>= 1) x thickness.
  double max_edge_scale = 1.75;
  /// Along each offset ray the implicit shape is sampled; the offset may use at most this
  /// fraction ((0, 1)) of the distance to where f stops decreasing (the medial axis, in
  /// parts thinner than twice the skin).
  double medial_fraction = 0.8;
  /// Where offsets converge (sharp convex edges such as the sole rim), inner faces shrink or
  /// fold. Faces whose inner triangle keeps less than `min_inner_area_ratio` ((0, 1)) of the
  /// outer triangle's area (signed; faces in thin parts, see medial_fraction, excepted)
  /// start a fan region: all vertices within fan_radius_factor (> 0) x thickness of them.
  /// Its directions get `fan_iterations` (>= 0) Jacobi smoothing steps
  /// (towards the harmonic field between the directions around it), each direction staying
  /// within max_normal_deviation_deg ((0, 90)) of the surface normal; the region grows for
  /// at most max_fan_rounds (>= 0) rounds while bad faces remain.
  double min_inner_area_ratio = 0.15;
  double fan_radius_factor = 3.0;
  int fan_iterations = 30;
  int max_fan_rounds = 6;
  double max_normal_deviation_deg = 60.0;
  /// Prism splits: any global vertex order gives a conforming split, so the order is
  /// searched locally (split_sweeps >= 0 sweeps) around prisms whose smallest dihedral
  /// angle is below split_target_dihedral_deg ([0, 70)); 0 sweeps = plain index order.
  double split_target_dihedral_deg = 15.0;
  int split_sweeps = 3;
  /// Inverted or flat tetrahedra are fixed by shrinking the offsets of their prism's
  /// vertices by `fix_shrink` ((0, 1)) per round, at most `max_fix_rounds` (>= 0) rounds.
  double fix_shrink = 0.8;
  int max_fix_rounds = 20;
  /// A tetrahedron counts as flat/inverted at or below this fraction (> 0) of a third of
  /// its prism's volume (outer face area x mean offset / layers).
  double min_volume_fraction = 1e-3;
};

/// Quality of the shell's tetrahedra.
struct SkinShellQuality {
  double min_dihedral_deg = 0, max_dihedral_deg = 0;  ///< over all six angles of all tets
  /// All six dihedral angles of every tet: bin k holds [10k, 10k + 10) degrees, k = 0..17.
  std::array<int, 18> dihedral_histogram{};
  double min_volume_m3 = 0, mean_volume_m3 = 0, max_volume_m3 = 0;
  int compressed_faces_initial = 0;  ///< faces with a shrunk or folded inner triangle at first
  int fan_rounds = 0;                ///< extra local direction-smoothing rounds used
  int inverted_initial =
      0;  ///< flat or inverted tets after fanning and split search, before the offset fix
  int inverted_final = 0;    ///< after it (buildSkinShell throws unless 0)
  int fix_rounds = 0;        ///< offset-reduction rounds used
  int clamped_vertices = 0;  ///< surface vertices whose thickness is below the nominal one
  double min_thickness_m = 0, max_thickness_m = 0;
  double volume_m3 = 0;  ///< total tet volume (m^3)
  double mass_kg = 0;    ///< volume_m3 x skin density (kg)
  /// #regions (region_names.size()): number of tets in each region.
  std::vector<int> tet_count_by_region;
};

/// What the shell builder needs to know about the body under a surface, for bodies with or
/// without an implicit shape (a built-in shape, a mesh distance, a grooved folding region).
struct SkinBody {
  /// Signed field of the body (m): < 0 inside, > 0 outside, decreasing inward near the
  /// surface (a signed distance or a first-order bound of one). Used only for the
  /// medial-axis clamp in thin parts; empty = no clamp (the body is thick everywhere).
  std::function<double(const Vec3&)> field;
  /// Region of an outer face from its centroid p_W (m): 0 = base skin, k >= 1 =
  /// region_names[k - 1]. Empty = every face is base skin.
  std::function<int(const Vec3&)> region_of;
  std::vector<std::string> region_names;  ///< names of regions 1..k (not "skin")
  /// Nominal thickness override (m) at outer vertex position p_W: a value > 0 replaces the
  /// foot-zone rule there, <= 0 keeps it. Empty = no override.
  std::function<double(const Vec3&)> thickness_m_at;
  /// Per region index 0..k: thickness (m) for vertices touching a face of that region
  /// (the smallest such override wins); <= 0 or missing entries keep the default rule.
  std::vector<double> region_thickness_m;
  /// #outer vertices or empty: 1 where the medial-axis clamp is skipped (surfaces whose
  /// thin features were validated where they were made, e.g. folding teeth, whose offset
  /// rays run along a ridge that `field` does not see).
  std::vector<char> skip_medial_clamp;
};

/// The SkinBody of an implicit shape: field = shape.eval (copied), region = the soft region
/// holding the primitive nearest (smallest Primitive::eval) to the face centroid.
SkinBody skinBodyFromShape(const mesh::ImplicitShape& shape, const SkinSpec& skin);

/// A prism shell of tetrahedra. Vertices are stored layer by layer: vertex k * n + i
/// (n = surface_vertices) is the copy of outer-surface vertex i in layer k; layer 0 is the
/// outer surface itself (same indices and positions as the input), layer `layers` the
/// inner surface.
struct SkinShell {
  TetMesh tets;  ///< V #V = n (layers + 1) by 3 (m, world, rest); T #T = 3 F layers by 4, positive
  int surface_vertices = 0;  ///< n
  int layers = 1;
  MatX3i outer_faces;  ///< #F by 3: the input faces, outward
  MatX3i inner_faces;  ///< #F by 3: the inner surface, oriented away from the shell (into the body)
  VecXi vertex_layer;  ///< #V: 0 (outer surface) .. layers (inner surface)
  /// #V: shell thickness at the vertex's column (m): the depth of its inner vertex below the
  /// planes of the outer faces around it (smallest), i.e. offset length x min(n . n_face).
  VecX thickness_m;
  VecXi tet_region;      ///< #T: 0 = base skin, k >= 1: skin.soft_regions[k - 1]
  VecXi tet_outer_face;  ///< #T: the outer face (row of outer_faces) whose prism holds the tet
  std::vector<std::string> region_names;  ///< [0] "skin", then the soft region names
  SkinShellQuality quality;

  [[nodiscard]] bool isOuter(int v) const { return vertex_layer[v] == 0; }
  [[nodiscard]] bool isInner(int v) const { return vertex_layer[v] == layers; }
  /// Index of outer vertex i's copy on the inner surface.
  [[nodiscard]] int innerVertex(int i) const { return layers * surface_vertices + i; }
};

/// Nominal skin thickness (m) at height z (m): foot_thickness_m below foot_zone_height_m,
/// thickness_m above, blended by a smoothstep of width blend_m centred on the zone height.
double skinThicknessAt(double z, const SkinSpec& skin, double foot_zone_height_m, double blend_m);

/// Builds the skin shell under `outer` (closed, manifold, outward; metres, world at rest).
/// Each outer vertex is offset inward along its smoothed normal (tilted at sharp tips until
/// it is within 75 degrees of every adjacent face normal) by the local thickness
/// (skinThicknessAt of its height), lengthened at sharp edges so the depth below every
/// adjacent face holds, and clamped where the implicit `shape` says the body is thinner
/// than twice the skin. Where offsets converge (the sole rim) the directions are fanned out
/// by further local smoothing. Each (outer face, layer) prism is split into 3 tets with the
/// conforming rule (each quad side's diagonal starts at its lowest-ranked vertex in one
/// global vertex order, so neighbouring prisms agree; the order is index order refined by
/// a local search for better dihedral angles). Flat or inverted tets left are fixed by
/// shrinking their offsets. A tet's region is the soft region holding the primitive nearest
/// (smallest Primitive::eval) to its outer face's centroid.
/// Throws Error(kBadInput) for a non-watertight surface or bad options, Error(kNumerical)
/// if inverted tets remain after the fix rounds. Deterministic.
SkinShell buildSkinShell(const TriMesh& outer, const mesh::ImplicitShape& shape,
                         const SkinSpec& skin, double foot_zone_height_m,
                         const SkinShellOptions& options = {});

/// The same on any body (see SkinBody): the medial clamp uses body.field (skipped where it
/// is empty or skip_medial_clamp is set), regions come from body.region_of, and the nominal
/// thickness from the foot-zone rule unless body.thickness_m_at / region_thickness_m
/// override it. quality.mass_kg uses skin.density_kg_m3. Throws as the overload above.
SkinShell buildSkinShell(const TriMesh& outer, const SkinBody& body, const SkinSpec& skin,
                         double foot_zone_height_m, const SkinShellOptions& options = {});

}  // namespace skinbot::design
