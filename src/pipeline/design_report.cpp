#include "pipeline/design_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>

#include "core/log.h"
#include "design/fabrication/skin_fabrication_writer.h"
#include "design/parts/fabrication_parts.h"
#include "design/skin_cross_section.h"
#include "design/urdf_geometry.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "io/msh_writer.h"
#include "io/vtk_writer.h"
#include "mesh/mesh_check.h"
#include "pipeline/robot_summary.h"
#include "report/format_quantity.h"
#include "report/image.h"
#include "report/pdf/pdf_writer.h"
#include "report/plot/line_plot.h"
#include "report/render/renderer.h"
#include "scenes/cross_section_image.h"
#include "scenes/design_scenes.h"
#include "scenes/robot_scene.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double rnd(double x, int digits) {
  const double f = std::pow(10.0, digits);
  return std::round(x * f) / f;
}

/// A position in the world frame to the millimetre: "-89, 164, 8 mm" (coordinates keep
/// fixed decimals: a symmetric robot's y of 1e-17 m reads 0).
std::string positionMm(const Vec3& p_W) {
  return report::formatFixed(1e3 * p_W.x(), 0) + ", " + report::formatFixed(1e3 * p_W.y(), 0) +
         ", " + report::formatFixed(1e3 * p_W.z(), 0) + " mm";
}

int totalDihedrals(const design::SkinShellQuality& q) {
  int n = 0;
  for (int c : q.dihedral_histogram) n += c;
  return n;
}

}  // namespace

