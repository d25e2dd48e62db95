#include "core/data_dir.h"

#include <dlfcn.h>

#include <cstdlib>
#include <system_error>

#include "core/build_config.h"

namespace skinbot {
namespace fs = std::filesystem;

fs::path installedDataDir() {
  Dl_info info{};
  // The shared object that holds this function: libskinbot_core.so, wherever it was loaded
  // from (a prefix copied elsewhere included).
  if (dladdr(reinterpret_cast<void*>(&installedDataDir), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path lib = fs::canonical(info.dli_fname, ec);
  if (ec) return {};
  const fs::path data = (lib.parent_path() / build::kLibToDataDir).lexically_normal();
  if (!fs::is_directory(data / "robots", ec)) return {};
  return data;
}

fs::path dataDir() {
  if (const char* env = std::getenv("SKINBOT_DATA_DIR"); env && *env) return env;
  if (fs::path installed = installedDataDir(); !installed.empty()) return installed;
  const fs::path src = build::kSourceDir;
  std::error_code ec;
  if (fs::is_directory(src / "robots", ec)) return src;
  return build::kInstallDataDir;
}

fs::path fontFile(FontFace face) {
  const char* system = face == FontFace::kBold   ? build::kFontBold
                       : face == FontFace::kMono ? build::kFontMono
                                                 : build::kFontRegular;
  const fs::path installed = dataDir() / "fonts" / fs::path(system).filename();
  std::error_code ec;
  if (fs::exists(installed, ec)) return installed;
  return system;
}

}  // namespace skinbot
