#include "experiments/reproduction.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <optional>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <thread>

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/csv.hpp"
#include "core/input_error.hpp"
#include "core/interruption.hpp"
#include "core/progress_bar.hpp"
#include "core/run_directory.hpp"
#include "core/run_lock.hpp"
#include "comparison/comparison.hpp"
#include "comparison/comparison_state.hpp"
#include "optimisers/evolution_run.hpp"
#include "experiments/adma_calibration.hpp"
#include "experiments/adma_study.hpp"
#include "experiments/study_records.hpp"
#include "ga/checkpoint.hpp"
#include "sim/strategy_library.hpp"
#include "sim/trial.hpp"
#include "sim/world.hpp"

namespace forage::experiments {

namespace fs = std::filesystem;

namespace {

// The library's names, one per distribution (the published naming).
struct Specialist {
  sim::Distribution distribution;
  const char* name;
};
constexpr Specialist kSpecialists[] = {{sim::Distribution::uniform, "CPFA_u"},
                                       {sim::Distribution::clustered, "CPFA_c"},
                                       {sim::Distribution::powerlaw, "CPFA_p"},
                                       {sim::Distribution::jumble, "CPFA_j"},
                                       {sim::Distribution::mystery, "CPFA_m"}};
constexpr const char* kCalibratedName = "ADMA_calibrated";
constexpr const char* kLibraries[] = {"evolved", "published"};
// ADMA fitted to the paper's Figure 2 (forage calibrate --objective shares):
// the reading of experiments/adma_study.hpp it uses. Today's until the
// sensitivity study on the final model names the best faithful one.
constexpr const char* kPaperName = "ADMA_paper";
constexpr const char* kPaperReading = "today";

sim::Scenario scenario_with(const std::vector<std::string>& settings) {
  Overrides overrides(settings);
  sim::Scenario scenario = sim::default_scenario(&overrides);
  overrides.reject_unused(sim::scenario_keys());
  return scenario;
}

ga::GaSettings ga_with(ga::GaSettings settings, int population, int generations, int trials, int elites,
                       std::uint64_t seed) {
  settings.population = population;
  settings.generations = generations;
  settings.trials = trials;
  settings.elites = elites;
  settings.seed = seed;
  return settings;
}

std::string path_in(const std::string& directory, const std::string& relative) {
  return (fs::path(directory) / relative).string();
}

// Progress: which stage, on standard error (each stage's own bar follows).
void announce(int stage, int stages, const std::string& what) {
  const std::string study = WholeProgress::describe();
  fmt::print(stderr, "forage reproduce: stage {}/{}: {}{}\n", stage, stages, what,
             study.empty() ? "" : " (" + study + ")");
  std::fflush(stderr);
}

struct StageClock {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
};

// The evolutions of a job array share the study directory: its settings
// file and stages.csv are read and written under this lock, which waits. It
// is a lock on the directory itself, so it adds no file to it.
class SetupLock {
 public:
  explicit SetupLock(const std::string& directory) {
    fs::create_directories(directory);
    descriptor_ = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (descriptor_ < 0) throw InputError(fmt::format("{}: cannot open ({})", directory, std::strerror(errno)));
    while (::flock(descriptor_, LOCK_EX) != 0 && errno == EINTR) {
    }
  }
  ~SetupLock() { ::close(descriptor_); }
  SetupLock(const SetupLock&) = delete;
  SetupLock& operator=(const SetupLock&) = delete;

