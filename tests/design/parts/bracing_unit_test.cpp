// Bracing units (design/parts/bracing_unit.h): on a synthetic capsule skin around one link
// and on the beetle's real skin; then the beetle's masses, bill of materials and STL files.
#include "design/parts/bracing_unit.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "core/error.h"
#include "design/glue_vertices.h"
#include "design/parts/bill_of_materials.h"
#include "design/parts/fabrication_parts.h"
#include "design/parts/link_mass.h"
#include "design/parts/link_part.h"
#include "design/skin_fixture.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_primitives.h"
#include "mesh/winding_number.h"

using namespace skinbot;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Points just inside a closed mesh: face centroids moved push_m against the face normal.
std::vector<Vec3> pointsJustInside(const TriMesh& m, int stride, double push_m) {
  std::vector<Vec3> pts;
  for (int f = 0; f < m.numFaces(); f += stride) {
    const Vec3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Vec3 n = (b - a).cross(c - a);
    if (n.norm() < 1e-12) continue;  // slivers: the centroid shift is ill-defined
    pts.push_back((a + b + c) / 3 - push_m * n.normalized());
  }
  return pts;
}

/// Checks a bracing unit: closed, inside the skin's inner solid, clear of its link part, and
/// touching every glue point (within tol_m of its surface).
void checkUnit(const design::BracingUnit& u, const design::LinkPart& part, const TriMesh& inner,
               const std::vector<Vec3>& glue, double tol_m) {
  ASSERT_GT(u.mesh_W.numFaces(), 0) << u.link_name;
  const mesh::MeshReport rep = mesh::checkMesh(u.mesh_W);
  EXPECT_TRUE(rep.watertight()) << u.link_name << ": " << ::testing::PrintToString(rep.problems());
  // Unit ⊂ skin solid and unit ∩ link = ∅, on points just inside the unit's faces. Where the
  // unit is a flange thinner than the push the point is not inside the unit itself: such
  // points test nothing and are skipped (they must stay rare).
  int outside_skin = 0, in_link = 0, n = 0, skipped = 0;
  for (const Vec3& p : pointsJustInside(u.mesh_W, 7, 1e-6)) {
    if (!mesh::insideMesh(u.mesh_W, p)) {
      ++skipped;
      continue;
    }
    ++n;
    outside_skin += !mesh::insideMesh(inner, p);
    in_link += mesh::insideMesh(part.mesh_W, p);
  }
  EXPECT_EQ(outside_skin, 0) << u.link_name << " of " << n << " samples";
  EXPECT_EQ(in_link, 0) << u.link_name << " of " << n << " samples";
  EXPECT_LT(skipped, 0.05 * (n + skipped)) << u.link_name;
  for (const Vec3& g : glue)
    EXPECT_LT(skin_test::distanceToMesh(g, u.mesh_W), tol_m)
        << u.link_name << " glue at " << g.transpose();
}

}  // namespace

