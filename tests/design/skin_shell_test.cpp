// The skin's prism shell (design/skin_shell.h): positive, conforming tets whose boundary is
// exactly the outer surface plus a closed inner surface one thickness below it.
#include "design/skin_shell.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>
#include <set>

#include "core/error.h"
#include "mesh/mesh_check.h"
#include "mesh/remesh_implicit.h"
#include "skin_fixture.h"

using namespace skinbot;
using skin_test::RobotSkin;

namespace {

mesh::ImplicitShape capsule(const Vec3& a, const Vec3& b, double r, const std::string& name = "c") {
  mesh::ImplicitShape s;
  mesh::Primitive p;
  p.type = mesh::Primitive::Type::kCapsule;
  p.name = name;
  p.a = a;
  p.b = b;
  p.radius_a = p.radius_b = r;
  s.primitives.push_back(p);
  s.blend_radius_m = 0;
  return s;
}

TriMesh remesh(const mesh::ImplicitShape& s, double L) {
  mesh::RemeshOptions o;
  o.target_edge_length_m = L;
  return mesh::remeshImplicit(s, o);
}

double tetVolume(const TetMesh& m, int t) {
  const Vec3 a = m.V.row(m.T(t, 0)), b = m.V.row(m.T(t, 1)), c = m.V.row(m.T(t, 2)),
             d = m.V.row(m.T(t, 3));
  return (b - a).cross(c - a).dot(d - a) / 6.0;
}

/// Checks the properties every shell must have; returns the total tet volume.
double expectValidShell(const design::SkinShell& s, const TriMesh& outer) {
  const int n = outer.numVertices(), nf = outer.numFaces(), L = s.layers;
  EXPECT_EQ(s.surface_vertices, n);
  EXPECT_EQ(s.tets.numVertices(), n * (L + 1));
  EXPECT_EQ(s.tets.numTets(), 3 * nf * L);
  EXPECT_EQ(s.tets.V.topRows(n), outer.V) << "layer 0 must be the outer surface itself";
  EXPECT_EQ(s.outer_faces, outer.F);
  EXPECT_EQ(s.quality.inverted_final, 0);
  // Positive volumes, computed here from the vertices.
  double vol = 0;
  int non_positive = 0;
  for (int t = 0; t < s.tets.numTets(); ++t) {
    const double v = tetVolume(s.tets, t);
    non_positive += v > 0 ? 0 : 1;
    vol += v;
  }
  EXPECT_EQ(non_positive, 0);
  EXPECT_NEAR(vol, s.quality.volume_m3, 1e-12);
  // Conforming: every face shared by at most two tets; the faces of only one tet are exactly
  // the outer surface (same orientation) and the inner surface (facing into the body).
  std::set<std::array<int, 3>> outer_keys, inner_keys, got_outer, got_inner;
  for (int f = 0; f < nf; ++f) {
    outer_keys.insert(skin_test::rotatedKey(outer.F(f, 0), outer.F(f, 1), outer.F(f, 2)));
    inner_keys.insert(
        skin_test::rotatedKey(s.inner_faces(f, 0), s.inner_faces(f, 1), s.inner_faces(f, 2)));
  }
  int over_shared = 0, stray_boundary = 0, interior = 0;
  for (const auto& [sorted, val] : skin_test::tetFaces(s.tets)) {
    if (val.first > 2) ++over_shared;
    if (val.first == 2) ++interior;
    if (val.first != 1) continue;
    const int l0 = s.vertex_layer[sorted[0]], l1 = s.vertex_layer[sorted[1]],
              l2 = s.vertex_layer[sorted[2]];
    if (l0 == 0 && l1 == 0 && l2 == 0)
      got_outer.insert(val.second);
    else if (l0 == L && l1 == L && l2 == L)
      got_inner.insert(val.second);
    else
      ++stray_boundary;
  }
  EXPECT_EQ(over_shared, 0);
  EXPECT_EQ(stray_boundary, 0) << "a quad side was split differently by its two prisms";
  EXPECT_TRUE(got_outer == outer_keys) << "tet boundary is not the outer surface";
  EXPECT_TRUE(got_inner == inner_keys) << "tet boundary is not the inner surface";
  // Interior faces: 2 per prism (its internal cuts) + 2 triangles per quad side (3/2 sides
  // per prism)
  // + the layer interfaces.
  EXPECT_EQ(interior, nf * L * 2 + nf * L * 3 + nf * (L - 1));
  // The inner surface, reversed to face outward, is a closed manifold with positive volume.
  TriMesh inner;
  inner.V = s.tets.V.bottomRows(n);
  inner.F.resize(nf, 3);
  for (int f = 0; f < nf; ++f)
    inner.F.row(f) << s.inner_faces(f, 0) - L * n, s.inner_faces(f, 2) - L * n,
        s.inner_faces(f, 1) - L * n;
  const mesh::MeshReport rep = mesh::checkMesh(inner);
  EXPECT_TRUE(rep.watertight()) << ::testing::PrintToString(rep.problems());
  // Vertex flags and per-column thickness.
  for (int v = 0; v < s.tets.numVertices(); ++v) {
    EXPECT_EQ(s.isOuter(v), v < n);
    EXPECT_EQ(s.isInner(v), v >= L * n);
    EXPECT_EQ(s.thickness_m[v], s.thickness_m[v % n]);
  }
  return vol;
}

/// Volume estimate: area of the mid surface x local thickness, face by face.
double midSurfaceVolume(const design::SkinShell& s) {
  const int n = s.surface_vertices, L = s.layers;
  double v = 0;
  for (int f = 0; f < s.outer_faces.rows(); ++f) {
    Vec3 p[3];
    double t = 0;
    for (int c = 0; c < 3; ++c) {
      const int i = s.outer_faces(f, c);
      p[c] = 0.5 * (s.tets.V.row(i) + s.tets.V.row(L * n + i)).transpose();
      t += s.thickness_m[i] / 3;
    }
    v += 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm() * t;
  }
  return v;
}

/// Fraction of inner vertices whose implicit distance estimate f / |grad f| is within
/// `rel` of minus their thickness.
double innerDepthAgreement(const design::SkinShell& s, const mesh::ImplicitShape& shape,
                           double rel) {
  int ok = 0;
  for (int i = 0; i < s.surface_vertices; ++i) {
    const int v = s.innerVertex(i);
    const Vec3 p = s.tets.V.row(v).transpose();
    const double est = shape.eval(p) / shape.gradient(p).norm();
    if (std::abs(est + s.thickness_m[v]) <= rel * s.thickness_m[v]) ++ok;
  }
  return static_cast<double>(ok) / s.surface_vertices;
}

}  // namespace

