#include "pipeline/run_motion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "report/format_quantity.h"

namespace skinbot::pipeline {
namespace {

using json = nlohmann::json;

/// The largest value of a per-motor object ({"joint": value, ...}); NaN when there is none.
double largestOf(const json& per_motor) {
  double m = std::numeric_limits<double>::quiet_NaN();
  if (!per_motor.is_object()) return m;
  for (const auto& [joint, v] : per_motor.items())
    if (v.is_number()) m = std::isnan(m) ? v.get<double>() : std::max(m, v.get<double>());
  return m;
}

double number(const json& figures, const char* key) {
  return figures.is_object() && figures.contains(key) && figures[key].is_number()
             ? figures[key].get<double>()
             : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

json runMotionFigures(const json& ps) {
  json m;
  for (const char* k :
       {"feasible", "binding_constraints", "rounds", "converged", "gait", "frames", "timestep_s",
        "speed_asked_m_s", "skin_vertices", "youngs_modulus_pa", "skin_model", "spacetime_s",
        "spacetime_iterations", "per_frame_optimization_s", "plan", "simulation", "baseline"})
    m[k] = ps.contains(k) ? ps[k] : json(nullptr);
  return m;
}

json runMotionReportData(const json& motion) {
  json d;
  if (motion.contains("error")) {
    d["error"] = motion["error"];
    return d;
  }
  const bool feasible = motion.value("feasible", false);
  d["verdict"] = feasible ? "Feasible: the full simulation confirms the plan."
                          : "No feasible plan: the full simulation does not confirm it (the "
                            "binding constraints are listed below).";
  d["gait"] = motion.value("gait", std::string());
  d["frames"] = motion.value("frames", 0);
  d["timestep"] = report::formatQuantity(motion.value("timestep_s", 0.0), "s");
  d["skin_vertices"] = motion.value("skin_vertices", 0);
  d["modulus"] = report::formatQuantity(motion.value("youngs_modulus_pa", 0.0), "Pa");
  d["rounds"] = motion.value("rounds", 0);
  d["converged"] = motion.value("converged", false) ? "converged" : "not converged";
  struct Row {
    const char* label;
    const char* key;  ///< a figure key, or "" for the per-motor largest of `per_motor`
    const char* per_motor;
    const char* unit;
  };
  const Row rows[] = {
      {"distance", "distance_m", "", "m"},
      {"speed", "speed_m_s", "", "m/s"},
      {"root roll range", "root_roll_range_deg", "", "°"},
      {"root pitch range", "root_pitch_range_deg", "", "°"},
      {"backward slips", "backward_slips", "", ""},
      {"smallest COP margin (positive inside)", "cop_margin_min_m", "", "m"},
      {"frames with the COP outside", "cop_outside_frames", "", ""},
      {"frames with unscheduled contact", "unscheduled_contact_frames", "", ""},
      {"largest motor torque", "", "torque_max_nm", "N·m"},
      {"largest share of frames at the torque limit", "", "saturated_fraction", "%"},
  };
  json table = json::array();
  for (const Row& r : rows) {
    json row;
    row["quantity"] = r.label;
    for (const char* obj : {"plan", "simulation", "baseline"}) {
      const json& f = motion.contains(obj) ? motion[obj] : json();
      double v = *r.key ? number(f, r.key) : largestOf(f.is_object() && f.contains(r.per_motor)
                                                           ? f[r.per_motor]
                                                           : json());
      const std::string unit = r.unit;
      if (unit == "%") v *= 100;
      const bool count = unit.empty();
      row[obj] = std::isnan(v) ? std::string("n/a")
                 : count       ? std::to_string(static_cast<long long>(std::llround(v)))
                               : report::formatQuantity(v, unit, 3);
    }
    table.push_back(row);
  }
  d["rows"] = table;
  json binding = json::array();
  if (motion.contains("binding_constraints") && motion["binding_constraints"].is_array())
    for (const auto& b : motion["binding_constraints"])
      binding.push_back({{"kind", b.value("kind", std::string())},
                         {"name", b.value("name", std::string())},
                         {"detail", b.value("detail", std::string())}});
  d["binding"] = binding;
  d["has_binding"] = !binding.empty();
  return d;
}

}  // namespace skinbot::pipeline
