// loadSkeletonTemplate (src/design/skeleton_template.cpp): the built-in template reads as
// written, axes come back unit length, and a bad file fails naming the key.
#include "design/skeleton_template.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace fs = std::filesystem;
using namespace skinbot;

namespace {

fs::path writeTemplate(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() /
                     ("skinbot_template_" + std::to_string(::getpid()) + "_" + name + ".toml");
  std::ofstream(p) << text;
  return p;
}

std::string errorOf(const fs::path& file) {
  try {
    design::loadSkeletonTemplate(file);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput) << e.what();
    return e.what();
  }
  ADD_FAILURE() << file << " loaded";
  return {};
}

}  // namespace

TEST(SkeletonTemplate, Template1HasThreeUnitLegLinks) {
  const auto t = design::loadSkeletonTemplate(fs::path(SKINBOT_SOURCE_DIR) / "robots" /
                                              "templates" / "template1.toml");
  EXPECT_EQ(t.name, "template1");
  EXPECT_EQ(t.spine_joints + t.tail_joints + t.neck_joints, 0);
  ASSERT_EQ(t.leg.size(), 3u);
  EXPECT_EQ(t.leg[0].joint, "shoulder");
  EXPECT_EQ(t.leg[2].joint, "ankle");
  for (const auto& l : t.leg) {
    EXPECT_NEAR(l.axis.norm(), 1.0, 1e-12) << l.name;
    EXPECT_NEAR(l.direction.norm(), 1.0, 1e-12) << l.name;
    EXPECT_GT(l.relative_length, 0.0) << l.name;
  }
  // Written unnormalised in the file (0.5, -0.866025403784): normalised on load.
  EXPECT_NEAR(t.leg[1].direction.z(), -0.866025403784 / Vec3(0, 0.5, -0.866025403784).norm(),
              1e-12);
}

TEST(SkeletonTemplate, BadFilesNameTheKey) {
  const auto head = [](int spine) {
    return "[template]\nname = \"t\"\ntitle = \"t\"\nspine_joints = " + std::to_string(spine) +
           "\ntail_joints = 0\nneck_joints = 0\n";
  };
  const std::string link =
      "[[template.leg_link]]\nname = \"a\"\njoint = \"j\"\naxis = [1.0, 0.0, 0.0]\n"
      "direction = [0.0, 1.0, 0.0]\n";
  // The well-formed file loads: each failure below is the one change it makes.
  EXPECT_EQ(design::loadSkeletonTemplate(writeTemplate("ok", head(0) + link)).leg.size(), 1u);
  EXPECT_NE(errorOf(writeTemplate("noleg", head(0))).find("leg_link"), std::string::npos);
  std::string zero_axis = head(0) + link;
  zero_axis.replace(zero_axis.find("[1.0, 0.0, 0.0]"), 15, "[0.0, 0.0, 0.0]");
  const std::string e = errorOf(writeTemplate("zeroaxis", zero_axis));
  EXPECT_NE(e.find("axis"), std::string::npos) << e;
  EXPECT_NE(e.find("non-zero"), std::string::npos) << e;
  EXPECT_NE(errorOf(writeTemplate("spine", head(9) + link)).find("spine_joints"),
            std::string::npos);
}
