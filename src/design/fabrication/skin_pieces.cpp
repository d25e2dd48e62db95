#include "design/fabrication/skin_pieces.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "core/error.h"
#include "design/glue_vertices.h"
#include "mesh/signed_volume.h"

namespace skinbot::design::fabrication {
namespace {

/// Outer surface connectivity: for every face its three edge neighbours.
struct SurfaceGraph {
  MatX3i face_neighbour;  ///< #F by 3: across edge (F(f,k), F(f,k+1)), -1 if none
  std::vector<std::vector<int>> vertex_faces;  ///< per outer vertex, incident faces (ascending)
};

SurfaceGraph buildGraph(const MatX3i& F, int n) {
  SurfaceGraph g;
  g.face_neighbour = MatX3i::Constant(F.rows(), 3, -1);
  g.vertex_faces.assign(static_cast<size_t>(n), {});
  std::map<std::pair<int, int>, std::pair<int, int>> edge;  // directed edge -> (face, slot)
  for (int f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      edge[{F(f, k), F(f, (k + 1) % 3)}] = {f, k};
      g.vertex_faces[static_cast<size_t>(F(f, k))].push_back(f);
    }
  for (const auto& [e, fs] : edge) {
    const auto it = edge.find({e.second, e.first});
    if (it != edge.end()) g.face_neighbour(fs.first, fs.second) = it->second.first;
  }
  return g;
}

/// Pieces' groups before splitting the torso: leg index (0..) or kTorso.
constexpr int kTorso = -1;

/// Moves faces of piece p at vertex v that are not in its largest fan component.
/// Returns the number of faces moved.
int fixPinch(int v, std::vector<int>& piece, const MatX3i& F, const SurfaceGraph& g) {
  const std::vector<int>& around = g.vertex_faces[static_cast<size_t>(v)];
  std::map<int, std::vector<int>> by_piece;
  for (const int f : around) by_piece[piece[static_cast<size_t>(f)]].push_back(f);
  int moved = 0;
  for (const auto& [p, faces] : by_piece) {
    // Fan components: faces around v linked across edges incident to v.
    std::map<int, int> comp;
    int ncomp = 0;
    for (const int seed : faces) {
      if (comp.count(seed)) continue;
      std::vector<int> stack = {seed};
      comp[seed] = ncomp;
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        for (int k = 0; k < 3; ++k) {
          if (F(f, k) != v && F(f, (k + 1) % 3) != v) continue;  // edge not incident to v
          const int nb = g.face_neighbour(f, k);
          if (nb < 0 || piece[static_cast<size_t>(nb)] != p || comp.count(nb)) continue;
          comp[nb] = ncomp;
          stack.push_back(nb);
        }
      }
      ++ncomp;
    }
    if (ncomp <= 1) continue;
    std::vector<int> size(static_cast<size_t>(ncomp), 0);
    for (const auto& [f, c] : comp) size[static_cast<size_t>(c)]++;
    const int keep = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
    // Target: the most frequent other piece around v (ties: lowest index).
    int target = -1, best = -1;
    for (const auto& [q, qf] : by_piece)
      if (q != p && static_cast<int>(qf.size()) > best)
        best = static_cast<int>(qf.size()), target = q;
    if (target < 0) continue;
    for (const auto& [f, c] : comp)
      if (c != keep) piece[static_cast<size_t>(f)] = target, ++moved;
    return moved;  // the fan changed: re-examine from scratch
  }
  return moved;
}

/// Keeps each piece's largest edge-connected patch; smaller patches join the neighbour
/// piece they share most edges with. Returns the number of faces moved.
int mergeIslands(std::vector<int>& piece, int npieces, const SurfaceGraph& g) {
  const int nf = static_cast<int>(piece.size());
  std::vector<int> comp(static_cast<size_t>(nf), -1);
  std::vector<std::vector<int>> comps;
  for (int s = 0; s < nf; ++s) {
    if (comp[static_cast<size_t>(s)] >= 0) continue;
    const int id = static_cast<int>(comps.size());
    comps.push_back({s});
    comp[static_cast<size_t>(s)] = id;
    for (size_t k = 0; k < comps.back().size(); ++k) {
      const int f = comps.back()[k];
      for (int e = 0; e < 3; ++e) {
        const int nb = g.face_neighbour(f, e);
        if (nb < 0 || comp[static_cast<size_t>(nb)] >= 0 ||
            piece[static_cast<size_t>(nb)] != piece[static_cast<size_t>(f)])
          continue;
        comp[static_cast<size_t>(nb)] = id;
        comps.back().push_back(nb);
      }
    }
  }
  std::vector<int> largest(static_cast<size_t>(npieces), -1);
  for (size_t c = 0; c < comps.size(); ++c) {
    const int p = piece[static_cast<size_t>(comps[c][0])];
    const int cur = largest[static_cast<size_t>(p)];
    if (cur < 0 || comps[c].size() > comps[static_cast<size_t>(cur)].size())
      largest[static_cast<size_t>(p)] = static_cast<int>(c);
  }
  int moved = 0;
  for (size_t c = 0; c < comps.size(); ++c) {
    const int p = piece[static_cast<size_t>(comps[c][0])];
    if (largest[static_cast<size_t>(p)] == static_cast<int>(c)) continue;
    std::map<int, int> shared;
    for (const int f : comps[c])
      for (int e = 0; e < 3; ++e) {
        const int nb = g.face_neighbour(f, e);
        if (nb >= 0 && piece[static_cast<size_t>(nb)] != p)
          shared[piece[static_cast<size_t>(nb)]]++;
      }
    int target = -1, best = 0;
    for (const auto& [q, cnt] : shared)
      if (cnt > best) best = cnt, target = q;
    if (target < 0) continue;
    for (const int f : comps[c]) piece[static_cast<size_t>(f)] = target;
    moved += static_cast<int>(comps[c].size());
  }
  return moved;
}

/// Seam smoothing: a face with two or three edges on one other piece (a spike of its piece
/// or a notch into the neighbour) joins that piece. Each move shortens the seams by at
/// least one edge, so repeated passes end. Returns the number of faces moved.
int smoothSeams(std::vector<int>& piece, const SurfaceGraph& g) {
  int moved = 0;
  for (size_t f = 0; f < piece.size(); ++f) {
    std::map<int, int> across;
    int boundary = 0;
    for (int e = 0; e < 3; ++e) {
      const int nb = g.face_neighbour(static_cast<int>(f), e);
      if (nb >= 0 && piece[static_cast<size_t>(nb)] != piece[f])
        ++boundary, across[piece[static_cast<size_t>(nb)]]++;
    }
    if (boundary < 2) continue;
    int target = -1, best = 0;
    for (const auto& [q, c] : across)
      if (c > best) best = c, target = q;
    if (best < 2) continue;  // edges to different pieces: moving would not shorten the seams
    piece[f] = target;
    ++moved;
  }
  return moved;
}

}  // namespace