json designSummary(const design::DesignedRobot& d) {
  const design::RobotSpec& r = d.robot;
  json j = robotSummary(r, mesh::checkMesh(r.body_mesh));
  const auto& q = d.shell.quality;
  j["joints"] = r.numMotorJoints();
  j["skin_vertices"] = d.shell.tets.numVertices();
  j["skin_tets"] = d.shell.tets.numTets();
  j["skin_surface_vertices"] = d.shell.surface_vertices;
  j["glue_vertices"] = static_cast<int>(d.glue.vertices.size());
  json glue_per_link = json::object();
  for (size_t i = 0; i < r.links.size(); ++i)
    glue_per_link[r.links[i].name] = d.glue.count_per_link[i];
  j["glue_vertices_per_link"] = glue_per_link;
  j["sole_patches"] = static_cast<int>(d.soles.size());
  json soles = json::object(), patches = json::array(), cut = json::array();
  double sole_area = 0;
  for (const auto& p : d.soles) {
    sole_area += p.area_m2;
    patches.push_back({{"leg", p.leg},
                       {"patch", p.patch},
                       {"vertices", static_cast<int>(p.vertices.size())},
                       {"area_m2", rnd(p.area_m2, 6)}});
  }
  for (const auto& f : d.flat_soles.feet)
    cut.push_back({{"foot", f.foot},
                   {"cut_depth_m", rnd(f.cut_depth_m, 4)},
                   {"refinements", f.refinements},
                   {"sole_vertices", f.sole_vertices},
                   {"sole_area_m2", rnd(f.sole_area_m2, 6)}});
  soles["area_m2"] = rnd(sole_area, 6);
  soles["patches"] = patches;
  soles["feet"] = cut;
  j["soles"] = soles;
  j["weight_kg"] = rnd(d.weight_kg, 4);
  j["skin_mass_kg"] = rnd(d.skin_mass_kg, 4);
  j["skin_mass_method"] = "tetrahedral shell volume x rubber density";
  j["skeleton_mass_kg"] = rnd(d.skeleton_mass_kg, 4);
  j["payload_kg"] = rnd(d.payload_kg, 4);
  double printed = 0, motors = 0, bracing = 0, screws = 0;
  for (const auto& l : d.links) {
    printed += l.mass.printed.mass_kg;
    motors += l.mass.motors.mass_kg;
    bracing += l.mass.bracing.mass_kg;
    screws += l.mass.screws.mass_kg;
  }
  j["mass_breakdown_kg"] = {{"printed_parts", rnd(printed, 4)}, {"servos", rnd(motors, 4)},
                            {"bracing_units", rnd(bracing, 4)}, {"screws", rnd(screws, 4)},
                            {"skin", rnd(d.skin_mass_kg, 4)},   {"payload", rnd(d.payload_kg, 4)}};
  j["skin_volume_m3"] = q.volume_m3;
  j["min_dihedral_deg"] = rnd(q.min_dihedral_deg, 2);
  j["max_dihedral_deg"] = rnd(q.max_dihedral_deg, 2);
  j["inverted_tets"] = q.inverted_final;
  json hist = json::array();
  for (int c : q.dihedral_histogram) hist.push_back(c);
  j["dihedral_histogram_10deg"] = hist;
  j["skin_thickness_range_m"] = {rnd(q.min_thickness_m, 5), rnd(q.max_thickness_m, 5)};
  j["min_clearance_m"] = rnd(d.clearance.min_clearance_m, 5);
  j["required_clearance_m"] = d.clearance.required_m;
  j["clearance_ok"] = d.clearance.ok();
  if (d.clearance.worst_part >= 0) {
    const auto& w = d.clearance.parts[static_cast<size_t>(d.clearance.worst_part)];
    j["min_clearance_at"] = {{"part", w.name},
                             {"link", w.link},
                             {"p_W_m", {rnd(w.p_W.x(), 4), rnd(w.p_W.y(), 4), rnd(w.p_W.z(), 4)}}};
  }
  json cparts = json::array();
  for (const auto& p : d.clearance.parts)
    cparts.push_back({{"part", p.name},
                      {"min_clearance_m", rnd(p.min_clearance_m, 5)},
                      {"p_W_m", {rnd(p.p_W.x(), 4), rnd(p.p_W.y(), 4), rnd(p.p_W.z(), 4)}}});
  j["clearance_per_part"] = cparts;
  json trimmed = json::array();
  for (const auto& [name, vol] : d.trimmed_parts)
    trimmed.push_back({{"link", name}, {"volume_removed_m3", rnd(vol, 9)}});
  j["trimmed_parts"] = trimmed;
  json folds = json::array();
  for (const auto& f : d.folding.joints)
    folds.push_back({{"joint", f.joint},
                     {"grooves_cut", f.grooves_cut},
                     {"grooves_planned", f.grooves_planned},
                     {"depth_m", rnd(f.max_depth_m, 5)},
                     {"area_added_m2", rnd(f.area_added_m2, 7)},
                     {"min_thickness_m", rnd(f.min_thickness_m, 5)}});
  j["folding_regions"] = folds;
  j["skin_pieces"] = static_cast<int>(d.pieces.size());
  j["mold_parts"] = static_cast<int>(3 * d.molds.size());
  json links = json::array();
  for (size_t i = 0; i < r.links.size(); ++i) {
    const auto& l = r.links[i];
    const auto& m = d.links[i].mass;
    json I = json::array();
    for (int a = 0; a < 3; ++a)
      I.push_back({rnd(l.I_Com_W(a, 0), 9), rnd(l.I_Com_W(a, 1), 9), rnd(l.I_Com_W(a, 2), 9)});
    links.push_back(
        {{"name", l.name},
         {"mass_kg", rnd(l.mass_kg, 5)},
         {"printed_kg", rnd(m.printed.mass_kg, 5)},
         {"servos_kg", rnd(m.motors.mass_kg, 5)},
         {"bracing_kg", rnd(m.bracing.mass_kg, 5)},
         {"screws_kg", rnd(m.screws.mass_kg, 5)},
         {"payload_kg", rnd(l.payload_mass_kg, 5)},
         {"com_W_m", {rnd(l.p_WCom.x(), 5), rnd(l.p_WCom.y(), 5), rnd(l.p_WCom.z(), 5)}},
         {"inertia_com_W_kgm2", I},
         {"glue_vertices", d.glue.count_per_link[i]}});
  }
  j["link_mass_properties"] = links;
  json bom = json::array();
  for (const auto& b : d.bom.rows)
    bom.push_back({{"item", b.item},
                   {"quantity", b.quantity},
                   {"material", b.material},
                   {"unit_mass_kg", rnd(b.unit_mass_kg, 5)},
                   {"unit_volume_cm3", rnd(b.unit_volume_m3 * 1e6, 2)},
                   {"notes", b.notes}});
  j["bom"] = bom;
  if (d.skeletal_line) {
    const auto& s = *d.skeletal_line;
    json br = json::array({"torso", "front_left", "front_right", "rear_left", "rear_right"});
    if (s.head) br.push_back("head");
    if (s.tail) br.push_back("tail");
    j["skeletal_line"] = {{"nodes", static_cast<int>(s.nodes.rows())},
                          {"remeshed_faces", s.remeshed_faces},
                          {"torso_length_m", rnd(s.torso.length(), 4)},
                          {"branches", br}};
  }
  if (d.robot.embedding)
    j["embedding"] = {{"seconds", rnd(d.robot.embedding->embedding_s, 3)},
                      {"notes", d.robot.embedding->notes}};
  json buried = json::array();
  for (int l : d.glue.buried_links) buried.push_back(d.robot.links[static_cast<size_t>(l)].name);
  j["links_without_skin"] = buried;
  if (d.body_dilation_m > 0) j["body_dilation_m"] = rnd(d.body_dilation_m, 5);
  j["warnings"] = d.warnings;
  return j;
}

