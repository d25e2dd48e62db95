#include "design/skeletal_line.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "core/error.h"
#include "design/robot_spec.h"
#include "io/mesh_io.h"
#include "mesh/mesh_check.h"
#include "mesh/remesh.h"
#include "mesh/remesh_implicit.h"
#include "skeleton_test_util.h"

using namespace skinbot;
namespace fs = std::filesystem;

namespace {

/// Body meshes and their skeletal lines, computed once per test program.
struct Case {
  TriMesh body;
  design::SkeletalLine line;
};
const Case& skeletonOf(const std::string& name) {
  static std::map<std::string, Case> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Case c;
  c.body = name == "cow"
               ? test::cowInWorldFrame()
               : io::readMesh(fs::path(SKINBOT_SOURCE_DIR) / "robots" / name / "body.obj");
  c.line = design::extractSkeletalLine(c.body);
  std::printf("[ timing   ] %s: remesh %.2f s (%d faces), contraction %.2f s, labelling %.2f s\n",
              name.c_str(), c.line.timings.remesh_s, c.line.remeshed_faces,
              c.line.timings.contraction_s, c.line.timings.labelling_s);
  return cache.emplace(name, std::move(c)).first->second;
}

Vec3 tipOf(const design::SkeletalBranch& b) { return b.points.row(b.size() - 1).transpose(); }

/// Limbs reach down to the ground on the side their label says; every node is inside.
void checkQuadruped(const Case& c, const std::string& name) {
  const auto& line = c.line;
  const double height = c.body.V.col(2).maxCoeff();
  for (int q = 0; q < 4; ++q) {
    const auto& limb = line.limbs[static_cast<size_t>(q)];
    ASSERT_GE(limb.size(), 2) << name << " " << design::kLegNames[q];
    EXPECT_EQ(limb.label, design::kLegNames[q]);
    const Vec3 tip = tipOf(limb);
    // The tip is a foot: in the lowest fifth of the body, and its surface distance
    // reaches (nearly) to the ground.
    EXPECT_LT(tip.z(), 0.2 * height) << name << " " << limb.label;
    EXPECT_LT(tip.z() - limb.radius_m[limb.size() - 1], 0.05 * height) << name << " " << limb.label;
    EXPECT_EQ(tip.y() > 0, q % 2 == 0) << name << " " << limb.label << " tip y " << tip.y();
    // Junction -> tip: the polyline descends overall.
    EXPECT_GT(limb.points(0, 2), tip.z()) << name << " " << limb.label;
  }
  for (int side = 0; side < 2; ++side)
    EXPECT_GT(tipOf(line.limbs[static_cast<size_t>(side)]).x(),
              tipOf(line.limbs[static_cast<size_t>(2 + side)]).x())
        << name << ": front tips ahead of rear tips";
  // Torso axis ordered rear -> front.
  EXPECT_LT(line.torso.points(0, 0), line.torso.points(line.torso.size() - 1, 0)) << name;
  // All nodes inside the body (independent ray parity), radii are the surface distances.
  int outside = 0;
  for (int i = 0; i < line.nodes.rows(); ++i)
    outside += !test::insideByParity(c.body, line.nodes.row(i).transpose());
  EXPECT_EQ(outside, 0) << name << ": skeleton nodes outside the body";
  for (int i = 0; i < line.nodes.rows(); i += 37)
    EXPECT_NEAR(line.radius_m[i], test::distanceToMesh(c.body, line.nodes.row(i).transpose()), 1e-9)
        << name << " node " << i;
  // A tree: #E = #N - 1.
  EXPECT_EQ(line.edges.rows(), line.nodes.rows() - 1) << name;
}

/// Each limb tip lies under the committed robot's foot (x, y within a tolerance: the
/// hand-written skeleton and the generated body share the foot positions).
void checkFeetMatchRobot(const Case& c, const std::string& name, double tol_m) {
  const design::RobotSpec r =
      design::loadRobot(fs::path(SKINBOT_SOURCE_DIR) / "robots" / name / "robot.toml", false);
  for (int q = 0; q < 4; ++q) {
    Vec3 foot = Vec3::Zero();
    for (const auto& l : r.links)
      if (l.leg == design::kLegNames[q]) foot = l.endW();
    const Vec3 tip = tipOf(c.line.limbs[static_cast<size_t>(q)]);
    EXPECT_LT((tip - foot).head<2>().norm(), tol_m)
        << name << " " << design::kLegNames[q] << " tip (" << tip.transpose() << ") foot ("
        << foot.transpose() << ")";
  }
}

}  // namespace

TEST(SkeletalLine, BeetleHasFourLimbsUnderItsFeet) {
  const Case& c = skeletonOf("beetle");
  checkQuadruped(c, "beetle");
  checkFeetMatchRobot(c, "beetle", 0.02);
  EXPECT_TRUE(c.line.head.has_value()) << "the head with its mandibles";
  if (c.line.head) EXPECT_GT(tipOf(*c.line.head).x(), 0.15);
}

TEST(SkeletalLine, MonsterHasFourLimbsAndATail) {
  const Case& c = skeletonOf("monster");
  checkQuadruped(c, "monster");
  checkFeetMatchRobot(c, "monster", 0.02);
  ASSERT_TRUE(c.line.tail.has_value());
  EXPECT_LT(tipOf(*c.line.tail).x(), -0.15);
}

