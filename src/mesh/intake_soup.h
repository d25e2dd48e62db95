#pragma once
/// Internal to mesh intake (mesh/mesh_repair.cpp): the stages that work on the triangle soup
/// before and after CGAL sees it, without CGAL headers. Not a public interface.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/mesh_repair.h"

namespace skinbot::mesh::intake {

using Tri = std::array<int, 3>;

/// The mesh while it is a soup: positions and triangles in input vertex numbering.
struct Soup {
  std::vector<Vec3> V;
  std::vector<Tri> F;
};

/// x with 4 significant digits (0 for denormal noise), for messages.
std::string fmt(double x);
/// "(x, y, z)" with fmt for each coordinate.
std::string fmt(const Vec3& p);
/// Key of the undirected edge {a, b} (a, b >= 0).
uint64_t edgeKey(int a, int b);

/// The intake's state (options, source name, report, soup, size) and its soup stages, in the
/// order intakeMesh runs them (see mesh/mesh_repair.cpp). Every stage throws
/// Error(kBadInput) through fail() naming the source and the defect.
class SoupStages {
 public:
  SoupStages(const IntakeOptions& o, const std::string& source) : opt_(o), src_(source) {}

  [[noreturn]] void fail(const std::string& what) const { throwBadInput(src_ + ": " + what); }
  /// Records a repair of `count` elements (nothing when count is 0).
  void note(const char* what, int count) {
    if (count > 0) report_.repairs.push_back({what, count});
  }

 protected:
  /// Face count, finite coordinates, index range of the input.
  void checkInput(const TriMesh& m);
  /// Sets diag_ (bounding-box diagonal of the points P); fails on a flat or thin input.
  void checkThickness(const std::vector<Vec3>& P);
  /// Moves the soup into the intake's own frame: centred on its bounding box, divided by
  /// diag_ and snapped to a grid of 2^-36 of the diagonal, so that every later stage, CGAL's
  /// included, sees the same numbers whatever the unit. Sets diag_ to the normalized diagonal.
  /// toInput gives kept input vertices back exactly (original_).
  void normalize();
  /// Renumbers the soup canonically: vertices sorted by position, each face rotated to start
  /// at its lowest vertex, faces sorted. Makes every later stage independent of the order
  /// of the input's vertices and faces. Records the input index of each vertex the first time.
  void canonicalize();
  /// A point of the normalized soup in the input's unit and frame (for messages and output):
  /// the input point itself where p is a snapped input vertex.
  [[nodiscard]] Vec3 toInput(const Vec3& p) const {
    auto it = original_.find({p.x(), p.y(), p.z()});
    return it != original_.end() ? it->second : Vec3(centre_ + scale_ * p);
  }
  /// A length of the normalized soup in the input's unit.
  [[nodiscard]] double inputLength(double x) const { return scale_ * x; }
  /// The input index of soup vertex v (v itself when it has none, e.g. a split copy).
  [[nodiscard]] int inputIndex(int v) const {
    return v >= 0 && v < static_cast<int>(input_index_.size()) ? input_index_[v] : v;
  }
  /// Merges vertices closer than merge_tolerance_rel * diag_ (grid hash).
  void mergeVertices();
  /// Drops faces with a repeated vertex and duplicated faces.
  void dropBadFaces();
  /// Fails on an edge shared by three or more faces.
  void checkEdges();
  /// Splits non-manifold (bowtie) vertices: one copy per fan.
  void splitVertices();
  /// Drops unreferenced vertices, keeping the order of the others.
  void compact();
  /// Keeps the largest component (by area) when the others are tiny; fails otherwise.
  void pickComponent();

  const IntakeOptions& opt_;
  std::string src_;
  IntakeReport report_;
  Soup s_;
  double diag_ = 0;
  Vec3 centre_ = Vec3::Zero();    ///< bbox centre of the input (input unit)
  double scale_ = 1;              ///< input units per normalized unit (the input's diagonal)
  std::vector<int> input_index_;  ///< soup vertex -> input vertex, set by canonicalize
  std::map<std::array<double, 3>, Vec3> original_;  ///< snapped position -> input point
};

}  // namespace skinbot::mesh::intake
