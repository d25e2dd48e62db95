// Skin molds (design/fabrication/skin_mold.h) and their files: every part closed, the two
// halves and the core fill the block around the piece, keys fit sockets, the sprue and
// vents open the cavity to the outside.
#include <gtest/gtest.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "design/fabrication/skin_fabrication_writer.h"
#include "design/fabrication/skin_mold.h"
#include "fabrication_fixture.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"
#include "mesh/mesh_boolean.h"
#include "mesh/mesh_check.h"

using namespace skinbot;
namespace fab = skinbot::design::fabrication;
using fabrication_test::inside;

namespace {

TriMesh box(const Vec3& lo, const Vec3& hi) {
  TriMesh m;
  m.V.resize(8, 3);
  for (int k = 0; k < 8; ++k)
    m.V.row(k) << (k & 1 ? hi.x() : lo.x()), (k & 2 ? hi.y() : lo.y()), (k & 4 ? hi.z() : lo.z());
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6,
      1, 3, 5, 3, 7, 5;
  return m;
}

double volume(const TriMesh& m) { return mesh::checkMesh(m).signed_volume_m3; }

/// Points just inside `b` (1 um under each face centroid) that lie inside `a`, and vice
/// versa: 0 for solids that only touch. (Independent of the booleans under test.)
int overlapSamples(const TriMesh& a, const TriMesh& b) {
  constexpr double kOffset = 1e-6;  // m
  int n = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const TriMesh& in = pass ? a : b;
    const TriMesh& other = pass ? b : a;
    for (int f = 0; f < in.numFaces(); ++f) {
      const Vec3 p0 = in.V.row(in.F(f, 0)), p1 = in.V.row(in.F(f, 1)), p2 = in.V.row(in.F(f, 2));
      const Vec3 nrm = (p1 - p0).cross(p2 - p0);
      // The sample must lie under its own face, not across a neighbour: skip slivers whose
      // inradius (2 area / perimeter) is below 10 offsets.
      const double perimeter = (p1 - p0).norm() + (p2 - p1).norm() + (p0 - p2).norm();
      if (nrm.norm() / perimeter < 10 * kOffset) continue;
      const Vec3 q = (p0 + p1 + p2) / 3.0 - kOffset * nrm.normalized();
      if (inside(other, q)) {
        ++n;
        std::printf("overlap sample at %.6f %.6f %.6f (face %d of %d, inradius %.2e m)\n", q.x(),
                    q.y(), q.z(), f, in.numFaces(), nrm.norm() / perimeter);
      }
    }
  }
  return n;
}

void checkMold(const fab::SkinPiece& piece, const fab::SkinMold& m, const fab::SkinMoldOptions& o) {
  SCOPED_TRACE(piece.name);
  for (const TriMesh* part : {&m.half_a, &m.half_b, &m.core, &m.outer_solid}) {
    const mesh::MeshReport r = mesh::checkMesh(*part);
    EXPECT_TRUE(r.watertight()) << (r.problems().empty() ? "" : r.problems()[0]);
  }
  // piece + core = outer solid (the core is the hollow closed by the outer caps) up to
  // the handle, which lies outside the outer solid except its first half thickness.
  const TriMesh block = box(m.block_min_W, m.block_max_W);
  const double v_block = volume(block), v_piece = volume(piece.surface);
  const double v_core_in = volume(mesh::meshIntersection(m.core, block));
  const double v_a = volume(m.half_a), v_b = volume(m.half_b);
  // No overlaps between halves, core and piece.
  EXPECT_EQ(overlapSamples(m.half_a, m.half_b), 0);
  EXPECT_EQ(overlapSamples(m.half_a, m.core), 0);
  EXPECT_EQ(overlapSamples(m.half_b, m.core), 0);
  EXPECT_EQ(overlapSamples(m.half_a, piece.surface), 0);
  EXPECT_EQ(overlapSamples(m.half_b, piece.surface), 0);
  EXPECT_EQ(overlapSamples(m.core, piece.surface), 0);
  // Volume balance: what the parts leave of the block is the sprue and vent channels,
  // vertical prisms from their start up through the block's top.
  const int n = o.cylinder_segments;
  double channels = 0, slack = 0;
  std::vector<fab::MoldCylinder> chans = m.vents;
  chans.push_back(m.sprue);
  for (const auto& c : chans) {
    const double area = 0.5 * n * std::sin(2 * std::numbers::pi / n) * c.radius_m * c.radius_m;
    channels += area * (m.block_max_W.z() - c.p_start_W.z());
    slack += area * 2 * piece.min_thickness_m;  // the part that lies in the rubber's cavity
  }
  const double rest = v_block - v_a - v_b - v_piece - v_core_in;
  EXPECT_NEAR(rest, channels, slack + 1e-9) << "block " << v_block << " halves " << v_a << " + "
                                            << v_b << " piece " << v_piece << " core " << v_core_in;
  // Keys: bumps on half A, sockets in half B, at the same places.
  ASSERT_EQ(m.key_centres_W.size(), 4u);
  Vec3 up = Vec3::Zero();
  up[m.parting_axis] = 1;
  for (const Vec3& c : m.key_centres_W) {
    EXPECT_NEAR(c[m.parting_axis], m.parting_offset_m, 1e-12);
    const Vec3 bump = c + 0.5 * m.key_radius_m * up;
    EXPECT_TRUE(inside(m.half_a, bump)) << "no bump at " << c.transpose();
    EXPECT_FALSE(inside(m.half_b, bump)) << "no socket at " << c.transpose();
    EXPECT_TRUE(inside(m.half_b, c + 1.5 * m.key_radius_m * up)) << "socket wall";
    EXPECT_TRUE(inside(m.half_a, c - 0.5 * m.key_radius_m * up));
  }
  // Sprue and vents: open from above the block down into the rubber's cavity.
  for (const auto& c : chans) {
    EXPECT_GT(c.p_end_W.z(), m.block_max_W.z());
    EXPECT_TRUE(inside(m.outer_solid, c.p_start_W)) << "channel ends outside the cavity";
    for (int k = 0; k <= 20; ++k) {
      const Vec3 p = c.p_start_W + (k / 20.0) * (c.p_end_W - c.p_start_W);
      EXPECT_FALSE(inside(m.half_a, p) || inside(m.half_b, p))
          << "channel blocked at " << p.transpose();
    }
    EXPECT_FALSE(inside(m.core, c.p_start_W)) << "channel ends in the core";
  }
  // The handle leaves the block.
  EXPECT_TRUE(
      inside(m.core, m.handle.p_end_W - 0.5 * o.handle_out_m *
                                            (m.handle.p_end_W - m.handle.p_start_W).normalized()));
  EXPECT_FALSE(inside(block, m.handle.p_end_W));
}

}  // namespace

