#pragma once
/// The skeletal line of a quadruped body: a curve skeleton by mean curvature flow on a
/// remeshed copy of the body, decomposed into a torso axis, four limbs and optional head
/// and tail branches (seed paper: "extract an initial skeletal line using mesh contraction").
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "mesh/curve_skeleton.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

struct SkeletalLineOptions {
  int remesh_faces = 20000;  ///< faces of the remeshed copy the flow runs on, >= 1000
                             ///< (at 5k faces legs vanish; 20k worked on all built-ins)
  mesh::CurveSkeletonOptions contraction;
  /// A branch tip reaches the ground when its lowest body point, tip z minus its distance
  /// to the surface, is below this fraction of the body height (z extent). (0, 0.5).
  double ground_tolerance_fraction = 0.05;
  /// A head or tail branch is reported when it is longer than this fraction of the body
  /// length (x extent). [0, 1).
  double min_end_branch_fraction = 0.05;
};

/// An ordered polyline of the skeletal line.
///   points     #P by 3 (m), world; limbs, head and tail run from the junction on the torso
///              axis to the tip; the torso axis runs from its rear end to its front end
///   radius_m   #P distance from each point to the body surface (m)
///   nodes      #P indices into SkeletalLine::nodes
struct SkeletalBranch {
  std::string label;  ///< "torso", "front_left", ..., "head", "tail"
  MatX3 points;
  VecX radius_m;
  std::vector<int> nodes;
  [[nodiscard]] int size() const { return static_cast<int>(points.rows()); }
  [[nodiscard]] double length() const;  ///< polyline length (m)
};

/// Seconds spent per stage of extractSkeletalLine.
struct SkeletalLineTimings {
  double remesh_s = 0, contraction_s = 0, labelling_s = 0;
};

/// The curve graph and its labelled decomposition, in the robot's world frame
/// (x forward, y left, z up, ground z = 0).
///   nodes     #N by 3 node positions (m)
///   edges     #E by 2 node indices (a tree: cycles of the raw skeleton are cut)
///   radius_m  #N distance from each node to the body surface (m)
struct SkeletalLine {
  MatX3 nodes;
  Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> edges;
  VecX radius_m;
  SkeletalBranch torso;
  std::array<SkeletalBranch, 4> limbs;  ///< front_left, front_right, rear_left, rear_right
  std::optional<SkeletalBranch> head, tail;
  int remeshed_faces = 0;
  SkeletalLineTimings timings;
};

/// Leg names in the order of SkeletalLine::limbs.
inline constexpr std::array<const char*, 4> kLegNames = {"front_left", "front_right", "rear_left",
                                                         "rear_right"};

/// Extracts and labels the skeletal line of `body`.
///   body  closed triangle surface (m) in the world frame, standing on z = 0; a vertex
///         shared by two fans of faces is split by the remesher
/// Limbs are the branches whose tips reach the ground (see options), classified by the
/// sign of x relative to the mid-point of the front and rear tips and by the sign of y;
/// each runs from the node where it joins the other limbs' subtree to its tip. The torso
/// axis is the path between the front-most and rear-most limb junctions; head and tail
/// are the longest branches leaving its front and rear ends away from the limbs.
/// Nodes the flow (on the remeshed copy) leaves just outside thin parts of `body` are
/// moved inside along the edge to their deepest neighbour.
/// Throws BadInput naming the ground-reaching tips found if there are not one per
/// quadrant. Deterministic.
SkeletalLine extractSkeletalLine(const TriMesh& body, const SkeletalLineOptions& options = {});

/// Labels a curve skeleton of `body` (the stage of extractSkeletalLine after contraction).
///   skeleton  curve skeleton in the body's frame; radius_m  its nodes' surface distances (m)
SkeletalLine labelSkeletalLine(const mesh::CurveSkeleton& skeleton, const VecX& radius_m,
                               const TriMesh& body, const SkeletalLineOptions& options = {});

}  // namespace skinbot::design
