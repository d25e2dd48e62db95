#include "io/msh_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>

#include "core/error.h"
#include "io/atomic_file.h"
#include "mesh/tet_box.h"

using namespace skinbot;

namespace {

/// What a small MSH reader sees in a file: nodes by tag, tets by tag with their
/// physical tag, physical names by tag.
struct Parsed {
  std::string version;
  std::map<int, Vec3> nodes;
  std::map<int, std::array<int, 4>> tets;
  std::map<int, int> tet_physical;
  std::map<int, std::string> physical_names;
};

Parsed parseMsh(const std::string& text) {
  std::istringstream in(text);
  Parsed p;
  std::string section;
  std::map<int, int> entity_physical;  // 4.1: volume entity -> physical tag
  while (in >> section) {
    if (section == "$MeshFormat") {
      int file_type = -1, size = -1;
      in >> p.version >> file_type >> size;
      EXPECT_EQ(file_type, 0);  // ASCII
      EXPECT_EQ(size, 8);
    } else if (section == "$PhysicalNames") {
      int n;
      in >> n;
      for (int i = 0; i < n; ++i) {
        int dim, tag;
        std::string name;
        in >> dim >> tag >> name;
        EXPECT_EQ(dim, 3);
        p.physical_names[tag] = name.substr(1, name.size() - 2);
      }
    } else if (section == "$Entities") {
      int np, nc, ns, nv;
      in >> np >> nc >> ns >> nv;
      EXPECT_EQ(np + nc + ns, 0);
      for (int i = 0; i < nv; ++i) {
        int tag, nphys, phys, nbound;
        double box[6];
        in >> tag;
        for (double& b : box) in >> b;
        in >> nphys;
        EXPECT_EQ(nphys, 1);
        in >> phys >> nbound;
        EXPECT_EQ(nbound, 0);
        entity_physical[tag] = phys;
      }
    } else if (section == "$Nodes" && p.version == "4.1") {
      int blocks, n, mn, mx;
      in >> blocks >> n >> mn >> mx;
      for (int b = 0; b < blocks; ++b) {
        int dim, tag, param, count;
        in >> dim >> tag >> param >> count;
        std::vector<int> tags(count);
        for (int& t : tags) in >> t;
        for (int t : tags) in >> p.nodes[t].x() >> p.nodes[t].y() >> p.nodes[t].z();
      }
      EXPECT_EQ(static_cast<int>(p.nodes.size()), n);
      EXPECT_EQ(p.nodes.begin()->first, mn);
      EXPECT_EQ(p.nodes.rbegin()->first, mx);
    } else if (section == "$Elements" && p.version == "4.1") {
      int blocks, n, mn, mx;
      in >> blocks >> n >> mn >> mx;
      for (int b = 0; b < blocks; ++b) {
        int dim, tag, type, count;
        in >> dim >> tag >> type >> count;
        EXPECT_EQ(dim, 3);
        EXPECT_EQ(type, 4);
        for (int i = 0; i < count; ++i) {
          int t;
          in >> t;
          for (int& v : p.tets[t]) in >> v;
          p.tet_physical[t] = entity_physical.at(tag);
        }
      }
      EXPECT_EQ(static_cast<int>(p.tets.size()), n);
    } else if (section == "$Nodes") {  // 2.2
      int n;
      in >> n;
      for (int i = 0; i < n; ++i) {
        int t;
        in >> t;
        in >> p.nodes[t].x() >> p.nodes[t].y() >> p.nodes[t].z();
      }
    } else if (section == "$Elements") {  // 2.2
      int n;
      in >> n;
      for (int i = 0; i < n; ++i) {
        int t, type, ntags, phys, elem;
        in >> t >> type >> ntags >> phys >> elem;
        EXPECT_EQ(type, 4);
        EXPECT_EQ(ntags, 2);
        for (int& v : p.tets[t]) in >> v;
        p.tet_physical[t] = phys;
      }
    }
  }
  return p;
}

void expectSameMesh(const TetMesh& m, const VecXi& region, const Parsed& p) {
  ASSERT_EQ(static_cast<int>(p.nodes.size()), m.numVertices());
  ASSERT_EQ(static_cast<int>(p.tets.size()), m.numTets());
  for (int v = 0; v < m.numVertices(); ++v) EXPECT_EQ(p.nodes.at(v + 1), Vec3(m.V.row(v)));
  for (int t = 0; t < m.numTets(); ++t) {
    for (int k = 0; k < 4; ++k) EXPECT_EQ(p.tets.at(t + 1)[k], m.T(t, k) + 1);
    EXPECT_EQ(p.tet_physical.at(t + 1), region[t] + 1);
  }
}

}  // namespace

TEST(MshWriter, Version41RoundTripWithRegions) {
  const TetMesh m = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(0.1, 0.05, 0.02), 3, 2, 1);
  VecXi region(m.numTets());
  for (int t = 0; t < m.numTets(); ++t) region[t] = m.V(m.T(t, 0), 0) < 0.05 ? 0 : 2;
  io::MshOptions o;
  o.region_names = {"torso", "", "leg"};
  const auto dir = std::filesystem::temp_directory_path() / "skinbot_msh_test";
  const auto path = dir / "box.msh";
  io::writeMsh(path, m, region, o);
  const std::string text = io::readFile(path);
  EXPECT_EQ(text.rfind("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n", 0), 0u);
  const Parsed p = parseMsh(text);
  EXPECT_EQ(p.version, "4.1");
  expectSameMesh(m, region, p);
  EXPECT_EQ(p.physical_names, (std::map<int, std::string>{{1, "torso"}, {3, "leg"}}));
  std::filesystem::remove_all(dir);
}

TEST(MshWriter, Version22RoundTripWithoutRegions) {
  const TetMesh m =
      mesh::makeTetBox(Vec3(-1, -1, 0), Vec3(1, 1, 0.5), 2, 2, 2, mesh::CubeSplit::kFiveTets);
  io::MshOptions o;
  o.version = io::MshVersion::k22;
  const std::string text = io::tetMeshToMsh(m, VecXi(), o);
  EXPECT_EQ(text.rfind("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", 0), 0u);
  const Parsed p = parseMsh(text);
  EXPECT_EQ(p.version, "2.2");
  expectSameMesh(m, VecXi::Zero(m.numTets()), p);
  EXPECT_EQ(p.physical_names, (std::map<int, std::string>{{1, "region_0"}}));
}

TEST(MshWriter, RejectsBadInput) {
  const TetMesh m = mesh::makeTetBox(Vec3(0, 0, 0), Vec3(1, 1, 1), 1, 1, 1);
  EXPECT_THROW(io::tetMeshToMsh(m, VecXi::Zero(2)), Error);
  EXPECT_THROW(io::tetMeshToMsh(m, VecXi::Constant(m.numTets(), -1)), Error);
  TetMesh bad = m;
  bad.T(0, 2) = 99;
  EXPECT_THROW(io::tetMeshToMsh(bad), Error);
  EXPECT_THROW(io::tetMeshToMsh(TetMesh{}), Error);
}
