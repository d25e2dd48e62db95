#pragma once
/// Embedding of a skeleton template into a body along its skeletal line (seed paper:
/// "a global scale of the template and local rotations of the links so the template is
/// inside the input surface; link start/end points chosen on the skeletal line, link
/// lengths and widths edited to match").
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "design/skeletal_line.h"
#include "design/skeleton_template.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

struct EmbeddingOptions {
  double skin_thickness_m = 0.004;  ///< skin shell thickness (m), >= 0
  double foot_thickness_m = 0.008;  ///< sole thickness: foot tips sit this high (m), > 0
  double clearance_m = 0.002;       ///< gap between a link and the skin's inner side (m), >= 0
  /// Widest printed cross-section per leg link (m), the template's leg order; empty:
  /// `default_max_width_m` for every link.
  std::vector<double> max_leg_link_widths_m;
  double default_max_width_m = 0.045;  ///< (m), > min_width_m
  double min_width_m = 0.002;          ///< narrowest link allowed (m), > 0
  /// The torso box starts at these fractions of the body's inside half-width and
  /// half-height at the torso centre, then shrinks until it is inside with
  /// skin_thickness_m + clearance_m to spare. (0, 1].
  double torso_width_fraction = 0.6, torso_height_fraction = 0.4;
  /// Servo fit: where a leg joint's servo would come closer to the skin than this radius
  /// (m, >= 0; the half-diagonal of the servo's cross-section across the leg) plus
  /// skin_thickness_m + clearance_m, the joint moves up its limb (towards the hip) to the
  /// farthest point where it fits, keeping min_joint_spacing_m (>= 0; the servo's length: its
  /// body is checked from 3/4 of it above the joint to 1/4 below) after the joint above it
  /// (or the template's spacing, if shorter). servo_fit_radius_m = 0 disables the search.
  double servo_fit_radius_m = 0;
  double min_joint_spacing_m = 0;
  /// Overrides (world frame, m): the left hips; the right ones are their mirror images.
  std::optional<Vec3> front_left_hip_W, rear_left_hip_W;
};

/// One leg's semantic parameters on the left side (right legs mirror y), in the torso
/// frame (origin at the torso centre, world axes).
struct EmbeddedLeg {
  Vec3 hip_m = Vec3::Zero();
  std::vector<double> lengths_m, widths_m;  ///< per template leg link
  std::vector<Vec3> directions;             ///< unit, per template leg link
};

/// A tail or neck chain in the torso frame.
struct EmbeddedChain {
  Vec3 root_m = Vec3::Zero();
  Vec3 direction = Vec3::UnitX();  ///< unit
  std::vector<double> lengths_m, widths_m;
};

/// Exactly what robot_spec's [skeleton] section holds, from the body.
struct EmbeddedSkeleton {
  Vec3 p_WTorso = Vec3::Zero();      ///< torso centre in the body's world frame (m)
  Vec3 torso_size_m = Vec3::Zero();  ///< length (x), width (y), height (z) (m)
  EmbeddedLeg front, rear;
  std::optional<EmbeddedChain> tail, neck;
  /// Links whose width the body limits below min_width_m (clamped), and similar findings.
  std::vector<std::string> notes;
  /// Leg joints whose servo fits nowhere below the joint above them (the leg is too thin for
  /// the servo at this size): leg ("front_left"), template joint ("knee"), the body depth
  /// left there and the depth the servo needs (m, both less skin and clearance).
  struct ServoMisfit {
    std::string leg, joint;
    double room_m = 0, need_m = 0;
  };
  std::vector<ServoMisfit> servo_misfits;
  double embedding_s = 0;  ///< seconds spent
};

/// Places the template in `body` along `line`: torso centre midway between the front and
/// rear feet on the torso axis, torso box inside the body; hips where the limbs leave the
/// torso box (at the torso centre's height, a quarter to all of the box's half-width
/// out); each leg's
/// joints along its limb polyline (hip, the polyline beyond the torso box, the tip moved
/// down to foot_thickness_m above the ground) split by the template's relative link
/// lengths, left and mirrored right legs averaged; widths min(max width, 2 x (lateral
/// body radius - clearance - skin)); tail and neck chains straight from the torso box end
/// toward their branch tips (shortened until the centre line keeps clearance_m inside),
/// split evenly.
///   tpl   skeleton template (leg links with relative lengths, tail/neck joint counts)
///   body  closed surface (m), world frame, ground z = 0; line: extractSkeletalLine(body)
/// Throws BadInput when the template needs a tail or neck the line does not have, or the
/// torso centre falls outside the body.
EmbeddedSkeleton embedTemplate(const SkeletonTemplate& tpl, const TriMesh& body,
                               const SkeletalLine& line, const EmbeddingOptions& options = {});

}  // namespace skinbot::design
