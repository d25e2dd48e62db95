// VTK legacy writer for the skin's tet mesh (io/vtk_writer.h): the text parses back to the
// same points, cells and arrays.
#include <gtest/gtest.h>

#include <sstream>

#include "core/error.h"
#include "io/vtk_writer.h"

using namespace skinbot;

namespace {

TetMesh twoTets() {
  TetMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.1 + 1.0 / 3.0, 1e-17, -2.5e-3;
  m.T.resize(2, 4);
  m.T << 0, 1, 2, 3, 1, 2, 3, 4;
  return m;
}

}  // namespace

TEST(SkinVtk, ParsesBackExactly) {
  const TetMesh m = twoTets();
  VecXi region(2);
  region << 0, 2;
  VecX thick(5);
  thick << 0.004, 0.008, 1.0 / 3.0, 0, -1e-300;
  const std::string s =
      io::tetMeshToVtk(m, {{"region", region}}, {{"thickness_m", thick}}, "beetle skin");
  std::istringstream in(s);
  std::string line, word;
  std::getline(in, line);
  EXPECT_EQ(line, "# vtk DataFile Version 3.0");
  std::getline(in, line);
  EXPECT_EQ(line, "beetle skin");
  std::getline(in, line);
  EXPECT_EQ(line, "ASCII");
  std::getline(in, line);
  EXPECT_EQ(line, "DATASET UNSTRUCTURED_GRID");
  int n = 0;
  in >> word >> n >> line;
  EXPECT_EQ(word, "POINTS");
  ASSERT_EQ(n, 5);
  EXPECT_EQ(line, "double");
  for (int v = 0; v < 5; ++v)
    for (int c = 0; c < 3; ++c) {
      double x;
      in >> x;
      EXPECT_EQ(x, m.V(v, c)) << "17 significant digits round-trip";
    }
  int cells = 0, size = 0;
  in >> word >> cells >> size;
  EXPECT_EQ(word, "CELLS");
  ASSERT_EQ(cells, 2);
  EXPECT_EQ(size, 10);
  for (int t = 0; t < 2; ++t) {
    int k;
    in >> k;
    EXPECT_EQ(k, 4);
    for (int c = 0; c < 4; ++c) {
      in >> k;
      EXPECT_EQ(k, m.T(t, c));
    }
  }
  in >> word >> cells;
  EXPECT_EQ(word, "CELL_TYPES");
  for (int t = 0; t < 2; ++t) {
    int k;
    in >> k;
    EXPECT_EQ(k, 10) << "VTK_TETRA";
  }
  std::string name, type, lookup, def;
  int comps;
  in >> word >> cells >> word >> name >> type >> comps >> lookup >> def;
  EXPECT_EQ(name, "region");
  EXPECT_EQ(type, "int");
  for (int t = 0; t < 2; ++t) {
    int k;
    in >> k;
    EXPECT_EQ(k, region[t]);
  }
  in >> word >> n >> word >> name >> type >> comps >> lookup >> def;
  EXPECT_EQ(name, "thickness_m");
  EXPECT_EQ(type, "double");
  for (int v = 0; v < 5; ++v) {
    double x;
    in >> x;
    EXPECT_EQ(x, thick[v]);
  }
  in >> word;
  EXPECT_TRUE(in.eof());
}

TEST(SkinVtk, RejectsMismatchedArraysAndBadNames) {
  const TetMesh m = twoTets();
  EXPECT_THROW(io::tetMeshToVtk(m, {{"region", VecXi::Zero(3)}}), Error);
  EXPECT_THROW(io::tetMeshToVtk(m, {}, {{"t", VecX::Zero(4)}}), Error);
  EXPECT_THROW(io::tetMeshToVtk(m, {{"my region", VecXi::Zero(2)}}), Error);
  EXPECT_THROW(io::tetMeshToVtk(m, {{"", VecXi::Zero(2)}}), Error);
  TetMesh bad = m;
  bad.T(1, 3) = 5;
  EXPECT_THROW(io::tetMeshToVtk(bad), Error);
  const std::string plain = io::tetMeshToVtk(m);
  EXPECT_EQ(plain.find("CELL_DATA"), std::string::npos);
  EXPECT_EQ(plain.find("POINT_DATA"), std::string::npos);
}
