#pragma once
/// Test fixtures for the multibody tests and benchmarks: random robots (seeded), random states
/// and an MJCF writer for MuJoCo cross-checks (test side, independent of src/io/urdf_writer).
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "physics/multibody/model.h"

namespace skinbot::multibody_test {

using physics::multibody::Link;
using physics::multibody::Model;

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Vec3 randomVec(std::mt19937& rng, double lo, double hi) {
  return Vec3(uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi));
}

inline Eigen::Quaterniond randomQuaternion(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q;
}

inline Mat3 randomRotation(std::mt19937& rng) { return randomQuaternion(rng).toRotationMatrix(); }

inline Vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 a(g(rng), g(rng), g(rng));
  return a.normalized();
}

/// Inertia about the COM of a solid box of random size (so it is physical), randomly rotated.
inline Mat3 randomInertia(std::mt19937& rng, double mass) {
  const Vec3 d = randomVec(rng, 0.02, 0.3);
  const Vec3 principal = mass / 12.0 *
                         Vec3(d.y() * d.y() + d.z() * d.z(), d.x() * d.x() + d.z() * d.z(),
                              d.x() * d.x() + d.y() * d.y());
  const Mat3 R = randomRotation(rng);
  Mat3 I = R * principal.asDiagonal() * R.transpose();
  return 0.5 * (I + I.transpose());
}

inline Link randomLink(std::mt19937& rng, const std::string& name, int parent) {
  Link l;
  l.name = name;
  l.parent = parent;
  l.joint_name = parent < 0 ? "" : name + "_joint";
  l.p_PJ = randomVec(rng, -0.2, 0.2);
  l.R_PJ = randomRotation(rng);
  l.axis_J = randomUnit(rng);
  l.lower_rad = -2.0;
  l.upper_rad = 2.0;
  l.torque_limit_nm = 1.96;
  l.mass_kg = uniform(rng, 0.05, 2.0);
  l.p_LCom = randomVec(rng, -0.1, 0.1);
  l.I_Com_L = randomInertia(rng, l.mass_kg);
  return l;
}

/// 13-link quadruped: torso (root) + 4 legs of hip, knee, ankle. The links are stored
/// breadth-first (torso, 4 hips, 4 knees, 4 ankles), so the order is topological but not
/// depth-first: loaders that reorder depth-first must be matched by name.
inline Model makeQuadruped(std::mt19937& rng, bool floating) {
  Model m;
  m.floating_base = floating;
  m.links.push_back(randomLink(rng, "torso", -1));
  m.links[0].mass_kg = uniform(rng, 1.0, 3.0);
  m.links[0].I_Com_L = randomInertia(rng, m.links[0].mass_kg);
  const char* legs[4] = {"fl", "fr", "hl", "hr"};
  const char* parts[3] = {"hip", "knee", "ankle"};
  for (int p = 0; p < 3; ++p) {
    for (int leg = 0; leg < 4; ++leg) {
      const int parent = p == 0 ? 0 : 1 + (p - 1) * 4 + leg;
      m.links.push_back(randomLink(rng, std::string(legs[leg]) + "_" + parts[p], parent));
    }
  }
  return m;
}

/// Serial chain of `num_links` links.
inline Model makeChain(std::mt19937& rng, int num_links, bool floating) {
  Model m;
  m.floating_base = floating;
  for (int k = 0; k < num_links; ++k) {
    m.links.push_back(randomLink(rng, "link" + std::to_string(k), k - 1));
  }
  return m;
}

inline VecX randomConfiguration(const Model& model, std::mt19937& rng) {
  VecX q(model.nq());
  int j0 = 0;
  if (model.floating_base) {
    q.head<3>() = randomVec(rng, -0.5, 0.5);
    const Eigen::Quaterniond quat = randomQuaternion(rng);
    q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
    j0 = 7;
  }
  for (int j = 0; j < model.numJoints(); ++j) q(j0 + j) = uniform(rng, -3.0, 3.0);
  return q;
}

inline VecX randomVector(int n, std::mt19937& rng, double scale) {
  VecX v(n);
  for (int i = 0; i < n; ++i) v(i) = uniform(rng, -scale, scale);
  return v;
}