 private:
  int descriptor_ = -1;
};

// The rows of DIR/stages.csv or DIR/sessions.csv, checked (none when the file is not there yet).
std::vector<std::vector<std::string>> record_rows(const std::string& path, const std::string& header) {
  if (!fs::exists(path)) return {};
  return parse_record_rows(read_whole_file(path), path, header);
}

// Adds `row` to DIR/`file` (written with `header` when new), under the lock
// the job array's tasks share.
void append_row(const std::string& directory, const std::string& file, const std::string& header,
                const std::string& row) {
  const SetupLock lock(directory);
  const std::string path = path_in(directory, file);
  std::string text = header + "\n";
  for (const auto& cells : record_rows(path, header)) text += fmt::format("{}\n", fmt::join(cells, ","));
  write_file_atomically(path, with_rows_hash(text + row + "\n"));
}

void record_stage_time(const std::string& directory, const std::string& stage, double seconds) {
  append_row(directory, "stages.csv", kStagesHeader, fmt::format("{},{:.1f}", stage, seconds));
}

// A study at paper scale runs over many sessions, perhaps by several builds:
// each session that has work to do adds its start, forage build and first
// stage to DIR/sessions.csv, so the report can say who made what.
void record_session(const std::string& directory, const std::string& scope, const std::string& first_stage,
                    const std::string& first_stage_state) {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  append_row(directory, "sessions.csv", kSessionsHeader,
             fmt::format("{:%Y-%m-%dT%H:%M:%SZ},{},{},{},{},{}", fmt::gmtime(now), forage_version(), forage_commit(),
                         scope, first_stage, first_stage_state));
}

// ---------------------------------------------------------------------------
// Stages

std::string evolve_directory(const std::string& directory, sim::Distribution distribution) {
  return path_in(directory, std::string("evolve/") + sim::distribution_name(distribution));
}

evaluators::RunConfig evolve_config(const ReproductionSettings& settings, sim::Distribution distribution) {
  evaluators::RunConfig config;
  config.ga = settings.evolve;
  config.scenario = settings.scenario;
  config.distribution = distribution;
  config.rescore_trials = settings.rescore_trials;
  config.rescore_finalists = settings.rescore_finalists;
  return config;
}

// A GA stage's saved state: none before its first checkpoint (or for a stage
// without one).
std::optional<ga::GaState> saved_ga_state(const std::string& checkpoint) {
  if (checkpoint.empty() || !fs::exists(checkpoint)) return std::nullopt;
  return ga::load_checkpoint(checkpoint);
}

int generations_saved(const std::string& checkpoint) {
  const auto state = saved_ga_state(checkpoint);
  return state ? state->generation : 0;
}

// "generation 36/100"
std::string generation_text(const ga::GaState& state) {
  return fmt::format("generation {}/{}", state.generation, state.settings.generations);
}

// Returns false when interrupted.
bool evolve_stage(const ReproduceRequest& request, const ReproductionSettings& settings, const Specialist& specialist) {
  const std::string directory = evolve_directory(request.directory, specialist.distribution);
  evaluators::EvolveRequest evolve;
  evolve.directory = directory;
  evolve.threads = request.threads;
  evolve.resume = true;
  evolve.config = evolve_config(settings, specialist.distribution);
  // One process per evolution, whether the whole study or a job-array task.
  const RunLock lock(directory, fmt::format("forage reproduce --out {} (stage evolve/{})", request.directory,
                                            sim::distribution_name(specialist.distribution)),
                     true);
  auto run = evaluators::EvolutionRun::prepare_evolve(evolve);
  const auto outcome = run.execute();
  return !outcome.interrupted;
}

bool evolve_done(const std::string& directory, sim::Distribution distribution) {
  return fs::exists(evaluators::RunPaths(evolve_directory(directory, distribution)).rescored);
}

std::string library_directory(const std::string& directory) { return path_in(directory, "library"); }

bool library_done(const std::string& directory) { return fs::exists(path_in(library_directory(directory), "ADMA.yaml")); }

void library_stage(const ReproduceRequest& request) {
  const std::string library = library_directory(request.directory);
  fs::create_directories(library);
  for (const auto& specialist : kSpecialists) {
    const std::string to = path_in(library, std::string(specialist.name) + ".yaml");
    if (fs::exists(to)) continue;  // written atomically: present means complete
    evaluators::export_best(evolve_directory(request.directory, specialist.distribution), specialist.name, to, true,
                            request.threads);
  }
  // Last, so its presence means the library is complete.
  write_file_atomically(path_in(library, "ADMA.yaml"),
                        "# forage reproduce: ADMA over this library's CPFA_u and CPFA_c with the paper's thresholds\n" +
                            sim::adma_strategy_to_yaml("ADMA", "CPFA_u.yaml", "CPFA_c.yaml", sim::AdmaSettings{}));
}

// The ADMA file and specialists of a library ("evolved" or "published").
CalibrationInputs library_inputs(const ReproduceRequest& request, const std::string& which) {
  const std::string library = which == "evolved" ? library_directory(request.directory) : request.published_library;
  std::vector<sim::FoundStrategy> specialists;
  for (const auto& specialist : kSpecialists)
    specialists.push_back(sim::find_strategy(specialist.name, library, "library"));
  return calibration_inputs(sim::find_strategy("ADMA", library, "library"), std::move(specialists));
}

std::string calibrate_directory(const std::string& directory, const std::string& which) {
  return path_in(directory, "calibrate/" + which);
}

CalibrationConfig calibrate_config(const ReproductionSettings& settings) {
  CalibrationConfig config;
  config.ga = settings.calibrate;
  config.scenario = settings.scenario;
  config.runs = settings.calibration_runs;
  config.validation_runs = settings.validation_runs;
  config.finalists = settings.calibration_finalists;
  return config;
}

bool calibrate_stage(const ReproduceRequest& request, const ReproductionSettings& settings, const std::string& which) {
  CalibrateRequest calibrate;
  calibrate.directory = calibrate_directory(request.directory, which);
  calibrate.name = kCalibratedName;
  calibrate.threads = request.threads;
  calibrate.config = calibrate_config(settings);
  calibrate.inputs = library_inputs(request, which);
  calibrate.provenance.command = command_line();
  calibrate.provenance.scenario_source = fmt::format("forage reproduce --scale {}", scale_name(request.scale));
  // The evolved library is then complete in library/: five sets, ADMA and ADMA calibrated.
  if (which == "evolved")
    calibrate.library_copy = path_in(library_directory(request.directory), std::string(kCalibratedName) + ".yaml");
  const auto outcome = run_calibration(calibrate);
  return !outcome.interrupted;
}

std::string paper_directory(const std::string& directory, const std::string& which) {
  return path_in(directory, "calibrate/paper-" + which);
}

// The paper reading over the library's CPFA_u and CPFA_c, fitted to Figure 2:
// calibrate/paper-L/ADMA_paper.yaml, and library/ADMA_paper.yaml for the evolved library.
bool paper_stage(const ReproduceRequest& request, const ReproductionSettings& settings, const std::string& which) {
  const std::string library = which == "evolved" ? library_directory(request.directory) : request.published_library;
  const std::string reading_file = path_in(request.directory, "readings/" + which + "/" + kPaperReading + ".yaml");
  if (!fs::exists(reading_file)) {
    fs::create_directories(fs::path(reading_file).parent_path());
    const auto absolute = [&](const char* name) {
      return fs::absolute(sim::find_strategy(name, library, "library").path).string();
    };
    for (const auto& reading : adma_readings())
      if (std::string(reading.name) == kPaperReading)
        write_file_atomically(reading_file, fmt::format("# forage reproduce: ADMA reading '{}' ({})\n", reading.name,
                                                        reading.description) +
                                                sim::adma_strategy_to_yaml(kPaperName, absolute("CPFA_u"),
                                                                           absolute("CPFA_c"), reading.settings));
  }
  CalibrateRequest calibrate;
  calibrate.directory = paper_directory(request.directory, which);
  calibrate.name = kPaperName;
  calibrate.threads = request.threads;
  calibrate.config = calibrate_config(settings);
  calibrate.config.objective = CalibrationObjective::shares;
  std::vector<sim::FoundStrategy> specialists;
  for (const auto& specialist : kSpecialists)
    specialists.push_back(sim::find_strategy(specialist.name, library, "library"));
  calibrate.inputs = calibration_inputs(sim::load_found_strategy(reading_file), std::move(specialists));
  calibrate.provenance.command = command_line();
  calibrate.provenance.scenario_source = fmt::format("forage reproduce --scale {}", scale_name(request.scale));
  if (which == "evolved")
    calibrate.library_copy = path_in(library_directory(request.directory), std::string(kPaperName) + ".yaml");
  return !run_calibration(calibrate).interrupted;
}

std::string compare_directory(const std::string& directory, const std::string& which) {
  return path_in(directory, "compare/" + which);
}

bool compare_stage(const ReproduceRequest& request, const ReproductionSettings& settings, const std::string& which) {
  const std::string directory = compare_directory(request.directory, which);
  evaluators::ComparisonPlan plan;
  evaluators::ComparisonRecord record;
  const bool resuming = fs::exists(path_in(directory, evaluators::kComparisonPlanFile));
  if (!resuming) {
    const std::string library = which == "evolved" ? library_directory(request.directory) : request.published_library;
    std::vector<sim::FoundStrategy> found;
    found.push_back(sim::load_found_strategy(
        path_in(calibrate_directory(request.directory, which), std::string(kCalibratedName) + ".yaml")));
    for (const auto& specialist : kSpecialists) found.push_back(sim::find_strategy(specialist.name, library, "library"));
    found.push_back(sim::find_strategy("DDSA", request.published_library, "library"));
    for (const auto& strategy : found)
      plan.algorithms.push_back(
          {strategy.file.name, strategy.path, strategy.file.strategy, strategy.files, strategy.hashes});
    for (const auto& name : sim::distribution_names()) plan.distributions.push_back(sim::parse_distribution(name));
    plan.runs = settings.compare_runs;
    plan.seed = request.seed;
    record.scenario = settings.scenario;
    record.scenario_source = "";
    record.command = fmt::format("forage reproduce --out {} --scale {} --seed {} (stage compare/{})", shell_quoted(request.directory),
                                 scale_name(request.scale), request.seed, which);
    for (const auto& algorithm : plan.algorithms)
      sim::check_motion(record.scenario, algorithm.strategy, algorithm.strategy_file);
  }
  // The stage has no lock of its own (the study's covers it): its leftovers are cleaned here.
  if (fs::is_directory(directory)) remove_stale_temporary_files(directory);
  const auto outcome = evaluators::run_comparison_directory(directory, plan, record, resuming, request.threads);
  return !outcome.interrupted;
}

// Trials an unfinished comparison has saved (0 before its plan, or when its
// files cannot be read: the stage itself then says why).
std::int64_t comparison_trials_finished(const ReproduceRequest& request, const std::string& which) {
  const std::string directory = compare_directory(request.directory, which);
  const std::string plan_path = path_in(directory, evaluators::kComparisonPlanFile);
  const std::string finished_path = path_in(directory, evaluators::kFinishedTrialsFile);
  if (!fs::exists(plan_path) || !fs::exists(finished_path)) return 0;
  try {
    evaluators::ComparisonPlan plan;
    evaluators::ComparisonRecord record;
    evaluators::parse_comparison_plan(read_whole_file(plan_path), plan_path, plan, record);
    return static_cast<std::int64_t>(
        evaluators::parse_finished_trials(read_whole_file(finished_path), finished_path, plan).count());
  } catch (const InputError&) {
    return 0;
  }
}

bool compare_done(const std::string& directory, const std::string& which) {
  const std::string compare = compare_directory(directory, which);
  return fs::exists(path_in(compare, "report.md")) && !fs::exists(path_in(compare, evaluators::kComparisonPlanFile));
}

// ---------------------------------------------------------------------------
// The report

std::string demoted(const std::string& markdown) {
  std::string text;
  std::size_t start = 0;
  while (start < markdown.size()) {
    const std::size_t end = markdown.find('\n', start);
    std::string line = markdown.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!line.empty() && line[0] == '#') line = "##" + line;
    text += line + "\n";
    start = end == std::string::npos ? markdown.size() : end + 1;
  }
  return text;
}

std::string evolution_section(const ReproduceRequest& request, const ReproductionSettings& settings) {
  std::string text = fmt::format(
      "## Evolution\n\nEach set evolved by `forage evolve` (population {}, {} generations, {} trials per genome per "
      "generation), the chosen genome re-scored on {} fresh trials (`library/`).\n\n"
      "| set | distribution | score during evolution | re-scored mean [95% CI] | chosen |\n| --- | --- | --- | --- | --- |\n",
      settings.evolve.population, settings.evolve.generations, settings.evolve.trials, settings.rescore_trials);
  for (const auto& specialist : kSpecialists) {
    const auto file = sim::load_strategy(path_in(library_directory(request.directory), std::string(specialist.name) + ".yaml"));
    const auto& provenance = *file.provenance;
    // Provenance keeps every digit; the table shows what a reader compares.
    const auto rounded = [](const std::string& number) {
      return fmt::format("{:.1f}", std::strtod(number.c_str(), nullptr));
    };
    text += fmt::format("| {} | {} | {} | {} [{}, {}] | generation {} |\n", specialist.name,
                        sim::distribution_name(specialist.distribution), rounded(provenance.fitness),
                        rounded(provenance.rescored_mean), rounded(provenance.rescored_ci95_low),
                        rounded(provenance.rescored_ci95_high), provenance.generation);
  }
  text += "\n";
  for (const auto& specialist : kSpecialists)
    text += fmt::format("![{} on {}](evolve/{}/fitness.png)\n", specialist.name,
                        sim::distribution_name(specialist.distribution), sim::distribution_name(specialist.distribution));
  return text + "\n";
}

std::string parameters_section(const ReproduceRequest& request) {
  std::string text = "## Evolved and published parameters\n\n| parameter |";
  for (const auto& specialist : kSpecialists) text += fmt::format(" {} evolved | {} published |", specialist.name, specialist.name);
  text += "\n| --- |";
  for (std::size_t i = 0; i < std::size(kSpecialists); ++i) text += " --- | --- |";
  text += "\n";
  std::vector<std::vector<double>> evolved, published;
  for (const auto& specialist : kSpecialists) {
    evolved.push_back(sim::to_vector(std::get<sim::CpfaParameters>(
        sim::load_strategy(path_in(library_directory(request.directory), std::string(specialist.name) + ".yaml")).strategy)));
    published.push_back(sim::to_vector(std::get<sim::CpfaParameters>(
        sim::find_strategy(specialist.name, request.published_library, "library").file.strategy)));
  }
  const auto& info = sim::cpfa_parameter_info();
  for (std::size_t p = 0; p < info.size(); ++p) {
    text += fmt::format("| {} |", info[p].symbol);
    for (std::size_t s = 0; s < evolved.size(); ++s) text += fmt::format(" {:.4g} | {:.4g} |", evolved[s][p], published[s][p]);
    text += "\n";
  }
  return text + "\n";
}

std::string calibration_section(const ReproduceRequest& request) {
  std::string text = "## Calibration\n\n";
  for (const char* which : kLibraries) {
    text += fmt::format("### {} library (`calibrate/{}/`)\n\n", which, which);
    std::string report = read_whole_file(path_in(calibrate_directory(request.directory, which), "report.md"));
    text += demoted(report.substr(report.find('\n') + 1)) + "\n";
  }
  return text;
}

nlohmann::json comparison_summary(const ReproduceRequest& request, const std::string& which) {
  return nlohmann::json::parse(read_whole_file(path_in(compare_directory(request.directory, which), "summary.json")));
}

std::string number_text(const nlohmann::json& value) {
  return value.is_number() ? fmt::format("{:.1f}", value.get<double>()) : "-";
}

std::string comparisons_section(const ReproduceRequest& request) {
  std::string text = "## Comparisons\n\n";
  for (const char* which : kLibraries) {
    const auto summary = comparison_summary(request, which);
    text += fmt::format("### With the {} library (`compare/{}/`, {} runs per cell, reference {})\n\n| algorithm |",
                        which, which, summary["runs"].get<int>(), summary["reference"].get<std::string>());
    for (const auto& distribution : summary["distributions"])
      text += fmt::format(" {} |", distribution["distribution"].get<std::string>());
    text += "\n| --- |";
    for (std::size_t i = 0; i < summary["distributions"].size(); ++i) text += " --- |";
    text += "\n";
    const auto& first = summary["distributions"][0]["algorithms"];
    for (std::size_t a = 0; a < first.size(); ++a) {
      text += "| " + first[a]["algorithm"].get<std::string>() + " |";
      for (const auto& distribution : summary["distributions"]) {
        const auto& entry = distribution["algorithms"][a];
        text += fmt::format(" {} [{}, {}] |", number_text(entry["mean"]), number_text(entry["ci95_low"]),
                            number_text(entry["ci95_high"]));
      }
      text += "\n";
    }
    text += "\nMean resources delivered [bootstrap 95% CI]. Tests, box plots and deliveries over time: "
            "`compare/" + std::string(which) + "/report.md`.\n\n";
    for (const auto& distribution : summary["distributions"])
      text += fmt::format("![{}](compare/{}/boxplot_{}.png)\n", distribution["distribution"].get<std::string>(), which,
                          distribution["distribution"].get<std::string>());
    text += "\n";
  }
  return text;
}

std::string flexibility_section(const ReproduceRequest& request) {
  std::string text =
      "## Flexibility\n\nPer distribution: the best algorithm, ADMA's (the calibrated one's) mean as a fraction of "
      "the best's, and whether ADMA is statistically indistinguishable from it (Holm-adjusted Wilcoxon signed-rank "
      "on the shared seeds, alpha 0.05).\n\n"
      "| library | distribution | best | best mean | ADMA mean | ADMA / best | indistinguishable |\n"
      "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const char* which : kLibraries) {
    const auto summary = comparison_summary(request, which);
    const std::string reference = summary["reference"].get<std::string>();
    for (const auto& distribution : summary["distributions"]) {
      const std::string best = distribution["best"].get<std::string>();
      double best_mean = 0.0, adma_mean = 0.0;
      for (const auto& entry : distribution["algorithms"]) {
        if (entry["algorithm"] == best) best_mean = entry["mean"].get<double>();
        if (entry["algorithm"] == reference) adma_mean = entry["mean"].get<double>();
      }
      bool same = best == reference;
      for (const auto& name : distribution["indistinguishable_from_best"]) same = same || name == reference;
      text += fmt::format("| {} | {} | {} | {:.1f} | {:.1f} | {} | {} |\n", which,
                          distribution["distribution"].get<std::string>(), best, best_mean, adma_mean,
                          best_mean > 0.0 ? fmt::format("{:.3f}", adma_mean / best_mean) : std::string("-"),
                          best == reference ? "ADMA is the best" : (same ? "yes" : "no"));
    }
  }
  return text + "\n";
}

