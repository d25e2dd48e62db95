#include "physics/multibody/validate_model.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

namespace skinbot::physics::multibody {
namespace {

std::string linkLabel(const Model& model, int i) {
  return "multibody model: link " + std::to_string(i) + " '" + model.links[i].name + "'";
}

[[noreturn]] void fail(const Model& model, int i, const std::string& what) {
  throwBadInput(linkLabel(model, i) + ": " + what);
}

template <typename Derived>
bool allFinite(const Eigen::MatrixBase<Derived>& m) {
  return m.allFinite();
}

std::string str(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

}  // namespace

void validateModel(const Model& model) {
  if (model.links.empty()) throwBadInput("multibody model: no links (need at least a root link)");
  if (!allFinite(model.gravity_W)) throwBadInput("multibody model: gravity_W is not finite");
  constexpr double kTol = 1e-9;
  for (int i = 0; i < model.numLinks(); ++i) {
    const Link& l = model.links[i];
    if (i == 0) {
      if (l.parent != -1)
        fail(model, i, "the root link must have parent -1, got " + std::to_string(l.parent));
    } else if (l.parent < 0 || l.parent >= i) {
      fail(model, i,
           "parent index " + std::to_string(l.parent) + " must lie in [0, " + std::to_string(i) +
               ") (one root, links ordered parent before child)");
    }
    if (!allFinite(l.p_PJ) || !allFinite(l.R_PJ) || !allFinite(l.axis_J) || !allFinite(l.p_LCom) ||
        !allFinite(l.I_Com_L) || !std::isfinite(l.mass_kg) || !std::isfinite(l.lower_rad) ||
        !std::isfinite(l.upper_rad) || !std::isfinite(l.damping_nms) ||
        !std::isfinite(l.torque_limit_nm) || !std::isfinite(l.velocity_limit_rps)) {
      fail(model, i,
           "a field is NaN or infinite (all values, joint limits included, must be finite)");
    }
    if (i > 0) {
      if (std::abs(l.axis_J.norm() - 1.0) > kTol) {
        fail(model, i, "axis_J must be a unit vector, its norm is " + str(l.axis_J.norm()));
      }
      const double orth = (l.R_PJ.transpose() * l.R_PJ - Mat3::Identity()).cwiseAbs().maxCoeff();
      const double det = l.R_PJ.determinant();
      if (orth > kTol || std::abs(det - 1.0) > kTol) {
        fail(model, i,
             "R_PJ must be a rotation matrix (|R^T R - I| = " + str(orth) + ", det = " + str(det) +
                 ")");
      }
      if (!(l.lower_rad <= l.upper_rad)) {
        fail(model, i,
             "joint limits need lower_rad <= upper_rad, got [" + str(l.lower_rad) + ", " +
                 str(l.upper_rad) + "]");
      }
      if (l.damping_nms < 0) fail(model, i, "damping_nms must be >= 0, got " + str(l.damping_nms));
      if (l.torque_limit_nm < 0) {
        fail(model, i, "torque_limit_nm must be >= 0, got " + str(l.torque_limit_nm));
      }
      if (!(l.velocity_limit_rps > 0)) {
        fail(model, i, "velocity_limit_rps must be > 0, got " + str(l.velocity_limit_rps));
      }
    }
    if (!(l.mass_kg > 0)) fail(model, i, "mass_kg must be > 0, got " + str(l.mass_kg));
    const Mat3& I = l.I_Com_L;
    const double scale = I.cwiseAbs().maxCoeff();
    if (!(scale > 0) || (I - I.transpose()).cwiseAbs().maxCoeff() > kTol * scale) {
      fail(model, i, "I_Com_L must be symmetric and non-zero");
    }
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (I + I.transpose()),
                                                  Eigen::EigenvaluesOnly);
    const Vec3 d = eig.eigenvalues();  // ascending
    if (!(d(0) > 0)) {
      fail(model, i,
           "I_Com_L must be positive definite, its smallest principal moment is " + str(d(0)) +
               " kg·m²");
    }
    if (d(0) + d(1) < d(2) * (1.0 - kTol)) {
      fail(model, i,
           "I_Com_L violates the triangle inequality of a rigid body's principal moments (" +
               str(d(0)) + " + " + str(d(1)) + " < " + str(d(2)) + " kg·m²)");
    }
  }
}

}  // namespace skinbot::physics::multibody
