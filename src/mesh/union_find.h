#pragma once
/// Disjoint sets over the integers 0..n-1 (union-find with path halving), used to label
/// connected components of faces, fans around a vertex and clusters of merged vertices.
#include <vector>

namespace skinbot::mesh {

/// Disjoint sets of 0..n-1. The representative of a set is always its smallest element, so
/// results do not depend on the order of the unions (deterministic component labels).
class UnionFind {
 public:
  /// n >= 0 singletons {0}, {1}, ..., {n-1}.
  explicit UnionFind(int n);

  /// The smallest element of x's set (0 <= x < size()). Halves the path it walks.
  int find(int x);
  /// Joins the sets of a and b (0 <= a, b < size()); returns false when they were one set.
  bool unite(int a, int b);
  /// Number of elements n.
  [[nodiscard]] int size() const { return static_cast<int>(parent_.size()); }

 private:
  std::vector<int> parent_;
};

}  // namespace skinbot::mesh
