#pragma once
/// Minimal logging: messages go to stderr and, when a run directory is open, to its log.
/// No global mutable state beyond one sink pointer set by the run driver.
#include <string>

namespace skinbot::log {

enum class Level { kDebug, kInfo, kWarn, kError };

/// Writes one line "[level] message" to stderr and the current sink.
void write(Level level, const std::string& message);
inline void info(const std::string& m) { write(Level::kInfo, m); }
inline void warn(const std::string& m) { write(Level::kWarn, m); }
inline void error(const std::string& m) { write(Level::kError, m); }
inline void debug(const std::string& m) { write(Level::kDebug, m); }

/// Lines at or above `level` are printed (default kInfo). SKINBOT_LOG=debug lowers it.
void setLevel(Level level);
/// Also append every line to this file path (empty: stop). The file is opened per line
/// so an interrupted run keeps what it logged.
void setFileSink(const std::string& path);

}  // namespace skinbot::log
