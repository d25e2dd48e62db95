#pragma once
// Metamorphic tests of the design stage (issue 14): the same body given another way (another
// unit with the size stated, faces flipped, elements reordered, axes rotated with up/forward
// stated, a few faces missing, duplicate vertices, STL or PLY instead of OBJ) must give the same
// design. The transforms are in support/mesh_transforms.h; here the writer of a robot copy
// that uses a transformed mesh, and the comparison of two designs with the tolerances.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "design/design_robot.h"
#include "design/robot_spec.h"
#include "io/mesh_io.h"
#include "mesh/mesh_distance.h"
#include "support/mesh_transforms.h"

namespace invariance {

using namespace skinbot;
namespace fs = std::filesystem;

/// How the robot file states its body: each set key replaces the source's [body] keys.
struct BodyKeys {
  std::string up_axis, forward_axis;  ///< both or neither
  double length_m = 0;                ///< > 0: `length_m`, else `scale`
  double scale = 1.0;
};

/// Writes dir/robot.toml: `source_toml` with its [body] table replaced by one naming
/// `mesh_file` (already in dir) and `keys`; shape and size_m are dropped (a mesh-only copy).
/// Returns the robot file's path.
inline fs::path writeRobotCopy(const fs::path& source_toml, const fs::path& dir,
                               const std::string& mesh_file, const BodyKeys& keys) {
  std::ifstream in(source_toml);
  std::string line, out;
  bool in_body = false;
  while (std::getline(in, line)) {
    const bool header = !line.empty() && line[0] == '[';
    if (header) in_body = line.rfind("[body]", 0) == 0;
    if (in_body && header) {
      char b[256];
      out += "[body]\nmesh = \"" + mesh_file + "\"\n";
      if (keys.length_m > 0)
        std::snprintf(b, sizeof b, "length_m = %.17g\n", keys.length_m);
      else
        std::snprintf(b, sizeof b, "scale = %.17g\n", keys.scale);
      out += b;
      if (!keys.up_axis.empty())
        out += "up_axis = \"" + keys.up_axis + "\"\nforward_axis = \"" + keys.forward_axis + "\"\n";
      continue;
    }
    if (in_body) {
      const auto k = line.find_first_not_of(" \t");
      if (k != std::string::npos && line[k] != '#') continue;  // the old body keys
    }
    out += line + "\n";
  }
  fs::create_directories(dir);
  writeText(dir / "robot.toml", out);
  return dir / "robot.toml";
}

// ---- comparison ----

/// Area of a patch: a third of the area of each outer-surface face at each of its vertices.
inline double patchArea(const TriMesh& outer, const std::vector<int>& vertices) {
  std::vector<double> a(static_cast<size_t>(outer.numVertices()), 0.0);
  for (int f = 0; f < outer.numFaces(); ++f) {
    const Vec3 p = outer.V.row(outer.F(f, 0)), q = outer.V.row(outer.F(f, 1)),
               r = outer.V.row(outer.F(f, 2));
    const double A = 0.5 * (q - p).cross(r - p).norm() / 3.0;
    for (int k = 0; k < 3; ++k) a[static_cast<size_t>(outer.F(f, k))] += A;
  }
  double s = 0;
  for (int v : vertices) s += a[static_cast<size_t>(v)];
  return s;
}

/// Symmetric Hausdorff distance (m) between two closed surfaces, over their vertices.
inline double hausdorff(const TriMesh& a, const TriMesh& b) {
  const mesh::MeshDistance da(a), db(b);
  double h = 0;
  for (int v = 0; v < a.numVertices(); ++v) h = std::max(h, db.distance(a.V.row(v).transpose()));
  for (int v = 0; v < b.numVertices(); ++v) h = std::max(h, da.distance(b.V.row(v).transpose()));
  return h;
}

/// The tolerances, relative (fractions).
struct Tolerances {
  double surface = 0.005;   ///< Hausdorff of the skin outer surfaces / body length
  double joint = 0.01;      ///< joint position distance / body length
  double mass = 0.02;       ///< per link
  double sole_area = 0.05;  ///< per sole patch
  double glue = 0.05;       ///< glue vertex count
};

/// Expects design b to be design a (the reference) within `tol`; `what` names the transform.
inline void expectSameDesign(const design::DesignedRobot& a, const design::DesignedRobot& b,
                             const std::string& what, const Tolerances& tol = {}) {
  SCOPED_TRACE(what);
  const double length = a.outer_surface.V.col(0).maxCoeff() - a.outer_surface.V.col(0).minCoeff();
  EXPECT_LE(hausdorff(a.outer_surface, b.outer_surface), tol.surface * length);
  ASSERT_EQ(a.robot.links.size(), b.robot.links.size());
  for (size_t i = 0; i < a.robot.links.size(); ++i) {
    const auto &la = a.robot.links[i], &lb = b.robot.links[i];
    EXPECT_LE((la.p_WJ - lb.p_WJ).norm(), tol.joint * length) << "joint of " << la.name;
    EXPECT_NEAR(lb.mass_kg, la.mass_kg, tol.mass * la.mass_kg) << "mass of " << la.name;
  }
  ASSERT_EQ(a.soles.size(), b.soles.size());
  for (size_t k = 0; k < a.soles.size(); ++k) {
    const double sa = patchArea(a.outer_surface, a.soles[k].vertices),
                 sb = patchArea(b.outer_surface, b.soles[k].vertices);
    EXPECT_NEAR(sb, sa, tol.sole_area * sa)
        << "sole patch " << a.soles[k].patch << " of " << a.soles[k].leg;
  }
  const double ga = static_cast<double>(a.glue.vertices.size()),
               gb = static_cast<double>(b.glue.vertices.size());
  EXPECT_NEAR(gb, ga, tol.glue * ga) << "glue vertices";
  EXPECT_EQ(a.clearance.ok(), b.clearance.ok()) << "clearance verdict";
}

/// Design options of the metamorphic tests: `skin_vertices`, no fabrication.
inline design::DesignOptions testOptions(int skin_vertices) {
  design::DesignOptions o;
  o.skin_vertices = skin_vertices;
  o.fabrication = false;
  return o;
}

}  // namespace invariance
