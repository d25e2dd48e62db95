#include "peers/peer_meshes.h"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <functional>
#include <string>

#include "core/error.h"

namespace skinbot::peers {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Splits every cell of an ni x nj x nk structured grid into 6 tets. vid(i, j, k) gives the
/// vertex index of grid node (i, j, k) (it may wrap, e.g. around a cylinder). Tets are oriented
/// positively using the vertex positions V.
MatX4i kuhnTets(int ni, int nj, int nk, const std::function<int(int, int, int)>& vid,
                const MatX3& V) {
  static const std::array<std::array<int, 3>, 6> kPerms = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  MatX4i T(6 * ni * nj * nk, 4);
  int t = 0;
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
        for (const auto& perm : kPerms) {
          std::array<int, 3> c = {i, j, k};
          std::array<int, 4> tet{};
          tet[0] = vid(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[static_cast<size_t>(perm[static_cast<size_t>(s)])];
            tet[static_cast<size_t>(s + 1)] = vid(c[0], c[1], c[2]);
          }
          Mat3 D;
          for (int s = 0; s < 3; ++s)
            D.col(s) = (V.row(tet[static_cast<size_t>(s + 1)]) - V.row(tet[0])).transpose();
          if (D.determinant() < 0) std::swap(tet[2], tet[3]);
          T.row(t++) << tet[0], tet[1], tet[2], tet[3];
        }
  return T;
}

}  // namespace

TetMesh makeTetBox(int nx, int ny, int nz, const Vec3& size, const Vec3& origin) {
  if (nx < 1 || ny < 1 || nz < 1)
    throwBadInput("makeTetBox: cell counts " + std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                  std::to_string(nz) + ": expected >= 1 each");
  if (!(size.minCoeff() > 0)) throwBadInput("makeTetBox: size must be > 0 in x, y and z");
  TetMesh m;
  m.V.resize((nx + 1) * (ny + 1) * (nz + 1), 3);
  auto vid = [&](int i, int j, int k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        m.V.row(vid(i, j, k)) =
            (origin + Vec3(size.x() * i / nx, size.y() * j / ny, size.z() * k / nz)).transpose();
  m.T = kuhnTets(nx, ny, nz, vid, m.V);
  return m;
}

namespace {
void checkSleeve(const SleeveSpec& s) {
  if (!((s.p_end - s.p_start).norm() > 0))
    throwBadInput("makeSleeve: p_start and p_end coincide: expected a segment of length > 0");
  if (!(s.inner_radius_m > 0 && s.outer_radius_m > s.inner_radius_m))
    throwBadInput("makeSleeve: radii inner = " + std::to_string(s.inner_radius_m) +
                  ", outer = " + std::to_string(s.outer_radius_m) + ": expected 0 < inner < outer");
  if (s.n_around < 3 || s.n_radial < 1 || s.n_along < 1)
    throwBadInput("makeSleeve: cell counts around/radial/along = " + std::to_string(s.n_around) +
                  "/" + std::to_string(s.n_radial) + "/" + std::to_string(s.n_along) +
                  ": expected >= 3/1/1");
}
}  // namespace

TetMesh makeSleeve(const SleeveSpec& s) {
  checkSleeve(s);
  const Vec3 axis = (s.p_end - s.p_start).normalized();
  // Any unit vector orthogonal to the axis, then the third by cross product (right-handed).
  Vec3 u = axis.unitOrthogonal();
  const Vec3 w = axis.cross(u);
  const int na = s.n_around, nr = s.n_radial + 1, ns = s.n_along + 1;
  TetMesh m;
  m.V.resize(na * nr * ns, 3);
  auto vid = [&](int a, int r, int k) { return (a % na) + na * (r + nr * k); };
  for (int k = 0; k < ns; ++k)
    for (int r = 0; r < nr; ++r)
      for (int a = 0; a < na; ++a) {
        const double theta = 2.0 * kPi * a / na;
        const double rad =
            s.inner_radius_m + (s.outer_radius_m - s.inner_radius_m) * r / s.n_radial;
        const Vec3 c = s.p_start + (s.p_end - s.p_start) * (static_cast<double>(k) / s.n_along);
        m.V.row(vid(a, r, k)) = (c + rad * (std::cos(theta) * u + std::sin(theta) * w)).transpose();
      }
  m.T = kuhnTets(na, s.n_radial, s.n_along, vid, m.V);
  return m;
}

std::vector<int> sleeveInnerVertices(const SleeveSpec& s, double from, double to) {
  checkSleeve(s);
  std::vector<int> out;
  const int na = s.n_around, nr = s.n_radial + 1;
  for (int k = 0; k <= s.n_along; ++k) {
    const double f = static_cast<double>(k) / s.n_along;
    if (f < from - 1e-12 || f > to + 1e-12) continue;
    for (int a = 0; a < na; ++a) out.push_back(a + na * (0 + nr * k));
  }
  return out;
}

physics::multibody::Model fixedTwoLinkLeg(double hip_z_m) {
  physics::multibody::Model m;
  m.floating_base = false;
  physics::multibody::Link root;
  root.name = "root";
  root.mass_kg = 1.0;
  root.I_Com_L = Mat3::Identity() * 1e-3;
  m.links.push_back(root);
  physics::multibody::Link thigh;
  thigh.name = "thigh";
  thigh.parent = 0;
  thigh.p_PJ = Vec3(0, 0, hip_z_m);
  thigh.axis_J = Vec3::UnitY();
  thigh.mass_kg = 0.5;
  thigh.p_LCom = Vec3(0, 0, -0.1);
  thigh.I_Com_L = Vec3(2e-3, 2e-3, 1e-4).asDiagonal();
  thigh.torque_limit_nm = 20;
  m.links.push_back(thigh);
  physics::multibody::Link shin = thigh;
  shin.name = "shin";
  shin.parent = 1;
  shin.p_PJ = Vec3(0, 0, -0.2);
  shin.mass_kg = 0.3;
  shin.I_Com_L = Vec3(1.2e-3, 1.2e-3, 6e-5).asDiagonal();
  m.links.push_back(shin);
  return m;
}

}  // namespace skinbot::peers
