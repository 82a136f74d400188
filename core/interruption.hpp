#pragma once
// SIGINT and SIGTERM for every long command. The first signal asks the
// process to stop soon: trials in progress notice within a simulated second
// or so and are abandoned (throwing Interrupted), the command saves what is
// complete, prints how to go on and exits 130. A second signal stops the
// process at once (exit 130), printing the hint the command registered.
//
// A scheduler (Slurm) sends SIGTERM and kills some 30 s later: the first
// signal must therefore never wait for a whole generation or batch.
#include <stdexcept>
#include <string>

namespace forage {

// Thrown by work abandoned on request (sim::run_trial, the trial runners).
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted by a signal") {}
};

// Installs the handlers (main, once, before any command runs).
void install_interrupt_handlers();
// Whether SIGINT/SIGTERM arrived since the handlers were installed.
bool interrupt_requested();
// Throws Interrupted when a signal arrived.
void throw_if_interrupted();
// What a second signal prints before exiting (for example the resume
// command); copied now, because the handler may not allocate.
void set_interrupt_hint(const std::string& text);
// Forgets an earlier signal (tests that run several commands in one process).
void clear_interrupt();

}  // namespace forage