json writeDesignFiles(const design::DesignedRobot& d, const fs::path& out) {
  const design::RobotSpec& robot = d.robot;
  json files = json::array();
  auto file = [&](const std::string& rel, const std::string& what) {
    files.push_back({{"path", rel}, {"what", what}});
  };
  {
    design::writeRobotUrdf(d, out / "robot");
    file("robot/" + robot.name + ".urdf",
         "skeleton with the parts' masses and inertias, the parts and servos as visual meshes "
         "(robot/meshes/, link frames) and bounding boxes as collision shapes (URDF)");
    io::writeMesh(out / "robot" / "body.stl", robot.body_mesh);
    file("robot/body.stl", "body surface after intake, metres, robot frame");
    io::writeMesh(out / "robot" / "skin_outer.stl", d.outer_surface);
    file("robot/skin_outer.stl", "skin outer surface with folding regions");
    VecXi glue_link = VecXi::Constant(d.shell.tets.numVertices(), -1);
    for (const auto& g : d.glue.vertices) glue_link[g.skin_vertex] = g.link;
    io::writeFileAtomic(out / "robot" / "skin.vtk",
                        io::tetMeshToVtk(d.shell.tets, {{"region", d.shell.tet_region}},
                                         {{"glue_link", glue_link.cast<double>()},
                                          {"link", d.skinning.cast<double>()}},
                                         robot.name + " skin"));
    file("robot/skin.vtk",
         "tetrahedral skin (ParaView): region per tet, glue link and skinning per vertex");
    io::writeMsh(out / "robot" / "skin.msh", d.shell.tets, d.shell.tet_region);
    file("robot/skin.msh", "tetrahedral skin (Gmsh MSH), regions as physical groups");
    const auto paths = design::writeFabricationParts(
        out / "parts",
        [&] {
          std::vector<design::LinkPart> v;
          for (const auto& l : d.links) v.push_back(l.part);
          return v;
        }(),
        [&] {
          std::vector<design::BracingUnit> v;
          for (const auto& l : d.links)
            if (l.bracing) v.push_back(*l.bracing);
          return v;
        }());
    file("parts/", std::to_string(paths.size()) +
                       " STL files: printed links (motor bays, pilot holes) and bracing units");
    design::writeBomCsv(out / "parts" / "bom.csv", d.bom);
    file("parts/bom.csv", "bill of materials");
    if (!d.pieces.empty()) {
      design::fabrication::writeSkinFabrication(out / "skin", d.pieces, d.molds);
      file("skin/", std::to_string(d.pieces.size()) + " skin pieces and " +
                        std::to_string(3 * d.molds.size()) +
                        " mold parts (two halves and a core per piece) as STL");
    }
  }
  return files;
}