// A stage: its name, whether it is finished, running it (false: interrupted),
// for a GA stage its checkpoint, which keeps the GA's own clock, and its trials
// (all, and left when unfinished: the study's ETA).
struct Stage {
  std::string name;
  std::function<bool()> done;
  std::function<bool()> run;
  std::string checkpoint;
  std::int64_t trials = 0;
  std::function<std::int64_t()> trials_left;
  std::string directory;  // exists once the stage has started
};

// A GA stage's wall seconds over every session (its generations', kept in its
// checkpoint, so a kill -9 loses at most the generation it interrupted); empty
// for the other stages.
std::string ga_seconds_of_stage(const std::vector<Stage>& stages, const std::string& name) {
  for (const auto& stage : stages)
    if (stage.name == name)
      if (const auto state = saved_ga_state(stage.checkpoint)) return fmt::format("{:.2f}", state->wall_seconds);
  return "";
}

std::string cost_section(const ReproduceRequest& request, const std::vector<Stage>& stages) {
  std::string text =
      "## Cost\n\nWall seconds of each stage in the session that finished it (`stages.csv`; a stage resumed after "
      "an interruption counts only its last session) and, for the evolutions and calibrations, the GA's own clock: "
      "its generations' wall seconds over every session (from its checkpoint; re-scoring and exporting not "
      "included):\n\n| stage | wall seconds, last session | GA wall seconds, all sessions |\n| --- | --- | --- |\n";
  for (const auto& row : record_rows(path_in(request.directory, "stages.csv"), kStagesHeader))
    text += fmt::format("| {} | {} | {} |\n", row[0], row.size() > 1 ? row[1] : "", ga_seconds_of_stage(stages, row[0]));
  return text + "\n";
}

