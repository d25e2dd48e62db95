// Mass properties of closed meshes (design/parts/mass_properties.h) against analytic solids,
// the parallel axis theorem, and the link mass combination (design/parts/link_mass.h).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "design/parts/link_mass.h"
#include "design/parts/mass_properties.h"
#include "design/robot_spec.h"
#include "mesh/mesh_boolean.h"
#include "mesh/mesh_primitives.h"

using namespace skinbot;
using design::MassProperties;

namespace {

mesh::Frame someFrame() {
  mesh::Frame f;
  f.R_WF = Eigen::AngleAxisd(0.9, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  f.p_WF = Vec3(0.4, -0.3, 1.2);
  return f;
}

void expectSame(const MassProperties& a, const MassProperties& b, double tol_rel) {
  EXPECT_NEAR(a.mass_kg, b.mass_kg, tol_rel * b.mass_kg);
  EXPECT_LT((a.p_WCom - b.p_WCom).norm(), 1e-9);
  EXPECT_LT((a.I_Com_W - b.I_Com_W).norm(), tol_rel * b.I_Com_W.norm()) << a.I_Com_W << "\nvs\n"
                                                                        << b.I_Com_W;
}

}  // namespace

TEST(PartsMass, RotatedBoxMatchesTheAnalyticTensor) {
  const mesh::Frame f = someFrame();
  const Vec3 s(0.03, 0.05, 0.08);
  const double rho = 1150;
  const MassProperties m = design::meshMassProperties(mesh::makeBox(s, f), rho);
  const MassProperties ref = design::boxMassProperties(rho * s.prod(), s, f.R_WF, f.p_WF);
  EXPECT_NEAR(m.volume_m3, s.prod(), 1e-15);
  expectSame(m, ref, 1e-10);
}

TEST(PartsMass, CylinderMatchesAnalyticWithinDiscretisation) {
  const mesh::Frame f = someFrame();
  const double r = 0.02, h = 0.1, rho = 1000;
  const MassProperties m = design::meshMassProperties(mesh::makeCylinder(r, h, 512, f), rho);
  const double mass = rho * std::numbers::pi * r * r * h;
  const double ia = 0.5 * mass * r * r, it = mass * (3 * r * r + h * h) / 12;
  const Mat3 I = f.R_WF * Vec3(it, it, ia).asDiagonal() * f.R_WF.transpose();
  EXPECT_NEAR(m.mass_kg / mass, 1.0, 1e-4);
  EXPECT_LT((m.p_WCom - f.p_WF).norm(), 1e-12);
  EXPECT_LT((m.I_Com_W - I).norm() / I.norm(), 2e-4);
}

TEST(PartsMass, TranslationMovesTheComAndKeepsTheCentralInertia) {
  const TriMesh a = mesh::makeCapsule(0.01, 0.04, 16, 4, someFrame());
  const Vec3 t(2.0, -1.0, 0.5);
  const MassProperties m0 = design::meshMassProperties(a, 900);
  const MassProperties m1 = design::meshMassProperties(mesh::translatedMesh(a, t), 900);
  EXPECT_NEAR(m1.mass_kg, m0.mass_kg, 1e-12 * m0.mass_kg);
  EXPECT_LT((m1.p_WCom - m0.p_WCom - t).norm(), 1e-12);
  EXPECT_LT((m1.I_Com_W - m0.I_Com_W).norm(), 1e-9 * m0.I_Com_W.norm());
  // Parallel axis theorem about a point o: I_o = I_c + m(|d|²1 - ddᵀ), checked against
  // moving the mesh so that o becomes the origin and the integral about the origin.
  const Vec3 o(0.1, 0.2, -0.1);
  const Mat3 I_o = design::inertiaAboutPoint(m0, o);
  const Vec3 d = m0.p_WCom - o;
  EXPECT_LT(
      (I_o - m0.I_Com_W - m0.mass_kg * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()))
          .norm(),
      1e-15);
  // Cross-check with a point-mass pair at ±e about the COM: inertia 2 m |e|² (1 - ê êᵀ).
  const Vec3 e(0, 0, 0.3);
  const MassProperties pair = design::combineMassProperties(design::pointMassProperties(1.0, e),
                                                            design::pointMassProperties(1.0, -e));
  EXPECT_LT((pair.I_Com_W - Vec3(0.18, 0.18, 0).asDiagonal().toDenseMatrix()).norm(), 1e-15);
}

TEST(PartsMass, TwoHalvesCombineToTheWhole) {
  const mesh::Frame f = someFrame();
  const TriMesh whole = mesh::makeCylinder(0.015, 0.06, 24, f);
  const Vec3 p = f.apply(Vec3(0.002, 0, 0.007)), n = Vec3(1, 1, 2);
  const TriMesh lo = mesh::clipToHalfSpace(whole, p, n);
  const TriMesh hi = mesh::clipToHalfSpace(whole, p, -n);
  const MassProperties mw = design::meshMassProperties(whole, 1150);
  const MassProperties ml = design::meshMassProperties(lo, 1150);
  const MassProperties mh = design::meshMassProperties(hi, 1150);
  EXPECT_GT(ml.mass_kg, 0.2 * mw.mass_kg);  // a genuine split
  EXPECT_GT(mh.mass_kg, 0.2 * mw.mass_kg);
  expectSame(design::combineMassProperties(ml, mh), mw, 1e-9);
}

TEST(PartsMass, LinkMassIsTheSumOfItsComponents) {
  const design::RobotSpec robot =
      design::loadRobot(SKINBOT_SOURCE_DIR "/robots/beetle/robot.toml", false);
  const int li = robot.linkIndex("front_left_upper_leg");
  ASSERT_GE(li, 0);
  const design::LinkPartOptions po;
  const design::LinkPart part = design::buildLinkPart(robot, li, po);
  const design::LinkMassOptions mo = design::linkMassOptionsFor(robot, po);
  const design::LinkMassProperties m =
      design::computeLinkMass(robot.links[static_cast<size_t>(li)], part, nullptr, robot.motor, mo);
  EXPECT_EQ(m.motor_count, 1);  // the knee servo
  EXPECT_EQ(m.screw_count, 4);
  EXPECT_NEAR(m.motors.mass_kg, robot.motor.mass_kg, 1e-15);
  EXPECT_NEAR(m.screws.mass_kg, 4 * mo.screw_mass_kg, 1e-15);
  EXPECT_NEAR(m.printed.mass_kg, part.volume_m3 * mo.resin_density_kg_m3 * mo.print_infill, 1e-12);
  EXPECT_NEAR(m.total.mass_kg, m.printed.mass_kg + m.motors.mass_kg + m.screws.mass_kg, 1e-15);
  const Vec3 mc = m.printed.mass_kg * m.printed.p_WCom + m.motors.mass_kg * m.motors.p_WCom +
                  m.screws.mass_kg * m.screws.p_WCom;
  EXPECT_LT((m.total.p_WCom - mc / m.total.mass_kg).norm(), 1e-12);
  // Inertia about any point is additive.
  const Vec3 o = robot.links[static_cast<size_t>(li)].p_WJ;
  EXPECT_LT((design::inertiaAboutPoint(m.total, o) - design::inertiaAboutPoint(m.printed, o) -
             design::inertiaAboutPoint(m.motors, o) - design::inertiaAboutPoint(m.screws, o))
                .norm(),
            1e-12);
  // Symmetric positive definite.
  EXPECT_LT((m.total.I_Com_W - m.total.I_Com_W.transpose()).norm(), 1e-15);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3>(m.total.I_Com_W).eigenvalues().minCoeff(), 0);
}
