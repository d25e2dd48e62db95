#pragma once
/// Atomic file output: data goes to "<path>.tmp-<pid>" and is renamed over <path> only
/// when complete, so an interrupted run never leaves a truncated file.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace skinbot::io {

/// Writes `bytes` to `path` atomically; creates parent directories. Throws Error(kIo).
void writeFileAtomic(const std::filesystem::path& path, std::string_view bytes);

/// Calls `write(tmp_path)` to let a library (OpenCV, libharu, ffmpeg) write a file at a
/// temporary path in the same directory, then renames it over `path`. If `write` throws
/// or leaves no file, the temporary is removed and an Error(kIo) names `path`.
void writeViaTempFile(const std::filesystem::path& path,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

/// Temporary sibling path used by the functions above (same directory and extension,
/// so libraries that pick a format by extension still work): "<stem>.tmp-<pid><ext>".
std::filesystem::path tempSibling(const std::filesystem::path& path);

/// Reads a whole file. Throws Error(kIo) naming the path when it cannot be read.
std::string readFile(const std::filesystem::path& path);

}  // namespace skinbot::io