std::string sessions_section(const ReproduceRequest& request) {
  std::string text =
      "## Sessions\n\nEvery session that ran part of the study (`sessions.csv`): when it started (UTC), the forage "
      "build that ran it and the stage it started from.\n\n| started (UTC) | forage | commit | scope | first stage | "
      "its state then |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& row : record_rows(path_in(request.directory, "sessions.csv"), kSessionsHeader)) {
    text += "|";
    for (const auto& cell : row) text += fmt::format(" {} |", cell);
    text += "\n";
  }
  return text + "\n";
}

std::string report_markdown(const ReproduceRequest& request, const ReproductionSettings& settings,
                            const std::vector<Stage>& stages) {
  std::string text = fmt::format(
      "# forage reproduce: the study at {} scale\n\nforage {} commit {}; seed {}; scenario: {}. Settings of every "
      "stage: `reproduce.yaml`.\n\n",
      scale_name(request.scale), forage_version(), forage_commit(), request.seed,
      evaluators::describe_scenario(settings.scenario));
  text += evolution_section(request, settings);
  text += parameters_section(request);
  text += calibration_section(request);
  text += comparisons_section(request);
  text += flexibility_section(request);
  // Wall times and sessions last: the only parts of the report that differ between runs.
  text += cost_section(request, stages);
  text += sessions_section(request);
  return text;
}

}  // namespace

