#include "pipeline/step_recorder.h"

#include <algorithm>
#include <cmath>

#include "physics/fem/skin_stress.h"
#include "physics/multibody/center_of_mass.h"
#include "physics/multibody/forward_kinematics.h"

namespace skinbot::pipeline {
namespace cp = physics::coupling;
namespace mb = physics::multibody;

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
