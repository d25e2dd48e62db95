#include "pipeline/step_recorder.h"

#include <algorithm>
#include <cmath>

#include "physics/fem/skin_stress.h"
#include "physics/multibody/center_of_mass.h"
#include "physics/multibody/forward_kinematics.h"

namespace skinbot::pipeline {
namespace cp = physics::coupling;
namespace mb = physics::multibody;

namespace {

/// Convex hull (counter-clockwise) of 2D points, monotone chain.
std::vector<Vec2> convexHull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

StepMeasures measureStep(const cp::CoupledModel& model, cp::CoupledData& data, mb::Data& mbd) {
  StepMeasures m;
  const Vec3 com_sk = mb::centerOfMass(model.skeleton, mbd, data.q);
  Vec3 skin_mc = Vec3::Zero();
  for (int v = 0; v < model.skin.numVertices(); ++v)
    skin_mc += model.skin.vertex_mass_kg[v] * data.fem.x.segment<3>(3 * v);
  const double m_sk = model.skeleton.totalMass();
  m.p_WCom = (com_sk * m_sk + skin_mc) / (m_sk + model.skin.total_mass_kg);
  Vec2 moment = Vec2::Zero();
  for (size_t k = 0; k < data.candidates.size(); ++k) {
    if (data.contact_mode[k] == cp::ContactMode::kFree) continue;
    const Vec3 p = data.fem.x.segment<3>(3 * data.candidates[k]);
    m.contact_xy.push_back(p.head<2>());
    m.normal_force_n += data.contact_force[k].z();
    moment += data.contact_force[k].z() * p.head<2>();
  }
  if (m.normal_force_n > 1e-9) m.p_WCop = Vec2(moment / m.normal_force_n);
  m.support_polygon = convexHull(m.contact_xy);
  return m;
}

void startRecord(SimulationRecord& rec, const design::RobotSpec& robot) {
  auto& csv = rec.csv;
  csv << "time_s,root_x_m,root_y_m,root_z_m,quat_w,quat_x,quat_y,quat_z";
  int nj = 0;
  for (const auto& l : robot.links)
    if (l.parent >= 0) {
      csv << "," << l.joint_name << "_rad";
      ++nj;
    }
  for (const auto& l : robot.links)
    if (l.parent >= 0) csv << "," << l.joint_name << "_torque_nm";
  csv << ",contact_normal_force_n,stick_contacts,slide_contacts,cop_x_m,cop_y_m,com_x_m,com_y_m,"
         "com_z_m,glue_violation_m,penetration_m,energy_j,newton_iterations,contact_rounds,"
         "step_time_s\n";
  rec.torque_nm.assign(static_cast<size_t>(nj), {});
}

void recordStep(SimulationRecord& rec, double t, const cp::CoupledData& data,
                const cp::CoupledStepReport& rep, const StepMeasures& m) {
  const int nj = static_cast<int>(rec.torque_nm.size());
  auto& csv = rec.csv;
  csv << t;
  for (int k = 0; k < 7; ++k) csv << "," << data.q[k];
  for (int j = 0; j < nj; ++j) csv << "," << data.q[7 + j];
  for (int j = 0; j < nj; ++j) {
    const double tau = data.tau[6 + j];
    csv << "," << tau;
    rec.torque_nm[static_cast<size_t>(j)].push_back(tau);
    rec.torque_max_nm = std::max(rec.torque_max_nm, std::abs(tau));
  }
  csv << "," << rep.contact_normal_force_n << "," << rep.stick_contacts << ","
      << rep.slide_contacts << ",";
  if (m.p_WCop)
    csv << m.p_WCop->x() << "," << m.p_WCop->y();
  else
    csv << ",";
  csv << "," << m.p_WCom.x() << "," << m.p_WCom.y() << "," << m.p_WCom.z() << ","
      << rep.glue_violation_max_m << "," << rep.penetration_max_m << "," << rep.energy_j << ","
      << rep.newton_iterations << "," << rep.contact_rounds << "," << rep.total_s << "\n";
  rec.t_s.push_back(t);
  rec.step_s.push_back(rep.total_s);
  rec.energy_j.push_back(rep.energy_j);
  rec.normal_force_n.push_back(rep.contact_normal_force_n);
  rec.glue_m.push_back(rep.glue_violation_max_m);
  rec.penetration_m.push_back(rep.penetration_max_m);
  rec.com_z_m.push_back(m.p_WCom.z());
  rec.glue_max_m = std::max(rec.glue_max_m, rep.glue_violation_max_m);
  rec.penetration_max_m = std::max(rec.penetration_max_m, rep.penetration_max_m);
  rec.saturated_steps += rep.saturated_joints > 0;
  rec.capsule_contacts_max = std::max(rec.capsule_contacts_max, rep.capsule_contacts);
  rec.self_contacts_max = std::max(rec.self_contacts_max, rep.self_contacts);
  rec.unconverged_steps += !rep.newton_converged;
}

void recordSnapshot(SimulationRecord& rec, double t, const cp::CoupledModel& model,
                    cp::CoupledData& data, mb::Data& mbd, const design::RobotSpec& robot,
                    int nouter, const StepMeasures& m) {
  FrameSnapshot f;
  f.t_s = t;
  f.outer.resize(nouter, 3);
  for (int v = 0; v < nouter; ++v) f.outer.row(v) = data.fem.x.segment<3>(3 * v).transpose();
  f.stress_pa = physics::fem::vertexVonMisesPa(model.skin, data.fem.x).head(nouter);
  mb::forwardKinematics(model.skeleton, mbd, data.q);
  for (size_t i = 0; i < robot.links.size(); ++i) {
    const auto& l = robot.links[i];
    auto world = [&](const Vec3& p_rest) {
      return Vec3(mbd.p_WL[i] + mbd.R_WL[i] * (p_rest - l.p_WJ));
    };
    f.links.push_back({world(l.startW()), world(l.endW())});
    if (l.motor) f.joints.push_back(mbd.p_WL[i]);
  }
  for (size_t k = 0; k < data.candidates.size(); ++k)
    if (data.contact_mode[k] != cp::ContactMode::kFree)
      f.forces.push_back({data.fem.x.segment<3>(3 * data.candidates[k]), data.contact_force[k]});
  f.support = m.support_polygon;
  if (m.p_WCop) f.cop = Vec3(m.p_WCop->x(), m.p_WCop->y(), 0.0);
  rec.frames.push_back(std::move(f));
  for (int i = 0; i < data.fem.x.size(); ++i)
    rec.positions.push_back(static_cast<float>(data.fem.x[i]));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace skinbot::pipeline