Scale parse_scale(const std::string& text) {
  if (text == "tiny") return Scale::tiny;
  if (text == "quick") return Scale::quick;
  if (text == "paper") return Scale::paper;
  throw InputError(fmt::format("--scale {}: expected quick, paper or tiny", text));
}

const char* scale_name(Scale scale) {
  switch (scale) {
    case Scale::tiny: return "tiny";
    case Scale::quick: return "quick";
    case Scale::paper: return "paper";
  }
  return "?";
}

ReproductionSettings reproduction_settings(Scale scale, std::uint64_t seed) {
  ReproductionSettings settings;
  const ga::GaSettings evolve_defaults;  // params/ga.yaml
  const ga::GaSettings calibrate_defaults = default_calibration_ga();
  switch (scale) {
    case Scale::tiny:  // tests and smoke runs: seconds
      settings.scenario = scenario_with({"robots=6", "duration=60", "jumble_period=20", "arena_size=8", "resources=96"});
      settings.evolve = ga_with(evolve_defaults, 4, 2, 1, 1, seed);
      settings.rescore_trials = 3;
      settings.rescore_finalists = 1;
      settings.calibrate = ga_with(calibrate_defaults, 4, 2, 1, 1, seed);
      settings.calibration_runs = 1;
      settings.validation_runs = 3;
      settings.calibration_finalists = 1;
      settings.compare_runs = 3;
      break;
    case Scale::quick:  // a few minutes on 2 cores
      // jumble re-draws three times an hour by default; a shorter run keeps the
      // three, or jumble (re-drawn) and mystery (drawn once) would be one
      settings.scenario = scenario_with({"duration=600", "jumble_period=200"});
      settings.evolve = ga_with(evolve_defaults, 16, 8, 2, 2, seed);
      settings.rescore_trials = 10;
      settings.rescore_finalists = 2;
      settings.calibrate = ga_with(calibrate_defaults, 8, 5, 1, 2, seed);
      settings.calibration_runs = 2;
      settings.validation_runs = 10;
      settings.calibration_finalists = 2;
      settings.compare_runs = 10;
      break;
    case Scale::paper:  // the original study's evolution: 100 x 100 x 8 on the default scenario
      settings.scenario = sim::default_scenario();
      settings.evolve = ga_with(evolve_defaults, 100, 100, 8, evolve_defaults.elites, seed);
      settings.rescore_trials = 40;
      settings.rescore_finalists = 5;
      settings.calibrate = ga_with(calibrate_defaults, 20, 20, 1, 2, seed);
      settings.calibration_runs = 8;
      settings.validation_runs = 100;
      settings.calibration_finalists = 3;
      settings.compare_runs = 100;
      break;
  }
  return settings;
}

