// Golden renders of the built-in robots: the renderer, the robot scene and the robots' data
// (skeleton, body meshes) together. Regenerate with SKINBOT_UPDATE_GOLDEN=1
// (docs/golden_images.md).
#include "scenes/robot_scene.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "design/robot_spec.h"
#include "report/render/renderer.h"
#include "support/golden.h"

using namespace skinbot;
namespace fs = std::filesystem;

class RobotGolden : public ::testing::TestWithParam<const char*> {};

TEST_P(RobotGolden, PerspectiveRenderMatchesTheGoldenImage) {
  const std::string name = GetParam();
  const design::RobotSpec robot =
      design::loadRobot(fs::path(SKINBOT_SOURCE_DIR) / "robots" / name / "robot.toml");
  const auto body = std::make_shared<const TriMesh>(robot.body_mesh);
  const report::render::Scene scene = scenes::restPoseScene(robot, body);
  report::render::RenderOptions ro;
  ro.width = 480;
  ro.height = 270;
  report::render::Renderer renderer(ro);
  const auto cam = report::render::cameraPreset(report::render::CameraPreset::kPerspective,
                                                report::render::sceneBounds(scene), 480.0 / 270.0);
  const report::Image img = renderer.render(scene, cam);
  // Same machine and Mesa: byte-identical; elsewhere anti-aliasing may move edges by a pixel.
  report::DiffOptions tol;
  tol.max_diff_fraction = 0.002;
  tol.min_ssim = 0.98;
  test::expectMatchesGolden(img, "robot_" + name + "_perspective", tol,
                            renderer.glRenderer() + " / " + renderer.glVersion());
}

INSTANTIATE_TEST_SUITE_P(Builtin, RobotGolden, ::testing::Values("beetle", "monster", "lizard"),
                         [](const auto& info) { return std::string(info.param); });
