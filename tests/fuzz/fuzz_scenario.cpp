// libFuzzer target: a scenario TOML as `skinbot run` / `simulate` validate it before any
// design or simulation: loadScenario, or loadVariants when it has [[variant]] tables.
// Robot references resolve against the source tree's robots/ (built-in names).
#include "fuzz_util.h"
#include "pipeline/scenario.h"
#include "pipeline/variants.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  skinbot::fuzz::useSourceDataDir();
  // The experiments' robots and targets CSV beside the fuzzed scenario (relative references).
  static const bool linked = skinbot::fuzz::linkIntoScratch(
      "examples/experiments", {"robots", "folding_regions_targets.csv"});
  (void)linked;
  const auto path = skinbot::fuzz::writeScratch(data, size, "scenario.toml");
  skinbot::fuzz::expectCleanResult([&] {
    if (skinbot::pipeline::scenarioHasVariants(path))
      (void)skinbot::pipeline::loadVariants(path);
    else
      (void)skinbot::pipeline::loadScenario(path);
  });
  return 0;
}
