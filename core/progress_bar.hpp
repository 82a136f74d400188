#pragma once
// Progress on stderr. On a terminal: a one-line bar redrawn in place. Not on a
// terminal (a log, a pipe): one plain line every FORAGE_PROGRESS_SECONDS
// seconds (default 5), and a last line at the end if any was printed, so a
// command that ends quickly prints nothing. Thread-safe: workers may call advance().
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace forage {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::int64_t total);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void advance(std::int64_t steps = 1);
  // Text shown after the bar (best fitness, evaluations/s, ...).
  void set_status(const std::string& status);
  void finish();
  static bool enabled();  // stderr is a terminal
  // Seconds between lines when stderr is not a terminal.
  static double log_interval();

 private:
  void draw(bool force);
  std::string label_;
  std::int64_t total_;
  std::atomic<std::int64_t> done_{0};
  std::string status_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  void log_line(bool last);
  bool enabled_;
  double log_interval_;
  bool logged_ = false;  // a plain line was printed
  bool finished_ = false;
};

}  // namespace forage
