// docs/schemas: the JSON Schemas of the four commands' summary.json are valid draft 2020-12
// schemas in which every numeric key carries its unit (name suffix or "[unit]" at the end of its
// description), and the validator rejects what does not match. Every summary the test suite
// writes through skinbot::test::runSkinbot (tests/pipeline/cli_util.h) is validated there.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "install/install_util.h"

namespace fs = std::filesystem;
using skinbot::install_test::freshDir;
using skinbot::install_test::run;

namespace {

const std::string kValidator =
    "/usr/bin/python3 " SKINBOT_SOURCE_DIR "/docs/schemas/validate_summary.py";

}  // namespace

TEST(SummarySchemas, AreValidAndGiveEveryNumberItsUnit) {
  const auto r = run(kValidator + " --check-schemas");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("4 schemas, 0 problems"), std::string::npos) << r.output;
}

TEST(SummarySchemas, ValidatorNamesAWrongTypeAnUnknownKeyAndAMissingVersion) {
  const fs::path d = freshDir("schemas");
  std::ofstream(d / "bad.json") << R"({"schema_version": 1, "steps": "many", "steps_furlongs": 3})";
  auto r = run(kValidator + " simulate " + (d / "bad.json").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("$.steps: 'many' is not of type 'integer'"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("'steps_furlongs' was unexpected"), std::string::npos) << r.output;
  std::ofstream(d / "old.json") << R"({"steps": 3})";
  r = run(kValidator + " simulate " + (d / "old.json").string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("'schema_version' is a required property"), std::string::npos)
      << r.output;
  fs::remove_all(d);
}
