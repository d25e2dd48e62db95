// The simulation skin (pipeline::buildSkinnedRobot) carries the robot's folding regions.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "design/folding_regions.h"
#include "design/robot_spec.h"
#include "pipeline/skinned_robot.h"

namespace skinbot {

TEST(SkinnedRobotFolding, AnkleFoldsAddVerticesAndKeepTheShellValid) {
  design::RobotSpec robot = design::loadRobot(SKINBOT_SOURCE_DIR "/robots/beetle/robot.toml");
  pipeline::SkinnedRobotOptions so;
  so.skin_vertices = 2000;
  const pipeline::SkinnedRobot smooth = pipeline::buildSkinnedRobot(robot, so);
  robot.skin.folding_regions = design::defaultFoldingRegions(robot);
  ASSERT_EQ(robot.skin.folding_regions.size(), 4u);  // the four ankles
  const pipeline::SkinnedRobot folded = pipeline::buildSkinnedRobot(robot, so);
  // The grooves are resolved by local refinement: more vertices, the same glue links.
  EXPECT_GT(folded.design.shell.tets.numVertices(), smooth.design.shell.tets.numVertices());
  EXPECT_EQ(folded.design.shell.quality.inverted_final, 0);
  EXPECT_GT(folded.design.shell.quality.min_dihedral_deg, 0.0);
  ASSERT_EQ(folded.design.glue.count_per_link.size(), smooth.design.glue.count_per_link.size());
  for (size_t i = 0; i < folded.design.glue.count_per_link.size(); ++i)
    EXPECT_GT(folded.design.glue.count_per_link[i], 0) << robot.links[i].name;
  // The folded outer surface has a larger area than the smooth one.
  auto area = [](const pipeline::SkinnedRobot& s) {
    double a = 0;
    const auto& V = s.design.shell.tets.V;
    for (int f = 0; f < s.design.shell.outer_faces.rows(); ++f) {
      const Vec3 p = V.row(s.design.shell.outer_faces(f, 0)), q = V.row(s.design.shell.outer_faces(f, 1)),
                 r = V.row(s.design.shell.outer_faces(f, 2));
      a += 0.5 * (q - p).cross(r - p).norm();
    }
    return a;
  };
  EXPECT_GT(area(folded), area(smooth));
}

}  // namespace skinbot
