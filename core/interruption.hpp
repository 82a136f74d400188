#pragma once
// SIGINT, SIGTERM, SIGUSR1 and SIGUSR2: the one place the process handles them (installed by
// tools/main.cpp, once, before a command runs; nothing else may install a
// handler for them).
//
// The contract, for every command:
//   - The first SIGINT or SIGTERM sets a flag and prints one line naming the
//     signal. Work in progress notices within about a second of wall time:
//     sim::run_trial checks every 4 simulated seconds and throws Interrupted,
//     the trial runners stop starting trials and throw TrialsInterrupted with
//     the finished ones (evaluators/trial_runner.hpp), MPI rank 0 checks in its
//     dispatch loop. The command then saves what is complete (evolve/resume:
//     the last finished generation is already the checkpoint; compare: every
//     finished trial, for `compare --resume`), prints how to continue and
//     exits 130. Commands with nothing to keep say so and exit 130.
//   - A second signal of either kind exits 130 at once (_exit), printing the
//     hint the command registered with set_interrupt_hint; but a SIGTERM
//     within a second of a first SIGTERM is that stop delivered twice (Slurm
//     signals a step's tasks, and srun forwards its own SIGTERM), not a second
//     one. Every output is
//     written atomically (core/atomic_file.hpp), so nothing is half-written;
//     run-directory locks (core/run_lock.hpp) are flocks the kernel drops.
//
// Why SIGTERM abandons trials instead of finishing the generation: a
// scheduler (Slurm at the time limit, on scancel or on preemption) sends
// SIGTERM and SIGKILL some 30 s later (KillWait), and a generation can take
// far longer. Abandoning keeps every finished generation and loses nothing
// the checkpoint could hold.
//
// Under mpirun or srun only rank 0 runs a command (tools/main.cpp); worker
// ranks have their own handlers (evaluators/mpi_backend.cpp): they outlive
// these signals, which a launcher or scheduler sends to every rank, and serve
// until rank 0 stops them, so the job ends with rank 0's status.
//
// SIGUSR1 and SIGUSR2 are a scheduler's warning (Slurm's `--signal=USR1@S`,
// S seconds before the time limit): there is time to finish the generation in
// progress, so evolve and resume do that and stop with it saved (exit 130);
// other commands carry on. Only stop_requested() sees a warning; a SIGTERM
// after it (the time limit itself) is still a first signal and abandons.
// Without the handler their default action would end the process unsaved.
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
// Whether SIGINT or SIGTERM arrived since the handlers were installed: abandon the work in progress.
bool interrupt_requested();
// Whether any of the four arrived: stop at the next point where the work is complete (a generation's end).
bool stop_requested();
// The first signal that arrived (SIGINT, SIGTERM, SIGUSR1, SIGUSR2), 0 when none did.
int interrupt_signal();
// Throws Interrupted when a signal arrived.
void throw_if_interrupted();
// What a second signal prints before exiting (for example the resume
// command); copied now, because the handler may not allocate.
void set_interrupt_hint(const std::string& text);
// The hint registered last (empty when none): what the command keeps.
std::string interrupt_hint();
// Forgets an earlier signal (tests that run several commands in one process).
void clear_interrupt();

}  // namespace forage