TEST(PartsBracing, CapsuleSkinAroundAFoot) {
  const design::RobotSpec robot =
      design::loadRobot(SKINBOT_SOURCE_DIR "/robots/beetle/robot.toml", false);
  const int li = robot.linkIndex("front_left_foot");
  const design::SkeletonLink& l = robot.links[static_cast<size_t>(li)];
  const design::LinkPart part = design::buildLinkPart(robot, li);
  // Skin inner surface: a capsule of radius 30 mm along the foot (the beam's corners are at
  // 24.7 mm); glue points: its vertices in the band.
  const TriMesh inner =
      mesh::makeCapsule(0.03, l.length_m, 40, 8, mesh::frameWithZAxis(l.midW(), l.direction_W));
  // Glue points: midpoints of every 4th side edge of the capsule (on its surface, t = 0.5).
  std::vector<Vec3> glue;
  const mesh::Frame fr = mesh::frameWithZAxis(l.midW(), l.direction_W);
  for (int i = 0; i < 40; i += 4) {
    const double th = 2 * std::numbers::pi * i / 40;
    glue.push_back(fr.apply(Vec3(0.03 * std::cos(th), 0.03 * std::sin(th), 0)));
  }
  ASSERT_GE(glue.size(), 3u);
  design::BracingOptions o;
  const design::BracingUnit u = design::buildBracingUnit(robot, li, part, inner, glue, 0.3, 0.7, o);
  checkUnit(u, part, inner, glue, 1e-7);
  EXPECT_EQ(u.components, 1);
  // Volume: the band of the capsule minus the beam clearance, less the drilled holes.
  const double band = 0.4 * l.length_m;
  const double w = l.width_m + 2 * o.link_clearance_m;
  const double full =
      mesh::checkMesh(mesh::makeCylinder(0.03, band, 40)).signed_volume_m3 - w * w * band;
  EXPECT_LT(u.volume_m3, full + 1e-12);
  EXPECT_GT(u.volume_m3, 0.5 * full);
  EXPECT_NEAR(mesh::checkMesh(u.mesh_L).signed_volume_m3, u.volume_m3, 1e-12);
  // Without glue constraints every hole is drilled and the unit is lighter.
  const design::BracingUnit free =
      design::buildBracingUnit(robot, li, part, inner, {inner.V.row(0).transpose()}, 0.3, 0.7, o);
  EXPECT_EQ(free.holes_drilled, o.holes);
  EXPECT_LE(u.holes_drilled, free.holes_drilled);
  EXPECT_LT(free.volume_m3, u.volume_m3 + 1e-15);
  // An offset gap moves the outer surface inside the skin.
  o.gap_m = 0.001;
  const design::BracingUnit gap =
      design::buildBracingUnit(robot, li, part, inner, glue, 0.3, 0.7, o);
  EXPECT_TRUE(mesh::checkMesh(gap.mesh_W).watertight());
  EXPECT_LT(gap.volume_m3, u.volume_m3);
  for (const Vec3& g : glue) {
    const double d = skin_test::distanceToMesh(g, gap.mesh_W);
    EXPECT_GT(d, 0.0009);
    EXPECT_LT(d, 0.0011 + 1e-4);
  }
  EXPECT_THROW(design::buildBracingUnit(robot, li, part, inner, {}, 0.3, 0.7), Error);
}

