#include "evaluators/backend.hpp"

#include <omp.h>
#include <unistd.h>

#include <cmath>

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

// The bytes one stored trial result costs a comparison.
static std::int64_t stored_result_bytes(const sim::Scenario& scenario) {
  const auto minutes = static_cast<std::int64_t>(std::ceil(scenario.duration / 60.0)) + 1;
  const std::int64_t result = static_cast<std::int64_t>(sizeof(sim::RunResult)) + minutes * std::int64_t{sizeof(int)};
  // Held four times (the finished trials, the comparison's runs with their
  // plan, the slice in progress, the report's columns) and twice as a row of
  // finished_trials.csv (the text and its copy as written: 120 bytes and 4 a
  // minute); then the report's text and pictures (runs.csv, 80 bytes a row;
  // deliveries_by_minute.csv, 16 a minute; a box plot's point) and the
  // allocator's share: 1000 bytes and 16 a minute. Measured: 1409 bytes a
  // trial at 60 s, the peak resident size of 200,000 trials less that of
  // 20,000 (docs/commands.md has the command); this gives 1768.
  return 4 * result + 64 + 2 * (120 + 4 * minutes) + 1000 + 16 * minutes;
}

void check_memory_budget(const sim::Scenario& scenario, int threads, std::int64_t stored_results) {
  const std::int64_t workers = threads > 0 ? threads : omp_get_num_procs();
  const std::int64_t per_trial = sim::trial_memory_bytes(scenario);
  const std::int64_t limit = memory_limit_bytes();
  const std::int64_t per_result = stored_result_bytes(scenario);
  const double needed = static_cast<double>(per_trial) * static_cast<double>(workers) +
                        static_cast<double>(per_result) * static_cast<double>(stored_results);
  if (needed > static_cast<double>(limit))
    throw InputError(fmt::format(
        "the {} needs about {} of memory ({} a trial x {} worker thread(s), robots = {}, resources = {}{}), more "
        "than the limit of {} (FORAGE_MEMORY_LIMIT; unset: 80% of this machine's memory); lower {}robots, resources "
        "or --threads, or raise FORAGE_MEMORY_LIMIT; nothing was written",
        stored_results > 0 ? "plan" : "scenario", gigabytes(static_cast<std::int64_t>(needed)), gigabytes(per_trial),
        workers, scenario.robots, scenario.resources,
        stored_results > 0 ? fmt::format(", and {} for each of its {} stored trial results", gigabytes(per_result),
                                         stored_results)
                           : "",
        gigabytes(limit), stored_results > 0 ? "--runs, the algorithms or distributions, " : ""));
}

}  // namespace forage::evaluators
