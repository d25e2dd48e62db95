#pragma once
/// Flat soles cut by the design stage (issue 14): where a foot of a mesh body has no flat
/// region big enough for its five sole patches (a rounded foot, a small hoof), the skin's outer
/// surface is cut by a horizontal plane a stated depth above the foot's lowest point and the cut
/// pressed onto the ground, and the flat sole is refined (red-green midpoint subdivision, which
/// keeps the surface's shape) until each of the five patches has vertices.
#include <string>
#include <vector>

#include "design/robot_spec.h"
#include "design/sole_patches.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

struct FlatSoleOptions {
  /// The sole needs an RMS horizontal radius of at least this (m, > 0; default 10 mm: a
  /// 30 mm-wide flat sole) before its patches are made; smaller flat regions are cut deeper.
  double min_sole_radius_m = 0.010;
  /// Cut depths tried above the foot's lowest point (m): from step_m up to max_depth_m
  /// (defaults 1 mm and 12 mm). A foot still smaller at max_depth_m keeps that cut.
  double depth_step_m = 0.001;
  double max_depth_m = 0.012;
  /// Each of the 5 patches needs at least this many vertices (>= 1, default 3); the sole is
  /// refined up to max_refinements times (default 4) to get them.
  int min_patch_vertices = 3;
  int max_refinements = 4;
  SolePatchOptions patches;  ///< sole height and foot distance, as findSolePatches uses them
};

/// What was done to one foot.
struct FlatSoleFoot {
  std::string foot;       ///< the foot link's name
  double lowest_z_m = 0;  ///< the foot's lowest surface point before the cut (m, world)
  double cut_depth_m =
      0;  ///< 0: the foot was flat enough; else the plane's height above lowest_z_m
  int pressed_vertices = 0;  ///< vertices moved down onto the ground by the cut
  int refinements = 0;       ///< subdivision rounds of the sole
  int sole_vertices = 0;     ///< after the cut and refinement
  double sole_area_m2 = 0;   ///< area of the flat faces of the sole (m^2)
};

struct FlatSoleReport {
  std::vector<FlatSoleFoot> feet;  ///< feet in link order
  int added_vertices = 0;          ///< by refinement
  /// One line per foot that was cut or refined, for the design report.
  [[nodiscard]] std::vector<std::string> lines() const;
};

/// Cuts and refines the soles of `surface` (closed outer surface at rest, m, world, the
/// robot standing on z = 0) in place, foot by foot (feet as findSolePatches finds them).
/// A foot whose lowest point is max_depth_m or more above the ground does not reach it and is
/// left alone (reported with cut_depth_m = 0 and no sole vertices); one lower (remeshing and
/// smoothing lift a round bottom by millimetres) is cut and pressed onto z = 0. Deterministic.
FlatSoleReport makeFlatSoles(TriMesh& surface, const RobotSpec& robot,
                             const FlatSoleOptions& options = {});

/// Red-green midpoint subdivision of the faces `red` (face indices) of m: red faces into 4,
/// neighbours with one split edge into 2 (faces with two get split as red), orientation kept.
/// New vertices are edge midpoints appended after the old ones. Returns the new face count.
int refineFaces(TriMesh& m, const std::vector<int>& red);

}  // namespace skinbot::design
