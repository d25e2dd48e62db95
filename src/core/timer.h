#pragma once
/// Wall-clock stage timers that feed summary.json and the reports.
#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include "core/log.h"

namespace skinbot {

/// Accumulates named stage durations in seconds.
class StageTimes {
 public:
  void add(const std::string& stage, double seconds) { seconds_[stage] += seconds; }
  [[nodiscard]] const std::map<std::string, double>& all() const { return seconds_; }

 private:
  std::map<std::string, double> seconds_;
};

/// Measures from construction to stop() (or destruction) and adds it to a StageTimes. Each
/// stage reports its start and its duration on the log (stderr): "stage surface ..." and
/// "stage surface: 5.56 s", so that a long command shows where it is.
class ScopedStage {
 public:
  ScopedStage(StageTimes& times, std::string stage)
      : times_(&times), stage_(std::move(stage)), start_(std::chrono::steady_clock::now()) {
    log::info("stage " + stage_ + " ...");
  }
  ~ScopedStage() { stop(); }
  ScopedStage(const ScopedStage&) = delete;
  ScopedStage& operator=(const ScopedStage&) = delete;
  /// Records the elapsed time once; returns it in seconds.
  double stop() {
    if (!times_) return 0.0;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    times_->add(stage_, s);
    times_ = nullptr;
    char buf[32];
    std::snprintf(buf, sizeof buf, ": %.2f s", s);
    log::info("stage " + stage_ + buf);
    return s;
  }

 private:
  StageTimes* times_;
  std::string stage_;
  std::chrono::steady_clock::time_point start_;
};

/// Seconds since an arbitrary epoch (steady clock), for ad-hoc timing.
inline double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace skinbot
