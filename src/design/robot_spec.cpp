#include "design/robot_spec.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numbers>
#include <tuple>

#include "core/data_dir.h"
#include "core/error.h"
#include "core/units.h"
#include "design/folding_regions.h"
#include "design/skeletal_line.h"
#include "design/template_embedding.h"
#include "design/thin_legs.h"
#include "io/config.h"
#include "io/mesh_io.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_frame.h"
#include "mesh/mesh_repair.h"

namespace skinbot::design {
namespace fs = std::filesystem;
using io::ConfigSection;

namespace {


/// Mirror for right legs: positions and polar vectors (x, -y, z); axial vectors (-x, y, -z).
Vec3 mirrorPoint(const Vec3& p) { return Vec3(p.x(), -p.y(), p.z()); }
Vec3 mirrorAxis(const Vec3& a) { return Vec3(-a.x(), a.y(), -a.z()); }

/// Inertia (about the centre) of a solid box with edge lengths (l along d, w, w) (kg·m²),
/// world axes.
Mat3 boxInertia(double m, double l, double w, double h, const Vec3& d) {
  const Vec3 diag(m / 12.0 * (w * w + h * h), m / 12.0 * (l * l + h * h),
                  m / 12.0 * (l * l + w * w));
  // Frame with x along d.
  Vec3 x = d.normalized();
  Vec3 helper = std::abs(x.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitY();
  Vec3 y = helper.cross(x).normalized();
  Vec3 z = x.cross(y);
  Mat3 R;
  R << x, y, z;
  return R * diag.asDiagonal() * R.transpose();
}

/// Adds a point/body mass to accumulated (m, m·c, inertia about the origin) sums.
struct MassSum {
  double m = 0;
  Vec3 mc = Vec3::Zero();
  Mat3 I_origin = Mat3::Zero();  // about the world origin
  void add(double mass, const Vec3& c, const Mat3& I_c) {
    m += mass;
    mc += mass * c;
    I_origin += I_c + mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
  }
  void finish(double& mass, Vec3& com, Mat3& I_com) const {
    mass = m;
    com = m > 0 ? Vec3(mc / m) : Vec3::Zero();
    I_com = I_origin - m * (com.squaredNorm() * Mat3::Identity() - com * com.transpose());
  }
};

Vec3 limitsDeg(const ConfigSection& lim, const std::string& key) {
  const auto v = lim.numbers(key, -180, 180);
  if (v.size() != 2 || v[0] >= v[1])
    lim.fail(key, "expected [lower_deg, upper_deg] with lower < upper");
  return Vec3(v[0] * kDegToRad, v[1] * kDegToRad, 0);
}

/// Per-leg-link numbers of a [skeleton] key, one per template leg link.
std::vector<double> legNumbers(const ConfigSection& sk, const std::string& key, double lo,
                               double hi, const SkeletonTemplate& tpl) {
  const auto v = sk.numbers(key, lo, hi);
  if (v.size() != tpl.leg.size())
    sk.fail(key, "template '" + tpl.name + "' has " + std::to_string(tpl.leg.size()) +
                     " leg links, got " + std::to_string(v.size()) + " numbers");
  return v;
}

/// Leg link directions (x, y, z per link) of a [skeleton] key; the template's if absent.
std::vector<Vec3> legDirections(const ConfigSection& sk, const std::string& key,
                                const SkeletonTemplate& tpl) {
  std::vector<Vec3> out;
  if (!sk.has(key)) {
    for (const auto& l : tpl.leg) out.push_back(l.direction);
    return out;
  }
  const auto d = sk.numbers(key, -1, 1);
  if (d.size() != 3 * tpl.leg.size())
    sk.fail(key,
            "expected " + std::to_string(3 * tpl.leg.size()) + " numbers (x, y, z per leg link)");
  for (size_t i = 0; i < tpl.leg.size(); ++i) {
    Vec3 v(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
    if (v.norm() < 1e-9) sk.fail(key, "leg link " + std::to_string(i) + " has a zero direction");
    out.push_back(v.normalized());
  }
  return out;
}

/// Rounds the placed body's coordinates (m) to 2^-30 m (0.93 nm): one body given in another
/// unit or orientation is then bit-identical, so later stages (skeletal line) see one body.
void snapToNanometres(TriMesh& m) {
  for (int v = 0; v < m.numVertices(); ++v)
    for (int k = 0; k < 3; ++k) m.V(v, k) = std::ldexp(std::round(std::ldexp(m.V(v, k), 30)), -30);
}

/// Reads the body mesh through the intake (repairs what it can, explains what it cannot)
/// and brings it into the world frame in metres. With up_axis/forward_axis given the mesh
/// is rotated (forward -> +x, up -> +z, y = z x x), scaled (length_m along x, or scale),
/// centred on its bounding box in x and y and dropped onto z = 0 (mesh_frame's
/// toWorldFrame); otherwise it is only scaled (built-in bodies are stored in the world frame).
TriMesh placeBodyMesh(BodySpec& body) {
  TriMesh m = io::readMesh(body.mesh, 1.0);
  const bool place = body.up_axis.has_value();
  char buf[160];
  if (place) {
    mesh::MeshPlacement p;
    p.up_axis = *body.up_axis;
    p.forward_axis = *body.forward_axis;
    if (body.length_m) {
      p.length_m = *body.length_m;
    } else {
      p.scale = body.scale;
    }
    // Rotated before the intake (an exact signed permutation of the axes), so that the
    // intake sees the same numbers whichever axes the file uses.
    const Mat3 R = mesh::placementRotation(p);
    m.V = m.V * R.transpose();
    body.intake = mesh::intakeMesh(m, mesh::IntakeOptions{}, body.mesh.string());
    mesh::MeshPlacement identity = p;
    identity.up_axis = "+z";
    identity.forward_axis = "+x";
    TriMesh w = mesh::toWorldFrame(m, identity);
    snapToNanometres(w);
    const double ext = m.V.col(0).maxCoeff() - m.V.col(0).minCoeff();
    if (body.length_m) body.scale = *body.length_m / ext;
    body.offset_m = w.V.row(0).transpose() - body.scale * m.V.row(0).transpose();
    std::snprintf(buf, sizeof buf, "with up %s, forward %s, %.6g m per mesh unit",
                  body.up_axis->c_str(), body.forward_axis->c_str(), body.scale);
    body.placement_text = buf;
    return w;
  }
  body.intake = mesh::intakeMesh(m, mesh::IntakeOptions{}, body.mesh.string());
  if (body.length_m) {
    const double ext = m.V.col(0).maxCoeff() - m.V.col(0).minCoeff();
    if (ext <= 0) throwBadInput("mesh '" + body.mesh.string() + "' has zero extent along x");
    body.scale = *body.length_m / ext;
  }
  if (body.scale != 1.0) {  // scale 1 is exact: the mesh stays as given
    m.V *= body.scale;
    snapToNanometres(m);
  }
  body.offset_m = Vec3::Zero();
  std::snprintf(buf, sizeof buf, "as stored (its own axes are the robot's), %.6g m per mesh unit",
                body.scale);
  body.placement_text = buf;
  return m;
}

}  // namespace

int RobotSpec::numMotorJoints() const {
  int n = 0;
  for (const auto& l : links) n += l.motor;
  return n;
}

int RobotSpec::linkIndex(const std::string& n) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return static_cast<int>(i);
  return -1;
}

double RobotSpec::skeletonMassKg() const {
  double m = 0;
  for (const auto& l : links) m += l.mass_kg;
  return m;
}

fs::path dataDir() { return skinbot::dataDir(); }

fs::path resolveRobotFile(const std::string& ref, const fs::path& base_dir) {
  fs::path p = ref;
  if (!p.is_absolute()) p = base_dir / p;
  if (fs::is_directory(p)) p /= "robot.toml";
  if (fs::exists(p)) return p;
  const fs::path builtin = dataDir() / "robots" / ref / "robot.toml";
  if (ref.find('/') == std::string::npos && fs::exists(builtin)) return builtin;
  std::string names;
  if (fs::exists(dataDir() / "robots"))
    for (const auto& e : fs::directory_iterator(dataDir() / "robots"))
      if (fs::exists(e.path() / "robot.toml"))
        names += (names.empty() ? "" : ", ") + e.path().filename().string();
  throwBadInput("robot '" + ref + "' is neither a robot.toml file (looked at '" + p.string() +
                "') nor a built-in robot (built-in: " + names + ")");
}

RobotSpec loadRobot(const fs::path& file, bool load_mesh) {
  const io::ConfigDoc doc = io::loadToml(file);
  const ConfigSection root(doc);
  RobotSpec r;
  r.file = file;

  const ConfigSection rob = root.section("robot");
  r.name = rob.string("name");
  r.title = rob.string("title", r.name);
  r.description = rob.string("description", "");
  rob.finish();

  // ---- body surface ----
  const ConfigSection body = root.section("body");
  r.body.mesh = body.file("mesh", load_mesh);
  if (body.has("shape")) r.body.shape = body.file("shape", true);
  if (body.has("size_m")) r.body.declared_size_m = body.vec3("size_m", 0.01, 10.0);
  if (body.has("scale") && body.has("length_m"))
    body.fail("length_m",
              "give either 'scale' (m per mesh unit) or 'length_m' (body length), not both");
  r.body.scale = body.number("scale", 1e-6, 1e6, 1.0);
  if (body.has("length_m")) r.body.length_m = body.number("length_m", 0.01, 10.0);
  const std::vector<std::string> axes = {"+x", "-x", "+y", "-y", "+z", "-z"};
  if (body.has("up_axis")) r.body.up_axis = body.choice("up_axis", axes);
  if (body.has("forward_axis")) r.body.forward_axis = body.choice("forward_axis", axes);
  if (r.body.up_axis.has_value() != r.body.forward_axis.has_value())
    body.fail(r.body.up_axis ? "up_axis" : "forward_axis",
              "give both 'up_axis' and 'forward_axis' (or neither)");
  if (r.body.up_axis && (*r.body.up_axis)[1] == (*r.body.forward_axis)[1])
    body.fail("forward_axis", "must differ from up_axis");
  body.finish();

  // ---- motor ----
  const ConfigSection mot = root.section("motor", true);
  r.motor.model = mot.string("model", r.motor.model);
  r.motor.torque_limit_nm = mot.number("torque_limit_nm", 1e-3, 100.0, r.motor.torque_limit_nm);
  r.motor.stall_torque_nm = mot.number("stall_torque_nm", 1e-3, 100.0, r.motor.torque_limit_nm);
  r.motor.voltage_v = mot.number("voltage_v", 1.0, 48.0, r.motor.voltage_v);
  r.motor.mass_kg = mot.number("mass_kg", 1e-3, 5.0, r.motor.mass_kg);
  r.motor.size_m = mot.vec3("size_m", 1e-3, 0.5, r.motor.size_m);
  r.motor.max_speed_rad_s = mot.number("max_speed_rad_s", 0.1, 100.0, r.motor.max_speed_rad_s);
  mot.finish();

  // ---- skin ----
  const ConfigSection skin = root.section("skin", true);
  r.skin.youngs_modulus_pa = skin.number("youngs_modulus_pa", 1e3, 1e11, r.skin.youngs_modulus_pa);
  r.skin.poisson_ratio = skin.number("poisson_ratio", 0.0, 0.499, r.skin.poisson_ratio);
  r.skin.density_kg_m3 = skin.number("density_kg_m3", 100, 5000, r.skin.density_kg_m3);
  r.skin.thickness_m = skin.number("thickness_m", 1e-4, 0.1, r.skin.thickness_m);
  r.skin.foot_thickness_m = skin.number("foot_thickness_m", 1e-4, 0.1, r.skin.foot_thickness_m);
  r.skin.tet_mesh_vertices =
      skin.integer("tet_mesh_vertices", 200, 500000, r.skin.tet_mesh_vertices);
  for (const ConfigSection& sr : skin.tables("soft_region", true)) {
    SoftRegion reg;
    reg.name = sr.string("name");
    reg.youngs_modulus_factor = sr.number("youngs_modulus_factor", 1e-3, 1.0);
    reg.primitives = sr.strings("primitives");
    sr.finish();
    r.skin.soft_regions.push_back(reg);
  }
  r.skin.folding_regions = readFoldingRegions(skin);
  skin.finish();

  // ---- design options ----
  if (root.has("design")) {
    const ConfigSection ds = root.section("design");
    r.design_clearance_m = ds.number("clearance_m", 0.0, 0.05, r.design_clearance_m);
    ds.finish();
  }

  // ---- mass budget ----
  const ConfigSection mass = root.section("mass");
  r.total_mass_kg = mass.number("total_kg", 0.01, 1000.0);
  r.resin_density_kg_m3 = mass.number("resin_density_kg_m3", 200, 3000, r.resin_density_kg_m3);
  r.print_infill = mass.number("print_infill", 0.05, 1.0, r.print_infill);
  mass.finish();

  // ---- skeleton from the template ----
  const ConfigSection sk = root.section("skeleton");
  const std::string tname = sk.string("template");
  const fs::path tfile = dataDir() / "robots" / "templates" / (tname + ".toml");
  if (!fs::exists(tfile))
    sk.fail("template", "no template '" + tname + "' (expected file '" + tfile.string() + "')");
  const SkeletonTemplate tpl = loadSkeletonTemplate(tfile);
  r.template_name = tpl.name;
  r.template_title = tpl.title;

  // Hand-written parameters, or embedded along the body's skeletal line.
  const bool embed =
      sk.has("embed") ? sk.choice("embed", {"auto", "none"}) == "auto" : !sk.has("torso_size_m");
  std::optional<TriMesh> placed;
  std::optional<EmbeddedSkeleton> emb;
  if (embed) {
    placed = placeBodyMesh(r.body);
    const ConfigSection e = sk.section("embed_options", true);
    SkeletalLineOptions lo;
    lo.remesh_faces = e.integer("remesh_faces", 1000, 200000, lo.remesh_faces);
    EmbeddingOptions eo;
    eo.skin_thickness_m = r.skin.thickness_m;
    eo.foot_thickness_m = r.skin.foot_thickness_m;
    eo.clearance_m = e.number("clearance_m", 0.0, 0.05, eo.clearance_m);
    eo.default_max_width_m = std::max(r.motor.size_m.x(), r.motor.size_m.z()) + 0.004;
    // A servo lies with its longest side along the leg: its cross-section across the leg
    // is the other two sides.
    {
      Vec3 m = r.motor.size_m;
      std::sort(m.data(), m.data() + 3);
      eo.servo_fit_radius_m =
          e.boolean("fit_servos", true) ? 0.5 * std::hypot(m[0], m[1]) : 0.0;
      eo.min_joint_spacing_m = m[2];
    }
    if (sk.has("leg_link_widths_m"))
      eo.max_leg_link_widths_m = legNumbers(sk, "leg_link_widths_m", 0.002, 1.0, tpl);
    if (e.has("front_left_hip_m")) eo.front_left_hip_W = e.vec3("front_left_hip_m", -10, 10);
    if (e.has("rear_left_hip_m")) eo.rear_left_hip_W = e.vec3("rear_left_hip_m", -10, 10);
    const bool refuse_thin_legs = e.boolean("refuse_thin_legs", true);
    e.finish();
    const SkeletalLine line = extractSkeletalLine(*placed, lo);
    emb = embedTemplate(tpl, *placed, line, eo);
    if (refuse_thin_legs && !emb->servo_misfits.empty()) refuseThinLegs(r, *emb, *placed);
    // The skeleton's torso centre is at x = y = 0: move the body under it.
    const Vec3 shift(-emb->p_WTorso.x(), -emb->p_WTorso.y(), 0.0);
    placed->V.rowwise() += shift.transpose();
    r.body.offset_m += shift;
    r.embedding = EmbeddingReport{line.timings, emb->embedding_s, line.remeshed_faces, emb->notes};
  }
  struct LegParams {
    Vec3 hip;
    std::vector<double> lengths, widths;
    std::vector<Vec3> directions;
  };
  LegParams front, rear;
  Vec3 torso;
  if (emb) {
    torso = emb->torso_size_m;
    front = {emb->front.hip_m, emb->front.lengths_m, emb->front.widths_m, emb->front.directions};
    rear = {emb->rear.hip_m, emb->rear.lengths_m, emb->rear.widths_m, emb->rear.directions};
  } else {
    torso = sk.vec3("torso_size_m", 0.01, 5.0);  // length, width, height
    front.hip = sk.vec3("front_hip_m", -5, 5);
    rear.hip = sk.vec3("rear_hip_m", -5, 5);
    auto perLeg = [&](const std::string& key, double lo, double hi) {
      const auto shared = sk.has(key) ? legNumbers(sk, key, lo, hi, tpl) : std::vector<double>{};
      auto get = [&](const std::string& k) {
        if (sk.has(k)) return legNumbers(sk, k, lo, hi, tpl);
        if (shared.empty())
          sk.fail(key, "required (or give 'front_" + key + "' and 'rear_" + key + "')");
        return shared;
      };
      return std::pair{get("front_" + key), get("rear_" + key)};
    };
    std::tie(front.lengths, rear.lengths) = perLeg("leg_link_lengths_m", 0.005, 5.0);
    std::tie(front.widths, rear.widths) = perLeg("leg_link_widths_m", 0.002, 1.0);
    const auto shared_dirs = legDirections(sk, "leg_link_directions", tpl);
    front.directions = sk.has("front_leg_link_directions")
                           ? legDirections(sk, "front_leg_link_directions", tpl)
                           : shared_dirs;
    rear.directions = sk.has("rear_leg_link_directions")
                          ? legDirections(sk, "rear_leg_link_directions", tpl)
                          : shared_dirs;
  }
  if (front.hip.y() <= 0 || rear.hip.y() <= 0)
    sk.fail(
        front.hip.y() <= 0 ? "front_hip_m" : "rear_hip_m",
        std::string("the left hip needs y > 0 (right legs are mirrored)") +
            (emb ? "; the embedding put it at y <= 0: give [skeleton.embed_options] hips" : ""));

  const ConfigSection lim = sk.section("joint_limits_deg");
  std::map<std::string, Vec3> limits;
  for (const auto& l : tpl.leg) limits[l.joint] = limitsDeg(lim, l.joint);
  if (tpl.spine_joints) limits["spine"] = limitsDeg(lim, "spine");
  if (tpl.tail_joints) limits["tail"] = limitsDeg(lim, "tail");
  if (tpl.neck_joints) limits["neck"] = limitsDeg(lim, "neck");
  lim.finish();

  // Torso segments (split along x at the centre for a spine joint).
  auto addLink = [&](SkeletonLink l) {
    r.links.push_back(std::move(l));
    return static_cast<int>(r.links.size()) - 1;
  };
  SkeletonLink t0;
  t0.name = tpl.spine_joints ? "torso_front" : "torso";
  t0.kind = "torso";
  t0.direction_W = Vec3::UnitX();
  t0.length_m = tpl.spine_joints ? 0.5 * torso.x() : torso.x();
  t0.start_offset_m = tpl.spine_joints ? 0.0 : -0.5 * torso.x();
  t0.width_m = torso.y();
  t0.height_m = torso.z();
  const int torso_front = addLink(t0);
  int torso_rear = torso_front;
  int prev = torso_front;
  for (int s = 0; s < tpl.spine_joints; ++s) {
    SkeletonLink ts;
    ts.name = tpl.spine_joints == 1 ? "torso_rear" : "torso_rear_" + std::to_string(s + 1);
    ts.kind = "torso";
    ts.parent = prev;
    ts.joint_kind = "spine";
    ts.joint_name = tpl.spine_joints == 1 ? "spine" : "spine_" + std::to_string(s + 1);
    ts.p_WJ = Vec3(-s * 0.5 * torso.x() / tpl.spine_joints, 0, 0);
    ts.axis_W = tpl.spine_axis;
    ts.direction_W = -Vec3::UnitX();
    ts.length_m = 0.5 * torso.x() / tpl.spine_joints;
    ts.width_m = torso.y();
    ts.height_m = torso.z();
    ts.motor = true;
    ts.lower_rad = limits["spine"][0];
    ts.upper_rad = limits["spine"][1];
    prev = torso_rear = addLink(ts);
  }

  const char* legs[4] = {"front_left", "front_right", "rear_left", "rear_right"};
  for (int leg = 0; leg < 4; ++leg) {
    const bool is_front = leg < 2, right = leg % 2 == 1;
    const LegParams& lp = is_front ? front : rear;
    Vec3 p = lp.hip;
    if (right) p = mirrorPoint(p);
    int parent = is_front ? torso_front : torso_rear;
    for (size_t k = 0; k < tpl.leg.size(); ++k) {
      SkeletonLink l;
      l.name = std::string(legs[leg]) + "_" + tpl.leg[k].name;
      l.kind = "leg";
      l.leg = legs[leg];
      l.leg_link_index = static_cast<int>(k);
      l.parent = parent;
      l.joint_kind = tpl.leg[k].joint;
      l.joint_name = std::string(legs[leg]) + "_" + tpl.leg[k].joint;
      l.p_WJ = p;
      l.axis_W = right ? mirrorAxis(tpl.leg[k].axis) : tpl.leg[k].axis;
      l.direction_W = right ? mirrorPoint(lp.directions[k]) : lp.directions[k];
      l.length_m = lp.lengths[k];
      l.width_m = lp.widths[k];
      l.motor = true;
      l.lower_rad = limits[l.joint_kind][0];
      l.upper_rad = limits[l.joint_kind][1];
      p = l.endW();
      parent = addLink(l);
    }
  }

  auto chain = [&](const std::string& kind, const std::string& base, int joints, int parent,
                   const Vec3& axis, const std::string& prefix) {
    Vec3 p, dir;
    std::vector<double> len, wid;
    std::optional<EmbeddedChain> ec;
    if (emb) ec = kind == "tail" ? emb->tail : emb->neck;
    if (ec) {
      p = ec->root_m;
      dir = ec->direction;
      len = ec->lengths_m;
      wid = ec->widths_m;
    } else {
      const ConfigSection c = sk.section(kind);
      p = c.vec3("root_m", -5, 5);
      dir = c.vec3("direction", -1, 1).normalized();
      len = c.numbers("link_lengths_m", 0.005, 5.0);
      wid = c.numbers("link_widths_m", 0.002, 1.0);
      if (static_cast<int>(len.size()) != joints || static_cast<int>(wid.size()) != joints)
        c.fail("link_lengths_m", "template '" + tname + "' has " + std::to_string(joints) + " " +
                                     kind + " joints: give that many lengths and widths");
      c.finish();
    }
    for (int s = 0; s < joints; ++s) {
      SkeletonLink l;
      l.name = joints == 1 ? base : base + "_" + std::to_string(s + 1);
      l.kind = kind == "neck" ? "head" : kind;
      l.parent = parent;
      l.joint_kind = kind;
      l.joint_name = joints == 1 ? prefix : prefix + "_" + std::to_string(s + 1);
      l.p_WJ = p;
      l.axis_W = axis;
      l.direction_W = dir;
      l.length_m = len[static_cast<size_t>(s)];
      l.width_m = wid[static_cast<size_t>(s)];
      l.motor = true;
      l.lower_rad = limits[kind][0];
      l.upper_rad = limits[kind][1];
      p = l.endW();
      parent = addLink(l);
    }
  };
  if (tpl.tail_joints) chain("tail", "tail", tpl.tail_joints, torso_rear, tpl.tail_axis, "tail");
  if (tpl.neck_joints) chain("neck", "head", tpl.neck_joints, torso_front, tpl.neck_axis, "neck");
  sk.finish();

  // Lowest foot tip sits foot_thickness_m above the ground.
  double min_z = 0;
  double ankle_z = 0;
  for (const auto& l : r.links)
    if (l.kind == "leg") {
      min_z = std::min(min_z, l.endW().z());
      if (l.leg_link_index == static_cast<int>(tpl.leg.size()) - 1) ankle_z = l.p_WJ.z();
    }
  // An embedded skeleton sits at the body's torso height (its feet may end above the
  // ground where a bent leg shortened them).
  r.root_height_m = emb ? emb->p_WTorso.z() : -min_z + r.skin.foot_thickness_m;
  for (auto& l : r.links) l.p_WJ.z() += r.root_height_m;
  r.foot_zone_height_m = ankle_z + r.root_height_m;

  // ---- body mesh and skin estimate ----
  if (load_mesh) {
    TriMesh m = placed ? std::move(*placed) : placeBodyMesh(r.body);
    const mesh::MeshReport rep = mesh::checkMesh(m);
    r.skin_area_m2 = rep.area_m2;
    double vol = 0;
    for (int f = 0; f < m.numFaces(); ++f) {
      const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
      const double area = 0.5 * (b - a).cross(c - a).norm();
      const double zc = (a.z() + b.z() + c.z()) / 3;
      vol += area * (zc < r.foot_zone_height_m ? r.skin.foot_thickness_m : r.skin.thickness_m);
    }
    r.skin_mass_estimate_kg = vol * r.skin.density_kg_m3;
    r.body_mesh = std::move(m);
  }

  // ---- masses ----
  const double motor_m = r.motor.mass_kg;
  std::vector<MassSum> sums(r.links.size());
  double parts = 0;
  for (size_t i = 0; i < r.links.size(); ++i) {
    SkeletonLink& l = r.links[i];
    const double h = l.kind == "torso" ? l.height_m : l.width_m;
    // Torso: a printed frame plate (20% of its box) rather than a solid block.
    const double fill = l.kind == "torso" ? 0.2 * r.print_infill : r.print_infill;
    const double vol = l.length_m * l.width_m * h * fill;
    l.printed_mass_kg = r.resin_density_kg_m3 * vol;
    const Vec3 c = l.midW();
    sums[i].add(l.printed_mass_kg, c,
                boxInertia(l.printed_mass_kg, l.length_m, l.width_m, h, l.direction_W));
    parts += l.printed_mass_kg;
    if (l.motor) {
      // The servo body sits in the parent link at the joint (its horn drives this link).
      const size_t p = static_cast<size_t>(l.parent);
      const Vec3& s = r.motor.size_m;
      const Mat3 Im = boxInertia(motor_m, s.x(), s.y(), s.z(), Vec3::UnitX());
      sums[p].add(motor_m, l.p_WJ, Im);
      r.links[p].motor_mass_kg += motor_m;
      parts += motor_m;
    }
  }
  const double payload = r.total_mass_kg - parts - r.skin_mass_estimate_kg;
  if (load_mesh && payload < 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%s: printed parts and servos (%.3f kg) plus the skin estimate (%.3f kg) exceed "
                  "mass.total_kg = %.3f kg",
                  file.string().c_str(), parts, r.skin_mass_estimate_kg, r.total_mass_kg);
    throwBadInput(buf);
  }
  if (load_mesh) {
    // Payload (controller board, battery) as a box filling 60% of the torso around its centre.
    SkeletonLink& t = r.links[0];
    t.payload_mass_kg = payload;
    const Vec3 c =
        t.p_WJ + (tpl.spine_joints ? Vec3(0.25 * t.length_m * Vec3::UnitX()) : Vec3(Vec3::Zero()));
    sums[0].add(
        payload, c,
        boxInertia(payload, 0.6 * t.length_m, 0.6 * t.width_m, 0.6 * t.height_m, Vec3::UnitX()));
  }
  for (size_t i = 0; i < r.links.size(); ++i)
    sums[i].finish(r.links[i].mass_kg, r.links[i].p_WCom, r.links[i].I_Com_W);
  readMotorOverrides(root, r);
  return r;
}

physics::multibody::Model toMultibodyModel(const RobotSpec& r) {
  physics::multibody::Model m;
  m.floating_base = true;
  for (size_t i = 0; i < r.links.size(); ++i) {
    const SkeletonLink& s = r.links[i];
    physics::multibody::Link l;
    l.name = s.name;
    l.parent = s.parent;
    l.joint_name = s.joint_name;
    const Vec3 p_parent =
        s.parent >= 0 ? r.links[static_cast<size_t>(s.parent)].p_WJ : Vec3::Zero();
    l.p_PJ = s.parent >= 0 ? Vec3(s.p_WJ - p_parent) : Vec3::Zero();
    l.R_PJ = Mat3::Identity();
    l.axis_J = s.axis_W;
    l.lower_rad = s.lower_rad;
    l.upper_rad = s.upper_rad;
    l.torque_limit_nm = jointTorqueLimit(r, s);
    l.mass_kg = std::max(s.mass_kg, 1e-6);
    l.p_LCom = s.p_WCom - s.p_WJ;
    l.I_Com_L = s.I_Com_W;
    // Keep the inertia strictly positive definite for point-like links.
    l.I_Com_L += Mat3::Identity() * 1e-9;
    m.links.push_back(l);
  }
  return m;
}

VecX restConfiguration(const RobotSpec& r) {
  VecX q = VecX::Zero(7 + static_cast<int>(r.links.size()) - 1);
  q.head<3>() = r.links[0].p_WJ;
  q[3] = 1.0;  // quaternion w
  return q;
}

}  // namespace skinbot::design
