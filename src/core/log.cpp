#include "core/log.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace skinbot::log {
namespace {
struct Sink {
  std::mutex mutex;
  Level level = [] {
    const char* env = std::getenv("SKINBOT_LOG");
    return (env && std::strcmp(env, "debug") == 0) ? Level::kDebug : Level::kInfo;
  }();
  std::string path;
};
Sink& sink() {
  static Sink s;
  return s;
}
const char* name(Level l) {
  switch (l) {
    case Level::kDebug:
      return "debug";
    case Level::kInfo:
      return "info";
    case Level::kWarn:
      return "warn";
    case Level::kError:
      return "error";
  }
  return "?";
}
}  // namespace

void write(Level level, const std::string& message) {
  Sink& s = sink();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (level < s.level) return;
  std::fprintf(stderr, "[%s] %s\n", name(level), message.c_str());
  if (!s.path.empty()) {
    if (FILE* f = std::fopen(s.path.c_str(), "a")) {
      std::fprintf(f, "[%s] %s\n", name(level), message.c_str());
      std::fclose(f);
    }
  }
}

void setLevel(Level level) {
  std::lock_guard<std::mutex> lock(sink().mutex);
  sink().level = level;
}

void setFileSink(const std::string& path) {
  std::lock_guard<std::mutex> lock(sink().mutex);
  sink().path = path;
}

}  // namespace skinbot::log
