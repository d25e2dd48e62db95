#pragma once
/// Triangle surface mesh shared by io, design, physics and report.
#include "core/types.h"

namespace skinbot {

/// A triangle mesh.
///   V  #V by 3  vertex positions (metres unless a loader says otherwise)
///   F  #F by 3  vertex indices, counter-clockwise seen from outside (outward normals)
struct TriMesh {
  MatX3 V;
  MatX3i F;
  [[nodiscard]] int numVertices() const { return static_cast<int>(V.rows()); }
  [[nodiscard]] int numFaces() const { return static_cast<int>(F.rows()); }
};

/// A tetrahedral mesh.
///   V  #V by 3  rest positions (m)
///   T  #T by 4  vertex indices with positive orientation (det[v1-v0, v2-v0, v3-v0] > 0)
struct TetMesh {
  MatX3 V;
  MatX4i T;
  [[nodiscard]] int numVertices() const { return static_cast<int>(V.rows()); }
  [[nodiscard]] int numTets() const { return static_cast<int>(T.rows()); }
};

}  // namespace skinbot