TEST(SkinShell, SphereShellHasTheExactShellVolumeAndDepth) {
  const double R = 0.05;
  const mesh::ImplicitShape ball = capsule(Vec3::Zero(), Vec3::Zero(), R);
  const TriMesh outer = remesh(ball, 0.006);
  design::SkinSpec skin;  // 4 mm, 8 mm at the feet
  for (int layers : {1, 2}) {
    design::SkinShellOptions o;
    o.layers = layers;
    // The whole sphere is above the foot zone.
    const design::SkinShell s = design::buildSkinShell(outer, ball, skin, -1.0, o);
    const double vol = expectValidShell(s, outer);
    const double t = skin.thickness_m;
    const double exact = 4.0 / 3.0 * std::numbers::pi * (std::pow(R, 3) - std::pow(R - t, 3));
    EXPECT_NEAR(vol / exact, 1.0, 0.02) << layers << " layers";
    EXPECT_NEAR(midSurfaceVolume(s) / vol, 1.0, 0.01);
    EXPECT_EQ(s.quality.clamped_vertices, 0);
    EXPECT_NEAR(s.quality.min_thickness_m, t, 1e-12);
    double worst = 0;
    for (int i = 0; i < s.surface_vertices; ++i)
      worst = std::max(worst, std::abs(s.tets.V.row(s.innerVertex(i)).norm() - (R - t)));
    EXPECT_LT(worst, 0.02 * t) << "inner vertices should lie on the sphere of radius R - t";
    EXPECT_GT(s.quality.min_dihedral_deg, 10.0);
    int hist = 0;
    for (int h : s.quality.dihedral_histogram) hist += h;
    EXPECT_EQ(hist, 6 * s.tets.numTets());
    for (int r = 0; r < s.tets.numTets(); ++r) ASSERT_EQ(s.tet_region[r], 0);
  }
}

TEST(SkinShell, ThinPartsAreClampedAtTheMedialAxis) {
  // A capsule of 4.5 mm radius cannot hold a 4 mm skin from both sides: the offset stops at
  // medial_fraction of the way to the axis.
  const mesh::ImplicitShape rod = capsule(Vec3(-0.02, 0, 0), Vec3(0.02, 0, 0), 0.0045);
  const TriMesh outer = remesh(rod, 0.002);
  design::SkinSpec skin;
  design::SkinShellOptions o;
  const design::SkinShell s = design::buildSkinShell(outer, rod, skin, -1.0, o);
  expectValidShell(s, outer);
  EXPECT_EQ(s.quality.clamped_vertices, s.surface_vertices);
  EXPECT_LT(s.quality.max_thickness_m, o.medial_fraction * 0.0045 * 1.1);
  EXPECT_GT(s.quality.min_thickness_m, 0.5 * o.medial_fraction * 0.0045);
  // The reported thickness is where the inner vertex actually is.
  EXPECT_GT(innerDepthAgreement(s, rod, 0.1), 0.95);
}

