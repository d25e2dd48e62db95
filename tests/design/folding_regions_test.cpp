// Folding regions (design/folding_regions.h): gear-teeth grooves about a joint axis, cut
// into a closed surface, and the skin shell hollowed under them.
#include "design/folding_regions.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <numbers>

#include "core/error.h"
#include "core/timer.h"
#include "design/body_shape.h"
#include "design/skin_cross_section.h"
#include "io/config.h"
#include "mesh/mesh_check.h"
#include "mesh/remesh_implicit.h"

using namespace skinbot;

namespace {

/// A vertical limb (capsule along z, radius r) with one joint at the origin about x.
struct Limb {
  double r = 0.03;
  mesh::ImplicitShape shape;
  design::RobotSpec robot;
  TriMesh outer;
};

Limb limb(double edge = 0.008) {
  Limb l;
  mesh::Primitive p;
  p.type = mesh::Primitive::Type::kCapsule;
  p.name = "limb";
  p.a = Vec3(0, 0, -0.09);
  p.b = Vec3(0, 0, 0.09);
  p.radius_a = p.radius_b = l.r;
  l.shape.primitives.push_back(p);
  l.shape.blend_radius_m = 0;
  mesh::RemeshOptions o;
  o.target_edge_length_m = edge;
  l.outer = mesh::remeshImplicit(l.shape, o);
  l.robot.name = "limb";
  design::SkeletonLink torso, child;
  torso.name = "torso";
  torso.kind = "torso";
  child.name = "foot";
  child.kind = "leg";
  child.parent = 0;
  child.joint_name = "ankle";
  child.joint_kind = "ankle";
  child.axis_W = Vec3::UnitX();
  child.direction_W = -Vec3::UnitZ();
  l.robot.links = {torso, child};
  l.robot.foot_zone_height_m = -1.0;  // all above the foot zone: 4 mm skin
  return l;
}

/// Segment [p, q] crosses triangle (a, b, c) in its interior (Moller-Trumbore).
bool segmentHitsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                         const Vec3& c) {
  const Vec3 d = q - p, e1 = b - a, e2 = c - a, h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-18) return false;
  const Vec3 s = p - a;
  const double u = s.dot(h) / det;
  if (u <= 1e-9 || u >= 1 - 1e-9) return false;
  const Vec3 qv = s.cross(e1);
  const double v = d.dot(qv) / det;
  if (v <= 1e-9 || u + v >= 1 - 1e-9) return false;
  const double t = e2.dot(qv) / det;
  return t > 1e-9 && t < 1 - 1e-9;
}

/// Pairs of faces among `faces` that share no vertex and intersect (an edge of one
/// crosses the other), brute force with a bounding-box pre-test.
int selfIntersections(const MatX3& V, const std::vector<std::array<int, 3>>& faces) {
  int hits = 0;
  const size_t n = faces.size();
  std::vector<Vec3> lo(n), hi(n);
  for (size_t i = 0; i < n; ++i) {
    lo[i] = hi[i] = V.row(faces[i][0]).transpose();
    for (int k = 1; k < 3; ++k) {
      lo[i] = lo[i].cwiseMin(V.row(faces[i][k]).transpose());
      hi[i] = hi[i].cwiseMax(V.row(faces[i][k]).transpose());
    }
  }
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      if ((lo[i].array() > hi[j].array()).any() || (lo[j].array() > hi[i].array()).any()) continue;
      bool shared = false;
      for (int a : faces[i])
        for (int b : faces[j]) shared |= a == b;
      if (shared) continue;
      bool hit = false;
      for (int pass = 0; pass < 2 && !hit; ++pass) {
        const auto& s = pass ? faces[j] : faces[i];
        const auto& t = pass ? faces[i] : faces[j];
        for (int k = 0; k < 3 && !hit; ++k)
          hit = segmentHitsTriangle(V.row(s[k]), V.row(s[(k + 1) % 3]), V.row(t[0]), V.row(t[1]),
                                    V.row(t[2]));
      }
      hits += hit ? 1 : 0;
    }
  return hits;
}

/// Faces of F with a vertex in `mark`, plus one ring around them, offset by `shift`.
std::vector<std::array<int, 3>> regionFaces(const MatX3i& F, const std::vector<char>& mark,
                                            int shift = 0) {
  std::vector<char> grown = mark;
  for (int f = 0; f < F.rows(); ++f) {
    bool any = false;
    for (int k = 0; k < 3; ++k) any |= mark[static_cast<size_t>(F(f, k) - shift)] != 0;
    if (any)
      for (int k = 0; k < 3; ++k) grown[static_cast<size_t>(F(f, k) - shift)] = 1;
  }
  std::vector<std::array<int, 3>> out;
  for (int f = 0; f < F.rows(); ++f) {
    bool any = false;
    for (int k = 0; k < 3; ++k) any |= grown[static_cast<size_t>(F(f, k) - shift)] != 0;
    if (any) out.push_back({F(f, 0), F(f, 1), F(f, 2)});
  }
  return out;
}