namespace {

/// Renders the design figures into out_dir/renders/NAME.png at 1280 x 720 and returns the
/// path relative to out_dir (the report's base directory).
class FigureRenderer {
 public:
  explicit FigureRenderer(const fs::path& out_dir)
      : out_dir_(out_dir), renderer_([] {
          report::render::RenderOptions ro;
          ro.width = 1280;
          ro.height = 720;
          return ro;
        }()) {}

  [[nodiscard]] double aspect() const { return 1280.0 / 720.0; }

  /// `scene` seen from `cam`, or from the perspective preset framing it.
  std::string operator()(const report::render::Scene& scene, const std::string& name,
                         std::optional<report::render::Camera> cam = std::nullopt) {
    const auto c = cam ? *cam
                       : report::render::cameraPreset(report::render::CameraPreset::kPerspective,
                                                      report::render::sceneBounds(scene), aspect());
    const std::string rel = "renders/" + name + ".png";
    report::writePng(out_dir_ / rel, renderer_.render(scene, c));
    return rel;
  }

 private:
  fs::path out_dir_;
  report::render::Renderer renderer_;
};

json intakeData(const design::RobotSpec& r) {
  const auto& in = *r.body.intake;
  return {{"source", in.source},
          {"input_vertices", in.input_vertices},
          {"input_faces", in.input_faces},
          {"time_s", in.seconds},
          {"placement", r.body.placement_text},
          {"lines", in.lines()}};
}

json skeletalLineData(const design::DesignedRobot& d, const json& summary,
                      const std::shared_ptr<const TriMesh>& body,
                      const std::shared_ptr<const TriMesh>& skin, FigureRenderer& render) {
  const design::RobotSpec& r = d.robot;
  json s = summary["skeletal_line"];
  std::string names;
  for (const auto& b : s["branches"]) names += (names.empty() ? "" : ", ") + b.get<std::string>();
  s["branch_count"] = s["branches"].size();
  s["branch_names"] = names;
  s["embedded"] = r.embedding.has_value();
  if (r.embedding && !r.embedding->notes.empty()) {
    s["embedding_notes"] = r.embedding->notes;
    s["has_embedding_notes"] = true;
  }
  s["image"] = render(scenes::skeletalLineScene(r, body, *d.skeletal_line), "skeletal_line");
  s["fit_image"] = render(scenes::partsScene(d, skin), "skeleton_in_skin");
  return s;
}

/// The clearance sentence and table, in mm in both (one unit for one quantity).
json clearanceData(const design::ClearanceReport& cl) {
  json c;
  c["min_mm"] = 1e3 * cl.min_clearance_m;
  c["required_mm"] = 1e3 * cl.required_m;
  c["ok"] = cl.ok();
  if (cl.worst_part >= 0) {
    const auto& w = cl.parts[static_cast<size_t>(cl.worst_part)];
    c["part"] = w.name;
    c["where"] = positionMm(w.p_W);
  }
  // Parts sorted from the tightest, at most 12 rows.
  std::vector<design::ClearanceReport::PartClearance> ps = cl.parts;
  std::stable_sort(ps.begin(), ps.end(), [](const auto& a, const auto& b) {
    return a.min_clearance_m < b.min_clearance_m;
  });
  json rows = json::array();
  for (size_t i = 0; i < ps.size() && i < 12; ++i)
    rows.push_back(
        {{"name", ps[i].name}, {"link", ps[i].link}, {"min_mm", 1e3 * ps[i].min_clearance_m}});
  c["parts"] = rows;
  return c;
}

/// Quantities go to the template in SI under keys that carry the unit; the template shows
/// them with their units ({{thickness}} -> "4.00 mm", see report_templates/README.md).
/// Figures that summary.json also holds are taken from it, so that each reads the same
/// wherever the report shows it.
json skinData(const design::DesignedRobot& d, const json& summary) {
  const design::RobotSpec& r = d.robot;
  return {{"thickness_m", r.skin.thickness_m},
          {"foot_thickness_m", r.skin.foot_thickness_m},
          {"tets", d.shell.tets.numTets()},
          {"vertices", d.shell.tets.numVertices()},
          {"target_vertices", r.skin.tet_mesh_vertices},
          {"min_dihedral_deg", summary["min_dihedral_deg"]},
          {"inverted", d.shell.quality.inverted_final},
          {"volume_m3", summary["skin_volume_m3"]},
          {"mass_kg", summary["skin_mass_kg"]},
          {"density_kg_m3", r.skin.density_kg_m3}};
}

json foldingTable(const design::DesignedRobot& d) {
  json folds = json::array();
  for (const auto& f : d.folding.joints)
    folds.push_back({{"joint", f.joint},
                     {"teeth", f.grooves_cut},
                     {"depth_mm", 1e3 * f.max_depth_m},
                     {"width_mm", 1e3 * f.geometry.spec.tooth_width_m},
                     {"area_added_cm2", 1e4 * f.area_added_m2},
                     {"min_thickness_mm", 1e3 * f.min_thickness_m}});
  return folds;
}

/// Cross-sections drawn into out_dir/renders: across the torso, along the first front-left
/// leg joint, and through the first folding region. Returns {path, caption} per image.
json crossSections(const design::DesignedRobot& d, const fs::path& out_dir) {
  const design::RobotSpec& r = d.robot;
  json cuts = json::array();
  auto addCut = [&](const std::string& name, const Vec3& p, const Vec3& n, const std::string& cap) {
    const design::CrossSection cs = design::crossSection(d.shell, p, n);
    if (cs.polygons.empty()) return;
    scenes::CrossSectionImageOptions co;
    co.thickness_max_m = std::max(0.010, 1.25 * r.skin.foot_thickness_m);
    co.title = name;
    const std::string rel = "renders/cross_section_" + name + ".png";
    report::writePng(out_dir / rel, scenes::drawCrossSection(cs, co));
    cuts.push_back({{"path", rel}, {"caption", cap}});
  };
  addCut("torso", r.links[0].midW(), Vec3::UnitX(),
         "Skin cross-section across the torso (plane x = " +
             report::formatFixed(r.links[0].midW().x(), 3) + " m), coloured by shell thickness.");
  for (const auto& l : r.links)
    if (l.kind == "leg" && l.leg == "front_left" && l.leg_link_index == 1) {
      addCut("front_left_leg", l.p_WJ, l.axis_W,
             "Cross-section through the front-left " + l.joint_kind +
                 " perpendicular to its axis: the thicker sole below.");
      break;
    }
  if (!d.folding.joints.empty()) {
    const auto& g = d.folding.joints[0].geometry;
    addCut("folding_" + d.folding.joints[0].joint, g.p_WJ, g.axis_W,
           "Cross-section through the folding region of " + d.folding.joints[0].joint +
               " perpendicular to the joint axis: the gear-teeth grooves.");
  }
  return cuts;
}

json glueData(const design::DesignedRobot& d, const std::shared_ptr<const TriMesh>& skin,
              FigureRenderer& render) {
  int sole_vertices = 0;
  for (const auto& s : d.soles) sole_vertices += static_cast<int>(s.vertices.size());
  const auto soles = scenes::solesScene(d, skin);
  const auto bottom = scenes::bottomCamera(report::render::sceneBounds(soles), render.aspect());
  return {{"count", static_cast<int>(d.glue.vertices.size())},
          {"links", static_cast<int>(std::count_if(d.glue.count_per_link.begin(),
                                                   d.glue.count_per_link.end(),
                                                   [](int c) { return c > 0; }))},
          {"sole_patches", static_cast<int>(d.soles.size())},
          {"sole_vertices", sole_vertices},
          {"image", render(scenes::glueScene(d, skin), "glue_vertices")},
          {"soles_image", render(soles, "sole_patches", bottom)}};
}

/// Per-link mass table rows from summary.json's link_mass_properties (COM to the mm).
json massTable(const json& summary) {
  json mass = json::array();
  for (const auto& l : summary["link_mass_properties"])
    mass.push_back({{"link", l["name"]},
                    {"mass_kg", l["mass_kg"]},
                    {"printed_kg", l["printed_kg"]},
                    {"servos_kg", l["servos_kg"]},
                    {"bracing_kg", l["bracing_kg"]},
                    {"screws_kg", l["screws_kg"]},
                    {"com", report::formatFixed(l["com_W_m"][0].get<double>(), 3) + ", " +
                                report::formatFixed(l["com_W_m"][1].get<double>(), 3) + ", " +
                                report::formatFixed(l["com_W_m"][2].get<double>(), 3)}});
  return mass;
}

/// Bill of materials: the design's rows, then one per skin piece.
json bomRows(const design::DesignedRobot& d) {
  json bom = json::array();
  for (const auto& b : d.bom.rows)
    bom.push_back({{"item", b.item},
                   {"quantity", b.quantity},
                   {"material", b.material},
                   {"volume_cm3", b.unit_volume_m3 * 1e6},
                   {"unit_mass_kg", b.unit_mass_kg},
                   {"notes", b.notes}});
  for (const auto& p : d.pieces)
    bom.push_back({{"item", "skin piece " + p.name},
                   {"quantity", 1},
                   {"material", "silicone rubber"},
                   {"volume_cm3", p.mass_kg / d.robot.skin.density_kg_m3 * 1e6},
                   {"unit_mass_kg", p.mass_kg},
                   {"notes", "injection molded"}});
  return bom;
}

/// Skin pieces with their mold block size (mm, walls included) and files.
json pieceRows(const design::DesignedRobot& d) {
  json pieces = json::array();
  for (size_t i = 0; i < d.pieces.size(); ++i) {
    const auto& p = d.pieces[i];
    std::string block;
    if (i < d.molds.size()) {
      const TriMesh& os = d.molds[i].outer_solid;
      if (os.numVertices() > 0) {
        const Vec3 ext = os.V.colwise().maxCoeff() - os.V.colwise().minCoeff();
        const double wall = 2 * design::fabrication::SkinMoldOptions{}.wall_m;
        block = report::formatFixed(1e3 * (ext.x() + wall), 0) + " × " +
                report::formatFixed(1e3 * (ext.y() + wall), 0) + " × " +
                report::formatFixed(1e3 * (ext.z() + wall), 0);
      }
    }
    pieces.push_back({{"name", p.name},
                      {"tets", static_cast<int>(p.tets.size())},
                      {"volume_cm3", p.mass_kg / d.robot.skin.density_kg_m3 * 1e6},
                      {"mass_kg", p.mass_kg},
                      {"block_mm", block},
                      {"files", "skin_" + p.name + ".stl, mold_" + p.name + "_*.stl"}});
  }
  return pieces;
}

}  // namespace

