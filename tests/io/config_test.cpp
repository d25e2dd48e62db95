#include "io/config.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "support/bad_input.h"

using namespace skinbot;
using skinbot::test::badInputMessage;

TEST(Config, ReadsTypedValuesWithDefaults) {
  const io::ConfigDoc doc =
      io::parseToml("[a]\nx_m = 2\ny = 0.5\nname = \"n\"\nv = [1, 2, 3]\nflag = true\n", "t.toml");
  const io::ConfigSection a = io::ConfigSection(doc).section("a");
  EXPECT_DOUBLE_EQ(a.number("x_m", 0, 10), 2.0);
  EXPECT_DOUBLE_EQ(a.number("y", 0, 1), 0.5);
  EXPECT_DOUBLE_EQ(a.number("z", 0, 1, 0.25), 0.25);
  EXPECT_EQ(a.string("name"), "n");
  EXPECT_EQ(a.vec3("v"), Vec3(1, 2, 3));
  EXPECT_TRUE(a.boolean("flag"));
  EXPECT_NO_THROW(a.finish());
}

TEST(Config, ErrorsNameFileLineKeyAndExpectation) {
  const io::ConfigDoc doc =
      io::parseToml("[motion]\nspeed_m_s = \"fast\"\nsteps = 3\n", "scenario.toml");
  const io::ConfigSection m = io::ConfigSection(doc).section("motion");
  std::string e = badInputMessage([&] { m.number("speed_m_s", 0, 2); });
  EXPECT_NE(e.find("scenario.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("motion.speed_m_s"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;
  e = badInputMessage([&] { m.integer("steps", 5, 10); });
  EXPECT_NE(e.find("out of range [5, 10]"), std::string::npos) << e;
  e = badInputMessage([&] { m.number("missing_key", 0, 1); });
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
}

TEST(Config, UnknownKeysAreRejectedWithTheAllowedOnes) {
  const io::ConfigDoc doc = io::parseToml("[s]\nspeed = 1\nsped = 2\n", "x.toml");
  const io::ConfigSection s = io::ConfigSection(doc).section("s");
  s.number("speed", 0, 5);
  const std::string e = badInputMessage([&] { s.finish(); });
  EXPECT_NE(e.find("s.sped"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("speed"), std::string::npos) << e;
}

TEST(Config, SyntaxErrorsGiveLineAndColumn) {
  const std::string e = badInputMessage([] { io::parseToml("a = 1\nb = = 2\n", "broken.toml"); });
  EXPECT_NE(e.find("broken.toml:2:"), std::string::npos) << e;
}

TEST(Config, ChoiceListsTheAllowedValues) {
  const io::ConfigDoc doc = io::parseToml("gait = \"gallop\"\n", "g.toml");
  const std::string e = badInputMessage([&] {
    io::ConfigSection(doc).choice("gait", {"walk", "trot"});
  });
  EXPECT_NE(e.find("\"walk\", \"trot\""), std::string::npos) << e;
}

// The guard in front of toml++ 3.3's TOML_UNREACHABLE (README "Robustness"): non-ASCII text is
// fine in strings and comments and refused elsewhere, naming the line and column.
TEST(Config, NonAsciiOutsideStringsAndCommentsIsRefusedBeforeTomlpp) {
  const io::ConfigDoc ok = io::parseToml(
      "# limits ±90°\na = \"±90°\"  # ° again\nb = ['°', \"\"\"x\n°\"\"\"]\n\"k°\" = 1\n",
      "t.toml");
  EXPECT_EQ(ok.root->size(), 3u);
  for (const char* bad : {"a = 1°\n", "a = 1\n° = 2\n", "a = 33\"±\"\n", "[t]\nx = [1, °]\n"}) {
    const std::string m = badInputMessage([&] { (void)io::parseToml(bad, "bad.toml"); });
    EXPECT_NE(m.find("bad.toml:"), std::string::npos) << bad << m;
    EXPECT_NE(m.find("non-ASCII character outside a string or comment"), std::string::npos)
        << bad << m;
  }
  EXPECT_EQ(badInputMessage([&] {
              (void)io::parseToml("x = 1\na = 1°\n", "p.toml");
            }).rfind("p.toml:2:6: ", 0),
            0u);
}
