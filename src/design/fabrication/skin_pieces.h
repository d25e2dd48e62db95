#pragma once
/// The skin cut into moldable pieces (seed paper: "molded in pieces, one per limb and two for
/// the torso, glued with PVA"): each piece is a set of whole prism columns of the skin
/// shell, its surface the closed boundary of its tetrahedra.
#include <string>
#include <vector>

#include "core/types.h"
#include "design/robot_spec.h"
#include "design/skin_shell.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design::fabrication {

/// How the torso skin is split in two.
enum class TorsoSplit {
  /// Front and rear halves at the plane x = torso centre (default). Each half is a cup
  /// that opens at its widest cross-section, so its core draws out along x, and the cut
  /// lies midway between the front and rear hips, away from the leg seams. The head (and
  /// mandibles) stay whole in the front half.
  kFrontRear,
  /// Left and right halves at y = torso centre: mirror-image pieces, but the cut runs over
  /// the back and through the head.
  kLeftRight,
};

struct SkinPieceOptions {
  TorsoSplit torso_split = TorsoSplit::kFrontRear;
  /// The leg-torso cut is a plane perpendicular to a leg link near the hip (see below).
  /// Planes are scanned from scan_start_fraction ((0, 1]) of the first link's far end
  /// towards the hip; the section loop of the skin around the link is a limb section
  /// while its largest distance from the link axis stays within merge_radius_factor (> 1)
  /// times that of the first plane. The first plane where it grows beyond is where the
  /// limb merges into the body; the cut lies hip_cut_margin_m (m, >= 0) beyond it (towards
  /// the foot, at most at the scan start), so the seam is a clean section of the limb.
  /// The cut is across the first leg link (from the hip) whose section at the scan start
  /// is a limb: largest distance from the axis at most limb_radius_factor (> 0) x the
  /// link's printed width (a short hip link inside the body is skipped).
  double limb_radius_factor = 2.0;
  double scan_start_fraction = 0.8;
  double merge_radius_factor = 1.5;
  double hip_cut_margin_m = 0.008;
  int max_fix_rounds = 50;  ///< rounds of moving pinched prism columns (> 0)
};

/// Kind of a piece surface triangle.
enum class PieceFaceKind { kOuter = 0, kInner = 1, kCut = 2 };

/// One moldable skin piece.
struct SkinPiece {
  std::string name;              ///< "front_left", ..., "torso_front", "torso_rear"
  std::string kind;              ///< "leg" or "torso" (a torso half also carries head/tail)
  std::vector<int> links;        ///< RobotSpec::links whose skin it is (ascending)
  std::vector<int> outer_faces;  ///< rows of SkinShell::outer_faces (prism columns), ascending
  std::vector<int> tets;         ///< rows of SkinShell::tets.T, ascending
  /// Closed, manifold, outward surface: outer skin, inner skin and the cut faces (m, world).
  TriMesh surface;
  VecXi surface_vertex;     ///< #surface.V: index of the vertex in SkinShell::tets.V
  VecXi surface_face_kind;  ///< #surface.F: PieceFaceKind
  /// Seams: the boundary loops of the piece's outer skin, as rows of surface.V, oriented
  /// like the outer faces (the piece's outer skin lies to the left walking along a loop
  /// seen from outside). One loop per cut (a leg has one, a torso half one per neighbour).
  std::vector<std::vector<int>> seam_loops;
  /// For each seam loop, the matching loop on the inner skin (rows of surface.V, same order).
  std::vector<std::vector<int>> inner_seam_loops;
  std::vector<std::string> seam_neighbours;  ///< for each seam loop, the piece on its other side
  double volume_m3 = 0;                      ///< sum of its tet volumes
  double mass_kg = 0;                        ///< volume x SkinSpec::density_kg_m3
  double min_thickness_m = 0;                ///< thinnest shell column of the piece
  int moved_columns = 0;                     ///< columns moved here to make the piece manifold
};

/// Splits the skin into pieces: one per leg (all links of the leg), two for the torso
/// (TorsoSplit). Head and tail links have no pieces of their own: their skin goes to the
/// torso half they attach to (head: front or left-by-position, tail: rear), since their
/// surfaces continue the torso's. Each prism column (an outer face and its tets) goes
/// whole to one piece:
///  1. nearest link (linkSegmentDistance) of the outer face centroid gives a leg or torso;
///  2. a leg is the patch of its and the torso's faces beyond its hip cut plane
///     (SkinPieceOptions) connected to its outermost face; the rest of its nearest-link
///     faces go to the torso;
///  3. the torso is split by its plane; every piece keeps its largest connected patch
///     (smaller patches join the neighbour they share most edges with);
///  4. columns at pinched vertices (a piece meeting a vertex in more than one fan) move
///     to a neighbour until every piece's outer patch is a manifold surface with boundary.
/// Inputs: `shell` built under robot's body (rest, world); `robot` with links.
/// Output: pieces ordered legs (robot order) then torso_front/torso_rear (or left/right);
/// their tets partition the shell's. Throws Error(kBadInput) for bad options or a robot
/// without torso/leg links, Error(kNumerical) if a piece stays non-manifold or empty.
/// Deterministic.
std::vector<SkinPiece> splitSkinPieces(const SkinShell& shell, const RobotSpec& robot,
                                       const SkinPieceOptions& options = {});

}  // namespace skinbot::design::fabrication
