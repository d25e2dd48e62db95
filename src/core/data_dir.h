#pragma once
/// Where skinbot's data lives: built-in robots (robots/), report templates
/// (report_templates/) and the report fonts (fonts/, installed copies of DejaVu).
///
/// An installed skinbot is relocatable: the data is looked up relative to the directory of
/// the loaded libskinbot_core.so (<prefix>/<libdir>/../share/skinbot, the relative path
/// fixed at configure time from GNUInstallDirs), so a prefix copied or moved elsewhere keeps
/// working. A build tree has no such directory and uses the source tree.
#include <filesystem>

namespace skinbot {

/// The installed data directory of the running library: <dir of libskinbot_core.so>/
/// build::kLibToDataDir, when it holds robots/; empty otherwise (a build tree).
std::filesystem::path installedDataDir();

/// The data directory holding robots/ and report_templates/, in this order: $SKINBOT_DATA_DIR
/// (when set and not empty), installedDataDir(), the source tree (when it holds robots/), the
/// configured install directory (CMAKE_INSTALL_FULL_DATADIR/skinbot).
std::filesystem::path dataDir();

enum class FontFace { kRegular, kBold, kMono };

/// The TrueType file of a report font: dataDir()/fonts/<DejaVuSans*.ttf> when it exists (an
/// install), else the system font found at configure time (fonts-dejavu-core).
std::filesystem::path fontFile(FontFace face);

}  // namespace skinbot