TEST(SkinShell, FootZoneIsThickerAndTheSoleStaysFlat) {
  // A lying capsule cut flat at z = 0 like the beetle's feet (radius 3 cm, axis 8 mm up, rim
  // angle about 105 degrees), foot zone below z = 2 cm and 4 mm skin above.
  const double R = 0.03, h = 0.008;
  mesh::ImplicitShape foot = capsule(Vec3(-0.03, 0, h), Vec3(0.03, 0, h), R);
  foot.floor_z_m = 0.0;
  const TriMesh outer = remesh(foot, 0.007);
  design::SkinSpec skin;
  design::SkinShellOptions o;
  const double zone = 0.02;
  const design::SkinShell s = design::buildSkinShell(outer, foot, skin, zone, o);
  expectValidShell(s, outer);
  const double w = std::sqrt(R * R - h * h);  // sole half-width
  int flat_sole = 0, near_floor = 0;
  for (int i = 0; i < s.surface_vertices; ++i) {
    const Vec3 p = outer.V.row(i);
    const double nominal = design::skinThicknessAt(p.z(), skin, zone, o.foot_blend_m);
    if (p.z() < zone - o.foot_blend_m / 2) EXPECT_EQ(nominal, skin.foot_thickness_m);
    if (p.z() > zone + o.foot_blend_m / 2) EXPECT_EQ(nominal, skin.thickness_m);
    const double r = std::hypot(std::max(std::abs(p.x()) - 0.03, 0.0), p.y());
    const bool near_rim = p.z() < 0.01 && std::abs(r - w) < 0.015;
    near_floor += near_rim ? 1 : 0;
    // Full thickness everywhere but along the sole rim, where the offset length is capped
    // (the rim is sharp) or shrunk to keep the tets positive.
    if (s.thickness_m[i] < nominal * (1 - 1e-9)) {
      EXPECT_TRUE(near_rim) << "thinned away from the rim at vertex " << i << " at z = " << p.z();
      EXPECT_GT(s.thickness_m[i], 0.3 * nominal);
    } else {
      EXPECT_NEAR(s.thickness_m[i], nominal, 1e-12 * nominal);
    }
    // Away from the rim the inner sole is flat at the foot thickness.
    if (p.z() < 1e-9 && r < w - 0.015) {
      ++flat_sole;
      EXPECT_NEAR(s.tets.V(s.innerVertex(i), 2), skin.foot_thickness_m, 1e-4);
    }
  }
  EXPECT_GT(flat_sole, 10);
  EXPECT_LT(s.quality.clamped_vertices, 0.75 * near_floor);
  EXPECT_GT(innerDepthAgreement(s, foot, 0.1), 0.95);
  EXPECT_NEAR(midSurfaceVolume(s) / s.quality.volume_m3, 1.0, 0.03);
}

TEST(SkinShell, BeetleShellIsValidDeterministicAndNearTheSeedPaperCount) {
  const RobotSkin b = skin_test::buildRobotSkin("beetle");
  const design::SkinShell& s = b.shell;
  expectValidShell(s, b.outer);
  EXPECT_NEAR(s.tets.numVertices() / 14152.0, 1.0, 0.05);
  EXPECT_NEAR(midSurfaceVolume(s) / s.quality.volume_m3, 1.0, 0.03);
  EXPECT_GT(innerDepthAgreement(s, b.shape.shape, 0.15), 0.95);
  EXPECT_LT(s.quality.clamped_vertices, s.surface_vertices / 50);
  EXPECT_GT(s.quality.min_dihedral_deg, 5.0);
  EXPECT_EQ(s.quality.inverted_final, 0);
  // Exact distance from a sample of inner vertices to the outer triangle mesh.
  int ok = 0, tried = 0;
  for (int i = 0; i < s.surface_vertices; i += 23, ++tried) {
    const double d = skin_test::distanceToMesh(s.tets.V.row(s.innerVertex(i)).transpose(), b.outer);
    if (std::abs(d - s.thickness_m[i]) < 0.1 * s.thickness_m[i]) ++ok;
  }
  EXPECT_GT(ok, 0.95 * tried);
  // Thickness: 8 mm in the foot zone, 4 mm above, except where thinned (clamped).
  int thinned = 0;
  for (int i = 0; i < s.surface_vertices; ++i) {
    const double z = b.outer.V(i, 2);
    const double zone = b.robot.foot_zone_height_m;
    const double nominal = z < zone - 0.01   ? b.robot.skin.foot_thickness_m
                           : z > zone + 0.01 ? b.robot.skin.thickness_m
                                             : -1.0;
    if (nominal < 0) continue;
    if (s.thickness_m[i] < nominal * (1 - 1e-9))
      ++thinned;
    else
      EXPECT_NEAR(s.thickness_m[i], nominal, 1e-12);
  }
  EXPECT_LE(thinned, s.quality.clamped_vertices);
  std::printf(
      "beetle shell: %d vertices, %d tets, min dihedral %.1f deg, clamped %d, inverted %d -> %d, "
      "volume %.1f cm^3\n",
      s.tets.numVertices(), s.tets.numTets(), s.quality.min_dihedral_deg,
      s.quality.clamped_vertices, s.quality.inverted_initial, s.quality.inverted_final,
      s.quality.volume_m3 * 1e6);
  const design::SkinShell again =
      design::buildSkinShell(b.outer, b.shape.shape, b.robot.skin, b.robot.foot_zone_height_m);
  EXPECT_EQ(again.tets.V, s.tets.V);
  EXPECT_EQ(again.tets.T, s.tets.T);
  EXPECT_EQ(again.tet_region, s.tet_region);
}