TEST(FabricationMold, BeetleMoldsAreClosedAndFillTheirBlocks) {
  const fabrication_test::BeetleSkin& b = fabrication_test::beetleSkin();
  const std::vector<fab::SkinPiece> pieces = fab::splitSkinPieces(b.shell, b.robot);
  fab::SkinMoldOptions o;
  std::vector<fab::SkinMold> molds;
  for (const auto& p : pieces) {
    molds.push_back(fab::buildSkinMold(p, o));
    const fab::SkinMold& m = molds.back();
    std::printf("mold %-12s parting %c, %zu vents, %d+%d+%d faces, %.2f s\n", p.name.c_str(),
                "xyz"[m.parting_axis], m.vents.size(), m.half_a.numFaces(), m.half_b.numFaces(),
                m.core.numFaces(), m.build_s);
    EXPECT_EQ(m.piece, p.name);
    // The chosen axis has the least undercut.
    for (int k = 0; k < 3; ++k)
      EXPECT_LE(m.undercut_area_m2[static_cast<size_t>(m.parting_axis)],
                m.undercut_area_m2[static_cast<size_t>(k)]);
  }
  // Full property checks on one leg and one torso half (booleans are the slow part).
  for (size_t i : {size_t(0), size_t(4)}) checkMold(pieces[i], molds[i], o);

  // Files: one STL per piece and mold part, and a manifest.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "skinbot_fab_test";
  std::filesystem::remove_all(dir);
  fab::writeSkinFabrication(dir, pieces, molds);
  const auto manifest = nlohmann::json::parse(io::readFile(dir / "skin_fabrication.json"));
  ASSERT_EQ(manifest["pieces"].size(), pieces.size());
  double total = 0;
  for (size_t i = 0; i < pieces.size(); ++i) {
    const std::string& n = pieces[i].name;
    const TriMesh skin = io::readMesh(dir / ("skin_" + n + ".stl"));
    EXPECT_TRUE(mesh::checkMesh(skin).watertight()) << n;
    EXPECT_NEAR(volume(skin), pieces[i].volume_m3, 1e-4 * pieces[i].volume_m3) << n;  // float STL
    for (const char* part : {"_half_a", "_half_b", "_core"})
      EXPECT_TRUE(std::filesystem::exists(dir / ("mold_" + n + part + ".stl"))) << n << part;
    EXPECT_EQ(manifest["pieces"][i]["name"], n);
    total += manifest["pieces"][i]["volume_m3"].get<double>();
  }
  EXPECT_NEAR(manifest["total_volume_m3"].get<double>(), total, 1e-12);
  std::filesystem::remove_all(dir);
  EXPECT_THROW(fab::writeSkinFabrication(dir, pieces, {molds[0]}), Error);
}
