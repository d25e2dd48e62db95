#pragma once
/// Curve skeleton of a closed surface by mean curvature flow (CGAL's
/// Mean_curvature_flow_skeletonization: Tagliasacchi et al. 2012). Implemented in
/// mesh/remesh.cpp (the CGAL surface translation unit).
#include <vector>

#include "core/types.h"
#include "mesh/tri_mesh.h"

namespace skinbot::mesh {

/// Parameters of the contraction (CGAL's names and defaults).
struct CurveSkeletonOptions {
  /// Weight of the velocity term toward the mean curvature flow (quality vs speed), > 0.
  double quality_speed_tradeoff = 0.1;
  /// Pull toward the medial axis, >= 0 (0 disables it).
  double medially_centered_speed_tradeoff = 0.2;
  int max_iterations = 500;  ///< contraction iterations, >= 1
};

/// The curve skeleton: a graph of points inside the surface.
///   nodes         #N by 3 node positions (m), the input's frame
///   edges         #E by 2 node indices
///   surface_vertices[i]  indices of the input mesh vertices that contracted into node i
///                 (each input vertex belongs to exactly one node)
struct CurveSkeleton {
  MatX3 nodes;
  Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> edges;
  std::vector<std::vector<int>> surface_vertices;
};

/// Contracts `mesh` by mean curvature flow until the area stops shrinking and turns the
/// result into a curve graph.
///   mesh  closed, manifold, oriented triangle surface (m); use isotropicRemesh first:
///         the flow needs roughly uniform triangles (about 20k faces for a quadruped)
/// Throws BadInput if the mesh is not closed. Deterministic.
CurveSkeleton meanCurvatureSkeleton(const TriMesh& mesh, const CurveSkeletonOptions& options = {});

}  // namespace skinbot::mesh
