#pragma once
/// Resource limits on outside input: a file, mesh or image that would need more memory or
/// time than a workstation has is refused before it is read, with a message naming the limit
/// and the environment variable that raises it.
///
///   SKINBOT_MAX_INPUT_BYTES     largest input file read whole (mesh, CSV), default 1 GiB
///   SKINBOT_MAX_CONFIG_BYTES    largest TOML file, default 16 MiB
///   SKINBOT_MAX_MESH_ELEMENTS   most vertices, and most faces, of one mesh, default 20,000,000
///   SKINBOT_MAX_IMAGE_PIXELS    most pixels of one input image, default 67,108,864 (8192²)
///
/// A variable that is set but not a positive integer is an Error(kBadInput) naming it.
#include <cstdint>
#include <filesystem>
#include <string>

namespace skinbot::io {

/// One limit: its environment variable, default and what it counts.
struct InputLimit {
  const char* env;  ///< e.g. "SKINBOT_MAX_MESH_ELEMENTS"
  std::uint64_t default_value;
  const char* unit;  ///< e.g. "bytes", "vertices"
};

inline constexpr InputLimit kMaxInputBytes{"SKINBOT_MAX_INPUT_BYTES", 1ull << 30, "bytes"};
inline constexpr InputLimit kMaxConfigBytes{"SKINBOT_MAX_CONFIG_BYTES", 16ull << 20, "bytes"};
inline constexpr InputLimit kMaxMeshElements{"SKINBOT_MAX_MESH_ELEMENTS", 20'000'000, "elements"};
inline constexpr InputLimit kMaxImagePixels{"SKINBOT_MAX_IMAGE_PIXELS", 1ull << 26, "pixels"};

/// The limit's value: the environment variable when set, else the default.
std::uint64_t limitValue(const InputLimit& limit);

/// Throws Error(kBadInput) "<what>: <amount> <unit> is above the limit of <value> (set <env>
/// to raise it)" when amount > limitValue(limit).
void checkLimit(const InputLimit& limit, std::uint64_t amount, const std::string& what);

/// Reads a whole file after checking its size against `limit` (kMaxInputBytes or
/// kMaxConfigBytes). Throws Error(kIo) when it cannot be read.
std::string readFileWithin(const std::filesystem::path& path, const InputLimit& limit);

}  // namespace skinbot::io
