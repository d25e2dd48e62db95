#pragma once
/// Bringing a user's mesh into skinbot's world frame W: x forward, y left, z up
/// (right-handed), metres, lowest point on the ground z = 0, bounding box centred on
/// x = y = 0.
#include <string>

#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// How a mesh in its own frame M (arbitrary unit) maps to the world frame W.
struct MeshPlacement {
  /// Metres per mesh unit (> 0). Used when length_m is 0. Default 1 (the mesh is in metres).
  double scale = 1.0;
  /// Target body length (m, >= 0) along the forward axis; when > 0 it sets the scale
  /// and `scale` must be left at 1.
  double length_m = 0.0;
  /// Signed axis names of M ("+x", "-y", "z" = "+z", case-insensitive) that become the
  /// world's up (+z) and forward (+x) directions. Must be orthogonal.
  std::string up_axis = "+z";
  std::string forward_axis = "+x";
};

/// Unit vector (in M) of a signed axis name; throws Error(kBadInput) naming `what` on a
/// bad name ("+x", "-x", "x", ... accepted).
Vec3 parseSignedAxis(const std::string& name, const std::string& what);

/// Rotation R_WM (proper, det +1) that takes forward to +x and up to +z; y = z cross x.
/// Throws Error(kBadInput) when the axes are not orthogonal or not valid names.
Mat3 placementRotation(const MeshPlacement& p);

/// The mesh in the world frame: p_W = s R_WM p_M + t, with s from `scale` or `length_m`
/// and t such that min z = 0 and the bbox centre has x = y = 0. Faces are kept (a proper
/// rotation and s > 0 keep outward normals outward).
///   m  #V by 3 positions in M, #F by 3 faces; must have at least one vertex.
/// Throws Error(kBadInput) on bad placement values or a mesh with zero forward extent
/// when length_m is given.
TriMesh toWorldFrame(const TriMesh& m, const MeshPlacement& p);

}  // namespace skinbot::mesh
