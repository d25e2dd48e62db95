#pragma once
/// The flat foot soles of the skin's outer surface, each split into five contact patches.
#include <string>
#include <vector>

#include "core/types.h"
#include "design/robot_spec.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

struct SolePatchOptions {
  double sole_height_m =
      0.0015;  ///< outer vertices below this height at rest (m, > 0) are sole vertices
  /// Sole vertices farther than this (m, > 0) horizontally from every foot tip (the endW()
  /// of a leg's last link) belong to no foot (e.g. a tail resting on the ground) and are skipped.
  double max_foot_distance_m = 0.08;
  /// Radius of the centre patch as a fraction (> 0) of the RMS horizontal distance of the
  /// foot's sole vertices from their centroid (0.632 gives a fifth of a uniform disc).
  double centre_radius_fraction = 0.632;
};

/// One contact patch of a foot sole.
struct SolePatch {
  int foot_link = -1;  ///< index into RobotSpec::links (the leg's last link)
  std::string leg;     ///< e.g. "front_left"
  /// 0: centre; 1..4: the quadrants around the sole centroid, counter-clockwise from the
  /// front-left one (1: +x +y, 2: -x +y, 3: -x -y, 4: +x -y; x forward, y left).
  int patch = 0;
  std::vector<int> vertices;  ///< outer-surface vertex indices (rows of outer.V), ascending
  Vec3 p_WC = Vec3::Zero();   ///< centroid of the patch's vertices (m, world, rest)
  /// Area of the patch (m^2): a third of each outer-surface face at each patch vertex.
  double area_m2 = 0;
};

/// The robot's feet: its leg links without children, in link order.
std::vector<int> footLinks(const RobotSpec& robot);

/// Groups the sole vertices of `outer` (the body / skin outer surface at rest, m, world)
/// by foot (nearest foot tip, horizontally) and splits each foot's sole into a centre disc
/// around the sole centroid and four quadrants of the rest. Returns 5 patches per foot, feet
/// in link order. Throws Error(kBadInput) naming the foot and patch if one is empty.
/// Deterministic (a fixed geometric split, no random seeding).
std::vector<SolePatch> findSolePatches(const TriMesh& outer, const RobotSpec& robot,
                                       const SolePatchOptions& options = {});

}  // namespace skinbot::design
