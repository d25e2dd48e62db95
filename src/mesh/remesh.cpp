// skinbot's CGAL translation unit for reshaping triangle surfaces: isotropic remeshing
// (mesh/remesh.h) and mean-curvature-flow curve skeletons (mesh/curve_skeleton.h). They
// share one file so CGAL's heavy headers are compiled once. Distance queries are
// mesh/mesh_distance.h (its own translation unit).
#include "mesh/remesh.h"

// The skeletonization's default sparse solver is Eigen's (CGAL enables it with this macro;
// the build links Eigen already).
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED 1
#endif
// Determinism: CGAL's skeletonization runs on a Polyhedron_3 and orders its edge-collapse
// queue (std::set<edge_descriptor>) by halfedge address, so its result depends on where
// the heap puts the elements. Every CGAL container in this file therefore allocates
// through ArenaAllocator: while a skeletonization runs, memory comes from a bump arena
// whose addresses grow in allocation order (the same order on every run); outside one it
// is plain operator new.
#include <sys/mman.h>

#include <cstddef>
#include <new>

namespace skinbot::mesh::detail {
struct Arena {
  char* base = nullptr;
  std::size_t size = 0, used = 0;
};
inline thread_local Arena* tl_arena = nullptr;

template <class T>
struct ArenaAllocator {
  using value_type = T;
  ArenaAllocator() noexcept = default;
  template <class U>
  ArenaAllocator(const ArenaAllocator<U>&) noexcept {}  // NOLINT(google-explicit-constructor)
  T* allocate(std::size_t n) {
    if (Arena* a = tl_arena) {
      constexpr std::size_t kAlign = alignof(std::max_align_t);
      const std::size_t off = (a->used + kAlign - 1) & ~(kAlign - 1);
      if (off + n * sizeof(T) <= a->size) {
        a->used = off + n * sizeof(T);
        return reinterpret_cast<T*>(a->base + off);
      }
    }
    return static_cast<T*>(::operator new(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t) noexcept {
    if (Arena* a = tl_arena; a && reinterpret_cast<char*>(p) >= a->base &&
                             reinterpret_cast<char*>(p) < a->base + a->size)
      return;  // freed with the arena
    ::operator delete(p);
  }
};
template <class T, class U>
bool operator==(const ArenaAllocator<T>&, const ArenaAllocator<U>&) {
  return true;
}
template <class T, class U>
bool operator!=(const ArenaAllocator<T>&, const ArenaAllocator<U>&) {
  return false;
}

/// Reserves address space for the arena (pages are committed when touched) and makes it
/// this thread's arena for its lifetime.
class ScopedArena {
 public:
  explicit ScopedArena(std::size_t bytes) {
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED) throw std::bad_alloc();
    arena_.base = static_cast<char*>(p);
    arena_.size = bytes;
    tl_arena = &arena_;
  }
  ~ScopedArena() {
    tl_arena = nullptr;
    munmap(arena_.base, arena_.size);
  }
  ScopedArena(const ScopedArena&) = delete;
  ScopedArena& operator=(const ScopedArena&) = delete;

 private:
  Arena arena_;
};
}  // namespace skinbot::mesh::detail

#define CGAL_ALLOCATOR(T) skinbot::mesh::detail::ArenaAllocator<T>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mean_curvature_flow_skeletonization.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/curve_skeleton.h"

namespace skinbot::mesh {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

/// Polygon soup -> repaired, oriented, outward surface mesh. Non-manifold vertices are
/// split by orient_polygon_soup (one copy per fan of faces).
SurfaceMesh toRepairedSurfaceMesh(const TriMesh& m, const char* what) {
  if (m.numFaces() == 0) throwBadInput(std::string(what) + ": the mesh has no faces");
  std::vector<Point> points;
  points.reserve(static_cast<size_t>(m.numVertices()));
  for (int i = 0; i < m.numVertices(); ++i) points.emplace_back(m.V(i, 0), m.V(i, 1), m.V(i, 2));
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(static_cast<size_t>(m.numFaces()));
  for (int f = 0; f < m.numFaces(); ++f)
    faces.push_back({static_cast<std::size_t>(m.F(f, 0)), static_cast<std::size_t>(m.F(f, 1)),
                     static_cast<std::size_t>(m.F(f, 2))});
  PMP::repair_polygon_soup(points, faces);
  PMP::orient_polygon_soup(points, faces);
  if (!PMP::is_polygon_soup_a_polygon_mesh(faces))
    throwBadInput(std::string(what) + ": the triangles (" + std::to_string(m.numFaces()) +
                  ") cannot be made a manifold polygon mesh after repair");
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, faces, sm);
  if (CGAL::is_closed(sm) && !PMP::is_outward_oriented(sm)) PMP::reverse_face_orientations(sm);
  return sm;
}

TriMesh toTriMesh(SurfaceMesh& sm) {
  sm.collect_garbage();
  TriMesh out;
  out.V.resize(static_cast<int>(sm.number_of_vertices()), 3);
  for (auto v : sm.vertices()) {
    const Point& p = sm.point(v);
    out.V.row(static_cast<int>(v.idx())) << p.x(), p.y(), p.z();
  }
  out.F.resize(static_cast<int>(sm.number_of_faces()), 3);
  int f = 0;
  for (auto fd : sm.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(fd), sm))
      out.F(f, k++) = static_cast<int>(v.idx());
    ++f;
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------- remeshing

TriMesh isotropicRemesh(const TriMesh& mesh, double target_edge_m, int iterations) {
  if (!(target_edge_m > 0)) throwBadInput("isotropicRemesh: target_edge_m must be > 0");
  if (iterations < 1) throwBadInput("isotropicRemesh: iterations must be >= 1");
  SurfaceMesh sm = toRepairedSurfaceMesh(mesh, "isotropicRemesh");
  PMP::isotropic_remeshing(faces(sm), target_edge_m, sm,
                           CGAL::parameters::number_of_iterations(iterations));
  return toTriMesh(sm);
}

TriMesh remeshToFaceCount(const TriMesh& mesh, int faces) {
  if (faces < 100) throwBadInput("remeshToFaceCount: faces must be >= 100");
  SurfaceMesh sm = toRepairedSurfaceMesh(mesh, "remeshToFaceCount");
  const double area = PMP::area(sm);
  // Equilateral triangles of edge L have area sqrt(3)/4 L^2.
  double edge = std::sqrt(4.0 * area / (std::sqrt(3.0) * faces));
  SurfaceMesh first = sm;
  PMP::isotropic_remeshing(CGAL::faces(first), edge, first,
                           CGAL::parameters::number_of_iterations(3));
  const double got = static_cast<double>(first.number_of_faces());
  if (std::abs(got - faces) <= 0.1 * faces) return toTriMesh(first);
  edge *= std::sqrt(got / faces);
  PMP::isotropic_remeshing(CGAL::faces(sm), edge, sm, CGAL::parameters::number_of_iterations(3));
  return toTriMesh(sm);
}

// ---------------------------------------------------------------- curve skeleton

CurveSkeleton meanCurvatureSkeleton(const TriMesh& mesh, const CurveSkeletonOptions& options) {
  if (options.quality_speed_tradeoff <= 0 || options.medially_centered_speed_tradeoff < 0 ||
      options.max_iterations < 1)
    throwBadInput(
        "meanCurvatureSkeleton: quality_speed_tradeoff must be > 0, "
        "medially_centered_speed_tradeoff >= 0 and max_iterations >= 1");
  // Built vertex by vertex so skeleton correspondences index the input's vertices.
  SurfaceMesh sm;
  for (int i = 0; i < mesh.numVertices(); ++i)
    sm.add_vertex(Point(mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2)));
  for (int f = 0; f < mesh.numFaces(); ++f) {
    using VI = SurfaceMesh::Vertex_index;
    const auto fd = sm.add_face(VI(static_cast<SurfaceMesh::size_type>(mesh.F(f, 0))),
                                VI(static_cast<SurfaceMesh::size_type>(mesh.F(f, 1))),
                                VI(static_cast<SurfaceMesh::size_type>(mesh.F(f, 2))));
    if (fd == SurfaceMesh::null_face())
      throwBadInput("meanCurvatureSkeleton: face " + std::to_string(f) +
                    " makes the surface non-manifold (remesh or repair it first)");
  }
  if (!CGAL::is_closed(sm))
    throwBadInput("meanCurvatureSkeleton: the surface is not closed (it has boundary edges)");

