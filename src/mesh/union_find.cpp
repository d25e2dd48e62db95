#include "mesh/union_find.h"

#include <algorithm>
#include <numeric>

#include "core/error.h"

namespace skinbot::mesh {

UnionFind::UnionFind(int n) {
  if (n < 0) throwBadInput("UnionFind: negative size " + std::to_string(n));
  parent_.resize(static_cast<size_t>(n));
  std::iota(parent_.begin(), parent_.end(), 0);
}

int UnionFind::find(int x) {
  while (parent_[static_cast<size_t>(x)] != x) {
    const int up = parent_[static_cast<size_t>(parent_[static_cast<size_t>(x)])];
    parent_[static_cast<size_t>(x)] = up;
    x = up;
  }
  return x;
}

bool UnionFind::unite(int a, int b) {
  a = find(a);
  b = find(b);
  if (a == b) return false;
  parent_[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  return true;
}

}  // namespace skinbot::mesh