TEST(SkeletalLine, LizardHasFourLimbsHeadAndTail) {
  const Case& c = skeletonOf("lizard");
  checkQuadruped(c, "lizard");
  checkFeetMatchRobot(c, "lizard", 0.03);
  ASSERT_TRUE(c.line.head.has_value());
  ASSERT_TRUE(c.line.tail.has_value());
  EXPECT_GT(tipOf(*c.line.head).x(), 0.3);
  EXPECT_LT(tipOf(*c.line.tail).x(), -0.4);
}

TEST(SkeletalLine, CowFromAThirdPartyMesh) {
  // The raw mesh has a non-manifold vertex (Euler characteristic 1); the remesher splits
  // it (orient_polygon_soup duplicates a vertex shared by two fans of faces).
  const Case& c = skeletonOf("cow");
  checkQuadruped(c, "cow");
  ASSERT_TRUE(c.line.head.has_value());
  EXPECT_GT(tipOf(*c.line.head).x(), 0.1) << "the cow's head is at +x";
}

TEST(SkeletalLine, Deterministic) {
  const Case& c = skeletonOf("beetle");
  const design::SkeletalLine again = design::extractSkeletalLine(c.body);
  EXPECT_EQ(again.nodes, c.line.nodes);
  EXPECT_EQ(again.edges, c.line.edges);
  for (int q = 0; q < 4; ++q) EXPECT_EQ(again.limbs[q].nodes, c.line.limbs[q].nodes);
}

TEST(SkeletalLine, LeglessBodyNamesWhatWasFound) {
  // An ellipsoid floating 0.1 m above the ground: no branch reaches z = 0.
  TriMesh m;
  const int nu = 48, nv = 24;
  m.V.resize(nu * (nv - 1) + 2, 3);
  int k = 0;
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
      m.V.row(k++) << 0.15 * std::sin(th) * std::cos(ph), 0.05 * std::sin(th) * std::sin(ph),
          0.15 + 0.05 * std::cos(th);
    }
  const int top = k++, bottom = k++;
  m.V.row(top) << 0, 0, 0.2;
  m.V.row(bottom) << 0, 0, 0.1;
  std::vector<Eigen::Vector3i> F;
  auto id = [&](int j, int i) { return (j - 1) * nu + (i % nu); };
  for (int i = 0; i < nu; ++i) {
    F.emplace_back(top, id(1, i), id(1, i + 1));
    F.emplace_back(bottom, id(nv - 1, i + 1), id(nv - 1, i));
    for (int j = 1; j < nv - 1; ++j) {
      F.emplace_back(id(j, i), id(j + 1, i), id(j + 1, i + 1));
      F.emplace_back(id(j, i), id(j + 1, i + 1), id(j, i + 1));
    }
  }
  m.F.resize(static_cast<int>(F.size()), 3);
  for (size_t f = 0; f < F.size(); ++f) m.F.row(static_cast<int>(f)) = F[f].transpose();
  try {
    design::SkeletalLineOptions o;
    o.remesh_faces = 4000;
    design::extractSkeletalLine(m, o);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("found 0 branch tip"), std::string::npos) << e.what();
  }
}

TEST(Remesh, FaceCountAndAWatertightResult) {
  const TriMesh body =
      io::readMesh(fs::path(SKINBOT_SOURCE_DIR) / "robots" / "beetle" / "body.obj");
  const TriMesh r = mesh::remeshToFaceCount(body, 8000);
  EXPECT_NEAR(r.numFaces(), 8000, 0.15 * 8000);
  const mesh::MeshReport rep = mesh::checkMesh(r);
  EXPECT_TRUE(rep.watertight()) << "boundary " << rep.boundary_edges << " nonmanifold "
                                << rep.nonmanifold_vertices << " volume " << rep.signed_volume_m3;
  EXPECT_EQ(rep.euler_characteristic, 2);
  // The remeshed surface keeps the volume (isotropic remeshing projects onto the input).
  EXPECT_NEAR(rep.signed_volume_m3, mesh::checkMesh(body).signed_volume_m3,
              0.01 * mesh::checkMesh(body).signed_volume_m3);
}

TEST(Remesh, SplitsTheCowsNonManifoldVertex) {
  const TriMesh cow = test::cowInWorldFrame();
  ASSERT_EQ(mesh::checkMesh(cow).euler_characteristic, 1);
  const double edge = 0.01;
  const TriMesh r = mesh::isotropicRemesh(cow, edge, 2);
  const mesh::MeshReport rep = mesh::checkMesh(r);
  EXPECT_TRUE(rep.watertight());
  EXPECT_EQ(rep.nonmanifold_vertices, 0);
  // The fans of the shared vertex become separate vertices: a sphere's characteristic.
  EXPECT_EQ(rep.euler_characteristic, 2);
  const mesh::TriQuality q = mesh::triangleQuality(r);
  EXPECT_GT(q.mean_edge_m, 0.5 * edge);
  EXPECT_LT(q.mean_edge_m, 1.5 * edge);
}