double rho(const design::FoldingGeometry& g, const Vec3& p) {
  const Vec3 q = p - g.p_WJ;
  return (q - q.dot(g.axis_W) * g.axis_W).norm();
}

}  // namespace

TEST(FoldingRegions, GroovesOnALimbAreDeepClosedAndLocal) {
  const Limb l = limb();
  design::FoldingRegionSpec spec;
  spec.joint = "ankle";
  design::FoldingReport rep;
  const TriMesh folded = design::applyFoldingRegions(l.outer, l.robot, {spec}, &rep);
  const mesh::MeshReport chk = mesh::checkMesh(folded);
  EXPECT_TRUE(chk.watertight()) << ::testing::PrintToString(chk.problems());
  EXPECT_EQ(chk.euler_characteristic, 2);
  ASSERT_EQ(rep.joints.size(), 1u);
  const design::FoldingJointReport& j = rep.joints[0];
  const design::FoldingGeometry& g = j.geometry;
  EXPECT_EQ(j.grooves_planned, 4);
  EXPECT_EQ(j.grooves_cut, 4);
  EXPECT_GT(rep.vertices_after, rep.vertices_before);
  EXPECT_NEAR(g.surface_radius_m[0], l.r, 0.03 * l.r);
  // The input's vertices keep their rows; outside the region they keep their positions.
  std::vector<char> moved(static_cast<size_t>(folded.numVertices()), 0);
  for (int v : j.vertices) moved[static_cast<size_t>(v)] = 1;
  for (int v = 0; v < l.outer.numVertices(); ++v)
    if (!moved[static_cast<size_t>(v)]) ASSERT_EQ(folded.V.row(v), l.outer.V.row(v));
  // Every moved vertex lies within the region and moved radially inward, at most the depth.
  for (int v : j.vertices) {
    const Vec3 p = folded.V.row(v).transpose();
    EXPECT_LE(std::abs((p - g.p_WJ).dot(g.axis_W)), spec.axial_half_width_m + 1e-12);
    EXPECT_GE(rho(g, p), l.r - spec.tooth_depth_m - 0.02 * l.r);
  }
  // Groove bottoms are at the tooth depth: at each groove centre, in the middle of the axial
  // span, the surface is tooth_depth below the smooth limb side, which lies at radius
  // sqrt(r^2 - x^2) / |cos(angle)| from the axis (x: axial offset, angle from the bend
  // direction).
  for (int s = 0; s < 2; ++s)
    for (double a : g.groove_angle_rad[s]) {
      double deepest = 0;
      int seen = 0;
      for (int v : j.vertices) {
        const Vec3 q = folded.V.row(v).transpose() - g.p_WJ;
        const double th = std::atan2(q.dot(g.side_W), q.dot(g.bend_W));
        const double x = q.dot(g.axis_W);
        if (std::abs(x) < spec.axial_half_width_m - spec.axial_fade_m &&
            std::abs(std::remainder(th - a, 2 * std::numbers::pi)) < 0.05) {
          const double smooth = std::sqrt(l.r * l.r - x * x) / std::abs(std::cos(th));
          deepest = std::max(deepest, smooth - rho(g, folded.V.row(v).transpose()));
          ++seen;
        }
      }
      EXPECT_GT(seen, 2) << "groove at " << a;
      EXPECT_NEAR(deepest, spec.tooth_depth_m, 0.05 * spec.tooth_depth_m) << "groove at " << a;
    }
  // The folds add area; the report's per-joint figure is the whole difference.
  EXPECT_GT(rep.area_after_m2, rep.area_before_m2 * 1.01);
  // (up to the tangential relaxation of the refined vertices, which barely changes area)
  EXPECT_NEAR(j.area_added_m2, rep.area_after_m2 - rep.area_before_m2, 0.02 * j.area_added_m2);
  // The grooved patch does not intersect itself.
  EXPECT_EQ(selfIntersections(folded.V, regionFaces(folded.F, moved)), 0);
}

