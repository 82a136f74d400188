#pragma once
// The MPI back-end: under `mpirun -np R` (R > 1) rank 0 runs the command and
// farms trials to every rank; the other ranks only serve trials.
//
// Protocol (all point-to-point and polled, never a blocking collective, so a
// dead or silent rank is noticed instead of hanging the job):
//   worker -> 0  hello   build fingerprint, host name, thread count
//   0 -> all     batch   scenario, distinct strategies, task table (one per
//                        TrialRunner::run call)
//   worker -> 0  report  finished results keyed by task index, plus a request
//                        for more tasks; also sent every second as a heartbeat
//   0 -> worker  assign  a range of task indices; an empty range means "no more
//                        in this batch"
//   0 -> all     stop    end of the command
// Rank 0 computes too: its own threads take tasks from the same counter.
// Grants shrink towards the end of a batch (guided self-scheduling), so long
// and short trials balance dynamically. Results land at their task's index,
// so they are bit-identical to OpenMP at any rank and thread count.
//
// Failure: rank 0 throws std::runtime_error naming the rank when a worker
// reports an error, an MPI call fails (MPI_ERRORS_RETURN is set) or a worker
// sends nothing for FORAGE_MPI_TIMEOUT seconds (default 60); the job is then
// aborted (MPI_Abort) after the command has printed its error. See
// docs/cluster.md for what Open MPI itself does when a rank is killed.
//
// Signals: worker ranks outlive SIGTERM, SIGUSR1, SIGUSR2 and a first SIGINT,
// which a scheduler sends to every rank at once, so that rank 0 can finish the
// generation in progress with them and then stop them (see mpi_backend.cpp).
//
// Without mpirun (or with one rank, or built without MPI) nothing of this is
// active: MPI is not even initialised and make_trial_runner gives OpenMP.
#include <memory>

#include "evaluators/trial_runner.hpp"

namespace forage::evaluators {

// The number of ranks mpirun, `srun --mpi=pmix` (Slurm) or another MPI
// launcher started, from the environment; 1 when not launched by one.
int launched_world_size();

// The process's part in an MPI job. Create one at the start of `main`.
class MpiSession {
 public:
  // Initialises MPI only when launched with more than one rank.
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const;     // initialised, more than one rank
  bool is_worker() const;  // active and rank != 0: serve(), do not run the command
  int rank() const;
  int size() const;

  // Worker ranks: run trials for rank 0 until it says stop; the exit code.
  int serve();
  // Rank 0, after the command: stops the workers and finalises MPI, or
  // aborts the job if a rank failed. Returns `exit_code`.
  int finish(int exit_code);
};

// Rank 0's runner while a session is active (threads per rank as in
// make_trial_runner); nullptr otherwise.
std::unique_ptr<TrialRunner> make_mpi_trial_runner(int threads);

}  // namespace forage::evaluators
