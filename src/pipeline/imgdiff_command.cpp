// skinbot imgdiff.
#include "report/imgdiff/imgdiff_command.h"

#include <iostream>
#include <optional>
#include <system_error>

#include "pipeline/commands.h"
#include "report/imgdiff/imgdiff_dirs.h"

namespace skinbot::pipeline {

int imgdiffCommand(const ImgdiffArgs& args) {
  report::DiffOptions options;
  if (!args.tolerance.empty()) options = report::parseTolerance(args.tolerance);
  std::optional<std::filesystem::path> out;
  if (!args.out_dir.empty()) out = args.out_dir;
  std::error_code ec;
  // Directory mode when either side is a directory (the other must be one too: exit 2).
  if (std::filesystem::is_directory(args.expected, ec) ||
      std::filesystem::is_directory(args.actual, ec) || args.update)
    return report::runImgdiffDirs(args.expected, args.actual, options, out, args.update, std::cout);
  return report::runImgdiff(args.expected, args.actual, options, out, std::cout);
}

}  // namespace skinbot::pipeline