TEST(FoldingRegions, ShellUnderTheTeethIsPositiveAndKeepsItsThickness) {
  const Limb l = limb();
  design::FoldingRegionSpec spec;
  spec.joint = "ankle";
  design::FoldingReport rep;
  const TriMesh folded = design::applyFoldingRegions(l.outer, l.robot, {spec}, &rep);
  const design::SkinBody body = design::foldedSkinBody(l.shape, l.robot, folded, rep);
  const design::SkinShell s = design::buildSkinShell(folded, body, l.robot.skin, -1.0);
  EXPECT_EQ(s.quality.inverted_final, 0);
  EXPECT_GT(s.quality.min_volume_m3, 0);
  for (int t = 0; t < s.tets.numTets(); ++t) {
    const Vec3 a = s.tets.V.row(s.tets.T(t, 0)), b = s.tets.V.row(s.tets.T(t, 1)),
               c = s.tets.V.row(s.tets.T(t, 2)), d = s.tets.V.row(s.tets.T(t, 3));
    ASSERT_GT((b - a).cross(c - a).dot(d - a), 0) << "tet " << t;
  }
  design::measureFoldingShell(s, rep);
  const design::FoldingJointReport& j = rep.joints[0];
  // The teeth hold (nearly) the full shell; the convex tooth corners may be trimmed a bit.
  EXPECT_GT(j.min_thickness_m, 0.4 * l.robot.skin.thickness_m);
  EXPECT_GT(j.mean_thickness_m, 0.85 * l.robot.skin.thickness_m);
  // The inner surface under the teeth does not intersect itself.
  std::vector<char> moved(static_cast<size_t>(folded.numVertices()), 0);
  for (int v : j.vertices) moved[static_cast<size_t>(v)] = 1;
  EXPECT_EQ(selfIntersections(s.tets.V, regionFaces(s.inner_faces, moved, s.innerVertex(0))), 0);
  std::printf(
      "limb folds: %d -> %d vertices, min dihedral %.1f deg, fold thickness %.2f..%.2f mm\n",
      rep.vertices_before, rep.vertices_after, s.quality.min_dihedral_deg, j.min_thickness_m * 1e3,
      j.mean_thickness_m * 1e3);
}

TEST(FoldingRegions, BadOptionsAndUnknownJointsAreClearErrors) {
  const Limb l = limb(0.012);
  design::FoldingRegionSpec spec;
  spec.joint = "knee";
  EXPECT_THROW(design::applyFoldingRegions(l.outer, l.robot, {spec}), Error);
  spec.joint = "ankle";
  spec.tooth_width_m = 0.008;  // 4 mm at the top: cannot hold two 4 mm shells
  try {
    design::applyFoldingRegions(l.outer, l.robot, {spec});
    FAIL() << "narrow teeth accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("teeth are"), std::string::npos) << e.what();
  }
  spec.tooth_width_m = 0.016;
  spec.tooth_depth_m = 0.025;  // bottom inside the clearance radius
  EXPECT_THROW(design::applyFoldingRegions(l.outer, l.robot, {spec}), Error);
  spec.tooth_depth_m = 0.008;
  spec.tooth_count = 6;  // 6 x 24 mm around a 30 mm radius: more than 144 degrees
  EXPECT_THROW(design::applyFoldingRegions(l.outer, l.robot, {spec}), Error);
  // Disabled regions leave the surface alone.
  spec.tooth_count = 2;
  spec.enabled = false;
  const TriMesh same = design::applyFoldingRegions(l.outer, l.robot, {spec});
  EXPECT_EQ(same.V, l.outer.V);
  EXPECT_EQ(same.F, l.outer.F);
}

TEST(FoldingRegions, ReadsFoldingRegionTablesFromTheSkinSection) {
  const io::ConfigDoc doc = io::parseToml(
      "[skin]\n[[skin.folding_region]]\njoint = \"front_left_ankle\"\ntooth_count = 3\n"
      "[[skin.folding_region]]\njoint = \"rear_left_ankle\"\nenabled = false\n",
      "robot.toml");
  const io::ConfigSection skin = io::ConfigSection(doc).section("skin");
  const auto regions = design::readFoldingRegions(skin);
  ASSERT_EQ(regions.size(), 2u);
  EXPECT_EQ(regions[0].joint, "front_left_ankle");
  EXPECT_EQ(regions[0].tooth_count, 3);
  EXPECT_EQ(regions[0].tooth_depth_m, design::FoldingRegionSpec{}.tooth_depth_m);
  EXPECT_FALSE(regions[1].enabled);
  const io::ConfigDoc typo = io::parseToml(
      "[skin]\n[[skin.folding_region]]\njoint = \"a\"\ntooth_dept_m = 0.01\n", "robot.toml");
  EXPECT_THROW(design::readFoldingRegions(io::ConfigSection(typo).section("skin")), Error);
}

