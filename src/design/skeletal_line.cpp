#include "design/skeletal_line.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <limits>
#include <set>

#include "core/error.h"
#include "mesh/mesh_distance.h"
#include "mesh/remesh.h"

namespace skinbot::design {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// A tree over the skeleton nodes with sorted adjacency (deterministic traversals).
struct Tree {
  std::vector<std::vector<int>> adj;
  explicit Tree(int n) : adj(static_cast<size_t>(n)) {}
  [[nodiscard]] int size() const { return static_cast<int>(adj.size()); }
  [[nodiscard]] int degree(int i) const {
    return static_cast<int>(adj[static_cast<size_t>(i)].size());
  }

  /// BFS parents from `root` (parent[root] = -1; unreachable nodes -2).
  [[nodiscard]] std::vector<int> parents(int root) const {
    std::vector<int> par(adj.size(), -2);
    std::deque<int> q{root};
    par[static_cast<size_t>(root)] = -1;
    while (!q.empty()) {
      const int u = q.front();
      q.pop_front();
      for (int v : adj[static_cast<size_t>(u)])
        if (par[static_cast<size_t>(v)] == -2) {
          par[static_cast<size_t>(v)] = u;
          q.push_back(v);
        }
    }
    return par;
  }
  /// Node path from a to b (inclusive).
  [[nodiscard]] std::vector<int> path(int a, int b) const {
    const std::vector<int> par = parents(b);
    std::vector<int> p;
    for (int u = a; u >= 0; u = par[static_cast<size_t>(u)]) p.push_back(u);
    if (p.back() != b) throwInternal("skeletal line: nodes are not connected");
    return p;
  }
};

std::string fmt(const Vec3& p) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.3f, %.3f, %.3f)", p.x(), p.y(), p.z());
  return b;
}

SkeletalBranch makeBranch(const std::string& label, const std::vector<int>& nodes, const MatX3& V,
                          const VecX& r) {
  SkeletalBranch b;
  b.label = label;
  b.nodes = nodes;
  b.points.resize(static_cast<int>(nodes.size()), 3);
  b.radius_m.resize(static_cast<int>(nodes.size()));
  for (size_t i = 0; i < nodes.size(); ++i) {
    b.points.row(static_cast<int>(i)) = V.row(nodes[i]);
    b.radius_m[static_cast<int>(i)] = r[nodes[i]];
  }
  return b;
}

}  // namespace

double SkeletalBranch::length() const {
  double l = 0;
  for (int i = 1; i < size(); ++i) l += (points.row(i) - points.row(i - 1)).norm();
  return l;
}

