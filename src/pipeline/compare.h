#pragma once
/// The comparison report of several runs (the variants of one scenario, or `skinbot compare`
/// over earlier run directories): comparison.pdf and comparison.mp4.
#include <filesystem>
#include <string>
#include <vector>

namespace skinbot::pipeline {

/// One run to compare: a run directory (summary.json, frames.csv, snapshots.csv,
/// video/simulation.mp4 of `skinbot simulate`; whatever is missing is said to be missing).
struct ComparedRun {
  std::string name;           ///< panel and table label
  std::filesystem::path dir;  ///< the run directory
  std::string expect;         ///< "" or "infeasible" (variants only)
  std::string error;          ///< non-empty: the run failed with this error
  double seconds = 0;         ///< wall time of the run (s), 0 when unknown
};

/// Writes out_dir/comparison.pdf (the key joint's reached angle against its target, its motor
/// torque with the limit lines, the skin's stress peak over time, all on shared axes; the
/// skin stress at the extreme poses side by side; a table of each run's figures with the
/// differences to the first run that did not fail; failed runs with their error) and
/// out_dir/comparison.mp4 (the runs' simulation videos side by side, frame by frame at the
/// same times, each panel labelled with its run; a run that stopped early holds its last
/// frame, one without a video shows its error). The key joint is the one whose target moves
/// most (from snapshots.csv). Images of the extreme poses go to out_dir/comparison/.
/// Throws Error(kBadInput) for no runs, Error(kIo) when a file cannot be written.
void writeComparison(const std::vector<ComparedRun>& runs, const std::filesystem::path& out_dir,
                     const std::string& title, const std::string& description);

/// The runs of earlier run directories: the name is the directory's name; the error is its
/// error.txt (written for a failed variant), else summary.json's "failure", else "no
/// summary.json" when there is none. Throws Error(kBadInput) for a directory that does not
/// exist.
std::vector<ComparedRun> runsFromDirectories(const std::vector<std::string>& dirs);

}  // namespace skinbot::pipeline
