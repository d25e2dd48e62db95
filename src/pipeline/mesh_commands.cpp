// skinbot shape / check-mesh.
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "core/log.h"
#include "core/timer.h"
#include "design/body_shape.h"
#include "design/robot_spec.h"
#include "io/mesh_io.h"
#include "mesh/mesh_check.h"
#include "mesh/mesh_implicit.h"
#include "pipeline/commands.h"

namespace skinbot::pipeline {
namespace fs = std::filesystem;

namespace {
void printReport(const mesh::MeshReport& r) {
  std::printf("vertices %d, faces %d, edges %d, components %d, Euler characteristic %d\n",
              r.vertices, r.faces, r.edges, r.components, r.euler_characteristic);
  std::printf("bounding box %.4f x %.4f x %.4f m, area %.5f m^2, volume %.6f m^3\n",
              r.bbox_max.x() - r.bbox_min.x(), r.bbox_max.y() - r.bbox_min.y(),
              r.bbox_max.z() - r.bbox_min.z(), r.area_m2, r.signed_volume_m3);
  const auto problems = r.problems();
  if (problems.empty())
    std::printf("watertight: closed, manifold, outward oriented, no degenerate faces\n");
  for (const auto& p : problems) std::printf("problem: %s\n", p.c_str());
}
}  // namespace

int shapeCommand(const ShapeArgs& args) {
  const fs::path file = design::resolveRobotFile(args.robot, fs::current_path());
  const design::RobotSpec robot = design::loadRobot(file, /*load_mesh=*/false);
  if (!robot.body.shape)
    throwBadInput(file.string() +
                  ": [body] has no 'shape' file to mesh (only built-in shapes are generated)");
  const design::BodyShape shape = design::loadBodyShape(*robot.body.shape, robot);
  const double t0 = nowSeconds();
  TriMesh m = mesh::meshImplicit(shape.shape, shape.meshing);
  const double secs = nowSeconds() - t0;
  const mesh::MeshReport r = mesh::checkMesh(m);
  printReport(r);
  if (!r.watertight()) {
    std::string why;
    for (const auto& p : r.problems()) why += "; " + p;
    throwInternal("generated body of '" + robot.name + "' is not watertight" + why);
  }
  const fs::path out = args.out_mesh.empty() ? robot.body.mesh : fs::path(args.out_mesh);
  m.V /= robot.body.scale;
  io::writeMesh(out, m);
  std::printf("wrote %s (%d vertices, %d faces) in %.2f s\n", out.string().c_str(), r.vertices,
              r.faces, secs);
  return 0;
}

int checkMeshCommand(const CheckMeshArgs& args) {
  const TriMesh m = io::readMesh(args.mesh, args.scale);
  const mesh::MeshReport r = mesh::checkMesh(m);
  printReport(r);
  return r.watertight() ? 0 : 1;
}

}  // namespace skinbot::pipeline
