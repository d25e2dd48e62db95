#include "motion/spacetime/spacetime_feet.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <string>

#include "core/error.h"
#include "physics/multibody/inverse_dynamics_t.h"

namespace skinbot::motion {
namespace mb = physics::multibody;

std::vector<SpacetimeFoot> feetFromRobot(const design::RobotSpec& robot, const GaitPlan& plan) {
  std::vector<SpacetimeFoot> feet;
  for (const FootPlan& fp : plan.feet) {
    if (fp.foot_link <= 0 || fp.foot_link >= static_cast<int>(robot.links.size())) {
      throwBadInput("spacetime feet: plan foot '" + fp.leg + "' has link " +
                    std::to_string(fp.foot_link) + ", not a link of robot '" + robot.name + "'");
    }
    const design::SkeletonLink& l = robot.links[fp.foot_link];
    SpacetimeFoot f;
    f.link = fp.foot_link;
    const Vec3 tip = l.endW();
    f.p_LSole = Vec3(tip.x(), tip.y(), 0.0) - l.p_WJ;  // link frames are world-aligned at rest
    f.radius_m = 0.5 * std::max(l.width_m, 0.01) + robot.skin.foot_thickness_m;
    feet.push_back(f);
  }
  return feet;
}

std::vector<SpacetimeFoot> feetFromDesign(const design::DesignedRobot& design,
                                          const GaitPlan& plan) {
  std::vector<SpacetimeFoot> feet = feetFromRobot(design.robot, plan);
  for (SpacetimeFoot& f : feet) {
    std::vector<Vec3> pts;
    for (const design::SolePatch& p : design.soles)
      if (p.foot_link == f.link)
        for (int v : p.vertices) pts.push_back(design.outer_surface.V.row(v).transpose());
    if (pts.size() < 3) continue;
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : pts) c += p;
    c /= static_cast<double>(pts.size());
    f.p_LSole = Vec3(c.x(), c.y(), 0.0) - design.robot.links[f.link].p_WJ;
    f.radius_m = 0;
    f.outline_m.clear();
    for (const Vec3& p : pts) {
      const Vec2 d = (p - c).head<2>();
      f.radius_m = std::max(f.radius_m, d.norm());
      f.outline_m.push_back(d);
    }
    f.radius_m = std::max(f.radius_m, 1e-3);
  }
  return feet;
}

SpacetimeOptions spacetimeOptionsFor(const design::RobotSpec& robot) {
  SpacetimeOptions o;
  o.max_speed_rad_s = robot.motor.max_speed_rad_s;
  return o;
}

double addSkinMass(mb::Model& model, const VecX& q_rest, const TetMesh& skin, const VecXi& skinning,
                   double density_kg_m3) {
  if (!(density_kg_m3 > 0)) throwBadInput("addSkinMass: density_kg_m3 must be > 0");
  if (q_rest.size() != model.nq()) throwBadInput("addSkinMass: q_rest must have nq entries");
  if (skinning.size() != skin.numVertices()) {
    throwBadInput("addSkinMass: skinning has " + std::to_string(skinning.size()) + " entries for " +
                  std::to_string(skin.numVertices()) + " skin vertices");
  }
  // Step 1: lumped vertex masses.
  VecX m_v = VecX::Zero(skin.numVertices());
  for (int t = 0; t < skin.numTets(); ++t) {
    const Vec3 a = skin.V.row(skin.T(t, 0)), b = skin.V.row(skin.T(t, 1)),
               c = skin.V.row(skin.T(t, 2)), d = skin.V.row(skin.T(t, 3));
    const double vol = std::abs((b - a).dot((c - a).cross(d - a))) / 6.0;
    for (int j = 0; j < 4; ++j) m_v(skin.T(t, j)) += 0.25 * vol * density_kg_m3;
  }
  // Step 2: rest link frames.
  mb::KinematicsT<double> k(model);
  const Eigen::Quaterniond quat(q_rest(3), q_rest(4), q_rest(5), q_rest(6));
  mb::forwardPosesT<double>(model, Vec3(q_rest.head<3>()), quat.normalized().toRotationMatrix(),
                            VecX(q_rest.tail(model.numJoints())), k);
  // Step 3: per link, accumulate mass, first and second moments in the link frame.
  const int L = model.numLinks();
  std::vector<double> mass(L, 0.0);
  std::vector<Vec3> first(L, Vec3::Zero());
  std::vector<Mat3> second(L, Mat3::Zero());  // sum m p p^T
  for (int v = 0; v < skin.numVertices(); ++v) {
    const int l = skinning(v);
    if (l < 0 || l >= L) {
      throwBadInput("addSkinMass: skin vertex " + std::to_string(v) + " follows link " +
                    std::to_string(l) + " (model has " + std::to_string(L) + ")");
    }
    const Vec3 p = k.R_WL[l].transpose() * (Vec3(skin.V.row(v).transpose()) - k.p_WL[l]);
    mass[l] += m_v(v);
    first[l] += m_v(v) * p;
    second[l] += m_v(v) * p * p.transpose();
  }
  // Step 4: combine with each link's own inertia (parallel axis theorem).
  for (int l = 0; l < L; ++l) {
    if (mass[l] <= 0) continue;
    mb::Link& link = model.links[l];
    const double M = link.mass_kg + mass[l];
    const Vec3 c = (link.mass_kg * link.p_LCom + first[l]) / M;
    auto shift = [](double m, const Vec3& d) {
      return Mat3(m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
    };
    // Skin points about c: sum m (|p - c|^2 I - (p - c)(p - c)^T).
    const Mat3 S = second[l] - first[l] * c.transpose() - c * first[l].transpose() +
                   mass[l] * c * c.transpose();
    const Mat3 I_skin = S.trace() * Mat3::Identity() - S;
    link.I_Com_L = link.I_Com_L + shift(link.mass_kg, link.p_LCom - c) + I_skin;
    link.mass_kg = M;
    link.p_LCom = c;
  }
  return m_v.sum();
}

}  // namespace skinbot::motion
