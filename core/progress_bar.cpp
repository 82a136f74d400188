#include "core/progress_bar.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

namespace forage {

bool ProgressBar::enabled() { return ::isatty(STDERR_FILENO) == 1; }

double ProgressBar::log_interval() {
  if (const char* text = std::getenv("FORAGE_PROGRESS_SECONDS")) {
    char* end = nullptr;
    const double seconds = std::strtod(text, &end);
    if (end != text && seconds >= 0) return seconds;
  }
  return 5.0;
}

ProgressBar::ProgressBar(std::string label, std::int64_t total)
    : label_(std::move(label)), total_(total > 0 ? total : 1), start_(std::chrono::steady_clock::now()),
      last_draw_(start_), enabled_(enabled()), log_interval_(log_interval()) {
  draw(true);
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(std::int64_t steps) {
  done_ += steps;
  if (enabled_)
    draw(false);
  else
    log_line(false);
}

void ProgressBar::log_line(bool last) {
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  const auto now = std::chrono::steady_clock::now();
  if (!last && std::chrono::duration<double>(now - last_draw_).count() < log_interval_) return;
  if (last && !logged_) return;
  last_draw_ = now;
  logged_ = true;
  const std::int64_t done = std::min(done_.load(), total_);
  const double fraction = static_cast<double>(done) / static_cast<double>(total_);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double remaining = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  if (last)
    std::fprintf(stderr, "%s: done, %lld/%lld in %.0f s  %s\n", label_.c_str(), static_cast<long long>(done),
                 static_cast<long long>(total_), elapsed, status_.c_str());
  else
    std::fprintf(stderr, "%s: %d%% %lld/%lld, %.0f s elapsed, ETA %.0f s  %s\n", label_.c_str(),
                 static_cast<int>(fraction * 100), static_cast<long long>(done), static_cast<long long>(total_),
                 elapsed, remaining, status_.c_str());
  std::fflush(stderr);
}

void ProgressBar::set_status(const std::string& status) {
  std::lock_guard lock(mutex_);
  status_ = status;
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) {
    log_line(true);
    return;
  }
  draw(true);
  std::fputc('\n', stderr);
}

void ProgressBar::draw(bool force) {
  if (!enabled_) return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const std::int64_t done = std::min(done_.load(), total_);
  const double fraction = static_cast<double>(done) / static_cast<double>(total_);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double remaining = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  constexpr int width = 30;
  const int filled = static_cast<int>(fraction * width);
  const std::string bar = std::string(filled, '#') + std::string(width - filled, '-');
  std::fprintf(stderr, "\r%s [%s] %3d%% %lld/%lld  %.0fs elapsed, ETA %.0fs  %s\x1b[K", label_.c_str(),
               bar.c_str(), static_cast<int>(fraction * 100), static_cast<long long>(done),
               static_cast<long long>(total_), elapsed, remaining, status_.c_str());
  std::fflush(stderr);
}

}  // namespace forage