SkeletalLine labelSkeletalLine(const mesh::CurveSkeleton& sk, const VecX& radius,
                               const TriMesh& body, const SkeletalLineOptions& opt) {
  const int n = static_cast<int>(sk.nodes.rows());
  if (n < 5)
    throwBadInput("skeletal line: the curve skeleton has only " + std::to_string(n) +
                  " nodes (is the body mesh too coarse?)");
  if (radius.size() != n) throwInternal("labelSkeletalLine: radius_m size differs from nodes");
  SkeletalLine out;
  out.nodes = sk.nodes;
  out.radius_m = radius;

  // Spanning tree by BFS from node 0 over sorted adjacency: cuts cycles deterministically.
  std::vector<std::set<int>> nb(static_cast<size_t>(n));
  for (int e = 0; e < sk.edges.rows(); ++e) {
    const int a = sk.edges(e, 0), b = sk.edges(e, 1);
    if (a == b) continue;
    nb[static_cast<size_t>(a)].insert(b);
    nb[static_cast<size_t>(b)].insert(a);
  }
  Tree tree(n);
  std::vector<char> seen(static_cast<size_t>(n), 0);
  std::vector<std::array<int, 2>> kept;
  for (int s = 0; s < n; ++s) {
    if (seen[static_cast<size_t>(s)]) continue;
    if (s > 0)
      throwBadInput(
          "skeletal line: the curve skeleton falls apart into pieces "
          "(is the body mesh one closed surface?)");
    std::deque<int> q{s};
    seen[static_cast<size_t>(s)] = 1;
    while (!q.empty()) {
      const int u = q.front();
      q.pop_front();
      for (int v : nb[static_cast<size_t>(u)])
        if (!seen[static_cast<size_t>(v)]) {
          seen[static_cast<size_t>(v)] = 1;
          tree.adj[static_cast<size_t>(u)].push_back(v);
          tree.adj[static_cast<size_t>(v)].push_back(u);
          kept.push_back({u, v});
          q.push_back(v);
        }
    }
  }
  for (auto& a : tree.adj) std::sort(a.begin(), a.end());
  out.edges.resize(static_cast<int>(kept.size()), 2);
  for (size_t e = 0; e < kept.size(); ++e)
    out.edges.row(static_cast<int>(e)) << kept[e][0], kept[e][1];

  // Ground-reaching tips.
  const double height = body.V.col(2).maxCoeff() - std::max(0.0, body.V.col(2).minCoeff());
  const double length = body.V.col(0).maxCoeff() - body.V.col(0).minCoeff();
  const double ground_tol = opt.ground_tolerance_fraction * height;
  std::vector<int> tips;
  for (int i = 0; i < n; ++i)
    if (tree.degree(i) == 1 && sk.nodes(i, 2) - radius[i] < ground_tol) tips.push_back(i);
  auto listTips = [&](const std::vector<int>& t) {
    std::string s;
    for (int i : t) s += (s.empty() ? "" : ", ") + fmt(sk.nodes.row(i));
    return s.empty() ? std::string("none") : s;
  };
  if (tips.size() < 4)
    throwBadInput("skeletal line: found " + std::to_string(tips.size()) +
                  " branch tip(s) reaching the ground (" + listTips(tips) +
                  " m), expected four limbs; branch tips whose lowest point is within " +
                  std::to_string(ground_tol) + " m of z = 0 count as feet");
  double xmin = std::numeric_limits<double>::max(), xmax = -xmin;
  for (int i : tips) {
    xmin = std::min(xmin, sk.nodes(i, 0));
    xmax = std::max(xmax, sk.nodes(i, 0));
  }
  const double xmid = 0.5 * (xmin + xmax);
  std::array<int, 4> limb_tip{-1, -1, -1, -1};
  for (int i : tips) {
    const int q = (sk.nodes(i, 0) < xmid ? 2 : 0) + (sk.nodes(i, 1) < 0 ? 1 : 0);
    auto& slot = limb_tip[static_cast<size_t>(q)];
    const double low = sk.nodes(i, 2) - radius[i];
    if (slot < 0 || low < sk.nodes(slot, 2) - radius[slot]) slot = i;
  }
  for (int q = 0; q < 4; ++q)
    if (limb_tip[static_cast<size_t>(q)] < 0)
      throwBadInput(std::string("skeletal line: no ground-reaching limb on the ") + kLegNames[q] +
                    " side; ground-reaching tips found: " + listTips(tips) +
                    " m (front/rear split at x = " + std::to_string(xmid) + " m)");

  // Longest path length (m) from u into the subtree entered through its neighbour v.
  auto reach = [&](int u, int v) {
    double best = 0;
    std::vector<std::pair<int, int>> stack{{v, u}};
    std::vector<double> dist_to(static_cast<size_t>(n), 0.0);
    dist_to[static_cast<size_t>(v)] = (sk.nodes.row(v) - sk.nodes.row(u)).norm();
    while (!stack.empty()) {
      const auto [x, from] = stack.back();
      stack.pop_back();
      best = std::max(best, dist_to[static_cast<size_t>(x)]);
      for (int y : tree.adj[static_cast<size_t>(x)])
        if (y != from) {
          dist_to[static_cast<size_t>(y)] =
              dist_to[static_cast<size_t>(x)] + (sk.nodes.row(y) - sk.nodes.row(x)).norm();
          stack.emplace_back(y, x);
        }
    }
    return best;
  };
  const double side_branch_min = opt.min_end_branch_fraction * length;

  // Junction of each limb: the first node, walking from its tip, on the subtree spanned
  // by the other three tips.
  std::array<int, 4> junction{};
  std::vector<char> on_limb(static_cast<size_t>(n), 0);
  for (int q = 0; q < 4; ++q) {
    std::vector<char> core(static_cast<size_t>(n), 0);
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        if (a == q || b == q) continue;
        for (int u : tree.path(limb_tip[static_cast<size_t>(a)], limb_tip[static_cast<size_t>(b)]))
          core[static_cast<size_t>(u)] = 1;
      }
    const int other = limb_tip[static_cast<size_t>((q + 1) % 4)];
    std::vector<int> p = tree.path(limb_tip[static_cast<size_t>(q)], other);
    size_t k = 0;
    while (k < p.size() && !core[static_cast<size_t>(p[k])]) ++k;
    // A side branch longer than a head/tail would be (not a twig) ends the limb earlier:
    // the limb then joins the torso there, and that branch stays reachable from the axis.
    for (size_t j = 1; j < k; ++j) {
      const int u = p[j];
      if (tree.degree(u) < 3) continue;
      bool significant = false;
      for (int v : tree.adj[static_cast<size_t>(u)])
        if (v != p[j - 1] && v != p[j + 1] && reach(u, v) > side_branch_min) significant = true;
      if (significant) {
        k = j;
        break;
      }
    }
    junction[static_cast<size_t>(q)] = p[k];
    std::vector<int> branch(p.begin(), p.begin() + static_cast<long>(k) + 1);
    std::reverse(branch.begin(), branch.end());  // junction -> tip
    for (size_t j = 1; j < branch.size(); ++j) on_limb[static_cast<size_t>(branch[j])] = 1;
    out.limbs[static_cast<size_t>(q)] = makeBranch(kLegNames[q], branch, sk.nodes, radius);
  }

  // Torso axis between the rear-most and front-most junctions.
  int jf = junction[0], jr = junction[0];
  for (int j : junction) {
    if (sk.nodes(j, 0) > sk.nodes(jf, 0)) jf = j;
    if (sk.nodes(j, 0) < sk.nodes(jr, 0)) jr = j;
  }
  const std::vector<int> axis = tree.path(jr, jf);
  out.torso = makeBranch("torso", axis, sk.nodes, radius);
  std::vector<char> blocked = on_limb;
  for (int u : axis) blocked[static_cast<size_t>(u)] = 1;

  // Head / tail: the most forward (backward) leaf reachable from the torso axis without
  // crossing it or a limb, beyond the axis' front (rear) end; the branch runs from the
  // axis node it leaves from to that leaf.
  auto endBranch = [&](double sign, const char* label) -> std::optional<SkeletalBranch> {
    std::vector<int> par(static_cast<size_t>(n), -2);
    std::deque<int> q;
    for (int u : axis) {
      par[static_cast<size_t>(u)] = -1;
      q.push_back(u);
    }
    const double end_x = sign > 0 ? sk.nodes(jf, 0) : sk.nodes(jr, 0);
    int best = -1;
    while (!q.empty()) {
      const int u = q.front();
      q.pop_front();
      if (par[static_cast<size_t>(u)] >= 0 && tree.degree(u) == 1 &&
          sign * (sk.nodes(u, 0) - end_x) > 0 &&
          (best < 0 || sign * sk.nodes(u, 0) > sign * sk.nodes(best, 0)))
        best = u;
      for (int v : tree.adj[static_cast<size_t>(u)])
        if (par[static_cast<size_t>(v)] == -2 && !blocked[static_cast<size_t>(v)]) {
          par[static_cast<size_t>(v)] = u;
          q.push_back(v);
        }
    }
    if (best < 0) return std::nullopt;
    std::vector<int> p;
    int u = best;
    for (; par[static_cast<size_t>(u)] >= 0; u = par[static_cast<size_t>(u)]) p.push_back(u);
    p.push_back(u);  // the axis node
    std::reverse(p.begin(), p.end());
    SkeletalBranch br = makeBranch(label, p, sk.nodes, radius);
    if (br.length() < opt.min_end_branch_fraction * length) return std::nullopt;
    return br;
  };
  out.head = endBranch(1.0, "head");
  out.tail = endBranch(-1.0, "tail");
  return out;
}

