#pragma once
/// The support polygon of a standing robot: the convex hull of its ground contact points in the
/// ground plane, and the signed distance of a point (the centre of pressure, COP, or the
/// projected centre of mass) to it, which the motion stage keeps positive as a stability margin.
///
/// Points are (x, y) in the world frame W on the ground plane (m). Both functions are
/// deterministic and allocate only their result.
#include <vector>

#include "core/types.h"

namespace skinbot::physics::contact {

/// Convex hull of 2D contact points (monotone chain), counter-clockwise.
///   points  any number, any order (m, world x y); duplicates and collinear points allowed;
///           every coordinate finite (throws Error(kBadInput) naming the first bad point)
///   returns the hull's vertices, counter-clockwise, starting at the lexicographically smallest
///           (x, then y) vertex, without repeated or collinear vertices:
///             no points                          -> empty
///             all points coincide                -> 1 vertex
///             all points on one line             -> 2 vertices (the extreme points)
///             otherwise                          -> k >= 3 vertices, positive area
/// Collinearity and coincidence are decided relative to the points' extent L (the larger side of
/// their bounding box): a vertex is dropped when the triangle it makes with its hull neighbours
/// has |cross| <= 1e-12 L^2, so the result does not flip under rotation or translation round-off.
[[nodiscard]] std::vector<Vec2> supportPolygon(const std::vector<Vec2>& points);

/// Signed distance (m) from `point` to a convex polygon: the distance to the nearest edge,
/// positive inside, negative outside, 0 on the boundary.
///   point    (x, y) (m, world)
///   polygon  as returned by supportPolygon: >= 1 vertex; with >= 3 vertices convex and
///            counter-clockwise (throws Error(kBadInput) naming the vertex that is not). A 1- or
///            2-vertex (degenerate) polygon has no inside: the result is minus the distance to
///            the point or segment.
/// Throws Error(kBadInput) on an empty polygon.
[[nodiscard]] double signedDistanceToPolygon(const Vec2& point, const std::vector<Vec2>& polygon);

}  // namespace skinbot::physics::contact
