#include "io/input_limits.h"

#include <cerrno>
#include <cstdlib>
#include <system_error>

#include "core/error.h"
#include "io/atomic_file.h"

namespace skinbot::io {

std::uint64_t limitValue(const InputLimit& limit) {
  const char* env = std::getenv(limit.env);
  if (!env || !*env) return limit.default_value;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(env, &end, 10);
  if (errno != 0 || end == env || *end != '\0' || v == 0 || env[0] == '-')
    throwBadInput(std::string("environment variable ") + limit.env + "='" + env +
                  "': expected a positive integer (" + limit.unit + ")");
  return v;
}

void checkLimit(const InputLimit& limit, std::uint64_t amount, const std::string& what) {
  const std::uint64_t max = limitValue(limit);
  if (amount > max)
    throwBadInput(what + ": " + std::to_string(amount) + " " + limit.unit +
                  " is above the limit of " + std::to_string(max) + " (set " + limit.env +
                  " to raise it)");
}

std::string readFileWithin(const std::filesystem::path& path, const InputLimit& limit) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) checkLimit(limit, size, "file '" + path.string() + "'");
  return readFile(path);
}

}  // namespace skinbot::io
