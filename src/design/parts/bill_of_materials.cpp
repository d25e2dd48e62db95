#include "design/parts/bill_of_materials.h"

#include <cstdio>
#include <map>

#include "core/error.h"
#include "io/atomic_file.h"

namespace skinbot::design {
namespace {

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string num(double v, const char* fmt = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

}  // namespace

BillOfMaterials buildBillOfMaterials(const RobotSpec& robot, const std::vector<LinkPart>& parts,
                                     const std::vector<BracingUnit>& bracings,
                                     const LinkMassOptions& mass, const BomOptions& o) {
  if (!(o.skin_volume_m3 >= 0)) throwBadInput("BomOptions.skin_volume_m3 must be >= 0");
  if (!(o.skin_density_kg_m3 > 0)) throwBadInput("BomOptions.skin_density_kg_m3 must be > 0");
  BillOfMaterials bom;
  int motors = 0, screws = 0;
  for (const LinkPart& p : parts) {
    motors += static_cast<int>(p.bays.size());
    screws += static_cast<int>(p.holes.size());
  }
  const MotorSpec& m = robot.motor;
  if (motors > 0)
    bom.rows.push_back({m.model + " servo", motors, m.mass_kg, 0.0, "purchased",
                        num(m.size_m.x() * 1e3, "%.1f") + " x " + num(m.size_m.y() * 1e3, "%.1f") +
                            " x " + num(m.size_m.z() * 1e3, "%.1f") + " mm"});
  const double rho_link = mass.resin_density_kg_m3 * mass.print_infill;
  const double rho_brace = mass.resin_density_kg_m3 * mass.bracing_infill;
  for (const LinkPart& p : parts) {
    bom.rows.push_back({"printed link " + p.link_name, 1, p.volume_m3 * rho_link, p.volume_m3,
                        "SLA resin",
                        "infill " + num(mass.print_infill, "%.2f") + ", " +
                            std::to_string(p.bays.size()) + " motor bays"});
    bom.printed_volume_m3 += p.volume_m3;
    bom.printed_mass_kg += p.volume_m3 * rho_link;
  }
  for (const BracingUnit& b : bracings) {
    if (b.mesh_W.numFaces() == 0) continue;
    bom.rows.push_back({"bracing unit " + b.link_name, 1, b.volume_m3 * rho_brace, b.volume_m3,
                        "SLA resin",
                        "infill " + num(mass.bracing_infill, "%.2f") + ", " +
                            std::to_string(b.holes_drilled) + " holes"});
    bom.printed_volume_m3 += b.volume_m3;
    bom.printed_mass_kg += b.volume_m3 * rho_brace;
  }
  std::string screw_name = o.screw_name;
  for (const LinkPart& p : parts)
    if (screw_name.empty() && !p.holes.empty())
      screw_name = "self-tapping screw, " + num(p.holes[0].diameter_m * 1e3, "%.1f") + " mm pilot";
  if (screws > 0)
    bom.rows.push_back({screw_name, screws, mass.screw_mass_kg, 0.0, "steel", "servo mounts"});
  if (o.skin_volume_m3 > 0)
    bom.rows.push_back({"skin", 1, o.skin_volume_m3 * o.skin_density_kg_m3, o.skin_volume_m3,
                        "silicone rubber",
                        "molded, density " + num(o.skin_density_kg_m3) + " kg/m^3"});
  for (const BomRow& r : bom.rows) bom.total_mass_kg += r.totalMassKg();
  return bom;
}

std::string bomToCsv(const BillOfMaterials& bom) {
  std::string s = "item,quantity,unit_mass_kg,total_mass_kg,unit_volume_cm3,material,notes\n";
  for (const BomRow& r : bom.rows)
    s += csvField(r.item) + "," + std::to_string(r.quantity) + "," + num(r.unit_mass_kg) + "," +
         num(r.totalMassKg()) + "," + num(r.unit_volume_m3 * 1e6) + "," + csvField(r.material) +
         "," + csvField(r.notes) + "\n";
  s += "TOTAL,," + std::string(",") + num(bom.total_mass_kg) + "," +
       num(bom.printed_volume_m3 * 1e6) + ",,printed volume in cm^3\n";
  return s;
}

void writeBomCsv(const std::filesystem::path& path, const BillOfMaterials& bom) {
  io::writeFileAtomic(path, bomToCsv(bom));
}

}  // namespace skinbot::design
