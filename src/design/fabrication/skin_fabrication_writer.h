#pragma once
/// Writes the skin pieces and their molds as binary STLs plus a manifest.
#include <filesystem>
#include <vector>

#include "design/fabrication/skin_mold.h"
#include "design/fabrication/skin_pieces.h"

namespace skinbot::design::fabrication {

/// Writes into `dir` (created if missing), each file atomically:
///   skin_<piece>.stl, mold_<piece>_half_a.stl, mold_<piece>_half_b.stl, mold_<piece>_core.stl
/// (binary STL, metres) and skin_fabrication.json: per piece its file names, tet count,
/// volume (m³), rubber mass (kg), seam count and neighbours, and per mold the block size,
/// parting axis/offset, part volumes (m³), keys, sprue, vents and handle (m, world).
/// `molds` is empty or parallel to `pieces` (molds[i].piece == pieces[i].name).
/// Throws Error(kBadInput) for mismatched lists, Error(kIo) when a file cannot be written.
void writeSkinFabrication(const std::filesystem::path& dir, const std::vector<SkinPiece>& pieces,
                          const std::vector<SkinMold>& molds);

}  // namespace skinbot::design::fabrication
