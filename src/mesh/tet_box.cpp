#include "mesh/tet_box.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/error.h"

namespace skinbot::mesh {
namespace {

using Tet = std::array<int, 4>;

/// Makes tet t positively oriented by swapping two vertices if needed; throws if flat.
void orient(const MatX3& V, Tet& t, const char* who) {
  Mat3 D;
  for (int k = 0; k < 3; ++k) D.col(k) = (V.row(t[k + 1]) - V.row(t[0])).transpose();
  const double det = D.determinant();
  if (det == 0.0 || !std::isfinite(det)) {
    throwInternal(std::string(who) + ": produced a flat tet");
  }
  if (det < 0.0) std::swap(t[2], t[3]);
}

/// The six Kuhn tets of a cell whose corner (a, b, c) in {0,1}^3 has vertex index corner(a,b,c).
void kuhnSplit(const std::function<int(int, int, int)>& corner, std::vector<Tet>& out) {
  static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    int c[3] = {0, 0, 0};
    Tet t;
    t[0] = corner(0, 0, 0);
    for (int s = 0; s < 3; ++s) {
      c[p[s]] = 1;
      t[s + 1] = corner(c[0], c[1], c[2]);
    }
    out.push_back(t);
  }
}

/// Five tets: the central tet on the corners of even global parity, and one tet per odd corner.
void fiveSplit(const std::function<int(int, int, int)>& corner, int parity, std::vector<Tet>& out) {
  Tet central;
  int nc = 0;
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      for (int c = 0; c < 2; ++c) {
        if ((a + b + c + parity) % 2 == 0) {
          central[nc++] = corner(a, b, c);
        } else {
          out.push_back(
              {corner(a, b, c), corner(1 - a, b, c), corner(a, 1 - b, c), corner(a, b, 1 - c)});
        }
      }
    }
  }
  out.push_back(central);
}

TetMesh finish(MatX3 V, std::vector<Tet>& tets, const char* who) {
  TetMesh m;
  m.V = std::move(V);
  m.T.resize(static_cast<Eigen::Index>(tets.size()), 4);
  for (size_t t = 0; t < tets.size(); ++t) {
    orient(m.V, tets[t], who);
    for (int a = 0; a < 4; ++a) m.T(static_cast<Eigen::Index>(t), a) = tets[t][a];
  }
  return m;
}

}  // namespace

TetMesh makeTetBox(const Vec3& lo, const Vec3& hi, int nx, int ny, int nz, CubeSplit split) {
  if (nx < 1 || ny < 1 || nz < 1) {
    throwBadInput("makeTetBox: cell counts (" + std::to_string(nx) + ", " + std::to_string(ny) +
                  ", " + std::to_string(nz) + ") must all be >= 1");
  }
  if (!(lo.array() < hi.array()).all() || !lo.allFinite() || !hi.allFinite()) {
    throwBadInput("makeTetBox: expected lo < hi componentwise (finite, m)");
  }
  const int sx = nx + 1, sy = ny + 1, sz = nz + 1;
  MatX3 V(sx * sy * sz, 3);
  for (int k = 0; k < sz; ++k) {
    for (int j = 0; j < sy; ++j) {
      for (int i = 0; i < sx; ++i) {
        const Vec3 u(double(i) / nx, double(j) / ny, double(k) / nz);
        V.row(i + sx * (j + sy * k)) = (lo.array() + u.array() * (hi - lo).array()).matrix();
      }
    }
  }
  std::vector<Tet> tets;
  tets.reserve(static_cast<size_t>(nx) * ny * nz * (split == CubeSplit::kSixTets ? 6 : 5));
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        auto corner = [&](int a, int b, int c) { return (i + a) + sx * ((j + b) + sy * (k + c)); };
        if (split == CubeSplit::kSixTets) {
          kuhnSplit(corner, tets);
        } else {
          fiveSplit(corner, (i + j + k) % 2, tets);
        }
      }
    }
  }
  return finish(std::move(V), tets, "makeTetBox");
}

TetMesh makeTetSleeve(double inner_radius_m, double outer_radius_m, double length_m, int segments,
                      int radial_layers, int length_segments) {
  if (!(inner_radius_m > 0.0 && inner_radius_m < outer_radius_m) ||
      !std::isfinite(outer_radius_m)) {
    throwBadInput("makeTetSleeve: expected 0 < inner_radius_m < outer_radius_m, got " +
                  std::to_string(inner_radius_m) + " and " + std::to_string(outer_radius_m));
  }
  if (!(length_m > 0.0) || !std::isfinite(length_m)) {
    throwBadInput("makeTetSleeve: length_m = " + std::to_string(length_m) + ", expected > 0");
  }
  if (segments < 6 || radial_layers < 1 || length_segments < 1) {
    throwBadInput(
        "makeTetSleeve: expected segments >= 6, radial_layers >= 1, "
        "length_segments >= 1, got " +
        std::to_string(segments) + ", " + std::to_string(radial_layers) + ", " +
        std::to_string(length_segments));
  }
  const int nl = radial_layers + 1, ns = segments, nk = length_segments + 1;
  MatX3 V(nl * ns * nk, 3);
  const double two_pi = 2.0 * std::acos(-1.0);
  for (int k = 0; k < nk; ++k) {
    for (int s = 0; s < ns; ++s) {
      const double th = two_pi * s / segments;
      for (int l = 0; l < nl; ++l) {
        const double r = inner_radius_m + (outer_radius_m - inner_radius_m) * l / radial_layers;
        V.row(l + nl * (s + ns * k)) =
            Vec3(r * std::cos(th), r * std::sin(th), length_m * k / length_segments).transpose();
      }
    }
  }
  std::vector<Tet> tets;
  tets.reserve(static_cast<size_t>(radial_layers) * segments * length_segments * 6);
  for (int k = 0; k < length_segments; ++k) {
    for (int s = 0; s < segments; ++s) {
      for (int l = 0; l < radial_layers; ++l) {
        auto corner = [&](int a, int b, int c) {
          return (l + a) + nl * (((s + b) % ns) + ns * (k + c));
        };
        kuhnSplit(corner, tets);
      }
    }
  }
  return finish(std::move(V), tets, "makeTetSleeve");
}

}  // namespace skinbot::mesh
