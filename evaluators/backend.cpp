#include "evaluators/backend.hpp"

#include <omp.h>
#include <unistd.h>

#include <charconv>
#include <cstdlib>
#include <string>

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "evaluators/mpi_backend.hpp"

namespace forage::evaluators {

std::unique_ptr<TrialRunner> make_trial_runner(int threads) {
  // Under mpirun with several ranks (rank 0 only: the others never run a
  // command) the trials go to every rank; otherwise OpenMP as always.
  if (auto runner = make_mpi_trial_runner(threads)) return runner;
  return std::make_unique<OpenMpTrialRunner>(threads);
}

static std::string gigabytes(std::int64_t bytes) { return fmt::format("{:.2f} GB", static_cast<double>(bytes) / 1e9); }

std::int64_t memory_limit_bytes() {
  if (const char* text = std::getenv("FORAGE_MEMORY_LIMIT"); text && *text) {
    const std::string given(text);
    std::int64_t number = 0;
    const auto [last, error] = std::from_chars(given.data(), given.data() + given.size(), number);
    const std::string suffix(last, given.data() + given.size());
    std::int64_t scale = 0;
    if (suffix.empty()) scale = 1;
    if (suffix == "K" || suffix == "k") scale = std::int64_t{1} << 10;
    if (suffix == "M" || suffix == "m") scale = std::int64_t{1} << 20;
    if (suffix == "G" || suffix == "g") scale = std::int64_t{1} << 30;
    if (error != std::errc() || number <= 0 || scale == 0 || number > (std::int64_t{1} << 52) / scale)
      throw InputError(fmt::format("FORAGE_MEMORY_LIMIT={}: expected a positive number of bytes, optionally with K, M "
                                   "or G (for example 8G)",
                                   given));
    return number * scale;
  }
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return std::int64_t{1} << 62;
  return static_cast<std::int64_t>(0.8 * static_cast<double>(pages) * static_cast<double>(page));
}

void check_memory_budget(const sim::Scenario& scenario, int threads) {
  const std::int64_t workers = threads > 0 ? threads : omp_get_num_procs();
  const std::int64_t per_trial = sim::trial_memory_bytes(scenario);
  const std::int64_t limit = memory_limit_bytes();
  if (per_trial > limit / workers)
    throw InputError(fmt::format(
        "the scenario needs about {} of memory ({} a trial x {} worker thread(s), robots = {}, resources = {}), more "
        "than the limit of {} (FORAGE_MEMORY_LIMIT; unset: 80% of this machine's memory); lower robots, resources or "
        "--threads, or raise FORAGE_MEMORY_LIMIT",
        gigabytes(per_trial * workers), gigabytes(per_trial), workers, scenario.robots, scenario.resources,
        gigabytes(limit)));
}

}  // namespace forage::evaluators
