#pragma once
/// Plane cuts through the skin shell, for drawing "skin cross-sections showing thickness and
/// folding teeth" in the design report.
#include <array>
#include <string>
#include <vector>

#include "core/types.h"
#include "design/skin_shell.h"

namespace skinbot::design {

/// One cut tetrahedron: a convex polygon in the plane.
struct CrossSectionPolygon {
  std::vector<Vec2>
      points;      ///< 3 or 4 corners (m, plane coordinates), counter-clockwise about the normal
  int tet = -1;    ///< row of shell.tets.T
  int region = 0;  ///< shell.tet_region of the tet
  double thickness_m = 0;  ///< mean shell thickness at the tet's vertices (m)
  double area_m2 = 0;
};

/// The cut. A plane point p_W = origin_W + x u_W + y v_W has plane coordinates (x, y).
struct CrossSection {
  Vec3 origin_W = Vec3::Zero();                   ///< the plane point given (m)
  Vec3 normal_W = Vec3::UnitZ();                  ///< unit normal
  Vec3 u_W = Vec3::UnitX(), v_W = Vec3::UnitY();  ///< in-plane orthonormal basis, u x v = normal
  std::vector<CrossSectionPolygon> polygons;      ///< tets in ascending order
  /// Outlines: where the outer and inner surfaces cross the plane, one segment per face.
  std::vector<std::array<Vec2, 2>> outer_segments, inner_segments;
  std::vector<std::string> region_names;  ///< shell.region_names
  double area_m2 = 0;                     ///< total polygon area (m^2)
};

/// Intersects the shell's tetrahedra with the plane through plane_point (m, world) with
/// normal plane_normal (any length > 0). Vertices exactly on the plane count as on its
/// positive side, so every cut is a proper polygon (tets touching the plane only at a
/// vertex, edge or face give none). Throws Error(kBadInput) for a zero normal.
CrossSection crossSection(const SkinShell& shell, const Vec3& plane_point,
                          const Vec3& plane_normal);

}  // namespace skinbot::design
