#pragma once
/// Progress of long loops on stderr: on a terminal one line rewritten in place with the count,
/// the rate and an estimate of the time left; otherwise (a log, a CI job) a single line when
/// the loop ends, so that logs stay short. No global state: one object per loop.
#include <chrono>
#include <string>

namespace skinbot {

/// Counts the iterations of one loop of known length and shows them on stderr.
///   label  what is counted, e.g. "simulate: steps" (appears at the start of the line)
///   total  number of iterations expected (>= 0; 0 shows counts without an estimate)
/// Thread-compatible (one thread calls step()).
class Progress {
 public:
  Progress(std::string label, int total);
  /// Writes the final line (done(), unless already called).
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Marks `count` more iterations done; on a terminal, redraws at most every 0.25 s.
  void step(int count = 1);
  /// Ends the loop: "label: N of total in T s (R/s)" on its own line (terminal or not).
  void done();

  /// Iterations done so far.
  [[nodiscard]] int count() const { return done_count_; }
  /// Estimated seconds left from the mean rate so far (negative while unknown).
  [[nodiscard]] double etaSeconds() const;

 private:
  std::string label_;
  int total_;
  int done_count_ = 0;
  bool finished_ = false;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

/// Human-readable duration: "0.4 s", "12 s", "3 min 05 s", "1 h 02 min".
std::string formatDuration(double seconds);

}  // namespace skinbot
