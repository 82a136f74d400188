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

// "11 h 42 min", "42 min", "35 s": a duration as a reader plans with it.
std::string duration_text(double seconds);
// 493200 -> "493,200"
std::string count_text(std::int64_t count);

// The whole of a job that runs as a sequence of bars (forage reproduce's
// stages). While one lives, every bar's line ends with the whole's share done
// and its ETA: the work left at the pace every bar has advanced since the
// whole began in this process. The job re-estimates its work as each part
// starts, in the bars' steps. One at a time per process.
class WholeProgress {
 public:
  WholeProgress(std::string label, std::string unit);
  ~WholeProgress();
  WholeProgress(const WholeProgress&) = delete;
  WholeProgress& operator=(const WholeProgress&) = delete;

  // The whole's work and what is left of it, from now.
  void estimate(std::int64_t total, std::int64_t left);
  // "study: 4% of 493,200 trials done, ETA 11 h 42 min"; "" when none lives.
  static std::string describe();
  // Every bar's steps (ProgressBar::advance).
  static void advance(std::int64_t steps);

 private:
  std::string text() const;
  std::string label_;
  std::string unit_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::atomic<std::int64_t> total_{0};
  std::atomic<std::int64_t> left_at_estimate_{0};
  std::atomic<std::int64_t> steps_{0};  // advanced since the whole began
  std::atomic<std::int64_t> steps_at_estimate_{0};
};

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
  // Seconds between lines when stderr is not a terminal: FORAGE_PROGRESS_SECONDS
  // (0 to 1e6; InputError otherwise), 5 without it.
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
