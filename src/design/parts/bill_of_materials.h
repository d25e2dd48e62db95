#pragma once
/// Bill of materials of a skinned robot: servos, printed links, bracing units, screws and the
/// skin's rubber, with unit masses and volumes; as rows for the PDF table and as CSV.
#include <filesystem>
#include <string>
#include <vector>

#include "design/parts/bracing_unit.h"
#include "design/parts/link_mass.h"
#include "design/parts/link_part.h"
#include "design/robot_spec.h"

namespace skinbot::design {

/// One line of the bill of materials.
struct BomRow {
  std::string item;           ///< e.g. "MG995R servo", "printed link front_left_foot"
  int quantity = 0;           ///< >= 0
  double unit_mass_kg = 0;    ///< per piece (kg)
  double unit_volume_m3 = 0;  ///< per piece (m³): printed or molded volume; 0 if not relevant
  std::string material;       ///< "SLA resin", "silicone rubber", "steel", "purchased"
  std::string notes;
  [[nodiscard]] double totalMassKg() const { return quantity * unit_mass_kg; }
  [[nodiscard]] double totalVolumeM3() const { return quantity * unit_volume_m3; }
};

struct BillOfMaterials {
  std::vector<BomRow> rows;
  double total_mass_kg = 0;      ///< sum of row masses
  double printed_volume_m3 = 0;  ///< printed links and bracing units (mesh volume)
  double printed_mass_kg = 0;    ///< their mass (density x infill)
};

struct BomOptions {
  double skin_volume_m3 = 0;           ///< molded skin volume (m³, >= 0; e.g. the tet mesh volume)
  double skin_density_kg_m3 = 1100.0;  ///< (kg/m³, > 0)
  /// Screw row name; empty: "self-tapping screw, <d> mm pilot" from the parts' pilot holes.
  std::string screw_name;
};

/// Rows in this order: servos (one row per model, count = bays), printed links (one per
/// link, link order), bracing units (one per non-empty unit), screws (one per pilot hole),
/// skin rubber (if skin_volume_m3 > 0). Masses use `mass` (density x infill); totals are the
/// sums of the rows. Throws Error(kBadInput) for negative inputs.
BillOfMaterials buildBillOfMaterials(const RobotSpec& robot, const std::vector<LinkPart>& parts,
                                     const std::vector<BracingUnit>& bracings,
                                     const LinkMassOptions& mass, const BomOptions& options = {});

/// CSV: header "item,quantity,unit_mass_kg,total_mass_kg,unit_volume_cm3,material,notes",
/// one line per row (fields with commas or quotes are quoted), then a "TOTAL" line.
std::string bomToCsv(const BillOfMaterials& bom);

/// Writes bomToCsv atomically (io/atomic_file.h). Throws Error(kIo).
void writeBomCsv(const std::filesystem::path& path, const BillOfMaterials& bom);

}  // namespace skinbot::design
