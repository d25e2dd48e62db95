#pragma once
// The two-link skinned leg of the coupling tests: a floating (or fixed) root link along x with
// a knee at x = 0.1 (axis y) and a 12-sided rubber sleeve (r 20..30 mm, x 0.03..0.17) glued to
// both links by its inner vertices near the ends.
#include <Eigen/Geometry>
#include <cmath>
#include <utility>
#include <vector>

#include "mesh/tet_box.h"
#include "physics/coupling/coupled_model.h"
#include "physics/fem/fem_model.h"

namespace skinbot::test {
using namespace skinbot::physics;
namespace cp = skinbot::physics::coupling;

/// A floating two-link "leg": root box along x and a child link jointed at x = 0.1 (axis y).
inline multibody::Model twoLinkLeg(bool floating, double torque_limit = 1.96) {
  multibody::Model m;
  m.floating_base = floating;
  multibody::Link root;
  root.name = "upper";
  root.mass_kg = 0.4;
  root.p_LCom = Vec3(0.05, 0, 0);
  root.I_Com_L = Vec3(2e-4, 6e-4, 6e-4).asDiagonal();
  multibody::Link child;
  child.name = "lower";
  child.parent = 0;
  child.joint_name = "knee";
  child.p_PJ = Vec3(0.1, 0, 0);
  child.axis_J = Vec3::UnitY();
  child.lower_rad = -2.5;
  child.upper_rad = 2.5;
  child.torque_limit_nm = torque_limit;
  child.mass_kg = 0.3;
  child.p_LCom = Vec3(0.05, 0, 0);
  child.I_Com_L = Vec3(1.5e-4, 4e-4, 4e-4).asDiagonal();
  m.links = {root, child};
  return m;
}

/// Sleeve around the x axis from x = 0.03 to 0.17 (r 20..30 mm) at height z0.
inline TetMesh sleeve(double z0) {
  TetMesh s = mesh::makeTetSleeve(0.02, 0.03, 0.14, 12, 1, 7);
  // Turn the 12-gon by half a segment so that a flat face, not an edge, is at the bottom.
  const Mat3 Rz = Eigen::AngleAxisd(M_PI / 12, Vec3::UnitZ()).toRotationMatrix();
  for (int i = 0; i < s.numVertices(); ++i) {
    const Vec3 p = Rz * s.V.row(i).transpose();
    s.V.row(i) = Vec3(p.z() + 0.03, p.y(), -p.x() + z0);  // rotation about y (+90°) then shift
  }
  return s;
}

struct Fixture {
  cp::CoupledModel model;
  VecX q0;
};

inline Fixture legFixture(bool floating, bool gravity, bool contact, double E = 2e5,
                          double z0 = 0.2) {
  Fixture f;
  f.model.skeleton = twoLinkLeg(floating);
  f.model.skeleton.gravity_W = gravity ? Vec3(0, 0, -9.81) : Vec3::Zero();
  const TetMesh skin = sleeve(z0);
  fem::NeoHookeanMaterial mat;
  mat.youngs_modulus_pa = E;
  mat.poisson_ratio = 0.45;
  mat.density_kg_m3 = 1100;
  fem::FemModelOptions fo;
  fo.gravity_W = f.model.skeleton.gravity_W;
  fo.rayleigh_alpha_per_s = 0.0;
  f.model.skin = fem::makeFemModel(skin, {mat}, {}, fo);
  const int nq = f.model.skeleton.nq();
  f.q0 = VecX::Zero(nq);
  if (floating) {
    f.q0.head<3>() = Vec3(0, 0, z0);
    f.q0[3] = 1.0;
  }
  // Glue: inner-radius vertices near each end (x < 0.045 -> upper, x > 0.155 -> lower).
  std::vector<std::pair<int, int>> vl;
  for (int i = 0; i < skin.numVertices(); ++i) {
    const Vec3 p = skin.V.row(i);
    const double r = std::hypot(p.y(), p.z() - z0);
    if (r > 0.021) continue;
    if (p.x() < 0.045)
      vl.push_back({i, 0});
    else if (p.x() > 0.155)
      vl.push_back({i, 1});
  }
  MatX3 rest = skin.V;
  if (!floating) rest.col(2).array() -= z0;  // fixed base sits at the origin
  if (!floating) {
    // Move the skin down to the fixed base at z = 0.
    TetMesh s2 = skin;
    s2.V = rest;
    f.model.skin = fem::makeFemModel(s2, {mat}, {}, fo);
  }
  f.model.glue = cp::glueAtConfiguration(f.model.skeleton, f.q0, rest, vl);
  f.model.contact.enabled = contact;
  f.model.timestep_s = 0.005;
  return f;
}

}  // namespace skinbot::test
