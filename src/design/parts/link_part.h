#pragma once
/// The printed part of each skeleton link: a square beam along the link's segment (the torso:
/// an open box tray), a housing with a motor bay for every servo the link carries (the servo
/// of each child joint sits in the parent at the joint, its output shaft on the joint axis,
/// as in loadRobot's mass model), and screw pilot holes at fixed offsets from each bay.
///
/// Semantic parameters (seed paper): link length and width come from the SkeletonLink, the
/// motor mount from the MotorSpec; pilot hole diameters and their offsets from the bay depend
/// only on LinkPartOptions, never on the link's size.
#include <string>
#include <vector>

#include "core/types.h"
#include "design/robot_spec.h"
#include "mesh/mesh_primitives.h"
#include "mesh/tri_mesh.h"

namespace skinbot::design {

/// Screw sizes for the servo mounts: the pilot hole is drilled for a self-tapping screw.
enum class ScrewSize { kM2, kM3 };

/// Pilot hole diameter (m): M2 1.6 mm, M3 2.5 mm.
double pilotDiameterM(ScrewSize s);
/// Mass (kg) of one steel pan-head screw: M2 x 8 mm 0.3 g, M3 x 10 mm 0.8 g.
double screwMassKg(ScrewSize s);
/// "M2" or "M3".
const char* screwName(ScrewSize s);

/// A box of edge lengths size_m along the columns of frame.R_WF, centred at frame.p_WF.
struct OrientedBox {
  mesh::Frame frame;
  Vec3 size_m = Vec3::Zero();
  /// True when p_W lies inside the box grown by margin_m (may be negative) on every side.
  [[nodiscard]] bool contains(const Vec3& p_W, double margin_m = 0) const;
  [[nodiscard]] double volumeM3() const { return size_m.prod(); }
  [[nodiscard]] TriMesh mesh(double grow_m = 0) const;  ///< closed box, grown on every side
};

struct LinkPartOptions {
  double motor_clearance_m = 0.0005;  ///< gap around the servo body in its bay (m), [0, 0.005]
  double wall_m = 0.0025;             ///< housing wall around a bay (m), (0, 0.02]
  /// Beam wall thickness (m): 0 prints the beam solid; > 0 leaves a closed cavity inside
  /// (the beam stays solid within wall of its ends). [0, width / 2).
  double beam_wall_m = 0.0;
  double torso_wall_m = 0.003;  ///< walls and floor of the torso's open tray (m), (0, height / 2)
  ScrewSize screw = ScrewSize::kM3;
  double pilot_depth_m = 0.008;  ///< depth of each pilot hole below the housing face (m), > 0
  /// Servo mounting-hole pattern about the servo body centre (MG995R: 49.5 mm along the
  /// body's length, 10 mm across), the same for every bay (m), > 0.
  double mount_hole_spacing_length_m = 0.0495;
  double mount_hole_spacing_width_m = 0.010;
  /// Output shaft offset from the servo body centre along its length (MG995R ~10.4 mm); the
  /// shaft is on the joint axis, the body extends back into the parent link (m), >= 0.
  double shaft_offset_m = 0.0104;
  int hole_segments = 16;  ///< polygon segments of a pilot hole, >= 6
};

/// One servo bay in a link's part.
struct MotorBay {
  int child_link = -1;           ///< the link whose joint this servo drives
  std::string joint_name;        ///< e.g. "front_left_knee"
  Vec3 p_WShaft = Vec3::Zero();  ///< shaft point: the child's joint p_WJ (m)
  Vec3 axis_W = Vec3::UnitZ();   ///< shaft axis = the joint axis (unit); the shaft exits +axis
  /// Servo body: frame columns = (length u, width w, height = axis) of the MotorSpec size;
  /// u points from the shaft back into this link.
  OrientedBox servo;
  OrientedBox cavity;   ///< the cut: servo + clearance, open through the +axis side
  OrientedBox housing;  ///< solid block around the bay (added to the part before the cut)
};

/// A screw pilot hole (a cylinder drilled from `p_W` along `drill_W` for depth_m).
struct PilotHole {
  Vec3 p_W = Vec3::Zero();       ///< centre of the hole's opening (m)
  Vec3 drill_W = Vec3::UnitZ();  ///< unit direction into the material
  double diameter_m = 0;
  double depth_m = 0;
  int bay = -1;  ///< index into LinkPart::bays
};

/// The printed part of one link.
struct LinkPart {
  int link = -1;
  std::string link_name;
  TriMesh mesh_W;    ///< closed, outward (m), world frame at rest
  TriMesh mesh_L;    ///< the same in the link frame L (world axes, origin at the link's p_WJ)
  OrientedBox beam;  ///< the beam (or torso box) before cuts
  std::vector<MotorBay> bays;
  std::vector<PilotHole> holes;
  std::vector<OrientedBox> cuts;  ///< every removed box: bay cavities, beam/torso cavity
  double volume_m3 = 0;           ///< enclosed volume of mesh_W
};

/// The servo body placement for a joint: the shaft at child.p_WJ on child.axis_W; the body's
/// length u runs back into the parent (along -parent.direction for limb parents, along
/// -child.direction for a torso parent, projected perpendicular to the axis).
MotorBay motorBayFor(const RobotSpec& robot, int child_link, const LinkPartOptions& options);

/// Builds the part of robot.links[link] (0 <= link < #links) with bays for every motor-driven
/// child. Throws Error(kBadInput) for bad options (naming the field) or a link whose width is
/// too small for its beam wall; Error(kNumerical) if a boolean fails (naming the link).
LinkPart buildLinkPart(const RobotSpec& robot, int link, const LinkPartOptions& options = {});

/// buildLinkPart for every link, in link order.
std::vector<LinkPart> buildLinkParts(const RobotSpec& robot, const LinkPartOptions& options = {});

}  // namespace skinbot::design
