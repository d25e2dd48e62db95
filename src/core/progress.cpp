#include "core/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "core/log.h"

namespace skinbot {

std::string formatDuration(double s) {
  char b[48];
  if (!(s >= 0)) return "?";
  if (s < 10)
    std::snprintf(b, sizeof b, "%.1f s", s);
  else if (s < 60)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%d min %02d s", static_cast<int>(s / 60),
                  static_cast<int>(std::fmod(s, 60.0)));
  else
    std::snprintf(b, sizeof b, "%d h %02d min", static_cast<int>(s / 3600),
                  static_cast<int>(std::fmod(s, 3600.0) / 60));
  return b;
}

Progress::Progress(std::string label, int total)
    : label_(std::move(label)),
      total_(total < 0 ? 0 : total),
      terminal_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { done(); }

double Progress::etaSeconds() const {
  if (total_ == 0 || done_count_ == 0) return -1;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return t / done_count_ * (total_ - done_count_);
}

void Progress::step(int count) {
  done_count_ += count;
  if (!terminal_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(250) && done_count_ < total_) return;
  last_draw_ = now;
  const double eta = etaSeconds();
  std::fprintf(stderr, "\r%s: %d/%d%s%s   ", label_.c_str(), done_count_, total_,
               eta >= 0 ? ", ETA " : "", eta >= 0 ? formatDuration(eta).c_str() : "");
  std::fflush(stderr);
}

void Progress::done() {
  if (finished_) return;
  finished_ = true;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (terminal_) std::fprintf(stderr, "\r\033[K");  // clear the progress line
  char rate[48] = "";
  if (t > 0 && done_count_ > 0) std::snprintf(rate, sizeof rate, " (%.3g/s)", done_count_ / t);
  log::info(label_ + ": " + std::to_string(done_count_) + " of " + std::to_string(total_) + " in " +
            formatDuration(t) + rate);
}

}  // namespace skinbot
