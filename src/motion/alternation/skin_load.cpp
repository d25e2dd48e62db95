#include "motion/alternation/skin_load.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <string>

#include "core/error.h"
#include "physics/multibody/data.h"
#include "physics/multibody/forward_kinematics.h"

namespace skinbot::motion {
namespace mb = physics::multibody;

std::vector<LumpedSkin> lumpedSkin(const mb::Model& with_skin, const mb::Model& bare) {
  if (with_skin.numLinks() != bare.numLinks())
    throwBadInput("lumpedSkin: the models have " + std::to_string(with_skin.numLinks()) +
                  " and " + std::to_string(bare.numLinks()) + " links");
  std::vector<LumpedSkin> out(static_cast<size_t>(bare.numLinks()));
  for (int k = 0; k < bare.numLinks(); ++k) {
    const mb::Link& a = with_skin.links[k];
    const mb::Link& b = bare.links[k];
    const double m = a.mass_kg - b.mass_kg;
    if (m < -1e-12)
      throwBadInput("lumpedSkin: link '" + b.name + "' is lighter with the skin (" +
                    std::to_string(a.mass_kg) + " kg) than without (" +
                    std::to_string(b.mass_kg) + " kg)");
    if (m <= 1e-12) continue;
    out[k].mass_kg = m;
    out[k].p_LCom = (a.mass_kg * a.p_LCom - b.mass_kg * b.p_LCom) / m;
  }
  return out;
}

namespace {

/// Adds a force applied at world point p to link k's load (link axes, about its origin).
void addForce(std::vector<LinkLoad>& loads, const mb::Data& d, int k, const Vec3& f_W,
              const Vec3& p_W) {
  const Mat3& R = d.R_WL[k];
  loads[k].force_L += R.transpose() * f_W;
  loads[k].torque_L += R.transpose() * (p_W - d.p_WL[k]).cross(f_W);
}

}  // namespace

std::vector<LinkLoad> skinLinkLoads(const physics::coupling::CoupledModel& model,
                                    const physics::coupling::CoupledData& data,
                                    const VecXi& vertex_link,
                                    const std::vector<LumpedSkin>& lumped) {
  const mb::Model& sk = model.skeleton;
  const int L = sk.numLinks();
  const int nV = model.skin.numVertices();
  if (vertex_link.size() != nV)
    throwBadInput("skinLinkLoads: vertex_link has " + std::to_string(vertex_link.size()) +
                  " entries for " + std::to_string(nV) + " skin vertices");
  if (!lumped.empty() && static_cast<int>(lumped.size()) != L)
    throwBadInput("skinLinkLoads: lumped skin has " + std::to_string(lumped.size()) +
                  " entries for " + std::to_string(L) + " links");
  if (data.glue_force.size() != 3 * static_cast<int>(model.glue.size()))
    throwBadInput("skinLinkLoads: the data's glue forces do not match the model's glue");
  mb::Data d(sk);
  mb::forwardKinematics(sk, d, data.q);
  std::vector<LinkLoad> loads(static_cast<size_t>(L));
  for (size_t g = 0; g < model.glue.size(); ++g) {
    const auto& gv = model.glue[g];
    const Vec3 p_W = d.R_WL[gv.link] * gv.p_LP + d.p_WL[gv.link];
    addForce(loads, d, gv.link, -data.glue_force.segment<3>(3 * static_cast<int>(g)), p_W);
  }
  for (int k = 0; k < L && !lumped.empty(); ++k) {
    if (lumped[k].mass_kg <= 0) continue;
    const Vec3 p_W = d.R_WL[k] * lumped[k].p_LCom + d.p_WL[k];
    addForce(loads, d, k, -lumped[k].mass_kg * sk.gravity_W, p_W);
  }
  const size_t nc = std::min(data.candidates.size(), data.contact_force.size());
  for (size_t c = 0; c < nc; ++c) {
    const Vec3& f = data.contact_force[c];
    if (f.isZero(0)) continue;
    const int v = data.candidates[c];
    const int k = vertex_link(v);
    if (k < 0 || k >= L)
      throwBadInput("skinLinkLoads: skin vertex " + std::to_string(v) + " follows link " +
                    std::to_string(k) + ", not one of the " + std::to_string(L) + " links");
    addForce(loads, d, k, -f, data.fem.x.segment<3>(3 * v));
  }
  return loads;
}

std::vector<mb::LinkWrench> loadsAsWrenches(const mb::Model& model, const VecX& q,
                                            const std::vector<LinkLoad>& loads) {
  if (static_cast<int>(loads.size()) != model.numLinks())
    throwBadInput("loadsAsWrenches: " + std::to_string(loads.size()) + " loads for " +
                  std::to_string(model.numLinks()) + " links");
  mb::Data d(model);
  mb::forwardKinematics(model, d, q);
  std::vector<mb::LinkWrench> w(loads.size());
  for (size_t k = 0; k < loads.size(); ++k) {
    w[k].force_W = d.R_WL[k] * loads[k].force_L;
    w[k].torque_W = d.R_WL[k] * loads[k].torque_L;
    w[k].p_LP = Vec3::Zero();
  }
  return w;
}

std::vector<std::vector<LinkLoad>> smoothLoads(const std::vector<std::vector<LinkLoad>>& loads,
                                               int half_window) {
  if (half_window <= 0 || loads.empty()) return loads;
  const int N = static_cast<int>(loads.size());
  std::vector<std::vector<LinkLoad>> out(loads.size());
  for (int i = 0; i < N; ++i) {
    const int a = std::max(0, i - half_window), b = std::min(N - 1, i + half_window);
    out[i].resize(loads[i].size());
    for (int j = a; j <= b; ++j) {
      if (loads[j].size() != loads[i].size())
        throwBadInput("smoothLoads: frame " + std::to_string(j) + " has " +
                      std::to_string(loads[j].size()) + " links, frame " + std::to_string(i) +
                      " " + std::to_string(loads[i].size()));
      for (size_t k = 0; k < loads[i].size(); ++k) {
        out[i][k].force_L += loads[j][k].force_L;
        out[i][k].torque_L += loads[j][k].torque_L;
      }
    }
    for (auto& l : out[i]) {
      l.force_L /= (b - a + 1);
      l.torque_L /= (b - a + 1);
    }
  }
  return out;
}

}  // namespace skinbot::motion