std::string reproduction_settings_text(Scale scale, std::uint64_t seed) {
  const auto settings = reproduction_settings(scale, seed);
  std::string text = fmt::format("scale: {}\nseed: {}\n", scale_name(scale), seed);
  text += fmt::format("rescore_trials: {}\nrescore_finalists: {}\ncalibration_runs: {}\nvalidation_runs: {}\n"
                      "calibration_finalists: {}\ncompare_runs: {}\n",
                      settings.rescore_trials, settings.rescore_finalists, settings.calibration_runs,
                      settings.validation_runs, settings.calibration_finalists, settings.compare_runs);
  const auto prefixed = [](const std::string& prefix, const std::string& lines) {
    std::string result;
    std::size_t start = 0;
    while (start < lines.size()) {
      const std::size_t end = lines.find('\n', start);
      result += prefix + lines.substr(start, end - start) + "\n";
      start = end == std::string::npos ? lines.size() : end + 1;
    }
    return result;
  };
  text += prefixed("evolve_", ga::canonical_settings_text(settings.evolve));
  text += prefixed("calibrate_", ga::canonical_settings_text(settings.calibrate));
  text += sim::scenario_to_yaml(settings.scenario);
  return text;
}

namespace {

// DIR/reproduce.yaml, checked as the study wrote it.
std::string read_study_settings(const std::string& path) {
  return check_study_settings(read_whole_file(path, kMaxYamlFileBytes), path);
}

// Checks DIR holds this study (or nothing) and writes its settings file when
// it is new; InputError, nothing written, otherwise.
void check_or_start_study(const ReproduceRequest& request) {
  const std::string settings_path = path_in(request.directory, "reproduce.yaml");
  const std::string settings_text = reproduction_settings_text(request.scale, request.seed);
  std::error_code error;
  if (fs::exists(request.directory, error) && !fs::is_directory(request.directory, error))
    throw InputError(fmt::format("--out {}: exists and is not a directory", request.directory));
  const SetupLock lock(request.directory);
  {
    if (fs::exists(settings_path)) {
      const std::string saved = read_study_settings(settings_path);
      const std::string body = saved.substr(saved.find("\nscale:") + 1);
      if (body != settings_text) {
        std::string listed;
        for (const auto& change : ga::changed_config_keys(body, settings_text))
          listed += fmt::format("\n  {}: {} -> {}", change.key, change.before, change.after);
        throw InputError(fmt::format("--out {}: holds a study with other settings (saved -> now):{}\nnothing was "
                                     "changed; use the same --scale and --seed to continue it, or another --out",
                                     request.directory, listed));
      }
    } else {
      if (!holds_only_startup_files(request.directory, {}))
          throw InputError(fmt::format("--out {}: the directory is not empty and holds no study (no reproduce.yaml); "
                                       "nothing was changed (use another --out)",
                                       request.directory));
    }
  }
  if (!fs::exists(settings_path))
    write_file_atomically(settings_path, fmt::format("# forage {} commit {}\n# {}\n", forage_version(), forage_commit(),
                                                     command_line()) +
                                             "# forage reproduce: the study's settings; a restart must match them\n" +
                                             settings_text);
}


// The study's stages in order: the five evolutions (kSpecialists' order) first.
std::vector<Stage> study_stages(const ReproduceRequest& request, const ReproductionSettings& settings) {
  std::vector<Stage> stages;
  for (const auto& specialist : kSpecialists) {
    const auto config = evolve_config(settings, specialist.distribution);
    const std::string checkpoint = evaluators::RunPaths(evolve_directory(request.directory, specialist.distribution)).checkpoint;
    stages.push_back({fmt::format("evolve {} on {}", specialist.name, sim::distribution_name(specialist.distribution)),
                      [&request, &specialist] { return evolve_done(request.directory, specialist.distribution); },
                      [&request, &settings, &specialist] { return evolve_stage(request, settings, specialist); },
                      checkpoint, evaluators::evolution_trials_left(config, 0),
                      [config, checkpoint] { return evaluators::evolution_trials_left(config, generations_saved(checkpoint)); },
                      evolve_directory(request.directory, specialist.distribution)});
  }
  // The exports read the re-scoring each evolution recorded: no trials.
  stages.push_back({"export the evolved library", [&request] { return library_done(request.directory); },
                    [&request] {
                      library_stage(request);
                      return true;
                    },
                    "", 0, [] { return std::int64_t{0}; }, library_directory(request.directory)});
  const auto calibration = calibrate_config(settings);
  const std::size_t specialists = std::size(kSpecialists);
  for (const char* which : kLibraries) {
    const std::string name = which;
    const std::string checkpoint = path_in(calibrate_directory(request.directory, name), "checkpoint.bin");
    stages.push_back(
        {"calibrate ADMA on the " + name + " library",
         [&request, name] { return fs::exists(path_in(calibrate_directory(request.directory, name), "report.md")); },
         [&request, &settings, name] { return calibrate_stage(request, settings, name); }, checkpoint,
         calibration_trials_left(calibration, specialists, 0), [calibration, specialists, checkpoint] {
           return calibration_trials_left(calibration, specialists, generations_saved(checkpoint));
         },
         calibrate_directory(request.directory, name)});
  }
  auto paper = calibration;
  paper.objective = CalibrationObjective::shares;
  for (const char* which : kLibraries) {
    const std::string name = which;
    const std::string checkpoint = path_in(paper_directory(request.directory, name), "checkpoint.bin");
    stages.push_back(
        {"fit ADMA_paper to the paper's CPFA_u shares on the " + name + " library",
         [&request, name] { return fs::exists(path_in(paper_directory(request.directory, name), "report.md")); },
         [&request, &settings, name] { return paper_stage(request, settings, name); }, checkpoint,
         calibration_trials_left(paper, specialists, 0), [paper, specialists, checkpoint] {
           return calibration_trials_left(paper, specialists, generations_saved(checkpoint));
         },
         paper_directory(request.directory, name)});
  }
  // ADMA, the five sets and DDSA on every distribution.
  const std::int64_t compare_trials = static_cast<std::int64_t>(specialists + 2) *
                                      static_cast<std::int64_t>(sim::distribution_names().size()) * settings.compare_runs;
  for (const char* which : kLibraries) {
    const std::string name = which;
    stages.push_back({"compare every algorithm with the " + name + " library",
                      [&request, name] { return compare_done(request.directory, name); },
                      [&request, &settings, name] { return compare_stage(request, settings, name); }, "",
                      compare_trials, [&request, name, compare_trials] {
                        return compare_trials - comparison_trials_finished(request, name);
                      },
                      compare_directory(request.directory, name)});
  }
  return stages;
}

// The study's trials, all and left, over the stages this process runs.
void estimate_study(WholeProgress& progress, const std::vector<Stage>& stages, const std::vector<std::size_t>& selected) {
  std::int64_t total = 0, left = 0;
  for (const std::size_t i : selected) {
    total += stages[i].trials;
    if (!stages[i].done()) left += stages[i].trials_left();
  }
  progress.estimate(total, left);
}

// "generation 30/100, GA clock 2 h 3 min" and, unfinished, its generations
// left at the pace of its last ten (a GA's early generations, and any pause,
// would say little of the rest).
std::string ga_progress(const ga::GaState& state) {
  std::string text = generation_text(state) + ", GA clock " + duration_text(state.wall_seconds);
  const int rows = static_cast<int>(state.history.size()), left = state.settings.generations - state.generation;
  if (left > 0 && rows >= 2) {
    const int recent = std::min(10, rows - 1);
    const double seconds = state.history[rows - 1].wall_seconds - state.history[rows - 1 - recent].wall_seconds;
    text += fmt::format("; its {} generations left: about {} at the pace of its last {}", left,
                        duration_text(seconds / recent * left), recent);
  }
  return text;
}

// The scale and seed a study directory was started with.
ReproduceRequest saved_study(const std::string& directory, const std::string& published_library) {
  const std::string path = path_in(directory, "reproduce.yaml");
  if (!fs::exists(path))
    throw InputError(fmt::format("--out {}: holds no study (no reproduce.yaml); start one with forage reproduce --out {}",
                                 directory, directory));
  const std::string text = read_study_settings(path);
  const auto value = [&](const std::string& key) {
    const std::size_t at = text.find("\n" + key + ": ");
    if (at == std::string::npos) throw InputError(fmt::format("{}: no '{}:' line (expected the study's settings)", path, key));
    const std::size_t start = at + key.size() + 3;
    return text.substr(start, text.find('\n', start) - start);
  };
  ReproduceRequest request;
  request.directory = directory;
  request.published_library = published_library;
  request.scale = parse_scale(value("scale"));
  char* end = nullptr;
  const std::string seed = value("seed");
  request.seed = std::strtoull(seed.c_str(), &end, 10);
  if (seed.empty() || *end != '\0') throw InputError(fmt::format("{}: seed '{}' (expected a whole number)", path, seed));
  return request;
}

}  // namespace

