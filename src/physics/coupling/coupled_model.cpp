#include "physics/coupling/coupled_model.h"

#include <set>
#include <string>

#include "core/error.h"

namespace skinbot::physics::coupling {

void validateCoupledModel(const CoupledModel& m) {
  const int nv = m.skin.numVertices();
  const int nl = m.skeleton.numLinks();
  if (!(m.timestep_s > 0)) throwBadInput("coupled model: timestep_s must be > 0");
  if (!m.skin.fixed_vertices.empty())
    throwBadInput(
        "coupled model: the skin model must have no fixed vertices (glue vertices move with the "
        "skeleton)");
  std::set<int> seen;
  for (size_t i = 0; i < m.glue.size(); ++i) {
    const GlueVertex& g = m.glue[i];
    const std::string where = "coupled model: glue[" + std::to_string(i) + "]";
    if (g.vertex < 0 || g.vertex >= nv)
      throwBadInput(where + ": vertex " + std::to_string(g.vertex) + " out of range [0, " +
                    std::to_string(nv) + ")");
    if (g.link < 0 || g.link >= nl)
      throwBadInput(where + ": link " + std::to_string(g.link) + " out of range [0, " +
                    std::to_string(nl) + ")");
    if (!seen.insert(g.vertex).second)
      throwBadInput(where + ": vertex " + std::to_string(g.vertex) + " is glued twice");
    if (!g.p_LP.allFinite()) throwBadInput(where + ": attachment point is not finite");
  }
  for (int c : m.contact.candidates)
    if (c < 0 || c >= nv)
      throwBadInput("coupled model: contact candidate " + std::to_string(c) + " out of range");
  if (m.contact.friction_mu < 0) throwBadInput("coupled model: friction_mu must be >= 0");
  if (m.contact.max_rounds < 1) throwBadInput("coupled model: contact max_rounds must be >= 1");
  if (!(m.servo.kp_nm_per_rad > 0) || m.servo.kd_nms_per_rad < 0)
    throwBadInput("coupled model: servo gains need kp > 0 and kd >= 0");
}

}  // namespace skinbot::physics::coupling

#include "physics/multibody/data.h"
#include "physics/multibody/forward_kinematics.h"

namespace skinbot::physics::coupling {

std::vector<GlueVertex> glueAtConfiguration(const multibody::Model& skeleton, const VecX& q0,
                                            const MatX3& skin_rest,
                                            const std::vector<std::pair<int, int>>& vertex_link) {
  multibody::Data data(skeleton);
  multibody::forwardKinematics(skeleton, data, q0);
  std::vector<GlueVertex> out;
  out.reserve(vertex_link.size());
  for (const auto& [v, l] : vertex_link) {
    if (v < 0 || v >= skin_rest.rows())
      throwBadInput("glueAtConfiguration: vertex " + std::to_string(v) + " out of range");
    if (l < 0 || l >= skeleton.numLinks())
      throwBadInput("glueAtConfiguration: link " + std::to_string(l) + " out of range");
    GlueVertex g;
    g.vertex = v;
    g.link = l;
    g.p_LP = data.R_WL[l].transpose() * (skin_rest.row(v).transpose() - data.p_WL[l]);
    out.push_back(g);
  }
  return out;
}

}  // namespace skinbot::physics::coupling
