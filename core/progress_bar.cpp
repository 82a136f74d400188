#include "core/progress_bar.hpp"

#include "core/input_error.hpp"

#include <unistd.h>

#include <cstdio>
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

namespace forage {

std::string duration_text(double seconds) {
  const long long whole = static_cast<long long>(seconds + 0.5);
  if (whole < 60) return fmt::format("{} s", whole);
  const long long minutes = (whole + 30) / 60;
  if (minutes < 60) return fmt::format("{} min", minutes);
  return fmt::format("{} h {} min", minutes / 60, minutes % 60);
}

std::string count_text(std::int64_t count) {
  const std::uint64_t magnitude = count < 0 ? 0 - static_cast<std::uint64_t>(count) : static_cast<std::uint64_t>(count);
  const std::string digits = fmt::format("{}", magnitude);
  std::string text = count < 0 ? "-" : "";
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) text += ',';
    text += digits[i];
  }
  return text;
}

namespace {
std::atomic<WholeProgress*> current_whole{nullptr};
}  // namespace

WholeProgress::WholeProgress(std::string label, std::string unit) : label_(std::move(label)), unit_(std::move(unit)) {
  current_whole = this;
}

WholeProgress::~WholeProgress() {
  WholeProgress* self = this;
  current_whole.compare_exchange_strong(self, nullptr);
}

void WholeProgress::estimate(std::int64_t total, std::int64_t left) {
  total_ = std::max<std::int64_t>(total, 1);
  left_at_estimate_ = std::clamp<std::int64_t>(left, 0, total_);
  steps_at_estimate_ = steps_.load();
}

void WholeProgress::advance(std::int64_t steps) {
  if (WholeProgress* whole = current_whole.load()) whole->steps_ += steps;
}

std::string WholeProgress::describe() {
  const WholeProgress* whole = current_whole.load();
  return whole ? whole->text() : std::string();
}

std::string WholeProgress::text() const {
  const std::int64_t steps = steps_.load(), total = total_.load();
  // Before any estimate (a study whose stages all finished earlier) there is no share to give.
  if (total <= 0) return fmt::format("{}: nothing left to run", label_);
  const std::int64_t left = std::max<std::int64_t>(0, left_at_estimate_.load() - (steps - steps_at_estimate_.load()));
  const int percent = static_cast<int>(100.0 * static_cast<double>(total - left) / static_cast<double>(total));
  std::string text = fmt::format("{}: {}% of {} {} done, ", label_, percent, count_text(total), unit_);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (steps == 0 || elapsed <= 0.0) return text + fmt::format("ETA once its first {} have run", unit_);
  return text + "ETA " + duration_text(static_cast<double>(left) * elapsed / static_cast<double>(steps));
}

namespace {
// A bar's status, then the whole job's share and ETA when one is running.
std::string with_whole(const std::string& status) {
  const std::string whole = WholeProgress::describe();
  if (whole.empty()) return status;
  return status.empty() ? "(" + whole + ")" : status + "  (" + whole + ")";
}
}  // namespace

bool ProgressBar::enabled() { return ::isatty(STDERR_FILENO) == 1; }

double ProgressBar::log_interval() {
  const char* text = std::getenv("FORAGE_PROGRESS_SECONDS");
  if (text == nullptr) return 5.0;
  char* end = nullptr;
  const double seconds = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(seconds) || seconds < 0 || seconds > 1.0e6)
    throw InputError(fmt::format("FORAGE_PROGRESS_SECONDS={}: expected a number of seconds from 0 to 1e6", text));
  return seconds;
}

ProgressBar::ProgressBar(std::string label, std::int64_t total)
    : label_(std::move(label)), total_(total > 0 ? total : 1), start_(std::chrono::steady_clock::now()),
      last_draw_(start_), enabled_(enabled()), log_interval_(log_interval()) {
  draw(true);
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(std::int64_t steps) {
  done_ += steps;
  WholeProgress::advance(steps);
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
  const std::string status = with_whole(status_);
  if (last)
    std::fprintf(stderr, "%s: done, %lld/%lld in %.0f s  %s\n", label_.c_str(), static_cast<long long>(done),
                 static_cast<long long>(total_), elapsed, status.c_str());
  else
    std::fprintf(stderr, "%s: %d%% %lld/%lld, %.0f s elapsed, ETA %.0f s  %s\n", label_.c_str(),
                 static_cast<int>(fraction * 100), static_cast<long long>(done), static_cast<long long>(total_),
                 elapsed, remaining, status.c_str());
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
               static_cast<long long>(total_), elapsed, remaining, with_whole(status_).c_str());
  std::fflush(stderr);
}

}  // namespace forage