namespace {

// Seconds of one trial of the study's scenario (the published CPFA_u on
// uniform resources), timed now: the pace before any stage has one.
double one_trial_seconds(const ReproduceRequest& request, const ReproductionSettings& settings) {
  const auto strategy = sim::find_strategy("CPFA_u", request.published_library, "library");
  const auto start = std::chrono::steady_clock::now();
  sim::run_trial(settings.scenario, strategy.file.strategy, sim::Distribution::uniform, request.seed);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string reproduction_status(const ReproduceRequest& if_not_started) {
  const std::string& directory = if_not_started.directory;
  const bool started = fs::exists(path_in(directory, "reproduce.yaml"));
  const ReproduceRequest request = started ? saved_study(directory, if_not_started.published_library) : if_not_started;
  const ReproductionSettings settings = reproduction_settings(request.scale, request.seed);
  const std::vector<Stage> stages = study_stages(request, settings);
  std::string text = started ? fmt::format("Study {} ({} scale, seed {})\n", directory, scale_name(request.scale),
                                           request.seed)
                             : fmt::format("Study {} not started: the plan at {} scale, seed {}\n", directory,
                                           scale_name(request.scale), request.seed);
  std::int64_t total = 0, left = 0, ga_trials = 0;
  double ga_seconds = 0.0;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const Stage& stage = stages[i];
    const bool done = stage.done();
    const std::int64_t stage_left = done ? 0 : stage.trials_left();
    total += stage.trials;
    left += stage_left;
    const auto ga_state = saved_ga_state(stage.checkpoint);
    if (ga_state) {
      ga_trials += stage.trials - stage_left;
      ga_seconds += ga_state->wall_seconds;
    }
    std::string state = done ? "done" : (fs::exists(stage.directory) ? "in progress" : "not started");
    if (ga_state) state += ": " + ga_progress(*ga_state);
    text += fmt::format("{:>3}  {:<52} {}\n", i + 1, stage.name, state);
  }
  text += fmt::format("{:>3}  {:<52} {}\n", stages.size() + 1, "write report.md",
                      fs::exists(path_in(directory, "report.md")) ? "done" : "not started");
  const int percent = static_cast<int>(100.0 * static_cast<double>(total - left) / static_cast<double>(std::max<std::int64_t>(total, 1)));
  text += fmt::format("Trials: {} of {} done ({}%)", count_text(total - left), count_text(total), percent);
  if (left > 0 && ga_trials > 0 && ga_seconds > 0.0) {
    text += fmt::format("; ETA {} at the pace of its GA stages so far ({:.1f} trials/s)",
                        duration_text(static_cast<double>(left) * ga_seconds / static_cast<double>(ga_trials)),
                        static_cast<double>(ga_trials) / ga_seconds);
  } else if (!started) {
    const int threads = request.threads > 0 ? request.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const double seconds = one_trial_seconds(request, settings);
    text += fmt::format("; ETA about {} on {} threads (one trial of its scenario took {:.2f} s just now)",
                        duration_text(static_cast<double>(left) * seconds / threads), threads, seconds);
  }
  return text + "\n";
}

ReproduceOutcome run_reproduction(const ReproduceRequest& request) {
  check_or_start_study(request);
  const ReproductionSettings settings = reproduction_settings(request.scale, request.seed);
  const std::vector<Stage> stages = study_stages(request, settings);
  // The whole study holds the directory; a job-array task only its evolution's.
  std::optional<RunLock> lock;
  std::vector<std::size_t> selected;
  if (request.evolve_only) {
    for (std::size_t i = 0; i < std::size(kSpecialists); ++i)
      if (kSpecialists[i].distribution == *request.evolve_only) selected.push_back(i);
  } else {
    lock.emplace(request.directory, "forage reproduce --out " + request.directory, true);
    // The library has no lock of its own: the study's covers it.
    if (fs::is_directory(library_directory(request.directory))) remove_stale_temporary_files(library_directory(request.directory));
    for (std::size_t i = 0; i < stages.size(); ++i) selected.push_back(i);
  }
  set_interrupt_hint(fmt::format("forage: finished stages and the stage in progress are saved. Continue with: "
                                 "forage reproduce --out {} --scale {} --seed {}\n",
                                 shell_quoted(request.directory), scale_name(request.scale), request.seed));

  ReproduceOutcome outcome;
  const int count = static_cast<int>(stages.size()) + 1;
  WholeProgress study_progress("study", "trials");
  bool session_recorded = false;
  for (const std::size_t i : selected) {
    if (stages[i].done()) {
      ++outcome.stages_skipped;
      continue;
    }
    if (!session_recorded) {
      const std::string scope = request.evolve_only
                                    ? fmt::format("evolve/{} only", sim::distribution_name(*request.evolve_only))
                                    : "the study";
      const auto state = saved_ga_state(stages[i].checkpoint);
      record_session(request.directory, scope, stages[i].name, state ? generation_text(*state) : "");
      session_recorded = true;
    }
    estimate_study(study_progress, stages, selected);
    announce(static_cast<int>(i) + 1, count, stages[i].name);
    const StageClock clock;
    bool finished = false;
    try {
      finished = stages[i].run();
    } catch (const Interrupted&) {
      finished = false;
    }
    if (!finished || interrupt_requested()) {
      outcome.interrupted = true;
      return outcome;
    }
    ++outcome.stages_run;
    record_stage_time(request.directory, stages[i].name, clock.seconds());
  }
  if (request.evolve_only) return outcome;
  announce(count, count, "write report.md");
  outcome.report = path_in(request.directory, "report.md");
  write_file_atomically(outcome.report, report_markdown(request, settings, stages));
  return outcome;
}

}  // namespace forage::experiments