std::vector<SkinPiece> splitSkinPieces(const SkinShell& shell, const RobotSpec& robot,
                                       const SkinPieceOptions& opt) {
  if (!(opt.hip_cut_margin_m >= 0))
    throwBadInput("SkinPieceOptions.hip_cut_margin_m must be >= 0 m, got " +
                  std::to_string(opt.hip_cut_margin_m));
  if (opt.max_fix_rounds <= 0) throwBadInput("SkinPieceOptions.max_fix_rounds must be > 0");
  if (!(opt.scan_start_fraction > 0 && opt.scan_start_fraction <= 1) ||
      !(opt.merge_radius_factor > 1))
    throwBadInput(
        "SkinPieceOptions: scan_start_fraction must be in (0, 1] and "
        "merge_radius_factor > 1");
  const MatX3i& F = shell.outer_faces;
  const MatX3& V = shell.tets.V;
  const int n = shell.surface_vertices, nf = static_cast<int>(F.rows());
  if (nf == 0 || shell.tet_outer_face.size() != shell.tets.numTets())
    throwBadInput("splitSkinPieces: the skin shell has no outer faces or no prism columns");

  // ---- groups: legs by name in robot order, torso (with head and tail) ----
  std::vector<std::string> legs;
  std::vector<int> group_of_link(robot.links.size(), kTorso);
  std::vector<int> first_link;  // per leg: its link at the hip
  bool has_torso = false;
  for (size_t l = 0; l < robot.links.size(); ++l) {
    const SkeletonLink& link = robot.links[l];
    if (link.kind == "torso") has_torso = true;
    if (link.kind != "leg") continue;
    auto it = std::find(legs.begin(), legs.end(), link.leg);
    if (it == legs.end()) {
      legs.push_back(link.leg);
      first_link.push_back(static_cast<int>(l));
      it = legs.end() - 1;
    }
    const int g = static_cast<int>(it - legs.begin());
    group_of_link[l] = g;
    if (link.leg_link_index <
        robot.links[static_cast<size_t>(first_link[static_cast<size_t>(g)])].leg_link_index)
      first_link[static_cast<size_t>(g)] = static_cast<int>(l);
  }
  if (!has_torso || legs.empty())
    throwBadInput("splitSkinPieces: robot '" + robot.name +
                  "' needs a torso link and leg links to cut the skin into pieces");

  MatX3 C(nf, 3);
  for (int f = 0; f < nf; ++f) C.row(f) = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
  const VecXi nearest = nearestLinkPerVertex(C, robot);
  const SurfaceGraph graph = buildGraph(F, n);

  std::vector<int> group(static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f)
    group[static_cast<size_t>(f)] = group_of_link[static_cast<size_t>(nearest[f])];

  // ---- hip cuts: a plane perpendicular to each leg's first link ----
  // Scanning planes from the first link's far end towards the hip, the section loop around
  // the link (the crossing faces' component nearest the axis) stays a limb section until
  // it merges with the body; the cut lies hip_cut_margin_m beyond the first merged plane.
  const int nlegs = static_cast<int>(legs.size());
  double mean_edge = 0;
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) mean_edge += (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm();
  mean_edge /= 3.0 * nf;
  for (int g = 0; g < nlegs; ++g) {
    // The leg's links from the hip out.
    std::vector<int> chain;
    for (size_t l = 0; l < robot.links.size(); ++l)
      if (group_of_link[l] == g) chain.push_back(static_cast<int>(l));
    std::sort(chain.begin(), chain.end(), [&](int x, int y) {
      return robot.links[static_cast<size_t>(x)].leg_link_index <
             robot.links[static_cast<size_t>(y)].leg_link_index;
    });
    VecX s_lo(nf), s_hi(nf), s_c(nf), rho(nf);
    double s_cut = 0;
    auto eligible = [&](int f) {
      const int gf = group[static_cast<size_t>(f)];
      return gf == g || gf == kTorso;
    };
    for (size_t ci = 0; ci < chain.size(); ++ci) {
      const SkeletonLink& l0 = robot.links[static_cast<size_t>(chain[ci])];
      const Vec3 hip = l0.p_WJ, d = l0.direction_W.normalized();
      const double s_end = l0.start_offset_m + l0.length_m;
      for (int f = 0; f < nf; ++f) {
        s_lo[f] = std::numeric_limits<double>::infinity();
        s_hi[f] = -s_lo[f];
        for (int k = 0; k < 3; ++k) {
          const double sv = (V.row(F(f, k)).transpose() - hip).dot(d);
          s_lo[f] = std::min(s_lo[f], sv);
          s_hi[f] = std::max(s_hi[f], sv);
        }
        const Vec3 r = C.row(f).transpose() - hip;
        s_c[f] = r.dot(d);
        rho[f] = (r - s_c[f] * d).norm();
      }
      double r_ref = -1;
      s_cut = 0;
      const double step = 0.25 * mean_edge;
      std::vector<int> mark(static_cast<size_t>(nf), -1);
      int stamp = 0;
      for (double sk = opt.scan_start_fraction * s_end; sk > 0; sk -= step, ++stamp) {
        int seed = -1;
        for (int f = 0; f < nf; ++f)
          if (eligible(f) && s_lo[f] <= sk && s_hi[f] > sk && (seed < 0 || rho[f] < rho[seed]))
            seed = f;
        if (seed < 0) continue;
        double max_rho = 0;
        std::vector<int> stack = {seed};
        mark[static_cast<size_t>(seed)] = stamp;
        while (!stack.empty()) {
          const int f = stack.back();
          stack.pop_back();
          max_rho = std::max(max_rho, rho[f]);
          for (int e = 0; e < 3; ++e) {
            const int nb = graph.face_neighbour(f, e);
            if (nb < 0 || mark[static_cast<size_t>(nb)] == stamp || !eligible(nb) ||
                !(s_lo[nb] <= sk && s_hi[nb] > sk))
              continue;
            mark[static_cast<size_t>(nb)] = stamp;
            stack.push_back(nb);
          }
        }
        if (r_ref < 0) {
          r_ref = max_rho;
          // Still inside the body (a short hip link): the section is no limb; try the next link.
          if (r_ref > opt.limb_radius_factor * l0.width_m && ci + 1 < chain.size()) break;
        }
        if (max_rho > opt.merge_radius_factor * r_ref) {
          s_cut = std::min(sk + opt.hip_cut_margin_m, opt.scan_start_fraction * s_end);
          break;
        }
      }
      if (r_ref >= 0 && r_ref > opt.limb_radius_factor * l0.width_m && ci + 1 < chain.size())
        continue;
      break;
    }
    // The leg: the patch beyond the plane connected to the leg's own faces farthest out.
    int seed = -1;
    for (int f = 0; f < nf; ++f)
      if (group[static_cast<size_t>(f)] == g && (seed < 0 || s_c[f] > s_c[seed])) seed = f;
    std::vector<bool> in_leg(static_cast<size_t>(nf), false);
    if (seed >= 0) {
      std::vector<int> stack = {seed};
      in_leg[static_cast<size_t>(seed)] = true;
      while (!stack.empty()) {
        const int f = stack.back();
        stack.pop_back();
        for (int e = 0; e < 3; ++e) {
          const int nb = graph.face_neighbour(f, e);
          if (nb < 0 || in_leg[static_cast<size_t>(nb)] || !eligible(nb) || s_c[nb] <= s_cut)
            continue;
          in_leg[static_cast<size_t>(nb)] = true;
          stack.push_back(nb);
        }
      }
    }
    for (int f = 0; f < nf; ++f) {
      if (in_leg[static_cast<size_t>(f)])
        group[static_cast<size_t>(f)] = g;
      else if (group[static_cast<size_t>(f)] == g)
        group[static_cast<size_t>(f)] = kTorso;
    }
  }

  // ---- torso halves ----
  const int axis = opt.torso_split == TorsoSplit::kFrontRear ? 0 : 1;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const SkeletonLink& l : robot.links)
    if (l.kind == "torso") {
      lo = std::min({lo, l.startW()[axis], l.endW()[axis]});
      hi = std::max({hi, l.startW()[axis], l.endW()[axis]});
    }
  const double centre = 0.5 * (lo + hi);
  const int torso_a = nlegs, torso_b = nlegs + 1;  // front/left, rear/right
  std::vector<int> piece(static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) {
    const int g = group[static_cast<size_t>(f)];
    if (g != kTorso) {
      piece[static_cast<size_t>(f)] = g;
      continue;
    }
    const SkeletonLink& link = robot.links[static_cast<size_t>(nearest[f])];
    // Head and tail skin follow their link's side, so they stay whole.
    const double x = link.kind == "head" || link.kind == "tail" ? link.midW()[axis] : C(f, axis);
    piece[static_cast<size_t>(f)] = x >= centre ? torso_a : torso_b;
  }
  const int npieces = nlegs + 2;
  std::vector<int> initial = piece;

  // ---- clean-up: one patch per piece, no pinched vertices ----
  bool clean = false;
  for (int round = 0; round < opt.max_fix_rounds && !clean; ++round) {
    int moved = mergeIslands(piece, npieces, graph) + smoothSeams(piece, graph);
    for (int v = 0; v < n; ++v) moved += fixPinch(v, piece, F, graph);
    clean = moved == 0;
  }
  if (!clean)
    throwNumerical("splitSkinPieces: pieces still have pinched vertices or islands after " +
                   std::to_string(opt.max_fix_rounds) + " rounds");

  // ---- pieces ----
  std::vector<SkinPiece> pieces(static_cast<size_t>(npieces));
  for (int p = 0; p < npieces; ++p) {
    SkinPiece& sp = pieces[static_cast<size_t>(p)];
    if (p < nlegs) {
      sp.name = legs[static_cast<size_t>(p)];
      sp.kind = "leg";
    } else {
      sp.kind = "torso";
      const bool a = p == torso_a;
      sp.name = opt.torso_split == TorsoSplit::kFrontRear ? (a ? "torso_front" : "torso_rear")
                                                          : (a ? "torso_left" : "torso_right");
    }
  }
  for (int f = 0; f < nf; ++f) {
    SkinPiece& sp = pieces[static_cast<size_t>(piece[static_cast<size_t>(f)])];
    sp.outer_faces.push_back(f);
    if (piece[static_cast<size_t>(f)] != initial[static_cast<size_t>(f)]) sp.moved_columns++;
  }
  for (int f = 0; f < nf; ++f) {
    std::vector<int>& links = pieces[static_cast<size_t>(piece[static_cast<size_t>(f)])].links;
    if (std::find(links.begin(), links.end(), nearest[f]) == links.end())
      links.push_back(nearest[f]);
  }
  const int nt = shell.tets.numTets();
  std::vector<int> tet_piece(static_cast<size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    tet_piece[static_cast<size_t>(t)] = piece[static_cast<size_t>(shell.tet_outer_face[t])];
    pieces[static_cast<size_t>(tet_piece[static_cast<size_t>(t)])].tets.push_back(t);
  }

  // Tet faces (outward from their tet), sorted by vertex set: unmatched = shell surface,
  // matched across pieces = cut.
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  struct TetFace {
    std::array<int, 3> key, tri;
    int tet;
  };
  std::vector<TetFace> faces;
  faces.reserve(static_cast<size_t>(4 * nt));
  for (int t = 0; t < nt; ++t)
    for (const auto& lf : kFace) {
      TetFace tf;
      tf.tri = {shell.tets.T(t, lf[0]), shell.tets.T(t, lf[1]), shell.tets.T(t, lf[2])};
      tf.key = tf.tri;
      std::sort(tf.key.begin(), tf.key.end());
      tf.tet = t;
      faces.push_back(tf);
    }
  std::sort(faces.begin(), faces.end(), [](const TetFace& a, const TetFace& b) {
    return a.key != b.key ? a.key < b.key : a.tet < b.tet;
  });
  std::vector<std::vector<std::array<int, 3>>> piece_tris(static_cast<size_t>(npieces));
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && faces[j].key == faces[i].key) ++j;
    if (j - i > 2)
      throwInternal("splitSkinPieces: a tet face is shared by " + std::to_string(j - i) + " tets");
    if (j - i == 1) {
      piece_tris[static_cast<size_t>(tet_piece[static_cast<size_t>(faces[i].tet)])].push_back(
          faces[i].tri);
    } else {
      const int pa = tet_piece[static_cast<size_t>(faces[i].tet)];
      const int pb = tet_piece[static_cast<size_t>(faces[i + 1].tet)];
      if (pa != pb) {
        piece_tris[static_cast<size_t>(pa)].push_back(faces[i].tri);
        piece_tris[static_cast<size_t>(pb)].push_back(faces[i + 1].tri);
      }
    }
    i = j;
  }

  for (int p = 0; p < npieces; ++p) {
    SkinPiece& sp = pieces[static_cast<size_t>(p)];
    if (sp.tets.empty()) throwNumerical("splitSkinPieces: piece '" + sp.name + "' got no skin");
    std::sort(sp.links.begin(), sp.links.end());
    auto& tris = piece_tris[static_cast<size_t>(p)];
    std::sort(tris.begin(), tris.end());
    std::vector<int> used;
    for (const auto& t : tris) used.insert(used.end(), t.begin(), t.end());
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    std::map<int, int> local;
    sp.surface.V.resize(static_cast<Eigen::Index>(used.size()), 3);
    sp.surface_vertex.resize(static_cast<Eigen::Index>(used.size()));
    for (size_t k = 0; k < used.size(); ++k) {
      local[used[k]] = static_cast<int>(k);
      sp.surface.V.row(static_cast<Eigen::Index>(k)) = V.row(used[k]);
      sp.surface_vertex[static_cast<Eigen::Index>(k)] = used[k];
    }
    sp.surface.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
    sp.surface_face_kind.resize(static_cast<Eigen::Index>(tris.size()));
    for (size_t k = 0; k < tris.size(); ++k) {
      int layer_min = shell.layers, layer_max = 0;
      for (int c = 0; c < 3; ++c) {
        sp.surface.F(static_cast<Eigen::Index>(k), c) = local.at(tris[k][static_cast<size_t>(c)]);
        layer_min = std::min(layer_min, shell.vertex_layer[tris[k][static_cast<size_t>(c)]]);
        layer_max = std::max(layer_max, shell.vertex_layer[tris[k][static_cast<size_t>(c)]]);
      }
      const PieceFaceKind kind = layer_max == 0              ? PieceFaceKind::kOuter
                                 : layer_min == shell.layers ? PieceFaceKind::kInner
                                                             : PieceFaceKind::kCut;
      sp.surface_face_kind[static_cast<Eigen::Index>(k)] = static_cast<int>(kind);
    }
    const MatX4i& T = shell.tets.T;
    for (const int t : sp.tets)
      sp.volume_m3 +=
          mesh::tetSignedVolume(V.row(T(t, 0)), V.row(T(t, 1)), V.row(T(t, 2)), V.row(T(t, 3)));
    sp.mass_kg = sp.volume_m3 * robot.skin.density_kg_m3;
    sp.min_thickness_m = std::numeric_limits<double>::infinity();
    for (const int v : used)
      if (v < n) sp.min_thickness_m = std::min(sp.min_thickness_m, shell.thickness_m[v]);

    // Seam loops: boundary edges of the piece's outer patch, chained.
    std::map<int, int> next;  // outer vertex -> next along the boundary
    for (const int f : sp.outer_faces)
      for (int e = 0; e < 3; ++e) {
        const int nb = graph.face_neighbour(f, e);
        if (nb >= 0 && piece[static_cast<size_t>(nb)] == p) continue;
        if (!next.emplace(F(f, e), F(f, (e + 1) % 3)).second)
          throwInternal("splitSkinPieces: piece '" + sp.name + "' has a pinched seam vertex");
      }
    while (!next.empty()) {
      std::vector<int> loop, inner;
      std::map<int, int> neighbour_votes;
      int v = next.begin()->first;
      while (true) {
        const auto it = next.find(v);
        if (it == next.end()) break;
        const int w = it->second;
        loop.push_back(local.at(v));
        inner.push_back(local.at(shell.innerVertex(v)));
        // The piece across edge (v, w).
        for (const int f : graph.vertex_faces[static_cast<size_t>(w)])
          if (piece[static_cast<size_t>(f)] != p &&
              std::find(graph.vertex_faces[static_cast<size_t>(v)].begin(),
                        graph.vertex_faces[static_cast<size_t>(v)].end(),
                        f) != graph.vertex_faces[static_cast<size_t>(v)].end())
            neighbour_votes[piece[static_cast<size_t>(f)]]++;
        next.erase(it);
        v = w;
      }
      int best = -1, arg = -1;
      for (const auto& [q, c] : neighbour_votes)
        if (c > best) best = c, arg = q;
      sp.seam_loops.push_back(loop);
      sp.inner_seam_loops.push_back(inner);
      sp.seam_neighbours.push_back(arg >= 0 ? pieces[static_cast<size_t>(arg)].name : "");
    }
  }
  return pieces;
}

}  // namespace skinbot::design::fabrication
