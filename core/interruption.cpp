#include "core/interruption.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstring>

namespace forage {

namespace {

volatile std::sig_atomic_t signals_received = 0;
char hint[2048];
volatile std::size_t hint_length = 0;
const char first_message[] =
    "\nforage: interrupted: abandoning the trials in progress and saving what is complete "
    "(a second signal stops at once)\n";
const char second_message[] = "\nforage: stopped at once on a second signal\n";

void write_all(const char* text, std::size_t length) {
  while (length > 0) {
    const ssize_t written = ::write(STDERR_FILENO, text, length);
    if (written <= 0) return;
    text += written;
    length -= static_cast<std::size_t>(written);
  }
}

// Async-signal-safe: a flag, write(2) and _exit(2) only.
extern "C" void on_signal(int) {
  if (signals_received == 0) {
    signals_received = 1;
    write_all(first_message, sizeof first_message - 1);
    return;
  }
  write_all(second_message, sizeof second_message - 1);
  write_all(hint, hint_length);
  ::_exit(130);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // reads and writes in progress carry on; the flag is polled
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool interrupt_requested() { return signals_received != 0; }

void throw_if_interrupted() {
  if (signals_received != 0) throw Interrupted();
}

void set_interrupt_hint(const std::string& text) {
  hint_length = 0;  // a signal meanwhile prints nothing rather than half a hint
  const std::size_t length = std::min(text.size(), sizeof hint);
  std::memcpy(hint, text.data(), length);
  hint_length = length;
}

void clear_interrupt() { signals_received = 0; }

}  // namespace forage
