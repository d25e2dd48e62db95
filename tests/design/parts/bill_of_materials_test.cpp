// Bill of materials (design/parts/bill_of_materials.h): rows add up, CSV is well formed.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "design/parts/bill_of_materials.h"
#include "design/parts/link_part.h"
#include "design/robot_spec.h"

using namespace skinbot;

TEST(PartsBom, RowsAddUpAndCsvHasOneLinePerRow) {
  const design::RobotSpec robot =
      design::loadRobot(SKINBOT_SOURCE_DIR "/robots/beetle/robot.toml", false);
  // Two links are enough: the torso (4 shoulder bays) and a foot (none).
  std::vector<design::LinkPart> parts = {
      design::buildLinkPart(robot, 0),
      design::buildLinkPart(robot, robot.linkIndex("rear_left_foot"))};
  design::BracingUnit fake;  // a unit given by its mesh volume only
  fake.link_name = "rear_left_foot";
  fake.volume_m3 = 2e-6;
  fake.mesh_W.F.resize(1, 3);
  design::LinkMassOptions mo;
  mo.print_infill = 0.5;
  mo.bracing_infill = 1.0;
  design::BomOptions bo;
  bo.skin_volume_m3 = 1e-4;
  bo.screw_name = "M3 x 10, pan head";  // a comma: the CSV field is quoted
  const design::BillOfMaterials bom = design::buildBillOfMaterials(robot, parts, {fake}, mo, bo);
  ASSERT_EQ(bom.rows.size(), 6u);  // servo, 2 links, 1 bracing, screws, skin
  EXPECT_EQ(bom.rows[0].quantity, 4);
  EXPECT_EQ(bom.rows[4].quantity, 16);
  double sum = 0;
  for (const auto& r : bom.rows) sum += r.quantity * r.unit_mass_kg;
  EXPECT_NEAR(bom.total_mass_kg, sum, 1e-15);
  const double printed = (parts[0].volume_m3 + parts[1].volume_m3) * 1150 * 0.5 + 2e-6 * 1150;
  const double expect = 4 * robot.motor.mass_kg + printed + 16 * mo.screw_mass_kg + 1e-4 * 1100;
  EXPECT_NEAR(bom.total_mass_kg, expect, 1e-12);
  EXPECT_NEAR(bom.printed_mass_kg, printed, 1e-12);
  const std::string csv = design::bomToCsv(bom);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 8);
  EXPECT_NE(csv.find("\"M3 x 10, pan head\""), std::string::npos);
  EXPECT_EQ(csv.rfind("TOTAL,", std::string::npos) != std::string::npos, true);
  bo.skin_volume_m3 = -1;
  EXPECT_THROW(design::buildBillOfMaterials(robot, parts, {}, mo, bo), Error);
}
