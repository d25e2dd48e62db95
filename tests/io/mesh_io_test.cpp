#include "io/mesh_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "mesh/mesh_check.h"

using namespace skinbot;
namespace fs = std::filesystem;

namespace {
fs::path tmp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "skinbot_mesh_io_test";
  fs::create_directories(d);
  return d / name;
}
void write(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }
TriMesh cube() {
  TriMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6,
      1, 3, 5, 3, 7, 5;
  return m;
}
}  // namespace

TEST(MeshIo, CubeFixtureIsWatertight) { EXPECT_TRUE(mesh::checkMesh(cube()).watertight()); }

TEST(MeshIo, ObjAndStlRoundTripWithScale) {
  const TriMesh c = cube();
  for (const char* ext : {".obj", ".stl"}) {
    const fs::path p = tmp(std::string("cube") + ext);
    io::writeMesh(p, c);
    const TriMesh r = io::readMesh(p, 0.001);
    ASSERT_EQ(r.numVertices(), 8) << ext << ": STL corners must be welded";
    ASSERT_EQ(r.numFaces(), 12);
    const auto rep = mesh::checkMesh(r);
    EXPECT_TRUE(rep.watertight()) << ext;
    EXPECT_NEAR(rep.signed_volume_m3, 1e-9, 1e-15) << ext << ": scale applies to positions";
  }
}

TEST(MeshIo, ReadsAsciiStlOffAndPly) {
  write(
      tmp("t.stl"),
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
      "endfacet\nendsolid t\n");
  EXPECT_EQ(io::readMesh(tmp("t.stl")).numFaces(), 1);
  write(tmp("t.off"), "OFF\n# comment\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  const TriMesh off = io::readMesh(tmp("t.off"));
  EXPECT_EQ(off.numFaces(), 2) << "quad is fan-triangulated";
  write(tmp("t.ply"),
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
        "float z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 "
        "0\n3 0 1 2\n");
  const TriMesh ply = io::readMesh(tmp("t.ply"));
  EXPECT_EQ(ply.numVertices(), 3);
  EXPECT_DOUBLE_EQ(ply.V(1, 0), 1.0);
  // Binary little-endian PLY with the same content.
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 2, 0, 0, 0, 2, 0};
  bin.append(reinterpret_cast<const char*>(v), sizeof v);
  bin.push_back(3);
  const int idx[3] = {0, 1, 2};
  bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
  write(tmp("b.ply"), bin);
  const TriMesh b = io::readMesh(tmp("b.ply"));
  EXPECT_EQ(b.numFaces(), 1);
  EXPECT_DOUBLE_EQ(b.V(1, 0), 2.0);
}

TEST(MeshIo, ErrorsNameTheFileAndTheProblem) {
  auto expectError = [](const fs::path& p, const std::string& needle) {
    try {
      io::readMesh(p);
      ADD_FAILURE() << "no error for " << p;
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(p.filename().string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    }
  };
  expectError(tmp("missing.obj"), "does not exist");
  write(tmp("bad.obj"), "v 0 0 0\nv 1 0 zero\n");
  expectError(tmp("bad.obj"), "line 2");
  write(tmp("range.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  expectError(tmp("range.obj"), "references vertex 8");
  write(tmp("x.dae"), "<collada/>");
  expectError(tmp("x.dae"), "unsupported extension");
  write(tmp("short.stl"), std::string(90, '\0'));
  expectError(tmp("short.stl"), "file size");
}

TEST(MeshIo, ReadsTheThirdPartyCowMesh) {
  const fs::path cow = fs::path(SKINBOT_SOURCE_DIR) / "robots" / "cow" / "cow.obj";  // ORIGIN.md
  const TriMesh m = io::readMesh(cow, 0.045);
  EXPECT_EQ(m.numVertices(), 2903);
  EXPECT_EQ(m.numFaces(), 5804);
  const auto r = mesh::checkMesh(m);
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.euler_characteristic, 1) << "as the data README says: closed but not clean";
}
