#pragma once
/// Variants of one scenario: `[[variant]]` tables, each with a `name` (and optionally
/// `expect = "infeasible"`), whose other keys override the scenario's (dotted table paths,
/// e.g. `simulation.youngs_modulus_pa = 9e7` or `scenario.robot = "..."`). `skinbot run` and
/// `skinbot simulate` run every variant into RUN_DIR/<name>/ and write the comparison report
/// (pipeline/compare.h) at the top of RUN_DIR.
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/scenario.h"

namespace skinbot::pipeline {

/// One variant, merged into its scenario and validated.
struct Variant {
  std::string name;       ///< names RUN_DIR/<name>/: letters, digits, '_' and '-'
  std::string expect;     ///< "" (must run) or "infeasible" (must fail with an error)
  bool simulate = false;  ///< the merged scenario has a [simulation] table
  Scenario scenario;
};

enum class VariantStage {
  kAuto,      ///< `skinbot run`: simulate when the scenario has [simulation], else run
  kSimulate,  ///< `skinbot simulate`
};

/// True when the TOML file has at least one [[variant]] table (false when it cannot be read:
/// the caller's loader then names the problem).
bool scenarioHasVariants(const std::filesystem::path& file);

/// The scenario's variants, each merged into the scenario (tables merged key by key, other
/// values and arrays replaced) and validated like the scenario itself. Throws Error(kBadInput)
/// "variant 'NAME': <the loader's message naming the key>" for an unknown or bad key, and for
/// a missing, bad or repeated name or a bad `expect`.
std::vector<Variant> loadVariants(const std::filesystem::path& file);

/// Validates every variant (nothing is written on bad input), runs each into a fresh
/// out_dir/<name>/ (a failed variant keeps its error in error.txt and the others still run),
/// writes variants.json and the comparison (comparison.pdf, comparison.mp4). out_dir empty:
/// runs/<scenario name>. Returns 0 when every variant met its expectation, else throws
/// Error(kCheckFailed) naming the variants that did not.
int runVariants(const std::filesystem::path& file, const std::string& out_dir, VariantStage stage);

/// `skinbot simulate` / `skinbot run` of one loaded scenario into `out` (pipeline/simulate.cpp,
/// pipeline/run_scenario.cpp).
int simulateScenario(const Scenario& scenario, const std::filesystem::path& out);
int runScenario(const Scenario& scenario, const std::filesystem::path& out);

}  // namespace skinbot::pipeline
