// Issue 14, the metamorphic set (label heavy): the cow designed at 3,000 skin vertices without
// fabrication, once as given and once per transform; every transform must give the same design
// within the tolerances (design_invariance.h).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "design/design_invariance.h"
#include "io/mesh_io.h"

namespace design_invariance_heavy_test {

using namespace skinbot;
using namespace invariance;

struct Body {
  std::string name;
  fs::path robot_toml, mesh;
  BodyKeys keys;  ///< how the reference states its body
};

Body body(const std::string& name) {
  const fs::path dir = fs::path(SKINBOT_SOURCE_DIR) / "robots" / name;
  if (name == "cow") {
    BodyKeys k;
    k.length_m = 1.0;
    k.up_axis = "+y";
    k.forward_axis = "+x";
    return {name, dir / "robot.toml", dir / "cow.obj", k};
  }
  BodyKeys k;  // built-in bodies are stored in metres, +z up, +x forward
  k.scale = 1.0;
  k.up_axis = "+z";
  k.forward_axis = "+x";
  return {name, dir / "robot.toml", dir / "body.obj", k};
}

/// Designs the robot copy in dir with `mesh_text` as file `file` and `keys`.
design::DesignedRobot designCopy(const Body& b, const std::string& tag, const std::string& file,
                                 const std::string& mesh_text, const BodyKeys& keys) {
  const fs::path dir = fs::temp_directory_path() / ("skinbot_invariance_" + b.name + "_" + tag);
  fs::create_directories(dir);
  writeText(dir / file, mesh_text);
  design::DesignOptions o = testOptions(3000);
  o.skeletal_line = false;
  const auto t0 = std::chrono::steady_clock::now();
  auto d = design::designRobot(design::loadRobot(writeRobotCopy(b.robot_toml, dir, file, keys)), o);
  std::printf("%s %s: designed in %.1f s\n", b.name.c_str(), tag.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  fs::remove_all(dir);
  return d;
}

/// Every transform of issue 14 against the body as given (mesh-only copies of its robot file):
/// units (millimetres, inches) with the size stated, faces flipped, vertex and face order,
/// rotated with the axes stated, exact duplicate vertices; then ASCII STL and PLY against the
/// binary STL, and the binary STL against the OBJ where `stl_like_obj`. The cow as binary STL
/// against its OBJ is not compared (see README, "Not yet invariant": float coordinates move
/// where the tail is cut loose from the rump, 12.5 mm against the 5.1 mm allowed).
void expectTransformsGiveTheSameDesign(const Body& b, const design::DesignedRobot& ref,
                                       const TriMesh& m, bool stl_like_obj) {
  auto unit = [&](double file_per_ref) {
    BodyKeys k = b.keys;
    if (k.length_m <= 0) k.scale = b.keys.scale / file_per_ref;
    return k;
  };
  BodyKeys turned = b.keys;
  turned.up_axis = rotatedAxis(b.keys.up_axis);
  turned.forward_axis = rotatedAxis(b.keys.forward_axis);

  expectSameDesign(ref, designCopy(b, "mm", "body.obj", exactObj(scaled(m, 1000)), unit(1000)),
                   "millimetres");
  expectSameDesign(
      ref, designCopy(b, "in", "body.obj", exactObj(scaled(m, 1 / 0.0254)), unit(1 / 0.0254)),
      "inches");
  expectSameDesign(ref, designCopy(b, "flip", "body.obj", exactObj(flipped(m)), b.keys), "flipped");
  expectSameDesign(ref, designCopy(b, "shuffle", "body.obj", exactObj(shuffled(m)), b.keys),
                   "vertex and face order");
  expectSameDesign(ref, designCopy(b, "rot", "body.obj", exactObj(rotated(m)), turned),
                   "rotated, axes stated");
  expectSameDesign(ref,
                   designCopy(b, "dup", "body.obj", exactObj(withDuplicateVertices(m)), b.keys),
                   "exact duplicate vertices");
  const design::DesignedRobot stl =
      designCopy(b, "stl", "body.stl", io::meshToBinaryStl(m), b.keys);
  if (stl_like_obj) expectSameDesign(ref, stl, "binary STL (float coordinates)");
  expectSameDesign(stl, designCopy(b, "astl", "body.stl", asciiStl(m), b.keys), "ASCII STL");
  expectSameDesign(stl, designCopy(b, "ply", "body.ply", asciiPly(m), b.keys), "PLY");
}

/// The cow (the reference as given) against its transformed copies. The default run designs the
/// reference and the copy with three faces removed (holes filled and reported); SKINBOT_FULL=1
/// adds every other transform and the file formats.
TEST(DesignInvarianceHeavy, CowTransformsGiveTheSameDesign) {
  const bool full = std::getenv("SKINBOT_FULL") != nullptr;
  const Body b = body("cow");
  const TriMesh m = io::readMesh(b.mesh);
  const design::DesignedRobot ref = designCopy(b, "ref", "body.obj", exactObj(m), b.keys);
  const design::DesignedRobot holes =
      designCopy(b, "holes", "body.obj", exactObj(withoutFaces(m, 3)), b.keys);
  ASSERT_TRUE(holes.robot.body.intake.has_value());
  EXPECT_EQ(holes.robot.body.intake->count(mesh::repair_names::kFilledHoles), 3);
  expectSameDesign(ref, holes, "three faces removed");
  if (full) expectTransformsGiveTheSameDesign(b, ref, m, false);
}

/// The built-in bodies through mesh-only copies of their robot files (their own robot files
/// mesh the skin from shape.toml, so a changed body.obj alone would test nothing). The default
/// run: the beetle in millimetres against the beetle as given; SKINBOT_FULL=1: all three bodies
/// and every transform.
TEST(DesignInvarianceHeavy, BuiltinBodiesAsMeshOnlyCopiesGiveTheSameDesign) {
  const bool full = std::getenv("SKINBOT_FULL") != nullptr;
  for (const char* name : {"beetle", "monster", "lizard"}) {
    if (!full && std::string(name) != "beetle") continue;
    SCOPED_TRACE(name);
    const Body b = body(name);
    const TriMesh m = io::readMesh(b.mesh);
    const design::DesignedRobot ref = designCopy(b, "ref", "body.obj", exactObj(m), b.keys);
    if (full) {
      // The monster as binary STL against its OBJ is not compared (README, "Not yet
      // invariant": skins 2.75 mm apart against the 2.44 mm allowed, measured); the beetle's
      // and the lizard's are.
      expectTransformsGiveTheSameDesign(b, ref, m, std::string(name) != "monster");
      continue;
    }
    BodyKeys mm = b.keys;
    mm.scale = b.keys.scale / 1000;
    expectSameDesign(ref, designCopy(b, "mm", "body.obj", exactObj(scaled(m, 1000)), mm),
                     "millimetres");
  }
}

}  // namespace design_invariance_heavy_test