  using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<SurfaceMesh>;
  // Everything the skeletonization allocates lives in the arena (4 GiB of address space,
  // committed as used) and dies before it.
  const detail::ScopedArena arena(std::size_t{4} << 30);
  Skeletonization mcs(sm);
  mcs.set_quality_speed_tradeoff(options.quality_speed_tradeoff);
  mcs.set_is_medially_centered(options.medially_centered_speed_tradeoff > 0);
  if (options.medially_centered_speed_tradeoff > 0)
    mcs.set_medially_centered_speed_tradeoff(options.medially_centered_speed_tradeoff);
  mcs.set_max_iterations(static_cast<std::size_t>(options.max_iterations));
  Skeletonization::Skeleton skel;
  mcs.contract_until_convergence();
  mcs.convert_to_skeleton(skel);

  CurveSkeleton out;
  const auto n = static_cast<int>(boost::num_vertices(skel));
  out.nodes.resize(n, 3);
  out.surface_vertices.resize(static_cast<size_t>(n));
  for (auto v : CGAL::make_range(boost::vertices(skel))) {
    const int i = static_cast<int>(v);
    const Point& p = skel[v].point;
    out.nodes.row(i) << p.x(), p.y(), p.z();
    for (auto sv : skel[v].vertices)
      out.surface_vertices[static_cast<size_t>(i)].push_back(static_cast<int>(sv.idx()));
  }
  out.edges.resize(static_cast<int>(boost::num_edges(skel)), 2);
  int e = 0;
  for (auto ed : CGAL::make_range(boost::edges(skel))) {
    out.edges(e, 0) = static_cast<int>(boost::source(ed, skel));
    out.edges(e, 1) = static_cast<int>(boost::target(ed, skel));
    ++e;
  }
  return out;
}

}  // namespace skinbot::mesh
