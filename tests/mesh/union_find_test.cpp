// Disjoint sets (mesh/union_find.h): the sets equal the connected components of the united
// pairs (checked against a flood fill), and the representative is the smallest element
// whatever the order of the unions.
#include "mesh/union_find.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "core/error.h"

using namespace skinbot;

namespace {

/// Smallest element of each element's component (depth-first search over the pairs).
std::vector<int> componentMinima(int n, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<std::vector<int>> adj(static_cast<size_t>(n));
  for (const auto& [a, b] : pairs) {
    adj[static_cast<size_t>(a)].push_back(b);
    adj[static_cast<size_t>(b)].push_back(a);
  }
  std::vector<int> label(static_cast<size_t>(n), -1);
  for (int s = 0; s < n; ++s) {  // ascending: the seed is its component's minimum
    if (label[static_cast<size_t>(s)] >= 0) continue;
    std::vector<int> stack = {s};
    label[static_cast<size_t>(s)] = s;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (const int w : adj[static_cast<size_t>(v)])
        if (label[static_cast<size_t>(w)] < 0)
          label[static_cast<size_t>(w)] = s, stack.push_back(w);
    }
  }
  return label;
}

}  // namespace

TEST(UnionFind, SetsAreTheComponentsWithTheSmallestElementAsRoot) {
  constexpr int n = 2000;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<std::pair<int, int>> pairs;
  for (int k = 0; k < 1500; ++k) pairs.emplace_back(pick(rng), pick(rng));
  const std::vector<int> expect = componentMinima(n, pairs);
  for (int order = 0; order < 2; ++order) {
    if (order == 1) std::shuffle(pairs.begin(), pairs.end(), rng);
    mesh::UnionFind uf(n);
    int joins = 0;
    for (const auto& [a, b] : pairs) joins += uf.unite(a, b);
    int sets = 0;
    for (int v = 0; v < n; ++v) {
      EXPECT_EQ(uf.find(v), expect[static_cast<size_t>(v)]) << "element " << v;
      sets += uf.find(v) == v;
    }
    EXPECT_EQ(sets, n - joins);  // every successful union removes one set
    EXPECT_GT(joins, 500);
    EXPECT_LT(sets, n - 500);
  }
}

TEST(UnionFind, UniteReportsWhetherItJoined) {
  mesh::UnionFind uf(4);
  EXPECT_EQ(uf.size(), 4);
  EXPECT_TRUE(uf.unite(3, 2));
  EXPECT_FALSE(uf.unite(2, 3));
  EXPECT_TRUE(uf.unite(1, 3));
  EXPECT_EQ(uf.find(3), 1);
  EXPECT_EQ(uf.find(0), 0);
  EXPECT_THROW(mesh::UnionFind(-1), Error);
}
