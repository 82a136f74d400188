#include "core/interruption.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <ctime>
#include <cstring>
#include <string_view>

namespace forage {

namespace {

struct InterruptSignal {
  int number;
  bool warning;  // a scheduler's warning (finish the generation) rather than a request to stop now
  std::string_view first_message;  // printed by the handler: a literal, no formatting
};

constexpr InterruptSignal kInterruptSignals[] = {
    {SIGINT, false, "\nforage: SIGINT received: abandoning the trials in progress and saving what is complete "
             "(a second signal stops at once)\n"},
    {SIGTERM, false, "\nforage: SIGTERM received: abandoning the trials in progress and saving what is complete "
              "(a second signal stops at once)\n"},
    {SIGUSR1, true, "\nforage: SIGUSR1 received (a warning, such as Slurm's --signal): evolve and resume finish the "
                    "generation in progress and stop with it saved; other commands carry on\n"},
    {SIGUSR2, true, "\nforage: SIGUSR2 received (a warning, such as Slurm's --signal): evolve and resume finish the "
                    "generation in progress and stop with it saved; other commands carry on\n"},
};

// Lock-free atomics are async-signal-safe; two signals handled at once on two
// threads still count as a first and a second.
std::atomic<int> signals_received{0};  // SIGINT and SIGTERM
std::atomic<int> warnings_received{0};
std::atomic<int> first_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

// A scheduler's stop can arrive twice: Slurm signals the job step's tasks
// and srun forwards its own SIGTERM to them a moment later. A SIGTERM within
// this long of a first SIGTERM is that same request, not a second one.
constexpr long long kRepeatedSigtermNanoseconds = 1'000'000'000;
std::atomic<long long> first_sigterm_at{0};  // CLOCK_MONOTONIC, nanoseconds
static_assert(std::atomic<long long>::is_always_lock_free);

long long monotonic_nanoseconds() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe
  return static_cast<long long>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

// The same scheduler stop delivered again (see above).
bool repeated_sigterm(int number) {
  if (number != SIGTERM || first_signal.load() != SIGTERM) return false;
  const long long first = first_sigterm_at.load();
  return first != 0 && monotonic_nanoseconds() - first < kRepeatedSigtermNanoseconds;
}

char hint[2048];
std::atomic<std::size_t> hint_length{0};
const char second_message[] = "\nforage: stopped at once on a second signal\n";

void write_all(const char* text, std::size_t length) {
  while (length > 0) {
    const ssize_t written = ::write(STDERR_FILENO, text, length);
    if (written <= 0) return;
    text += written;
    length -= static_cast<std::size_t>(written);
  }
}

void write_first_message(int number) {
  for (const auto& signal : kInterruptSignals)
    if (signal.number == number) write_all(signal.first_message.data(), signal.first_message.size());
}

bool is_warning(int number) {
  for (const auto& signal : kInterruptSignals)
    if (signal.number == number) return signal.warning;
  return false;
}

// Async-signal-safe: atomics, write(2) and _exit(2) only. A warning never
// stops the process: only SIGINT and SIGTERM count as a first and a second.
extern "C" void on_signal(int number) {
  int none = 0;
  first_signal.compare_exchange_strong(none, number);
  if (is_warning(number)) {
    if (warnings_received.fetch_add(1) == 0) write_first_message(number);
    return;
  }
  if (repeated_sigterm(number)) return;
  if (signals_received.fetch_add(1) == 0) {
    if (number == SIGTERM) first_sigterm_at.store(monotonic_nanoseconds());
    write_first_message(number);
    return;
  }
  write_all(second_message, sizeof second_message - 1);
  write_all(hint, hint_length.load());
  ::_exit(130);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // reads and writes in progress carry on; the flag is polled
  for (const auto& signal : kInterruptSignals) sigaction(signal.number, &action, nullptr);
}

bool interrupt_requested() { return signals_received.load() != 0; }

bool stop_requested() { return interrupt_requested() || warnings_received.load() != 0; }

int interrupt_signal() { return first_signal.load(); }

void throw_if_interrupted() {
  if (interrupt_requested()) throw Interrupted();
}

void set_interrupt_hint(const std::string& text) {
  hint_length.store(0);  // a signal meanwhile prints nothing rather than half a hint
  const std::size_t length = std::min(text.size(), sizeof hint);
  std::memcpy(hint, text.data(), length);
  hint_length.store(length);
}

std::string interrupt_hint() { return std::string(hint, hint_length.load()); }

void clear_interrupt() {
  first_sigterm_at.store(0);
  signals_received.store(0);
  warnings_received.store(0);
  first_signal.store(0);
}

}  // namespace forage
