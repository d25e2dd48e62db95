#pragma once
/// A robot as described by robots/<name>/robot.toml and its skeleton template
/// (robots/templates/<template>.toml): motor, skin material, skeleton in its rest pose,
/// mass budget, body surface.
///
/// World frame W at rest: z up, x forward (the robot's heading), y to the robot's left,
/// ground plane z = 0. The rest pose is the standing pose at zero joint angles, with the
/// lowest foot tip `skin.foot_thickness_m` above the ground (the skin sole under it).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"
#include "io/config.h"
#include "design/folding_region_spec.h"
#include "design/skeletal_line.h"
#include "design/skeleton_template.h"
#include "mesh/mesh_repair.h"
#include "mesh/tri_mesh.h"
#include "physics/multibody/model.h"

namespace skinbot::design {

/// Hobby servo. Defaults: MG995R (20 kg·cm at 6.4 V; used limit 1.96 N·m).
struct MotorSpec {
  std::string model = "MG995R";
  double torque_limit_nm = 1.96;  ///< |tau| limit used by the optimizer (N·m), > 0
  double stall_torque_nm = 1.96;  ///< datasheet stall torque at `voltage_v` (N·m)
  double voltage_v = 6.4;
  double mass_kg = 0.055;                    ///< per motor (kg), > 0
  Vec3 size_m = Vec3(0.0408, 0.020, 0.038);  ///< body size l x w x h (m)
  double max_speed_rad_s = 7.5;              ///< no-load speed (rad/s)
};

/// A part of the skin with a scaled Young's modulus (e.g. the monster's tail and belly at 15%).
struct SoftRegion {
  std::string name;
  double youngs_modulus_factor = 1.0;   ///< (0, 1]
  std::vector<std::string> primitives;  ///< shape primitive names covered by this region
};

/// Neo-Hookean rubber skin.
struct SkinSpec {
  double youngs_modulus_pa = 0.09e9;  ///< seed paper's printed value; configurable, > 0
  double poisson_ratio = 0.46;        ///< (0, 0.5)
  double density_kg_m3 = 1100.0;      ///< silicone rubber
  double thickness_m = 0.004;         ///< shell thickness
  double foot_thickness_m = 0.008;    ///< shell thickness at the feet
  std::vector<SoftRegion> soft_regions;
  /// Gear-teeth folding regions at joints (`[[skin.folding_region]]`), cut before hollowing.
  std::vector<FoldingRegionSpec> folding_regions;
  int tet_mesh_vertices = 14000;  ///< target vertex count of the tetrahedral skin, [200, 500000]
};

/// One skeleton link with the joint to its parent, in the rest pose.
struct SkeletonLink {
  std::string name;                     ///< e.g. "torso", "front_left_upper_leg", "tail_2"
  std::string kind;                     ///< "torso", "leg", "tail", "head"
  std::string leg;                      ///< "front_left", ... for leg links; empty otherwise
  int leg_link_index = -1;              ///< index within the template's leg links (0 = at the hip)
  int parent = -1;                      ///< parent link index; -1 for the root (torso)
  std::string joint_name;               ///< e.g. "front_left_knee"; empty for the root
  std::string joint_kind;               ///< template joint name, e.g. "knee", "spine", "tail"
  Vec3 p_WJ = Vec3::Zero();             ///< joint (link frame origin) at rest (m), world
  Vec3 axis_W = Vec3::UnitZ();          ///< joint axis at rest, world (unit)
  Vec3 direction_W = Vec3::UnitX();     ///< unit direction from the joint to the link's end, rest
  double length_m = 0;                  ///< joint to end (m); for the torso, its full length
  double width_m = 0;                   ///< printed cross-section (square) width (m)
  double height_m = 0;                  ///< torso only: height (m)
  double lower_rad = 0, upper_rad = 0;  ///< joint limits
  bool motor = false;                   ///< driven by a servo (all joints of the templates are)
  /// This joint's motor limit when a [[motor_override]] names it (N·m); 0 = the robot's [motor].
  double torque_limit_override_nm = 0;
  // Mass properties (kg, m, kg·m²), world axes at rest, about the link's COM.
  double mass_kg = 0;
  Vec3 p_WCom = Vec3::Zero();
  Mat3 I_Com_W = Mat3::Zero();
  double printed_mass_kg = 0, motor_mass_kg = 0, payload_mass_kg = 0;
  double start_offset_m = 0;  ///< the printed segment spans [start_offset, start_offset + length]
                              ///< along direction from p_WJ
  [[nodiscard]] Vec3 startW() const { return p_WJ + start_offset_m * direction_W; }
  [[nodiscard]] Vec3 endW() const { return p_WJ + (start_offset_m + length_m) * direction_W; }
  [[nodiscard]] Vec3 midW() const { return 0.5 * (startW() + endW()); }
};

/// The surface of the robot's body and where it comes from.
struct BodySpec {
  std::filesystem::path mesh;      ///< surface mesh file (OBJ/STL/PLY/OFF)
  double scale = 1.0;              ///< metres per mesh unit (from `scale` or `length_m`)
  std::optional<double> length_m;  ///< declared body length (x extent) when scale is derived
  std::optional<std::filesystem::path> shape;  ///< implicit shape the mesh was generated from
  std::optional<Vec3> declared_size_m;         ///< overall size l x w x h the shape should have
  /// Mesh axes pointing up and forward ("+y", "-x", ...): when given, the mesh is rotated,
  /// centred in x and y and dropped onto z = 0 (third-party meshes).
  std::optional<std::string> up_axis, forward_axis;
  /// Translation applied to the scaled (and rotated) mesh (m): the placement's centring
  /// and ground drop, and the embedding's move of the torso centre to x = y = 0.
  Vec3 offset_m = Vec3::Zero();
  /// What the mesh intake repaired (set when the mesh was loaded).
  std::optional<mesh::IntakeReport> intake;
  /// How the mesh was placed in the world frame, in words (for the report).
  std::string placement_text;
};

/// What the skeleton embedding did (robots with `[skeleton] embed = "auto"`).
struct EmbeddingReport {
  SkeletalLineTimings line_timings;
  double embedding_s = 0;
  int remeshed_faces = 0;
  std::vector<std::string> notes;  ///< e.g. links narrowed below the motor width
};

struct RobotSpec {
  std::string name, title, description, template_name, template_title;
  std::filesystem::path file;  ///< robot.toml
  BodySpec body;
  MotorSpec motor;
  SkinSpec skin;
  double total_mass_kg = 0;  ///< target weight incl. skin (kg)
  double resin_density_kg_m3 = 1150.0;
  double print_infill = 0.4;         ///< solid fraction of printed links, (0, 1]
  double root_height_m = 0;          ///< torso centre above ground at rest (derived)
  TriMesh body_mesh;                 ///< body surface in metres, rest pose (empty if not loaded)
  double skin_area_m2 = 0;           ///< body surface area (m²)
  double skin_mass_estimate_kg = 0;  ///< area x thickness x density until the design stage
  double foot_zone_height_m = 0;     ///< below this height the skin is foot_thickness_m thick
  std::vector<SkeletonLink> links;   ///< parents before children; links[0] is the torso
  std::optional<EmbeddingReport> embedding;  ///< set when the skeleton was embedded
  /// Required gap between the skeleton's parts and the skin's inner surface (m, [0, 0.05]);
  /// `[design] clearance_m`, default 0.5 mm.
  double design_clearance_m = 0.0005;

