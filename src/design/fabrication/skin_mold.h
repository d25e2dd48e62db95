#pragma once
/// Injection mold of one skin piece: a cavity block split into two halves along a parting
/// plane (registration keys on the parting faces), a sprue and vents through the block,
/// and a core that fills the piece's hollow, held by a handle through the block wall.
#include <array>
#include <string>
#include <vector>

#include "core/types.h"
#include "design/fabrication/skin_pieces.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design::fabrication {

struct SkinMoldOptions {
  double wall_m = 0.010;            ///< block margin around the piece's outer solid (m, > 0)
  double key_radius_m = 0.003;      ///< hemispherical key radius (m, (0, wall / 2))
  double sprue_diameter_m = 0.006;  ///< (m, > 0)
  double vent_diameter_m = 0.002;   ///< (m, > 0)
  int max_vents = 3;                ///< vents at the cavity's highest points (>= 0)
  /// Minimum distance between channel entries (m, >= 0). If no local maximum is that far
  /// from the sprue, one vent goes to the highest free point a quarter wall from it.
  double vent_spacing_m = 0.02;
  /// Sprue and vents are vertical (world +z, the mold stands as the robot does) and enter
  /// the cavity where the outer skin's normal is within this angle of +z (deg, (0, 90)).
  double max_channel_tilt_deg = 35.0;
  double handle_radius_m = 0.008;  ///< core handle radius, at most (m, > 0)
  double handle_out_m = 0.015;     ///< how far the handle sticks out of the block (m, > 0)
  int cylinder_segments = 16;      ///< sides of the channel/handle prisms (>= 6)
  /// The parting plane keeps at least this distance (m, >= 0) from the piece's vertices
  /// (moved off the centroid if needed) and from the channel and handle prisms, so the
  /// rounded halves carry no zero-area slivers.
  double parting_clearance_m = 1e-4;
};

/// A straight round channel or rod (sprue, vent, handle).
struct MoldCylinder {
  Vec3 p_start_W = Vec3::Zero();  ///< inner end (in the cavity or the core) (m, world)
  Vec3 p_end_W = Vec3::Zero();    ///< outer end, beyond the block (m, world)
  double radius_m = 0;
};

struct SkinMold {
  std::string piece;  ///< SkinPiece::name
  /// The piece's outer solid = the piece plus its hollow: its outer skin and cut faces,
  /// closed by fan caps over the inner seam loops. Closed, outward (m, world).
  TriMesh outer_solid;
  /// Cavity block halves: block minus outer solid, handle hole, sprue and vents, split at
  /// the parting plane; half_a is the side below it (coordinate < parting_offset_m) and
  /// carries the key bumps, half_b the matching sockets.
  TriMesh half_a, half_b;
  /// The core: the hollow (inner skin closed by the same caps, so piece + core = outer
  /// solid exactly) united with the handle rod.
  TriMesh core;
  Vec3 block_min_W = Vec3::Zero(), block_max_W = Vec3::Zero();  ///< the block (m, world)
  int parting_axis = 2;         ///< 0 x, 1 y, 2 z: the parting plane's normal
  double parting_offset_m = 0;  ///< the plane: coordinate[parting_axis] = offset (m)
  /// Per axis: outer skin area (m²) facing against its half's draw direction, projected
  /// (sum of area x max(0, -side x n_axis)); the parting axis has the least.
  std::array<double, 3> undercut_area_m2{};
  std::vector<Vec3> key_centres_W;  ///< on the parting plane: bumps on half_a, sockets in half_b
  double key_radius_m = 0;
  MoldCylinder sprue;
  std::vector<MoldCylinder> vents;
  MoldCylinder handle;
  double block_volume_m3 = 0;
  double build_s = 0;  ///< wall time (s)
};

/// Builds the mold of `piece` (splitSkinPieces). The parting plane passes through the
/// outer solid's centroid (or next to it, see parting_clearance_m); its normal is the world axis
/// whose two half-spaces see the outer skin most frontally (least undercut area, see
/// SkinMold::undercut_area_m2). Keys sit at the four corners of the parting face, wall / 2 in from
/// the block's sides. The sprue enters at the outer-skin vertex nearest (horizontally) to the
/// centroid whose normal is within max_channel_tilt_deg of +z and whose way up is free; vents at
/// the highest such local maxima of the outer skin (a piece with no skin facing up, such as a
/// hanging limb, gets its sprue at its highest point off the seam, rising through its cut,
/// and no vents unless one qualifies); all channels end half the piece's thinnest
/// thickness under the outer skin. The handle leaves the core through the largest seam
/// cap (inner seam loop) along the cap's normal. All parts are closed, outward meshes (m, world).
/// Throws Error(kBadInput) for bad options, Error(kNumerical) when a cap cannot be fanned
/// or no sprue position is found, and what mesh::applyBooleans throws.
SkinMold buildSkinMold(const SkinPiece& piece, const SkinMoldOptions& options = {});

}  // namespace skinbot::design::fabrication
