// Issue 14: test-made quadruped meshes that the design stage used to refuse or leave without
// sole patches (rounded feet, small hooves; a long neck, 0.5 m, still fails: one front foot's
// skin ends more than 12 mm above the ground and its inner skin surface self-intersects, see
// README, "Not yet invariant"), each written as an OBJ with a
// robot file (the cow's, template 3, embedded), designed at 3,000 skin vertices without
// fabrication: the design succeeds, every foot gets its 5 sole patches (cut flat and refined
// where needed, and reported), every link that carries skin has glue, the parts are closed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "design/design_invariance.h"
#include "design/made_quadruped.h"
#include "mesh/mesh_check.h"

namespace flat_soles_heavy_test {

using namespace skinbot;
using namespace invariance;

struct Case {
  const char* name;
  double leg_radius_m, foot_radius_m, neck_length_m;
};

class MadeQuadruped : public ::testing::TestWithParam<Case> {};

TEST_P(MadeQuadruped, DesignsWithSolesGlueAndClosedParts) {
  const Case c = GetParam();
  const fs::path dir = fs::temp_directory_path() / (std::string("skinbot_made_") + c.name);
  fs::create_directories(dir);
  writeText(dir / "body.obj",
            exactObj(quadruped(c.leg_radius_m, c.foot_radius_m, c.neck_length_m)));
  BodyKeys keys;
  keys.length_m = 1.0;
  keys.up_axis = "+z";
  keys.forward_axis = "+x";
  const fs::path toml =
      writeRobotCopy(fs::path(SKINBOT_SOURCE_DIR) / "robots/cow/robot.toml", dir, "body.obj", keys);
  design::DesignOptions o = testOptions(3000);
  o.skeletal_line = false;
  const design::DesignedRobot d = design::designRobot(design::loadRobot(toml), o);
  fs::remove_all(dir);
  for (const auto& w : d.warnings) std::printf("  %s: %s\n", c.name, w.c_str());
  ASSERT_EQ(d.soles.size(), 20u) << "every foot has its 5 patches";
  for (const auto& p : d.soles) EXPECT_GT(p.area_m2, 0.0) << p.leg << " " << p.patch;
  ASSERT_EQ(d.flat_soles.feet.size(), 4u);
  for (size_t i = 0; i < d.robot.links.size(); ++i) {
    const bool buried =
        std::count(d.glue.buried_links.begin(), d.glue.buried_links.end(), static_cast<int>(i)) > 0;
    if (!buried) EXPECT_GT(d.glue.count_per_link[i], 0) << d.robot.links[i].name;
    const mesh::MeshReport r = mesh::checkMesh(d.links[i].part.mesh_W);
    EXPECT_TRUE(r.watertight()) << d.robot.links[i].name << " part";
  }
}

INSTANTIATE_TEST_SUITE_P(Issue14, MadeQuadruped,
                         ::testing::Values(Case{"rounded_feet", 0.05, 0.045, 0.2},
                                           Case{"small_hooves", 0.05, 0.012, 0.2}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace flat_soles_heavy_test
