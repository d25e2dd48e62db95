#pragma once
// Transforms of a body mesh that must not change what skinbot makes of it (issue 14's
// metamorphic tests): another unit, faces flipped, elements reordered, axes turned, duplicate
// vertices, a few faces missing; and writers of the same mesh as ASCII STL, PLY and exact OBJ.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesh/tri_mesh.h"

namespace invariance {

using namespace skinbot;
namespace fs = std::filesystem;

// ---- transforms of a mesh (each returns a new mesh; shapes as TriMesh) ----

/// Every face reversed (the surface points inward).
inline TriMesh flipped(TriMesh m) {
  m.F.col(1).swap(m.F.col(2));
  return m;
}

/// Positions multiplied by s (another unit: 1000 for mm from m, 1 / 0.0254 for inches).
inline TriMesh scaled(TriMesh m, double s) {
  m.V *= s;
  return m;
}

/// Vertices and faces permuted and each face rotated cyclically (same orientation), with a
/// fixed seed.
inline TriMesh shuffled(const TriMesh& m, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::vector<int> p(static_cast<size_t>(m.numVertices())), q(static_cast<size_t>(m.numFaces()));
  std::iota(p.begin(), p.end(), 0);
  std::iota(q.begin(), q.end(), 0);
  std::shuffle(p.begin(), p.end(), rng);
  std::shuffle(q.begin(), q.end(), rng);
  TriMesh out;
  out.V.resize(m.numVertices(), 3);
  for (int v = 0; v < m.numVertices(); ++v) out.V.row(p[v]) = m.V.row(v);
  out.F.resize(m.numFaces(), 3);
  for (int f = 0; f < m.numFaces(); ++f) {
    const int r = static_cast<int>(rng() % 3);
    for (int k = 0; k < 3; ++k) out.F(q[f], k) = p[m.F(f, (k + r) % 3)];
  }
  return out;
}

/// The axes turned (a proper rotation): a point (x, y, z) of m goes to (z, x, y). What was
/// the signed axis a in m is then rotatedAxis(a).
inline TriMesh rotated(TriMesh m) {
  const MatX3 V = m.V;
  m.V.col(0) = V.col(2);
  m.V.col(1) = V.col(0);
  m.V.col(2) = V.col(1);
  return m;
}
/// Where the signed axis name `a` ("+x", "-y", ...) of m points after rotated():
/// x -> y, y -> z, z -> x, the sign kept.
inline std::string rotatedAxis(const std::string& a) {
  const char c = a.back();
  return std::string(1, a[0]) + (c == 'x' ? 'y' : c == 'y' ? 'z' : 'x');
}

/// Every `every`-th face gets its first corner from a new, exact copy of that vertex.
inline TriMesh withDuplicateVertices(TriMesh m, int every = 7) {
  std::vector<int> faces;
  for (int f = 0; f < m.numFaces(); f += every) faces.push_back(f);
  const int n = m.numVertices();
  m.V.conservativeResize(n + static_cast<int>(faces.size()), 3);
  for (size_t k = 0; k < faces.size(); ++k) {
    m.V.row(n + static_cast<int>(k)) = m.V.row(m.F(faces[k], 0));
    m.F(faces[k], 0) = n + static_cast<int>(k);
  }
  return m;
}

/// `count` faces removed, spread over the face list (small holes far apart).
inline TriMesh withoutFaces(const TriMesh& m, int count = 3) {
  std::vector<char> drop(static_cast<size_t>(m.numFaces()), 0);
  for (int k = 0; k < count; ++k)
    drop[static_cast<size_t>((2 * k + 1) * m.numFaces() / (2 * count))] = 1;
  TriMesh out;
  out.V = m.V;
  out.F.resize(m.numFaces() - count, 3);
  int r = 0;
  for (int f = 0; f < m.numFaces(); ++f)
    if (!drop[static_cast<size_t>(f)]) out.F.row(r++) = m.F.row(f);
  return out;
}

// ---- files ----

/// The mesh as ASCII STL: the float coordinates a binary STL stores, each printed exactly
/// (17 digits), so that both files hold the same numbers.
inline std::string asciiStl(const TriMesh& m) {
  std::string s = "solid invariance\n";
  char b[160];
  for (int f = 0; f < m.numFaces(); ++f) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const auto p = m.V.row(m.F(f, k)).cast<float>();
      std::snprintf(b, sizeof b, "   vertex %.17g %.17g %.17g\n", double(p(0)), double(p(1)),
                    double(p(2)));
      s += b;
    }
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid invariance\n";
}

/// The mesh as ASCII PLY with float coordinates printed exactly (the numbers of its STL).
inline std::string asciiPly(const TriMesh& m) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(m.numVertices()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                  std::to_string(m.numFaces()) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  char b[160];
  for (int v = 0; v < m.numVertices(); ++v) {
    const auto p = m.V.row(v).cast<float>();
    std::snprintf(b, sizeof b, "%.17g %.17g %.17g\n", double(p(0)), double(p(1)), double(p(2)));
    s += b;
  }
  for (int f = 0; f < m.numFaces(); ++f) {
    std::snprintf(b, sizeof b, "3 %d %d %d\n", m.F(f, 0), m.F(f, 1), m.F(f, 2));
    s += b;
  }
  return s;
}

/// The mesh as OBJ with full double precision (io's writer keeps 7 digits).
inline std::string exactObj(const TriMesh& m) {
  std::string s;
  char b[160];
  for (int v = 0; v < m.numVertices(); ++v) {
    std::snprintf(b, sizeof b, "v %.17g %.17g %.17g\n", m.V(v, 0), m.V(v, 1), m.V(v, 2));
    s += b;
  }
  for (int f = 0; f < m.numFaces(); ++f) {
    std::snprintf(b, sizeof b, "f %d %d %d\n", m.F(f, 0) + 1, m.F(f, 1) + 1, m.F(f, 2) + 1);
    s += b;
  }
  return s;
}

/// The file's text, written as is.
inline void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace invariance