SkeletalLine extractSkeletalLine(const TriMesh& body, const SkeletalLineOptions& opt) {
  if (opt.remesh_faces < 1000) throwBadInput("extractSkeletalLine: remesh_faces must be >= 1000");
  if (!(opt.ground_tolerance_fraction > 0 && opt.ground_tolerance_fraction < 0.5))
    throwBadInput("extractSkeletalLine: ground_tolerance_fraction must be in (0, 0.5)");
  const auto t0 = Clock::now();
  const TriMesh remeshed = mesh::remeshToFaceCount(body, opt.remesh_faces);
  const auto t1 = Clock::now();
  const mesh::CurveSkeleton sk = mesh::meanCurvatureSkeleton(remeshed, opt.contraction);
  const auto t2 = Clock::now();
  const mesh::MeshDistance dist(body);
  // The flow ran on the remeshed copy: in parts thinner than the remeshing's deviation a
  // node can end up just outside the input surface. Move such a node along its edge to
  // the deepest neighbour, to the first inside point (tenths of the edge).
  mesh::CurveSkeleton moved = sk;
  std::vector<std::vector<int>> nb(static_cast<size_t>(sk.nodes.rows()));
  for (int e = 0; e < sk.edges.rows(); ++e) {
    nb[static_cast<size_t>(sk.edges(e, 0))].push_back(sk.edges(e, 1));
    nb[static_cast<size_t>(sk.edges(e, 1))].push_back(sk.edges(e, 0));
  }
  for (int pass = 0; pass < 8; ++pass) {
    bool all_inside = true;
    for (int i = 0; i < moved.nodes.rows(); ++i) {
      const Vec3 p = moved.nodes.row(i).transpose();
      if (dist.inside(p)) continue;
      int deepest = -1;
      double best = 0;
      for (int j : nb[static_cast<size_t>(i)]) {
        const double d = -dist.signedDistance(moved.nodes.row(j).transpose());
        if (d > best) best = d, deepest = j;
      }
      all_inside = false;
      if (deepest < 0) continue;  // retried after its neighbours moved
      const Vec3 q = moved.nodes.row(deepest).transpose();
      for (int k = 1; k <= 10; ++k)
        if (const Vec3 x = p + 0.1 * k * (q - p); dist.inside(x)) {
          moved.nodes.row(i) = x.transpose();
          break;
        }
    }
    if (all_inside) break;
  }
  VecX r(moved.nodes.rows());
  for (int i = 0; i < moved.nodes.rows(); ++i) r[i] = dist.distance(moved.nodes.row(i).transpose());
  SkeletalLine out = labelSkeletalLine(moved, r, body, opt);
  const auto t3 = Clock::now();
  out.remeshed_faces = remeshed.numFaces();
  out.timings = {seconds(t0, t1), seconds(t1, t2), seconds(t2, t3)};
  return out;
}

}  // namespace skinbot::design