inline std::string mjcfNum(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

inline std::string mjcfVec(const Vec3& v) {
  return mjcfNum(v.x()) + " " + mjcfNum(v.y()) + " " + mjcfNum(v.z());
}

/// How the MJCF states each link's inertia.
enum class MjcfInertia {
  /// Principal moments (diaginertia) and axes (quat) from an exact test-side eigen
  /// decomposition: MuJoCo uses them as given.
  kDiagonalised,
  /// fullinertia="ixx iyy izz ixy ixz iyz": MuJoCo's compiler diagonalises it with a Jacobi
  /// iteration that stops at an absolute off-diagonal of 1e-12 kg·m² (mjuu_eig3), which perturbs
  /// small inertias by up to ~1e-8 relative.
  kFull,
};

inline void mjcfBody(const Model& model, int k, int depth, MjcfInertia inertia, std::string& s) {
  const Link& l = model.links[k];
  const std::string ind(2 * depth, ' ');
  const Eigen::Quaterniond quat(l.R_PJ);
  if (k == 0) {
    s += ind + "<body name=\"" + l.name + "\" pos=\"0 0 0\" quat=\"1 0 0 0\">\n";
    if (model.floating_base) s += ind + "  <freejoint name=\"root\"/>\n";
  } else {
    s += ind + "<body name=\"" + l.name + "\" pos=\"" + mjcfVec(l.p_PJ) + "\" quat=\"" +
         mjcfNum(quat.w()) + " " + mjcfNum(quat.x()) + " " + mjcfNum(quat.y()) + " " +
         mjcfNum(quat.z()) + "\">\n";
    s += ind + "  <joint name=\"" + l.joint_name + "\" type=\"hinge\" pos=\"0 0 0\" axis=\"" +
         mjcfVec(l.axis_J) + "\" damping=\"" + mjcfNum(l.damping_nms) + "\"/>\n";
  }
  const Mat3& I = l.I_Com_L;
  s += ind + "  <inertial pos=\"" + mjcfVec(l.p_LCom) + "\" mass=\"" + mjcfNum(l.mass_kg) + "\" ";
  if (inertia == MjcfInertia::kFull) {
    // MuJoCo's fullinertia order: ixx iyy izz ixy ixz iyz.
    s += "fullinertia=\"" + mjcfNum(I(0, 0)) + " " + mjcfNum(I(1, 1)) + " " + mjcfNum(I(2, 2)) +
         " " + mjcfNum(I(0, 1)) + " " + mjcfNum(I(0, 2)) + " " + mjcfNum(I(1, 2)) + "\"/>\n";
  } else {
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
    Mat3 axes = eig.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
    const Eigen::Quaterniond iq(axes);
    s += "quat=\"" + mjcfNum(iq.w()) + " " + mjcfNum(iq.x()) + " " + mjcfNum(iq.y()) + " " +
         mjcfNum(iq.z()) + "\" diaginertia=\"" + mjcfVec(eig.eigenvalues()) + "\"/>\n";
  }
  for (int c = k + 1; c < model.numLinks(); ++c) {
    if (model.links[c].parent == k) mjcfBody(model, c, depth + 1, inertia, s);
  }
  s += ind + "</body>\n";
}

/// MJCF equivalent of `model`: nested bodies (pos = p_PJ, quat = R_PJ), hinge joints about
/// axis_J with the model's damping, <inertial> stated as `inertia` says, a <freejoint/> on a
/// floating root, gravity = model.gravity_W, Euler integrator with time step dt_s, contacts
/// disabled.
inline std::string toMjcf(const Model& model, double dt_s = 1e-3,
                          MjcfInertia inertia = MjcfInertia::kDiagonalised) {
  std::string s = "<mujoco model=\"skinbot_test\">\n";
  s += "  <compiler angle=\"radian\"/>\n";
  s += "  <option gravity=\"" + mjcfVec(model.gravity_W) + "\" integrator=\"Euler\" timestep=\"" +
       mjcfNum(dt_s) + "\">\n";
  s += "    <flag contact=\"disable\"/>\n";
  s += "  </option>\n";
  s += "  <worldbody>\n";
  mjcfBody(model, 0, 2, inertia, s);
  s += "  </worldbody>\n";
  s += "</mujoco>\n";
  return s;
}

/// The four test robots: a floating and a fixed quadruped, a floating and a fixed 3-link chain.
inline std::vector<Model> testModels(std::mt19937& rng) {
  return {makeQuadruped(rng, true), makeQuadruped(rng, false), makeChain(rng, 3, true),
          makeChain(rng, 3, false)};
}

/// |a - b| / |b| (Frobenius).
inline double relErr(const MatX& a, const MatX& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

}  // namespace skinbot::multibody_test
