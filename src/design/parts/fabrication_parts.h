#pragma once
/// Printable output: every link's printed part and bracing unit as binary STL.
#include <filesystem>
#include <vector>

#include "design/parts/bracing_unit.h"
#include "design/parts/link_part.h"

namespace skinbot::design {

/// Frame the STL files are written in.
enum class PartFrame {
  kWorldRest,  ///< assembled at rest (parts line up in a viewer)
  kLink,       ///< each in its link frame (origin at the joint)
};

/// Writes "<dir>/<link>.stl" for every part and "<dir>/<link>_bracing.stl" for every
/// non-empty bracing unit (metres; binary STL, each written atomically), creating `dir`.
/// Returns the written paths in that order. Throws Error(kIo) when a file cannot be
/// written, Error(kBadInput) for a link name that is not a plain file name.
std::vector<std::filesystem::path> writeFabricationParts(const std::filesystem::path& dir,
                                                         const std::vector<LinkPart>& parts,
                                                         const std::vector<BracingUnit>& bracings,
                                                         PartFrame frame = PartFrame::kWorldRest);

}  // namespace skinbot::design
