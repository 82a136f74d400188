#include "core/progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

namespace forage {

bool ProgressBar::enabled() { return ::isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, std::int64_t total)
    : label_(std::move(label)), total_(total > 0 ? total : 1), start_(std::chrono::steady_clock::now()),
      last_draw_(start_), enabled_(enabled()) {
  draw(true);
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(std::int64_t steps) {
  done_ += steps;
  if (enabled_) draw(false);
}

void ProgressBar::set_status(const std::string& status) {
  std::lock_guard lock(mutex_);
  status_ = status;
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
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