TEST(PartsBracing, BeetlePartsBracingMassAndBillOfMaterials) {
  const auto t_skin = std::chrono::steady_clock::now();
  const skin_test::RobotSkin b = skin_test::buildRobotSkin("beetle");
  const design::GlueOptions go;
  const design::GlueVertices glue = design::findGlueVertices(b.shell, b.robot, go);
  std::printf("beetle skin and glue: %.2f s\n", seconds(t_skin));
  const design::RobotSpec& robot = b.robot;
  const TriMesh inner = design::skinInnerSolid(b.shell);
  ASSERT_TRUE(mesh::checkMesh(inner).watertight());
  std::printf("skin inner surface: %d vertices, sum of coordinates %.17g\n", inner.numVertices(),
              inner.V.sum());

  const auto t0 = std::chrono::steady_clock::now();
  const design::LinkPartOptions po;
  const std::vector<design::LinkPart> parts = design::buildLinkParts(robot, po);
  const double t_parts = seconds(t0);
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<design::BracingUnit> units;
  const size_t nl = robot.links.size();
  std::vector<std::vector<Vec3>> glue_pts(nl);
  for (const design::GlueVertex& g : glue.vertices)
    glue_pts[static_cast<size_t>(g.link)].push_back(b.shell.tets.V.row(g.skin_vertex).transpose());
  for (size_t i = 0; i < nl; ++i)
    if (!glue_pts[i].empty())
      units.push_back(design::buildBracingUnit(robot, static_cast<int>(i), parts[i], inner,
                                               glue_pts[i], go.band_start, go.band_end));
  const double t_brace = seconds(t1);
  std::printf("beetle: %zu link parts in %.2f s, %zu bracing units in %.2f s\n", parts.size(),
              t_parts, units.size(), t_brace);

  // Glue vertices touch their unit, or lie on the link itself where the skin hugs the beam
  // closer than the clearance (then there is no room for a unit there).
  for (const design::BracingUnit& u : units) {
    const size_t i = static_cast<size_t>(u.link);
    std::vector<Vec3> on_unit;
    int on_link = 0;
    for (const Vec3& g : glue_pts[i]) {
      if (parts[i].beam.contains(g, 0.0015)) {
        ++on_link;
        continue;
      }
      on_unit.push_back(g);
    }
    checkUnit(u, parts[i], inner, on_unit, 1e-6);
    std::printf("  %-24s glue %2zu (%d at the beam), %d faces, %d holes\n", u.link_name.c_str(),
                glue_pts[i].size(), on_link, u.mesh_W.numFaces(), u.holes_drilled);
  }

  // Masses: computed from the parts vs the box estimate of loadRobot.
  const design::LinkMassOptions mo = design::linkMassOptionsFor(robot, po);
  double computed = 0, estimate = 0;
  std::printf("  %-24s %9s %8s %9s %8s %8s %8s\n", "link", "part_cm3", "part_g", "brace_cm3",
              "brace_g", "total_g", "box_g");
  for (size_t i = 0; i < nl; ++i) {
    const design::BracingUnit* u = nullptr;
    for (const auto& x : units)
      if (x.link == static_cast<int>(i)) u = &x;
    const design::LinkMassProperties m =
        design::computeLinkMass(robot.links[i], parts[i], u, robot.motor, mo);
    const double box = robot.links[i].printed_mass_kg + robot.links[i].motor_mass_kg;
    computed += m.total.mass_kg;
    estimate += box;
    std::printf("  %-24s %9.1f %8.1f %9.1f %8.1f %8.1f %8.1f\n", robot.links[i].name.c_str(),
                parts[i].volume_m3 * 1e6, m.printed.mass_kg * 1e3, m.bracing.volume_m3 * 1e6,
                m.bracing.mass_kg * 1e3, m.total.mass_kg * 1e3, box * 1e3);
    EXPECT_GT(m.total.mass_kg, 0);
  }
  std::printf("beetle skeleton: computed %.3f kg vs box estimate %.3f kg (payload %.3f kg)\n",
              computed, estimate, robot.links[0].payload_mass_kg);

  // Bill of materials: rows add up to the total; the computed link masses are in it.
  design::BomOptions bo;
  bo.skin_volume_m3 = b.shell.quality.volume_m3;
  bo.skin_density_kg_m3 = robot.skin.density_kg_m3;
  const design::BillOfMaterials bom = design::buildBillOfMaterials(robot, parts, units, mo, bo);
  double sum = 0, screws_mass = 0;
  int motors = 0;
  for (const design::BomRow& r : bom.rows) {
    sum += r.totalMassKg();
    if (r.item.find("servo") != std::string::npos) motors += r.quantity;
    if (r.material == "steel") screws_mass += r.totalMassKg();
  }
  EXPECT_EQ(motors, robot.numMotorJoints());
  EXPECT_NEAR(sum, bom.total_mass_kg, 1e-12);
  EXPECT_NEAR(computed + bo.skin_volume_m3 * bo.skin_density_kg_m3, bom.total_mass_kg, 1e-9);
  EXPECT_NEAR(screws_mass, 4 * motors * mo.screw_mass_kg, 1e-12);
  std::printf("beetle BOM: %zu rows, %.3f kg total (skin %.3f kg), printed %.1f cm^3\n",
              bom.rows.size(), bom.total_mass_kg, bo.skin_volume_m3 * bo.skin_density_kg_m3,
              bom.printed_volume_m3 * 1e6);

  // Files: CSV and STLs read back as the same closed solids.
  const auto dir =
      std::filesystem::temp_directory_path() / ("skinbot_parts_test_" + std::to_string(::getpid()));
  design::writeBomCsv(dir / "bom.csv", bom);
  const std::string csv = io::readFile(dir / "bom.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(bom.rows.size()) + 2);
  const auto files = design::writeFabricationParts(dir / "stl", parts, units);
  ASSERT_EQ(files.size(), parts.size() + units.size());
  EXPECT_EQ(files[0].filename(), robot.links[0].name + ".stl");
  for (size_t k = 0; k < files.size(); ++k) {
    const TriMesh m = io::readMesh(files[k]);
    const double v = k < parts.size() ? parts[k].volume_m3 : units[k - parts.size()].volume_m3;
    const mesh::MeshReport rep = mesh::checkMesh(m, 0.0);
    EXPECT_TRUE(rep.closed() && rep.manifold()) << files[k];
    EXPECT_NEAR(rep.signed_volume_m3, v, 1e-6 * v + 1e-12) << files[k];  // float32 STL
  }
  std::filesystem::remove_all(dir);
}
