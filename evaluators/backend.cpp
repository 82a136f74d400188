#include "evaluators/backend.hpp"

#include "evaluators/mpi_backend.hpp"

namespace forage::evaluators {

std::unique_ptr<TrialRunner> make_trial_runner(int threads) {
  // Under mpirun with several ranks (rank 0 only: the others never run a
  // command) the trials go to every rank; otherwise OpenMP as always.
  if (auto runner = make_mpi_trial_runner(threads)) return runner;
  return std::make_unique<OpenMpTrialRunner>(threads);
}

}  // namespace forage::evaluators
