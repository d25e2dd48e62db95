#include "io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace skinbot::io {
namespace fs = std::filesystem;

fs::path tempSibling(const fs::path& path) {
  fs::path tmp = path;
  tmp.replace_filename(path.stem().string() + ".tmp-" + std::to_string(::getpid()) +
                       path.extension().string());
  return tmp;
}

namespace {
void ensureParent(const fs::path& path) {
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  if (ec) throwIo("cannot create directory '" + path.parent_path().string() + "': " + ec.message());
}
}  // namespace

void writeFileAtomic(const fs::path& path, std::string_view bytes) {
  writeViaTempFile(path, [&](const fs::path& tmp) {
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throwIo("cannot open '" + tmp.string() + "' for writing: " + std::strerror(errno));
    const size_t n = std::fwrite(bytes.data(), 1, bytes.size(), f);
    const bool ok = (n == bytes.size()) && std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
    std::fclose(f);
    if (!ok) throwIo("short write to '" + tmp.string() + "'");
  });
}

void writeViaTempFile(const fs::path& path, const std::function<void(const fs::path& tmp)>& write) {
  ensureParent(path);
  const fs::path tmp = tempSibling(path);
  std::error_code ec;
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (!fs::exists(tmp)) throwIo("writing '" + path.string() + "' produced no file");
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throwIo("cannot move '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
  }
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throwIo("cannot read file '" + path.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace skinbot::io
