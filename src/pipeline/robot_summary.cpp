#include "pipeline/robot_summary.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numbers>

#include "core/units.h"

namespace skinbot::pipeline {
using nlohmann::json;

namespace {
double round6(double x) { return std::round(x * 1e6) / 1e6; }
std::string axisName(const Vec3& a) {
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(a[k]) - 1.0) < 1e-9) return std::string(a[k] > 0 ? "+" : "-") + names[k];
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f, %.2f)", a.x(), a.y(), a.z());
  return buf;
}
}  // namespace

nlohmann::json stageTimesJson(const StageTimes& times) {
  nlohmann::json t = nlohmann::json::object();
  for (const auto& [k, v] : times.all()) t[k] = std::round(v * 1000.0) / 1000.0;
  return t;
}

std::string reportDate() {
  std::time_t t = std::time(nullptr);
  if (const char* e = std::getenv("SOURCE_DATE_EPOCH"); e && *e)
    t = static_cast<std::time_t>(std::atoll(e));
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", std::gmtime(&t));
  return buf;
}

json robotSummary(const design::RobotSpec& r, const mesh::MeshReport& body) {
  json j;
  j["robot"] = r.name;
  j["robot_title"] = r.title;
  j["template"] = r.template_name;
  j["template_title"] = r.template_title;
  j["joints"] = r.numMotorJoints();
  j["links"] = static_cast<int>(r.links.size());
  j["skin_vertices"] = nullptr;             // tetrahedral skin: design stage
  j["glue_vertices"] = nullptr;             // design stage
  j["per_frame_optimization_s"] = nullptr;  // motion stage
  j["body_surface_vertices"] = body.vertices;
  j["body_surface_faces"] = body.faces;
  auto r3 = [](double x) { return std::round(x * 1e3) / 1e3; };
  j["body_size_m"] = {r3(body.bbox_max.x() - body.bbox_min.x()),
                      r3(body.bbox_max.y() - body.bbox_min.y()),
                      r3(body.bbox_max.z() - body.bbox_min.z())};
  j["body_area_m2"] = std::round(body.area_m2 * 1e4) / 1e4;
  j["body_volume_m3"] = round6(body.signed_volume_m3);
  j["body_watertight"] = body.watertight();
  // Masses (weight_kg, skin_mass_kg, mass_breakdown_kg) come from the design (designSummary):
  // the parts and the tetrahedral shell, one value for each quantity.
  j["weight_target_kg"] = r.total_mass_kg;
  j["standing_height_m"] = round6(r.root_height_m);
  j["motor"] = {{"model", r.motor.model},
                {"torque_limit_nm", r.motor.torque_limit_nm},
                {"stall_torque_nm", r.motor.stall_torque_nm},
                {"voltage_v", r.motor.voltage_v},
                {"mass_kg", r.motor.mass_kg},
                {"size_m", {r.motor.size_m.x(), r.motor.size_m.y(), r.motor.size_m.z()}}};
  json soft = json::array();
  for (const auto& s : r.skin.soft_regions)
    soft.push_back({{"name", s.name}, {"youngs_modulus_factor", s.youngs_modulus_factor}});
  j["skin"] = {{"material", "neo-Hookean"},
               {"youngs_modulus_pa", r.skin.youngs_modulus_pa},
               {"poisson_ratio", r.skin.poisson_ratio},
               {"density_kg_m3", r.skin.density_kg_m3},
               {"thickness_m", r.skin.thickness_m},
               {"foot_thickness_m", r.skin.foot_thickness_m},
               {"soft_regions", soft}};
  return j;
}

json jointTable(const design::RobotSpec& r) {
  json rows = json::array();
  for (const auto& l : r.links) {
    if (l.parent < 0) continue;
    char lo[32], hi[32];
    std::snprintf(lo, sizeof lo, "%.0f", l.lower_rad * kRadToDeg);
    std::snprintf(hi, sizeof hi, "%.0f", l.upper_rad * kRadToDeg);
    rows.push_back({{"name", l.joint_name},
                    {"link", l.name},
                    {"parent", r.links[static_cast<size_t>(l.parent)].name},
                    {"axis", axisName(l.axis_W)},
                    {"lower_deg", std::stod(lo)},
                    {"upper_deg", std::stod(hi)},
                    {"motor", l.motor ? r.motor.model : std::string("passive")},
                    {"torque_limit_nm", design::jointTorqueLimit(r, l)}});
  }
  return rows;
}

json linkTable(const design::RobotSpec& r) {
  json rows = json::array();
  for (const auto& l : r.links) {
    rows.push_back(
        {{"link", l.name},
         {"parent", l.parent >= 0 ? r.links[static_cast<size_t>(l.parent)].name : std::string("-")},
         {"length_m", round6(l.length_m)},
         {"mass_kg", round6(l.mass_kg)},
         {"printed_kg", round6(l.printed_mass_kg)},
         {"servos_kg", round6(l.motor_mass_kg)},
         {"payload_kg", round6(l.payload_mass_kg)},
         {"com_m", {round6(l.p_WCom.x()), round6(l.p_WCom.y()), round6(l.p_WCom.z())}}});
  }
  return rows;
}

}  // namespace skinbot::pipeline
