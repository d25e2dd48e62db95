#pragma once
/// Where the skin is glued to the skeleton's bracing units, and which link each skin vertex
/// follows.
#include <string>
#include <vector>

#include "core/types.h"
#include "design/robot_spec.h"
#include "design/skin_shell.h"

namespace skinbot::design {

struct GlueOptions {
  /// Middle portion of each link's printed segment [startW, endW] holding its bracing unit,
  /// as fractions of the segment length: 0 <= band_start < band_end <= 1.
  double band_start = 0.3, band_end = 0.7;
  /// An inner-surface vertex touches the bracing ring if its distance from the link's segment
  /// is at most the ring radius (the smallest such distance in the band) plus this (m, >= 0).
  double radial_tolerance_m = 0.005;
  int count_per_link = 11;  ///< glue vertices chosen per link (> 0); fewer if fewer touch the ring
  /// Links that carry no skin (no glue expected), by name. All other links must get glue.
  std::vector<std::string> links_without_skin;
  /// A link with no inner skin vertex near its band whose midpoint lies inside the skin's
  /// hollow (e.g. a hip inside a large torso) carries no skin instead of being an error.
  bool allow_buried_links = true;
};

/// One glue vertex: a skin vertex rigidly attached to a link.
struct GlueVertex {
  int skin_vertex = -1;  ///< index into SkinShell::tets.V (an inner-surface vertex)
  int link = -1;         ///< index into RobotSpec::links
  Vec3 p_LG =
      Vec3::Zero();  ///< attachment point in the link frame L (rest world axes, origin p_WJ) (m)
  double distance_m = 0;      ///< distance from the link's segment at rest (m)
  double axial_fraction = 0;  ///< where its closest segment point lies, 0 (startW) .. 1 (endW)
};

struct GlueVertices {
  std::vector<GlueVertex> vertices;   ///< grouped by link (ascending), then by skin vertex
  std::vector<int> count_per_link;    ///< #links
  std::vector<double> ring_radius_m;  ///< #links: bracing ring radius (0 for links without skin)
  /// Links found inside the hollow, away from the skin (ascending; see allow_buried_links).
  std::vector<int> buried_links;
};

/// Distance (m) from p to the link's printed segment [startW(), endW()] at rest; `t` (if not
/// null) receives the closest point's fraction along it (0 for a zero-length segment).
double linkSegmentDistance(const SkeletonLink& link, const Vec3& p, double* t = nullptr);

/// Skinning for initialisation and COM: for every row of V (#V by 3, m, world at rest) the
/// index of the link with the nearest segment (ties: the lower index). Returns #V.
VecXi nearestLinkPerVertex(const MatX3& V, const RobotSpec& robot);

/// Glue vertices of `shell` (built under robot's body at rest). Each skinned link's bracing
/// unit is a ring around the middle band of its segment: candidates are inner-surface
/// vertices whose nearest link (nearestLinkPerVertex) is this link, whose closest segment
/// point lies in the band and whose distance is within ring radius + tolerance. Of those,
/// count_per_link are picked spread around the link: one per angular sector about the link
/// direction (the best score = axial offset from the band centre + radial excess over the
/// ring radius), the rest by score. Throws Error(kBadInput) naming the link if a skinned
/// link outside the hollow gets no glue vertex, or for bad options / unknown link names. Deterministic.
GlueVertices findGlueVertices(const SkinShell& shell, const RobotSpec& robot,
                              const GlueOptions& options = {});

}  // namespace skinbot::design
