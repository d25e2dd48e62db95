#pragma once
/// Support polygons on the ground plane: the convex hull of the scheduled stance soles, written
/// as half-planes n_e . p <= b_e (n_e the outward unit edge normal, p in W's xy plane, m).
#include <vector>

#include "core/types.h"

namespace skinbot::motion {

struct HalfPlane {
  Vec2 normal = Vec2::UnitX();  ///< outward unit normal
  double offset = 0;            ///< n . p <= offset inside (m)
};

struct SupportPolygon {
  std::vector<Vec2> vertices;    ///< hull vertices, counter-clockwise (m, W xy)
  std::vector<HalfPlane> edges;  ///< one per hull edge (empty when < 3 vertices)
  /// Signed distance-like margin of p: min over edges of offset - n . p (m); > 0 inside.
  /// -infinity for a polygon without edges.
  [[nodiscard]] double margin(const Vec2& p) const;
};

/// Convex hull (Andrew's monotone chain) of `points` (m, W xy), shrunk inward by `inset_m`
/// (>= 0, each edge moved along its normal). Collinear and duplicate points are dropped.
SupportPolygon convexSupportPolygon(const std::vector<Vec2>& points, double inset_m = 0.0);

/// Points on a circle of `radius_m` around `centre` (m, W xy), `count` >= 3 of them (a sole).
std::vector<Vec2> circlePoints(const Vec2& centre, double radius_m, int count);

}  // namespace skinbot::motion