DesignReportSection renderDesignSection(const design::DesignedRobot& d, const json& summary,
                                        const fs::path& out_dir) {
  FigureRenderer render(out_dir);
  const auto body = std::make_shared<const TriMesh>(d.robot.body_mesh);
  const auto skin = std::make_shared<const TriMesh>(d.outer_surface);
  json dd;
  dd["warnings"] = d.warnings;
  dd["has_warnings"] = !d.warnings.empty();
  if (d.robot.body.intake) dd["intake"] = intakeData(d.robot);
  if (d.skeletal_line) dd["skeletal_line"] = skeletalLineData(d, summary, body, skin, render);
  dd["clearance"] = clearanceData(d.clearance);
  dd["skin"] = skinData(d, summary);
  dd["folding_table"] = foldingTable(d);
  dd["cross_sections"] = crossSections(d, out_dir);
  dd["glue"] = glueData(d, skin, render);
  dd["mass_table"] = massTable(summary);
  for (const char* k : {"skeleton_mass_kg", "skin_mass_kg", "payload_kg", "weight_kg"})
    dd[k] = summary[k];
  dd["bom"] = bomRows(d);
  dd["pieces"] = pieceRows(d);
  dd["piece_count"] = static_cast<int>(d.pieces.size());
  dd["files"] = summary["files"];
  dd["has_files"] = summary.contains("files") && !summary["files"].empty();
  if (!dd.contains("skeletal_line"))
    dd["fit_image"] = render(scenes::partsScene(d, skin), "skeleton_in_skin");

  DesignReportSection out;
  out.data = dd;
  out.tet_quality = tetQualityPlot(d.shell.quality);
  return out;
}