TEST(FoldingRegions, BeetleAnklesGetTeethAndAValidShell) {
  const design::RobotSpec robot = design::loadRobot(std::filesystem::path(SKINBOT_SOURCE_DIR) /
                                                    "robots" / "beetle" / "robot.toml");
  const design::BodyShape shape = design::loadBodyShape(*robot.body.shape, robot);
  mesh::RemeshOptions ro;
  ro.target_vertices = robot.skin.tet_mesh_vertices / 2;
  ro.target_edge_length_m = mesh::edgeLengthForVertexCount(robot.skin_area_m2, ro.target_vertices);
  const TriMesh outer = mesh::remeshImplicit(shape.shape, ro);
  const auto specs = design::defaultFoldingRegions(robot);
  ASSERT_EQ(specs.size(), 4u);
  design::FoldingReport rep;
  const TriMesh folded = design::applyFoldingRegions(outer, robot, specs, &rep);
  EXPECT_TRUE(mesh::checkMesh(folded).watertight());
  EXPECT_GT(rep.area_after_m2, rep.area_before_m2);
  double t0 = nowSeconds();
  const design::SkinShell plain =
      design::buildSkinShell(outer, shape.shape, robot.skin, robot.foot_zone_height_m);
  const double plain_s = nowSeconds() - t0;
  t0 = nowSeconds();
  const design::SkinShell s =
      design::buildSkinShell(folded, design::foldedSkinBody(shape.shape, robot, folded, rep),
                             robot.skin, robot.foot_zone_height_m);
  const double shell_s = nowSeconds() - t0;
  EXPECT_EQ(s.quality.inverted_final, 0);
  EXPECT_GT(s.quality.min_volume_m3, 0);
  design::measureFoldingShell(s, rep);
  // Cross-sections through each ankle, normal to its axis, show the teeth: the outer outline
  // on the bent sides swings in and out by about the tooth depth.
  for (const design::FoldingJointReport& j : rep.joints) {
    const design::FoldingGeometry& g = j.geometry;
    const design::CrossSection cs = design::crossSection(s, g.p_WJ, g.axis_W);
    for (int side = 0; side < 2; ++side) {
      double lo = 1e9, hi = 0;
      const Vec3 dir = side == 0 ? g.bend_W : Vec3(-g.bend_W);
      const Vec2 dir2(dir.dot(cs.u_W), dir.dot(cs.v_W));
      for (const auto& seg : cs.outer_segments)
        for (const Vec2& q : seg)
          if (q.norm() < 1.4 * g.surface_radius_m[side] && q.normalized().dot(dir2) > 0.85)
            lo = std::min(lo, q.norm()), hi = std::max(hi, q.norm());
      EXPECT_GT(hi - lo, 0.8 * g.spec.tooth_depth_m) << j.joint << " side " << side;
    }
    EXPECT_GT(cs.area_m2, 0);
    // Neither the grooved surface nor the inner surface under it intersects itself.
    std::vector<char> moved(static_cast<size_t>(folded.numVertices()), 0);
    for (int v : j.vertices) moved[static_cast<size_t>(v)] = 1;
    EXPECT_EQ(selfIntersections(folded.V, regionFaces(folded.F, moved)), 0) << j.joint;
    EXPECT_EQ(selfIntersections(s.tets.V, regionFaces(s.inner_faces, moved, s.innerVertex(0))), 0)
        << j.joint;
  }
  for (const design::FoldingJointReport& j : rep.joints) {
    EXPECT_EQ(j.grooves_cut, j.grooves_planned) << j.joint;
    EXPECT_NEAR(j.max_depth_m, j.geometry.spec.tooth_depth_m, 0.05 * j.geometry.spec.tooth_depth_m)
        << j.joint;
    EXPECT_GT(j.area_added_m2, 0) << j.joint;
    EXPECT_GT(j.min_thickness_m, 0.4 * j.geometry.thickness_m) << j.joint;
    std::printf(
        "beetle %s: %d/%d grooves, %d vertices moved, depth %.1f mm, area +%.1f cm^2, radius "
        "%.1f/%.1f mm, shell %.2f..%.2f mm (nominal %.1f)\n",
        j.joint.c_str(), j.grooves_cut, j.grooves_planned, j.vertices_moved, j.max_depth_m * 1e3,
        j.area_added_m2 * 1e4, j.geometry.surface_radius_m[0] * 1e3,
        j.geometry.surface_radius_m[1] * 1e3, j.min_thickness_m * 1e3, j.mean_thickness_m * 1e3,
        j.geometry.thickness_m * 1e3);
  }
  std::printf(
      "beetle folds: %d -> %d surface vertices (%d rounds, %.2f s refine, %.3f s cut), shell %d "
      "tets in %.2f s, min dihedral %.1f deg, inverted %d -> %d, %.1f cm^3, %.3f kg\n",
      rep.vertices_before, rep.vertices_after, rep.refinement_rounds, rep.refine_s, rep.cut_s,
      s.tets.numTets(), shell_s, s.quality.min_dihedral_deg, s.quality.inverted_initial,
      s.quality.inverted_final, s.quality.volume_m3 * 1e6, s.quality.mass_kg);
  std::printf("beetle without folds: shell %d tets in %.2f s, min dihedral %.1f deg, %.3f kg\n",
              plain.tets.numTets(), plain_s, plain.quality.min_dihedral_deg, plain.quality.mass_kg);
}
