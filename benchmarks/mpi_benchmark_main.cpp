// forage_mpi_benchmark [--trials N] [--duration S] [--threads T] [--repeats K] [--openmp]
//   One batch of trials through make_trial_runner (MPI under mpirun with
//   several ranks), or through OpenMP with --openmp; prints one JSON line.
//   mpirun --allow-run-as-root --oversubscribe -np 4 build/benchmarks/forage_mpi_benchmark --threads 1
#include <cstdio>
#include <cstdlib>
#include <string>

#include <fmt/format.h>

#include "evaluators/backend.hpp"
#include "evaluators/mpi_backend.hpp"
#include "benchmarks/mpi_benchmark.hpp"

int main(int argc, char** argv) {
  forage::evaluators::MpiSession mpi(argc, argv);
  if (mpi.is_worker()) return mpi.serve();
  int trials = 48, threads = 0, repeats = 3;
  double duration = 3600;
  bool openmp = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const char* value = i + 1 < argc ? argv[i + 1] : "";
    if (arg == "--trials") trials = std::atoi(value), ++i;
    else if (arg == "--duration") duration = std::atof(value), ++i;
    else if (arg == "--threads") threads = std::atoi(value), ++i;
    else if (arg == "--repeats") repeats = std::atoi(value), ++i;
    else if (arg == "--openmp") openmp = true;
    else {
      fmt::print(stderr, "usage: forage_mpi_benchmark [--trials N] [--duration S] [--threads T] [--repeats K] [--openmp]\n");
      return mpi.finish(2);
    }
  }
  forage::sim::Scenario scenario = forage::sim::default_scenario();
  scenario.duration = duration;
  int code = 0;
  try {
    auto runner = openmp ? std::make_unique<forage::evaluators::OpenMpTrialRunner>(threads)
                         : forage::evaluators::make_trial_runner(threads);
    const auto timing =
        forage::evaluators::time_trial_batch(*runner, scenario, forage::sim::Distribution::clustered, trials, repeats);
    fmt::print("{{\"ranks\":{},\"threads\":{},\"duration\":{},\"backend\":\"{}\",\"timing\":{}}}\n", mpi.size(), threads,
               duration, openmp || mpi.size() == 1 ? "openmp" : "mpi", forage::evaluators::to_json(timing));
  } catch (const std::exception& error) {
    fmt::print(stderr, "forage_mpi_benchmark: error: {}\n", error.what());
    code = 1;
  }
  return mpi.finish(code);
}
