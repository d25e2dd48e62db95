// skinbot imgdiff.
#include "report/imgdiff/imgdiff_command.h"

#include <iostream>
#include <optional>

#include "pipeline/commands.h"

namespace skinbot::pipeline {

int imgdiffCommand(const ImgdiffArgs& args) {
  report::DiffOptions options;
  if (!args.tolerance.empty()) options = report::parseTolerance(args.tolerance);
  std::optional<std::filesystem::path> out;
  if (!args.out_dir.empty()) out = args.out_dir;
  return report::runImgdiff(args.expected, args.actual, options, out, std::cout);
}

}  // namespace skinbot::pipeline
