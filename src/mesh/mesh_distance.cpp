// MeshDistance: CGAL AABB tree over a Surface_mesh (this is the only CGAL distance TU).
#include "mesh/mesh_distance.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <thread>
#include <vector>

#include "core/error.h"

namespace skinbot::mesh {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;
using Side = CGAL::Side_of_triangle_mesh<SurfaceMesh, Kernel, CGAL::Default, Tree>;
namespace PMP = CGAL::Polygon_mesh_processing;
}  // namespace

struct MeshDistance::Impl {
  SurfaceMesh sm;
  Tree tree;
  std::unique_ptr<Side> side;
};

MeshDistance::MeshDistance(const TriMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.numFaces() == 0) throwBadInput("MeshDistance: the mesh has no faces");
  std::vector<Point> points;
  points.reserve(static_cast<size_t>(mesh.numVertices()));
  for (int v = 0; v < mesh.numVertices(); ++v)
    points.emplace_back(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
  std::vector<std::array<std::size_t, 3>> polys;
  polys.reserve(static_cast<size_t>(mesh.numFaces()));
  for (int f = 0; f < mesh.numFaces(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= mesh.numVertices())
        throwBadInput("MeshDistance: face " + std::to_string(f) + " refers to vertex " +
                      std::to_string(mesh.F(f, k)) + " of " + std::to_string(mesh.numVertices()));
    polys.push_back({static_cast<std::size_t>(mesh.F(f, 0)), static_cast<std::size_t>(mesh.F(f, 1)),
                     static_cast<std::size_t>(mesh.F(f, 2))});
  }
  // Splits vertices shared by several fans of faces (a raw scan's pinch), keeping the faces
  // and their order, so face k of the tree is face k of `mesh`.
  PMP::orient_polygon_soup(points, polys);
  if (!PMP::is_polygon_soup_a_polygon_mesh(polys))
    throwBadInput(
        "MeshDistance: the " + std::to_string(mesh.numFaces()) +
        " faces cannot form a polygon mesh (a face repeats a vertex, or an edge is shared "
        "by three or more faces: run intakeMesh first)");
  SurfaceMesh& sm = impl_->sm;
  PMP::polygon_soup_to_polygon_mesh(points, polys, sm);
  if (static_cast<int>(sm.number_of_faces()) != mesh.numFaces())
    throwInternal("MeshDistance: the surface mesh lost faces");
  impl_->tree.insert(faces(sm).first, faces(sm).second, sm);
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
  impl_->side = std::make_unique<Side>(impl_->tree);
}

MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;

Vec3 MeshDistance::closestPoint(const Vec3& p, int* face) const {
  const auto [c, f] = impl_->tree.closest_point_and_primitive(Point(p.x(), p.y(), p.z()));
  if (face) *face = static_cast<int>(static_cast<SurfaceMesh::size_type>(f));
  return Vec3(c.x(), c.y(), c.z());
}

double MeshDistance::distance(const Vec3& p) const {
  return std::sqrt(impl_->tree.squared_distance(Point(p.x(), p.y(), p.z())));
}

bool MeshDistance::inside(const Vec3& p) const {
  return (*impl_->side)(Point(p.x(), p.y(), p.z())) == CGAL::ON_BOUNDED_SIDE;
}

double MeshDistance::signedDistance(const Vec3& p) const {
  const double d = distance(p);
  return d > 0 && inside(p) ? -d : d;
}

VecX MeshDistance::signedDistances(const MatX3& P, int threads) const {
  const int n = static_cast<int>(P.rows());
  VecX out(n);
  auto work = [&](int begin, int end) {
    for (int i = begin; i < end; ++i) out[i] = signedDistance(P.row(i).transpose());
  };
  threads = std::clamp(threads, 1, 64);
  if (threads == 1 || n < 256) {
    work(0, n);
    return out;
  }
  std::vector<std::thread> pool;
  const int chunk = (n + threads - 1) / threads;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(work, std::min(n, t * chunk), std::min(n, (t + 1) * chunk));
  work(0, std::min(n, chunk));
  for (auto& th : pool) th.join();
  return out;
}

}  // namespace skinbot::mesh
