// Rounding-sliver clean-up (mesh/remove_slivers.h): needles collapse, caps flip, the mesh
// stays closed and keeps its volume.
#include "mesh/remove_slivers.h"

#include <gtest/gtest.h>

#include "mesh/mesh_check.h"
#include "mesh/mesh_primitives.h"

using namespace skinbot;

namespace {

/// A tetrahedron whose face (0, 1, 2) is split at a point p on (or within 1e-18 m of) the
/// edge 0-1: a cap (0, p, 2)/(p, 1, 2) pair on one side and a sliver on the other.
TriMesh splitTetrahedron(const Vec3& p) {
  TriMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, p.x(), p.y(), p.z();
  m.F.resize(6, 3);
  // Outward faces of tet (0,1,2,3) with edge 0-1 split at vertex 4.
  m.F << 0, 2, 4, 4, 2, 1,  // bottom z = 0, split
      0, 4, 3, 4, 1, 3,     // front y = 0, split
      1, 2, 3,              // slanted
      0, 3, 2;              // x = 0
  return m;
}

/// The same tetrahedron with only the front face split at p and a cap face (0, 1, 4)
/// closing the gap to the unsplit bottom face: p near edge 0-1 makes it zero-area.
TriMesh cappedTetrahedron(const Vec3& p) {
  TriMesh m = splitTetrahedron(p);
  m.F.resize(6, 3);
  m.F << 0, 2, 1, 0, 1, 4, 0, 4, 3, 4, 1, 3, 1, 2, 3, 0, 3, 2;
  return m;
}

}  // namespace

TEST(RemoveSlivers, NeedleCollapsesAndCapFlips) {
  // Vertex 4 1e-18 from vertex 0: the faces next to edge 0-4 are needles.
  const TriMesh needle = splitTetrahedron(Vec3(1e-18, 0, 0));
  mesh::SliverReport rep;
  const TriMesh a = mesh::removeSlivers(needle, 1e-9, &rep);
  EXPECT_EQ(rep.collapsed_edges, 1);
  EXPECT_EQ(rep.removed_faces, 2);
  EXPECT_EQ(a.numVertices(), 4);
  EXPECT_TRUE(mesh::checkMesh(a).watertight());
  EXPECT_NEAR(mesh::checkMesh(a).signed_volume_m3, 1.0 / 6, 1e-15);
  // Vertex 4 1e-18 off the middle of edge 0-1: the face (0, 1, 4) is a cap.
  const TriMesh cap = cappedTetrahedron(Vec3(0.5, 1e-18, 0));
  EXPECT_TRUE(mesh::checkMesh(cap, 0.0).closed());
  EXPECT_FALSE(mesh::checkMesh(cap).watertight());  // zero-area faces at 1e-14
  const TriMesh b = mesh::removeSlivers(cap, 1e-9, &rep);
  EXPECT_GE(rep.flipped_edges, 1);
  EXPECT_TRUE(mesh::checkMesh(b).closed());
  EXPECT_TRUE(mesh::checkMesh(b).manifold());
  EXPECT_NEAR(mesh::checkMesh(b).signed_volume_m3, 1.0 / 6, 1e-12);
  // A clean mesh is returned unchanged.
  const TriMesh box = mesh::makeBox(Vec3(0.01, 0.02, 0.03));
  const TriMesh c = mesh::removeSlivers(box, 1e-9, &rep);
  EXPECT_EQ(rep.collapsed_edges + rep.flipped_edges + rep.removed_faces, 0);
  EXPECT_EQ(c.V, box.V);
  EXPECT_EQ(c.F, box.F);
}