  [[nodiscard]] int numMotorJoints() const;
  [[nodiscard]] int linkIndex(const std::string& name) const;  ///< -1 if absent
  [[nodiscard]] double skeletonMassKg() const;                 ///< sum of link masses (no skin)
};

/// Loads and validates robot.toml (and its template). Errors name the file, line and key.
/// Skeleton parameters: hand-written in [skeleton] (torso_size_m, front_hip_m, rear_hip_m,
/// leg_link_lengths_m / _widths_m / _directions, each optionally per front_/rear_ pair,
/// [skeleton.tail], [skeleton.neck]), or, with `embed = "auto"` or without torso_size_m,
/// from embedTemplate on the body's skeletal line (options in [skeleton.embed_options]:
/// remesh_faces, clearance_m, front_left_hip_m / rear_left_hip_m overrides in the world
/// frame; leg_link_widths_m then caps the widths). The body then moves so the torso centre
/// is at x = y = 0 (BodySpec::offset_m); embedding reads the mesh even if !load_mesh.
/// Link masses: printed part (resin density x infill x link box volume) and servos are
/// computed; the balance to `mass.total_kg` after the skin estimate (body area x
/// thickness x density) is the payload (controller board, battery) carried in the torso.
/// If the parts alone exceed the total, that is an error naming both figures.
/// With `load_mesh` false (used while generating the body mesh) the mesh is not read and
/// the skin estimate and payload are zero.
RobotSpec loadRobot(const std::filesystem::path& robot_toml, bool load_mesh = true);

/// The torque limit of the motor at link l's joint (N·m): its [[motor_override]] or the
/// robot's [motor] torque_limit_nm; 0 for a passive joint.
double jointTorqueLimit(const RobotSpec& robot, const SkeletonLink& l);

/// Reads the robot file's `[[motor_override]]` tables (`joint` = a motor joint's name,
/// `torque_limit_nm` in [1e-3, 100]) into the links (the experiments' weak or strong motor at
/// one joint). Throws Error(kBadInput) naming the table and key: an unknown or passive joint, a
/// joint named twice, a limit out of range, an unknown key.
void readMotorOverrides(const io::ConfigSection& root, RobotSpec& robot);

/// Resolves a robot reference: an existing path to a robot.toml or its folder, or the
/// name of a built-in robot (robots/<name>/robot.toml in the data directory).
std::filesystem::path resolveRobotFile(const std::string& ref,
                                       const std::filesystem::path& base_dir);

/// The data directory holding robots/ and report_templates/: skinbot::dataDir()
/// (core/data_dir.h: $SKINBOT_DATA_DIR, else the install prefix this library was loaded
/// from, else the source tree).
std::filesystem::path dataDir();

/// The skeleton as a floating-base multibody model (link frames aligned with the world
/// at rest, so R_PJ = I and axes are the rest axes). Skin is not included.
physics::multibody::Model toMultibodyModel(const RobotSpec& robot);

/// The rest configuration q0 (7 + n) of toMultibodyModel(robot): torso centre at
/// (0, 0, root_height_m), identity orientation, zero joint angles.
VecX restConfiguration(const RobotSpec& robot);

}  // namespace skinbot::design
