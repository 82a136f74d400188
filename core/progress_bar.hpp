#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal
// (CI logs and pipes stay clean). Thread-safe: workers may call advance().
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

 private:
  void draw(bool force);
  std::string label_;
  std::int64_t total_;
  std::atomic<std::int64_t> done_{0};
  std::string status_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool enabled_;
  bool finished_ = false;
};

}  // namespace forage