json stageTimesTable(const StageTimes& times) {
  json rows = json::array();
  for (const auto& [k, v] : times.all())
    rows.push_back({{"stage", k}, {"seconds", report::formatFixed(v, 2)}});
  return rows;
}

report::LinePlot tetQualityPlot(const design::SkinShellQuality& q) {
  report::LinePlot hist;
  hist.title = "Tetrahedron quality";
  hist.x_label = "dihedral angle (°)";
  hist.y_label = "share of angles (%)";
  report::Series s;
  const double total = std::max(1, totalDihedrals(q));
  for (size_t k = 0; k < q.dihedral_histogram.size(); ++k) {
    const double y = 100.0 * q.dihedral_histogram[k] / total;
    s.x.push_back(10.0 * k);
    s.y.push_back(y);
    s.x.push_back(10.0 * (k + 1));
    s.y.push_back(y);
  }
  s.name = "skin tetrahedra";
  hist.series.push_back(s);
  hist.x_min = 0;
  hist.x_max = 180;
  hist.y_min = 0;
  hist.y_max = std::max(1.0, 1.1 * *std::max_element(s.y.begin(), s.y.end()));
  hist.legend = false;
  return hist;
}

void writeDesignReport(const design::DesignedRobot& d, const json& summary, const fs::path& out_dir,
                       const fs::path& pdf, const StageTimes& times) {
  const design::RobotSpec& r = d.robot;
  const DesignReportSection sec = renderDesignSection(d, summary, out_dir);
  const json& dd = sec.data;
  // The report: the design report template with the design section.
  json data = summary;
  data["date"] = reportDate();
  data["design"] = dd;
  data["cover_image"] =
      dd.contains("skeletal_line") ? dd["skeletal_line"]["fit_image"] : dd["fit_image"];
  data["run_dir"] = fs::absolute(out_dir).lexically_normal().string();
  data["joint_table"] = jointTable(r);
  data["link_table"] = linkTable(r);
  data["stage_times"] = stageTimesTable(times);
  json mass_rows = json::array();
  for (const auto& [key, label] : std::vector<std::pair<std::string, std::string>>{
           {"printed_parts", "printed parts (resin)"},
           {"servos", "servos"},
           {"bracing_units", "bracing units (resin)"},
           {"screws", "screws"},
           {"skin", "skin (tetrahedral shell)"},
           {"payload", "payload (controller, battery)"}})
    mass_rows.push_back({{"part", label}, {"mass_kg", summary["mass_breakdown_kg"][key]}});
  data["mass_table"] = mass_rows;
  data["has_mass_table"] = true;
  json missing = json::array();
  missing.push_back({{"stage", "motion"},
                     {"sentence",
                      "space-time and frame-by-frame optimization (torque curves, COP, "
                      "support polygons) are not part of a design run"}});
  data["missing_stages"] = missing;

  const fs::path tpl = design::dataDir() / "report_templates" / "design_report.mustache";
  report::PdfOptions po;
  po.title = r.title + " — design report";
  report::writeReportPdf(tpl, data, {{"tet_quality", sec.tet_quality}}, out_dir, pdf, po);
}

}  // namespace skinbot::pipeline