TEST(SkinShell, MonsterSoftRegionsCoverTheTailAndBelly) {
  const RobotSkin m = skin_test::buildRobotSkin("monster");
  const design::SkinShell& s = m.shell;
  ASSERT_EQ(s.region_names.size(), 3u);
  EXPECT_EQ(s.region_names[1], "tail");
  EXPECT_EQ(s.region_names[2], "belly");
  std::array<int, 3> count{};
  for (int t = 0; t < s.tets.numTets(); ++t) count[static_cast<size_t>(s.tet_region[t])]++;
  for (int r = 0; r < 3; ++r)
    EXPECT_GT(count[static_cast<size_t>(r)], 100) << s.region_names[static_cast<size_t>(r)];
  ASSERT_EQ(s.quality.tet_count_by_region.size(), 3u);
  for (int r = 0; r < 3; ++r)
    EXPECT_EQ(s.quality.tet_count_by_region[static_cast<size_t>(r)], count[static_cast<size_t>(r)]);
  EXPECT_NEAR(s.quality.mass_kg, s.quality.volume_m3 * m.robot.skin.density_kg_m3, 1e-12);
  // Tail tets lie behind the torso, in the tail primitives' reach.
  const Vec3 torso = m.robot.links[0].p_WJ;
  for (int t = 0; t < s.tets.numTets(); ++t)
    if (s.tet_region[t] == 1) ASSERT_LT(s.tets.V(s.tets.T(t, 0), 0), torso.x() - 0.1);
  EXPECT_EQ(s.quality.inverted_final, 0);
}

TEST(SkinShell, RejectsOpenSurfacesAndBadOptions) {
  const mesh::ImplicitShape ball = capsule(Vec3::Zero(), Vec3::Zero(), 0.03);
  TriMesh outer = remesh(ball, 0.008);
  design::SkinSpec skin;
  design::SkinShellOptions o;
  o.layers = 3;
  EXPECT_THROW(design::buildSkinShell(outer, ball, skin, 0, o), Error);
  TriMesh open = outer;
  open.F.conservativeResize(open.F.rows() - 1, 3);
  EXPECT_THROW(design::buildSkinShell(open, ball, skin, 0), Error);
  skin.thickness_m = 0;
  EXPECT_THROW(design::buildSkinShell(outer, ball, skin, 0), Error);
}

TEST(SkinShell, ThicknessBlendIsMonotoneAndC1) {
  design::SkinSpec skin;
  const double zone = 0.05, w = 0.006;
  EXPECT_DOUBLE_EQ(design::skinThicknessAt(0.0, skin, zone, w), skin.foot_thickness_m);
  EXPECT_DOUBLE_EQ(design::skinThicknessAt(0.1, skin, zone, w), skin.thickness_m);
  EXPECT_NEAR(design::skinThicknessAt(zone, skin, zone, w),
              0.5 * (skin.thickness_m + skin.foot_thickness_m), 1e-15);
  double prev = design::skinThicknessAt(zone - w, skin, zone, w);
  for (double z = zone - w; z <= zone + w; z += w / 100) {
    const double t = design::skinThicknessAt(z, skin, zone, w);
    EXPECT_LE(t, prev + 1e-15);
    prev = t;
  }
  // Zero slope at both ends of the blend.
  const double h = 1e-7;
  for (double z : {zone - w / 2, zone + w / 2})
    EXPECT_NEAR((design::skinThicknessAt(z + h, skin, zone, w) -
                 design::skinThicknessAt(z - h, skin, zone, w)) /
                    h,
                0.0, 1e-3);
}
