// buildSkinShell on a general SkinBody (design/skin_shell.h): no implicit shape, region
// classifiers, thickness overrides, per-region tet counts and mass.
#include <gtest/gtest.h>

#include "core/error.h"
#include "design/skin_shell.h"
#include "mesh/remesh_implicit.h"

using namespace skinbot;

namespace {

mesh::ImplicitShape ball(double R) {
  mesh::ImplicitShape s;
  mesh::Primitive p;
  p.type = mesh::Primitive::Type::kCapsule;
  p.a = p.b = Vec3::Zero();
  p.radius_a = p.radius_b = R;
  s.primitives.push_back(p);
  s.blend_radius_m = 0;
  return s;
}

TriMesh sphere(double R, double L) {
  mesh::RemeshOptions o;
  o.target_edge_length_m = L;
  return mesh::remeshImplicit(ball(R), o);
}

}  // namespace

TEST(SkinBody, AMeshOnlyBodyGivesTheShellOfTheImplicitOneWhereNothingIsThin) {
  const double R = 0.04;
  const TriMesh outer = sphere(R, 0.006);
  design::SkinSpec skin;
  const design::SkinShell a = design::buildSkinShell(outer, ball(R), skin, -1.0);
  const design::SkinShell b = design::buildSkinShell(outer, design::SkinBody{}, skin, -1.0);
  EXPECT_EQ(a.tets.V, b.tets.V);
  EXPECT_EQ(a.tets.T, b.tets.T);
  EXPECT_EQ(b.quality.inverted_final, 0);
  EXPECT_GT(b.quality.min_volume_m3, 0);
  EXPECT_NEAR(b.quality.mass_kg, b.quality.volume_m3 * skin.density_kg_m3, 1e-15);
  ASSERT_EQ(b.quality.tet_count_by_region.size(), 1u);
  EXPECT_EQ(b.quality.tet_count_by_region[0], b.tets.numTets());
}

TEST(SkinBody, RegionsAndThicknessOverridesApply) {
  const double R = 0.04;
  const TriMesh outer = sphere(R, 0.006);
  design::SkinSpec skin;  // 4 mm
  design::SkinBody body;
  body.region_names = {"front"};
  body.region_of = [](const Vec3& c) { return c.x() > 0 ? 1 : 0; };
  body.region_thickness_m = {0.0, 0.006};  // base default, "front" 6 mm
  body.thickness_m_at = [](const Vec3& p) { return p.z() > 0.03 ? 0.003 : 0.0; };
  const design::SkinShell s = design::buildSkinShell(outer, body, skin, -1.0);
  ASSERT_EQ(s.region_names.size(), 2u);
  EXPECT_EQ(s.region_names[1], "front");
  ASSERT_EQ(s.quality.tet_count_by_region.size(), 2u);
  EXPECT_EQ(s.quality.tet_count_by_region[0] + s.quality.tet_count_by_region[1], s.tets.numTets());
  EXPECT_GT(s.quality.tet_count_by_region[1], s.tets.numTets() / 3);
  for (int t = 0; t < s.tets.numTets(); ++t) {
    const int f = s.tet_outer_face[t];
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 3; ++k) c += outer.V.row(s.outer_faces(f, k)).transpose() / 3.0;
    ASSERT_EQ(s.tet_region[t], c.x() > 0 ? 1 : 0);
  }
  // Vertex thickness: the point override, else 6 mm if any face around is "front", else 4 mm
  // (on a sphere nothing is thinned).
  std::vector<char> front(static_cast<size_t>(outer.numVertices()), 0);
  for (int f = 0; f < outer.numFaces(); ++f) {
    const Vec3 c =
        (outer.V.row(outer.F(f, 0)) + outer.V.row(outer.F(f, 1)) + outer.V.row(outer.F(f, 2)))
            .transpose() /
        3.0;
    if (c.x() > 0)
      for (int k = 0; k < 3; ++k) front[static_cast<size_t>(outer.F(f, k))] = 1;
  }
  for (int v = 0; v < outer.numVertices(); ++v) {
    const double want = outer.V(v, 2) > 0.03            ? 0.003
                        : front[static_cast<size_t>(v)] ? 0.006
                                                        : 0.004;
    ASSERT_NEAR(s.thickness_m[v], want, 1e-12) << "vertex " << v;
  }
  EXPECT_EQ(s.quality.inverted_final, 0);
  // A classifier returning an unnamed region is an input error.
  body.region_of = [](const Vec3&) { return 2; };
  EXPECT_THROW(design::buildSkinShell(outer, body, skin, -1.0), Error);
}
