#include "physics/coupling/step_measures.h"

#include <algorithm>

#include "physics/contact/support_polygon.h"
#include "physics/multibody/center_of_mass.h"

namespace skinbot::physics::coupling {

StepMeasures measureStep(const CoupledModel& model, CoupledData& data, multibody::Data& mbd) {
  StepMeasures m;
  const Vec3 com_sk = multibody::centerOfMass(model.skeleton, mbd, data.q);
  Vec3 skin_mc = Vec3::Zero();
  for (int v = 0; v < model.skin.numVertices(); ++v)
    skin_mc += model.skin.vertex_mass_kg[v] * data.fem.x.segment<3>(3 * v);
  const double m_sk = model.skeleton.totalMass();
  m.p_WCom = (com_sk * m_sk + skin_mc) / (m_sk + model.skin.total_mass_kg);
  Vec2 moment = Vec2::Zero();
  for (size_t k = 0; k < data.candidates.size(); ++k) {
    if (data.contact_mode[k] == ContactMode::kFree) continue;
    const Vec3 p = data.fem.x.segment<3>(3 * data.candidates[k]);
    m.contact_vertices.push_back(data.candidates[k]);
    m.contact_xy.push_back(p.head<2>());
    m.normal_force_n += data.contact_force[k].z();
    moment += data.contact_force[k].z() * p.head<2>();
  }
  if (m.normal_force_n > 1e-9) m.p_WCop = Vec2(moment / m.normal_force_n);
  m.support_polygon = contact::supportPolygon(m.contact_xy);
  return m;
}

}  // namespace skinbot::physics::coupling
