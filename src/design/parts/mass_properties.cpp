#include "design/parts/mass_properties.h"

#include <Eigen/Geometry>
#include <cstdio>

#include "core/error.h"

namespace skinbot::design {
namespace {

/// Eberly's per-axis subexpressions of the polyhedral integrals.
void subexpressions(double w0, double w1, double w2, double& f1, double& f2, double& f3, double& g0,
                    double& g1, double& g2) {
  const double t0 = w0 + w1;
  f1 = t0 + w2;
  const double t1 = w0 * w0;
  const double t2 = t1 + w1 * t0;
  f2 = t2 + w2 * f1;
  f3 = w0 * t1 + w1 * t2 + w2 * f2;
  g0 = f2 + w0 * (f1 + w0);
  g1 = f2 + w1 * (f1 + w1);
  g2 = f2 + w2 * (f1 + w2);
}

Mat3 shift(double m, const Vec3& d) {
  return m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

}  // namespace

MassProperties meshMassProperties(const TriMesh& mesh, double density_kg_m3) {
  if (!(density_kg_m3 > 0)) throwBadInput("meshMassProperties: density must be > 0");
  MassProperties r;
  if (mesh.numFaces() == 0) return r;
  const Vec3 o = 0.5 * (mesh.V.colwise().minCoeff() + mesh.V.colwise().maxCoeff()).transpose();
  // ∫1, ∫x, ∫y, ∫z, ∫x², ∫y², ∫z², ∫xy, ∫yz, ∫zx over the solid (coordinates about o).
  double in[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const Vec3 p0 = mesh.V.row(mesh.F(f, 0)).transpose() - o;
    const Vec3 p1 = mesh.V.row(mesh.F(f, 1)).transpose() - o;
    const Vec3 p2 = mesh.V.row(mesh.F(f, 2)).transpose() - o;
    const Vec3 d = (p1 - p0).cross(p2 - p0);
    double f1x, f2x, f3x, g0x, g1x, g2x, f1y, f2y, f3y, g0y, g1y, g2y, f1z, f2z, f3z, g0z, g1z, g2z;
    subexpressions(p0.x(), p1.x(), p2.x(), f1x, f2x, f3x, g0x, g1x, g2x);
    subexpressions(p0.y(), p1.y(), p2.y(), f1y, f2y, f3y, g0y, g1y, g2y);
    subexpressions(p0.z(), p1.z(), p2.z(), f1z, f2z, f3z, g0z, g1z, g2z);
    in[0] += d.x() * f1x;
    in[1] += d.x() * f2x;
    in[2] += d.y() * f2y;
    in[3] += d.z() * f2z;
    in[4] += d.x() * f3x;
    in[5] += d.y() * f3y;
    in[6] += d.z() * f3z;
    in[7] += d.x() * (p0.y() * g0x + p1.y() * g1x + p2.y() * g2x);
    in[8] += d.y() * (p0.z() * g0y + p1.z() * g1y + p2.z() * g2y);
    in[9] += d.z() * (p0.x() * g0z + p1.x() * g1z + p2.x() * g2z);
  }
  static constexpr double kMult[10] = {1.0 / 6,  1.0 / 24, 1.0 / 24,  1.0 / 24,  1.0 / 60,
                                       1.0 / 60, 1.0 / 60, 1.0 / 120, 1.0 / 120, 1.0 / 120};
  for (int k = 0; k < 10; ++k) in[k] *= kMult[k];
  const double vol = in[0];
  if (vol < 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "meshMassProperties: enclosed volume %.3g m^3 is negative (inward-oriented "
                  "mesh of %d faces)",
                  vol, mesh.numFaces());
    throwBadInput(buf);
  }
  if (vol == 0) return r;
  const Vec3 c(in[1] / vol, in[2] / vol, in[3] / vol);
  // Second moments about o (per unit density), then about the centroid.
  Mat3 I;
  I(0, 0) = in[5] + in[6];
  I(1, 1) = in[4] + in[6];
  I(2, 2) = in[4] + in[5];
  I(0, 1) = I(1, 0) = -in[7];
  I(1, 2) = I(2, 1) = -in[8];
  I(0, 2) = I(2, 0) = -in[9];
  r.volume_m3 = vol;
  r.mass_kg = density_kg_m3 * vol;
  r.p_WCom = o + c;
  r.I_Com_W = density_kg_m3 * (I - shift(vol, c));
  return r;
}

MassProperties boxMassProperties(double mass_kg, const Vec3& s, const Mat3& R_WB,
                                 const Vec3& p_WC) {
  if (!(mass_kg >= 0)) throwBadInput("boxMassProperties: mass must be >= 0");
  MassProperties r;
  r.mass_kg = mass_kg;
  r.volume_m3 = s.x() * s.y() * s.z();
  r.p_WCom = p_WC;
  const Vec3 d(s.y() * s.y() + s.z() * s.z(), s.x() * s.x() + s.z() * s.z(),
               s.x() * s.x() + s.y() * s.y());
  r.I_Com_W = R_WB * (mass_kg / 12.0 * d).asDiagonal() * R_WB.transpose();
  return r;
}

MassProperties pointMassProperties(double mass_kg, const Vec3& p_WC) {
  MassProperties r;
  r.mass_kg = mass_kg;
  r.p_WCom = p_WC;
  return r;
}

Mat3 inertiaAboutPoint(const MassProperties& b, const Vec3& p_WO) {
  return b.I_Com_W + shift(b.mass_kg, b.p_WCom - p_WO);
}

MassProperties combineMassProperties(const MassProperties& a, const MassProperties& b) {
  MassProperties r;
  r.mass_kg = a.mass_kg + b.mass_kg;
  r.volume_m3 = a.volume_m3 + b.volume_m3;
  if (r.mass_kg <= 0) {
    r.p_WCom = 0.5 * (a.p_WCom + b.p_WCom);
    return r;
  }
  r.p_WCom = (a.mass_kg * a.p_WCom + b.mass_kg * b.p_WCom) / r.mass_kg;
  r.I_Com_W = inertiaAboutPoint(a, r.p_WCom) + inertiaAboutPoint(b, r.p_WCom);
  return r;
}

}  // namespace skinbot::design
