#include "experiments/adma_study.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "analysis/plots.hpp"
#include "comparison/comparison_report.hpp"
#include "comparison/comparison_state.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/input_error.hpp"
#include "core/progress_bar.hpp"
#include "core/run_lock.hpp"
#include "evaluators/output_schema.hpp"
#include "ga/checkpoint.hpp"
#include "sim/strategy_library.hpp"
#include "sim/world.hpp"

namespace forage::experiments {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSpecialists[] = {"CPFA_u", "CPFA_c", "CPFA_p", "CPFA_j", "CPFA_m"};
constexpr int kBootstrapReplicates = 2000;
constexpr double kAlpha = 0.05;

std::string path_in(const std::string& directory, const std::string& name) {
  return (fs::path(directory) / name).string();
}

const char* objective_tag(CalibrationObjective objective) {
  return objective == CalibrationObjective::shares ? "shares" : "ratio";
}

// The label of a calibrated ADMA in the comparison and the table.
std::string adma_label(const std::string& reading, CalibrationObjective objective) {
  return fmt::format("ADMA_{}_{}", reading, objective_tag(objective));
}

const AdmaReading& reading_named(const std::string& name) {
  for (const auto& reading : adma_readings())
    if (name == reading.name) return reading;
  throw InputError(fmt::format("--readings: no reading '{}'", name));
}

std::string reading_file(const AdmaStudyRequest& request, const AdmaStudyLibrary& library, const std::string& reading) {
  return path_in(request.directory, fmt::format("readings/{}/{}.yaml", library.name, reading));
}

std::string calibration_directory(const AdmaStudyRequest& request, const AdmaStudyLibrary& library,
                                  const std::string& reading, CalibrationObjective objective) {
  return path_in(request.directory, fmt::format("calibrate/{}/{}/{}", library.name, reading, objective_tag(objective)));
}

std::string compare_directory(const AdmaStudyRequest& request, const AdmaStudyLibrary& library) {
  return path_in(request.directory, "compare/" + library.name);
}

// The specialists' re-scoring runs every calibration of the library shares.
std::string specialists_directory(const AdmaStudyRequest& request, const AdmaStudyLibrary& library) {
  return path_in(request.directory, "specialists/" + library.name);
}

std::vector<sim::FoundStrategy> specialists_of(const AdmaStudyLibrary& library) {
  std::vector<sim::FoundStrategy> specialists;
  for (const char* name : kSpecialists) specialists.push_back(sim::find_strategy(name, library.directory, "library"));
  return specialists;
}

CalibrationInputs inputs_of(const AdmaStudyRequest& request, const AdmaStudyLibrary& library,
                            const std::string& reading) {
  return calibration_inputs(sim::load_found_strategy(reading_file(request, library, reading)), specialists_of(library));
}

// The reading over the library's two sets (absolute paths: the file lives in the study).
void write_reading_file(const AdmaStudyRequest& request, const AdmaStudyLibrary& library, const std::string& reading) {
  const std::string path = reading_file(request, library, reading);
  if (fs::exists(path)) return;  // written atomically: present means complete
  fs::create_directories(fs::path(path).parent_path());
  const auto absolute = [&](const char* name) {
    return fs::absolute(sim::find_strategy(name, library.directory, "library").path).string();
  };
  write_file_atomically(path, fmt::format("# forage adma-study: reading '{}' ({}) over the {} library\n",
                                          reading, reading_named(reading).description, library.name) +
                                  sim::adma_strategy_to_yaml("ADMA_" + reading, absolute("CPFA_u"), absolute("CPFA_c"),
                                                             reading_named(reading).settings));
}

bool calibrate(const AdmaStudyRequest& request, const AdmaStudyLibrary& library, const std::string& reading,
               CalibrationObjective objective) {
  CalibrateRequest calibrate;
  calibrate.directory = calibration_directory(request, library, reading, objective);
  calibrate.name = adma_label(reading, objective);
  calibrate.threads = request.threads;
  calibrate.config = request.calibration;
  calibrate.config.objective = objective;
  calibrate.inputs = inputs_of(request, library, reading);
  calibrate.provenance.command = request.command;
  calibrate.provenance.scenario_source = "forage adma-study";
  calibrate.shared_specialist_runs = specialists_directory(request, library);
  return !run_calibration(calibrate).interrupted;
}

bool compare(const AdmaStudyRequest& request, const AdmaStudyLibrary& library) {
  const std::string directory = compare_directory(request, library);
  if (fs::exists(path_in(directory, "report.md")) && !fs::exists(path_in(directory, evaluators::kComparisonPlanFile)))
    return true;
  evaluators::ComparisonPlan plan;
  evaluators::ComparisonRecord record;
  const bool resuming = fs::exists(path_in(directory, evaluators::kComparisonPlanFile));
  if (!resuming) {
    std::vector<sim::FoundStrategy> found;
    for (const auto& reading : request.readings)
      for (const auto objective : request.objectives)
        found.push_back(sim::load_found_strategy(path_in(calibration_directory(request, library, reading, objective),
                                                         adma_label(reading, objective) + ".yaml")));
    for (const char* name : kSpecialists) found.push_back(sim::find_strategy(name, library.directory, "library"));
    found.push_back(sim::load_found_strategy(request.ddsa));
    for (const auto& strategy : found)
      plan.algorithms.push_back({strategy.file.name, strategy.path, strategy.file.strategy, strategy.files,
                                 strategy.hashes});
    for (const auto& name : sim::distribution_names()) plan.distributions.push_back(sim::parse_distribution(name));
    plan.runs = request.compare_runs;
    plan.seed = request.seed;
    record.scenario = request.calibration.scenario;
    record.command = fmt::format("{} (stage compare/{})", request.command, library.name);
    for (const auto& algorithm : plan.algorithms)
      sim::check_motion(record.scenario, algorithm.strategy, algorithm.strategy_file);
  }
  return !evaluators::run_comparison_directory(directory, plan, record, resuming, request.threads).interrupted;
}

std::string read_text(const std::string& path) { return read_whole_file(path); }

std::string table_csv(const std::vector<AdmaStudyRow>& rows) {
  std::string csv = "library,objective,reading,distribution,adma_mean,best,best_mean,ratio,ratio_ci95_low,"
                    "ratio_ci95_high,wilcoxon_p,wilcoxon_p_holm,uniform_strategy_share,uniform_strategy_share_ci95_low,"
                    "uniform_strategy_share_ci95_high,best_cpfa,best_cpfa_mean,ratio_to_best_cpfa\n";
  for (const auto& r : rows)
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.library, r.objective, r.reading,
                       r.distribution, r.adma_mean, r.best, r.best_mean, r.ratio, r.ratio_ci95.low, r.ratio_ci95.high,
                       r.p_value, r.p_holm, r.uniform_strategy_share.share, r.uniform_strategy_share.ci95_low,
                       r.uniform_strategy_share.ci95_high, r.best_cpfa, r.best_cpfa_mean, r.ratio_to_best_cpfa);
  return csv;
}

std::string table_markdown(const std::vector<AdmaStudyRow>& rows) {
  std::string text = "| library | objective | reading | distribution | ADMA / best [95% CI] | best | Holm p | CPFA_u share "
                     "| ADMA / best CPFA set |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& r : rows)
    text += fmt::format("| {} | {} | {} | {} | {:.3f} [{:.3f}, {:.3f}] | {} | {}{} | {:.1f}% | {:.3f} ({}) |\n",
                        r.library, r.objective, r.reading, r.distribution, r.ratio, r.ratio_ci95.low,
                        r.ratio_ci95.high, r.best, analysis::format_p_value(r.p_holm),
                        r.p_holm < kAlpha ? " (differs)" : "", 100 * r.uniform_strategy_share.share,
                        r.ratio_to_best_cpfa, r.best_cpfa);
  return text;
}

// One picture per library and objective: x = the five distributions, a line per reading.
std::vector<std::string> draw_ratios(const AdmaStudyRequest& request, const std::vector<AdmaStudyRow>& rows) {
  std::vector<std::string> pictures;
  const auto names = sim::distribution_names();
  std::vector<double> x;
  for (std::size_t d = 0; d < names.size(); ++d) x.push_back(static_cast<double>(d + 1));
  for (const auto& library : request.libraries)
    for (const auto objective : request.objectives) {
      std::vector<analysis::Series> series;
      for (const auto& reading : request.readings) {
        analysis::Series line{reading, std::vector<double>(names.size(), std::nan(""))};
        for (const auto& row : rows)
          if (row.library == library.name && row.objective == objective_tag(objective) && row.reading == reading)
            for (std::size_t d = 0; d < names.size(); ++d)
              if (row.distribution == names[d]) line.values[d] = row.ratio;
        series.push_back(std::move(line));
      }
      const std::string stem = fmt::format("ratio_to_best_{}_{}", library.name, objective_tag(objective));
      std::string axis = "distribution (";
      for (std::size_t d = 0; d < names.size(); ++d) axis += fmt::format("{}{} {}", d ? ", " : "", d + 1, names[d]);
      analysis::line_plot(fmt::format("ADMA / best non-ADMA algorithm, {} library, {} calibration", library.name,
                                      objective_tag(objective)),
                          axis + ")", "mean delivered / best's", x, series, path_in(request.directory, stem + ".png"),
                          path_in(request.directory, stem + ".svg"));
      pictures.push_back(stem);
    }
  return pictures;
}

// Per library and objective, the readings under which ADMA is within kAdmaWithinBest of `ratio_of`'s
// denominator (`denominator`: "the best", ...) everywhere, and where the others fall short ("- LIBRARY
// library, OBJECTIVE calibration AGAINST: holds under ..."), then the readings that hold for them all.
std::string verdict_lines(const AdmaStudyRequest& request, const std::vector<AdmaStudyRow>& rows,
                          const std::string& against, const std::string& denominator,
                          double (*ratio_of)(const AdmaStudyRow&), const std::string& (*best_of)(const AdmaStudyRow&)) {
  const auto joined = [](const std::vector<std::string>& items) {
    return items.empty() ? std::string("none") : fmt::format("{}", fmt::join(items, ", "));
  };
  std::string text;
  std::vector<std::string> everywhere = request.readings;  // holding for every library and objective
  for (const auto& library : request.libraries)
    for (const auto objective : request.objectives) {
      std::vector<std::string> holds, short_of;
      for (const auto& reading : request.readings) {
        const AdmaStudyRow* worst = nullptr;
        int told_apart = 0, cells = 0;
        for (const auto& row : rows)
          if (row.library == library.name && row.objective == objective_tag(objective) && row.reading == reading) {
            ++cells;
            told_apart += row.p_holm < kAlpha ? 1 : 0;
            if (!worst || ratio_of(row) < ratio_of(*worst)) worst = &row;
          }
        if (worst && ratio_of(*worst) >= 1 - kAdmaWithinBest) {
          holds.push_back(reading);
          continue;
        }
        everywhere.erase(std::remove(everywhere.begin(), everywhere.end(), reading), everywhere.end());
        if (worst)
          short_of.push_back(fmt::format("{} ({:.3f} of {} on {}; told apart from the best of all on {} of {})",
                                         reading, ratio_of(*worst), best_of(*worst), worst->distribution, told_apart,
                                         cells));
      }
      text += fmt::format("- {} library, {} calibration{}: holds under {}; falls short under {}.\n", library.name,
                          objective_tag(objective), against, joined(holds), joined(short_of));
    }
  return text + (everywhere.empty()
                     ? fmt::format("\nNo reading keeps ADMA within that margin of {} for every library and objective "
                                   "studied.\n",
                                   denominator)
                     : fmt::format("\nFor every library and objective studied, ADMA holds{} under: {}.\n", against,
                                   joined(everywhere)));
}

// The verdict in plain words, twice: against the best non-ADMA algorithm (the "the best algorithm",
// DDSA included) and against the best CPFA set alone (the paper's "the best specialist": ADMA chooses
// between CPFA sets, and DDSA leads on piles).
std::string verdict_markdown(const AdmaStudyRequest& request, const std::vector<AdmaStudyRow>& rows) {
  std::string text = fmt::format(
      "## Verdict\n\nADMA's flexibility holds under a reading when its mean is at least {:.0f}% of the best non-ADMA "
      "algorithm's on every distribution ({} runs a cell; \"told apart\": Holm-adjusted p < {}).\n\n",
      100 * (1 - kAdmaWithinBest), request.compare_runs, kAlpha);
  text += verdict_lines(
      request, rows, "", "the best", [](const AdmaStudyRow& row) { return row.ratio; },
      [](const AdmaStudyRow& row) -> const std::string& { return row.best; });
  text += fmt::format("\nAgainst the best CPFA set alone (the paper's \"best specialist\"), at least {:.0f}% of its "
                      "mean on every distribution:\n\n",
                      100 * (1 - kAdmaWithinBest));
  text += verdict_lines(
      request, rows, " against the best CPFA set", "the best CPFA set",
      [](const AdmaStudyRow& row) { return row.ratio_to_best_cpfa; },
      [](const AdmaStudyRow& row) -> const std::string& { return row.best_cpfa; });
  return text + "\n";
}

// Each calibration's fit, as its report says it (the shares ones say whether the reading reaches Figure 2).
std::string calibration_lines(const AdmaStudyRequest& request) {
  std::string text;
  for (const auto& library : request.libraries)
    for (const auto& reading : request.readings)
      for (const auto objective : request.objectives) {
        const std::string report = path_in(calibration_directory(request, library, reading, objective), "report.md");
        const std::string body = read_text(report);
        const auto verdict = body.find("This reading ");
        text += fmt::format("- {} / {} / {}: `{}`{}\n", library.name, reading, objective_tag(objective),
                            fs::relative(report, request.directory).string(),
                            verdict == std::string::npos ? ""
                                                         : " — " + body.substr(verdict, body.find('\n', verdict) - verdict));
      }
  return text;
}

// What made the study's own files: the version and commit, command, scenario
// and seeds ('#' lines); every stage's own files name their strategies and hashes.
std::string provenance_of(const AdmaStudyRequest& request) {
  evaluators::OutputProvenance provenance;
  provenance.command = request.command;
  provenance.scenario_source = "forage adma-study";
  provenance.scenario = request.calibration.scenario;
  provenance.seeds = fmt::format(
      "calibrations: GA seed {} (forage calibrate); comparisons: forage compare --seed {}; ratio CIs: bootstrap "
      "seed derive_seed({}, distribution index in the comparison)",
      request.calibration.ga.seed, request.seed, request.seed);
  for (const auto& library : request.libraries)
    for (const char* name : kSpecialists)
      provenance.strategies.push_back(evaluators::record_of(sim::find_strategy(name, library.directory, "library")));
  return evaluators::provenance_comment(provenance);
}

}  // namespace

const std::vector<AdmaReading>& adma_readings() {
  static const std::vector<AdmaReading> readings = [] {
    std::vector<AdmaReading> list;
    sim::AdmaSettings today;
    list.push_back({"today", "s^2/(s^2+theta^2), the survey's reach, active trails, CPFA_c kept", today});
    sim::AdmaSettings steep = today;
    steep.response_exponent = 4.0;
    list.push_back({"steep", "s^n/(s^n+theta^n) with n fitted", steep});
    sim::AdmaSettings gate = today;
    gate.response = sim::AdmaResponse::gate;
    gate.pickup_threshold = 0.9;
    gate.nest_threshold = 0.5;
    gate.pickup_count = 1;
    gate.nest_count = 5;
    list.push_back({"gate", "stimulus above a count, then a draw below theta", gate});
    sim::AdmaSettings radius = today;
    radius.pickup_radius = 1.0;
    radius.pickup_threshold = 3.0;
    list.push_back({"radius", "decision point 1 counts resources within a fitted radius", radius});
    sim::AdmaSettings recent = today;
    recent.nest_window = 120.0;
    recent.nest_returns_to_uniform = true;
    list.push_back({"recent", "decision point 2 counts trails laid in the last 120 s and may return to CPFA_u", recent});
    return list;
  }();
  return readings;
}

std::string adma_study_settings_text(const AdmaStudyRequest& request) {
  std::string text = fmt::format("seed: {}\ncompare_runs: {}\nreadings: \"", request.seed, request.compare_runs);
  for (const auto& reading : request.readings) text += reading + (&reading == &request.readings.back() ? "" : ",");
  text += "\"\nobjectives: \"";
  for (const auto objective : request.objectives)
    text += std::string(calibration_objective_name(objective)) + (objective == request.objectives.back() ? "" : ",");
  text += "\"\n";
  for (const auto& library : request.libraries)
    text += fmt::format("library_{}: \"{}\"\n", library.name, fs::absolute(library.directory).string());
  text += fmt::format("ddsa: \"{}\"\n", fs::absolute(request.ddsa).string());
  text += fmt::format("calibration_population: {}\ncalibration_generations: {}\ncalibration_runs: {}\n"
                      "validation_runs: {}\ncalibration_finalists: {}\n",
                      request.calibration.ga.population, request.calibration.ga.generations, request.calibration.runs,
                      request.calibration.validation_runs, request.calibration.finalists);
  return text + sim::scenario_to_yaml(request.calibration.scenario);
}

namespace {

// The GA state a calibration directory has saved, if any.
std::optional<ga::GaState> saved_calibration(const std::string& directory) {
  const std::string checkpoint = path_in(directory, "checkpoint.bin");
  if (!fs::exists(checkpoint)) return std::nullopt;
  return ga::load_checkpoint(checkpoint);
}

CalibrationConfig config_for(const AdmaStudyRequest& request, CalibrationObjective objective) {
  CalibrationConfig config = request.calibration;
  config.objective = objective;
  return config;
}

// Comparison trials finished in a comparison directory (0 before its plan).
std::int64_t comparison_trials_done(const std::string& directory) {
  const std::string plan_path = path_in(directory, evaluators::kComparisonPlanFile);
  const std::string finished_path = path_in(directory, evaluators::kFinishedTrialsFile);
  if (!fs::exists(plan_path) || !fs::exists(finished_path)) return 0;
  evaluators::ComparisonPlan plan;
  evaluators::ComparisonRecord record;
  evaluators::parse_comparison_plan(read_whole_file(plan_path), plan_path, plan, record);
  return static_cast<std::int64_t>(
      evaluators::parse_finished_trials(read_whole_file(finished_path), finished_path, plan).count());
}

}  // namespace

std::vector<AdmaStudyStage> adma_study_plan(const AdmaStudyRequest& request) {
  std::vector<AdmaStudyStage> stages;
  const std::size_t specialists = std::size(kSpecialists);
  for (const auto& library : request.libraries) {
    for (const auto& reading : request.readings)
      for (const auto objective : request.objectives) {
        const std::string directory = calibration_directory(request, library, reading, objective);
        const CalibrationConfig config = config_for(request, objective);
        AdmaStudyStage stage{fs::relative(directory, request.directory).string(), "to do",
                             calibration_trials_left(config, specialists, 0, false), 0};
        stage.trials_left = stage.trials;
        if (fs::exists(path_in(directory, "report.md"))) {
          stage.state = "done";
          stage.trials_left = 0;
        } else if (const auto state = saved_calibration(directory)) {
          stage.state = fmt::format("generation {}/{} saved", state->generation, state->settings.generations);
          stage.trials_left = calibration_trials_left(config, specialists, state->generation, false);
        }
        stages.push_back(std::move(stage));
      }
    const CalibrationConfig config = config_for(request, request.objectives.front());
    AdmaStudyStage shared{fs::relative(specialists_directory(request, library), request.directory).string(), "to do",
                          specialist_rescoring_trials(config, specialists), 0};
    shared.trials_left = shared.trials;
    if (specialist_rescoring_stored(config, specialists_of(library), specialists_directory(request, library))) {
      shared.state = "done";
      shared.trials_left = 0;
    }
    stages.push_back(std::move(shared));
    const std::string directory = compare_directory(request, library);
    const auto algorithms = static_cast<std::int64_t>(request.readings.size() * request.objectives.size() +
                                                      specialists + 1);
    AdmaStudyStage comparison{fs::relative(directory, request.directory).string(), "to do",
                              algorithms * static_cast<std::int64_t>(sim::distribution_names().size()) *
                                  request.compare_runs,
                              0};
    const std::int64_t done = comparison_trials_done(directory);
    comparison.trials_left = comparison.trials - done;
    if (fs::exists(path_in(directory, "report.md")) && !fs::exists(path_in(directory, evaluators::kComparisonPlanFile))) {
      comparison.state = "done";
      comparison.trials_left = 0;
    } else if (done > 0) {
      comparison.state = fmt::format("{} of {} trials done", count_text(done), count_text(comparison.trials));
    }
    stages.push_back(std::move(comparison));
  }
  return stages;
}

std::int64_t adma_study_trials_left(const AdmaStudyRequest& request) {
  std::int64_t trials = 0;
  for (const auto& stage : adma_study_plan(request)) trials += stage.trials_left;
  return trials;
}

double adma_study_measured_pace(const AdmaStudyRequest& request) {
  double seconds = 0.0;
  std::int64_t trials = 0;
  for (const auto& library : request.libraries)
    for (const auto& reading : request.readings)
      for (const auto objective : request.objectives)
        if (const auto state = saved_calibration(calibration_directory(request, library, reading, objective))) {
          const CalibrationConfig config = config_for(request, objective);
          seconds += state->wall_seconds;
          trials += calibration_trials_left(config, std::size(kSpecialists), 0) -
                    calibration_trials_left(config, std::size(kSpecialists), state->generation);
        }
  return trials > 0 && seconds > 0.0 ? seconds / static_cast<double>(trials) : 0.0;
}

std::vector<AdmaStudyRow> adma_study_rows(const std::string& runs_csv, const std::string& source,
                                          const std::string& library, std::uint64_t seed) {
  const auto lines = csv_lines(runs_csv);
  if (lines.empty()) throw InputError(fmt::format("{}: no header", source));
  const auto header = csv_fields(lines[0]);
  const auto column = [&](const char* name) {
    const auto at = std::find(header.begin(), header.end(), name);
    if (at == header.end()) throw InputError(fmt::format("{}: no column '{}'", source, name));
    return static_cast<std::size_t>(at - header.begin());
  };
  const std::size_t distribution = column("distribution"), strategy = column("strategy"),
                    delivered = column("delivered"), uniform = column("uniform_strategy_choices"),
                    clustered = column("clustered_strategy_choices");
  struct Runs {
    std::vector<double> delivered;
    std::size_t uniform = 0, decisions = 0;
  };
  std::vector<std::string> distributions, strategies;
  std::map<std::pair<std::string, std::string>, Runs> runs;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto fields = csv_fields(lines[i]);
    if (fields.size() != header.size()) throw InputError(fmt::format("{}: row {} has {} fields", source, i, fields.size()));
    if (std::find(distributions.begin(), distributions.end(), fields[distribution]) == distributions.end())
      distributions.push_back(fields[distribution]);
    if (std::find(strategies.begin(), strategies.end(), fields[strategy]) == strategies.end())
      strategies.push_back(fields[strategy]);
    auto& cell = runs[{fields[distribution], fields[strategy]}];
    cell.delivered.push_back(std::stod(fields[delivered]));
    cell.uniform += std::stoul(fields[uniform]);
    cell.decisions += std::stoul(fields[uniform]) + std::stoul(fields[clustered]);
  }
  const auto is_study_adma = [](const std::string& name) { return name.rfind("ADMA_", 0) == 0; };
  std::vector<AdmaStudyRow> rows;
  for (std::size_t d = 0; d < distributions.size(); ++d) {
    const auto& name = distributions[d];
    std::string best, best_cpfa;
    const auto mean_of = [&](const std::string& s) { return analysis::summarise(runs[{name, s}].delivered).mean; };
    for (const auto& s : strategies) {
      if (is_study_adma(s)) continue;
      if (best.empty() || mean_of(s) > mean_of(best)) best = s;
      if (s.rfind("CPFA_", 0) == 0 && (best_cpfa.empty() || mean_of(s) > mean_of(best_cpfa))) best_cpfa = s;
    }
    const std::size_t first = rows.size();
    std::vector<double> p_values;
    for (const auto& s : strategies) {
      if (!is_study_adma(s)) continue;
      const auto& adma = runs[{name, s}];
      const auto& other = runs[{name, best}];
      AdmaStudyRow row;
      row.library = library;
      const auto tail = s.rfind('_');
      row.reading = s.substr(5, tail - 5);
      row.objective = s.substr(tail + 1);
      row.distribution = name;
      row.best = best;
      row.adma_mean = analysis::summarise(adma.delivered).mean;
      row.best_mean = analysis::summarise(other.delivered).mean;
      const auto ratio = analysis::paired_ratio_of_means(adma.delivered, other.delivered, derive_seed(seed, d),
                                                         kBootstrapReplicates);
      row.ratio = ratio.ratio;
      row.ratio_ci95 = ratio.ci95;
      row.p_value = analysis::wilcoxon_signed_rank(adma.delivered, other.delivered).p_two_tailed;
      row.uniform_strategy_share = analysis::share_of(adma.uniform, adma.decisions);
      row.best_cpfa = best_cpfa;
      row.best_cpfa_mean = best_cpfa.empty() ? 0.0 : mean_of(best_cpfa);
      row.ratio_to_best_cpfa = row.best_cpfa_mean > 0 ? row.adma_mean / row.best_cpfa_mean : 1.0;
      p_values.push_back(row.p_value);
      rows.push_back(row);
    }
    const auto adjusted = analysis::holm_adjust(p_values);
    for (std::size_t k = 0; k < adjusted.size(); ++k) rows[first + k].p_holm = adjusted[k];
  }
  return rows;
}

void check_adma_study_directory(const AdmaStudyRequest& request) {
  for (const auto& reading : request.readings) reading_named(reading);
  const std::string settings_path = path_in(request.directory, "study.yaml");
  std::error_code error;
  if (fs::exists(settings_path)) {
    if (read_text(settings_path) != adma_study_settings_text(request))
      throw InputError(fmt::format("--out {}: holds an ADMA study of other settings (see {}); nothing was changed; use "
                                   "another --out",
                                   request.directory, settings_path));
  } else if (fs::exists(request.directory) && !fs::is_empty(request.directory, error)) {
    throw InputError(fmt::format("--out {}: the directory is not empty and holds no ADMA study; nothing was changed",
                                 request.directory));
  }
}

AdmaStudyOutcome run_adma_study(const AdmaStudyRequest& request) {
  check_adma_study_directory(request);
  const std::string settings_path = path_in(request.directory, "study.yaml");
  if (!fs::exists(settings_path)) {
    fs::create_directories(request.directory);
    write_file_atomically(settings_path, adma_study_settings_text(request));
  }
  // Calibrations lock their own directories; the comparisons run under this one.
  const RunLock lock(request.directory, request.command, false);
  AdmaStudyOutcome outcome;
  // Every stage's bars end with the whole study's share done and its ETA.
  WholeProgress whole("ADMA study", "trials");
  std::int64_t total = 0;
  for (const auto& stage : adma_study_plan(request)) total += stage.trials;
  const auto estimate = [&] { whole.estimate(total, adma_study_trials_left(request)); };
  for (const auto& library : request.libraries)
    for (const auto& reading : request.readings) {
      write_reading_file(request, library, reading);
      for (const auto objective : request.objectives) {
        estimate();
        if (!calibrate(request, library, reading, objective)) return {true, ""};
      }
    }
  std::vector<AdmaStudyRow> rows;
  for (const auto& library : request.libraries) {
    estimate();
    if (!compare(request, library)) return {true, ""};
    const std::string runs = path_in(compare_directory(request, library), "runs.csv");
    for (auto& row : adma_study_rows(read_text(runs), runs, library.name, request.seed)) rows.push_back(row);
  }
  const std::string provenance = provenance_of(request);
  write_file_atomically(path_in(request.directory, "table.csv"), provenance + table_csv(rows));
  write_file_atomically(path_in(request.directory, "table.md"), provenance + "\n" + table_markdown(rows));
  const auto pictures = draw_ratios(request, rows);
  std::string report = fmt::format("# Does ADMA's flexibility hold? (forage adma-study)\n\nCommand: `{}`\n\n",
                                   request.command);
  report += fmt::format(
      "Every reading (docs/model.md section 6, \"Readings\") calibrated by each objective on each library, then "
      "compared with the five CPFA sets and DDSA on all five distributions, {} runs a cell. Ratio: ADMA's mean "
      "delivered over the best non-ADMA algorithm's on the same seeds (paired bootstrap 95% CI); Holm p: Wilcoxon "
      "signed-rank against that best, Holm-adjusted over the library's ADMAs on the distribution.\n\n",
      request.compare_runs);
  report += verdict_markdown(request, rows);
  report += "## Table\n\n" + table_markdown(rows) + "\n";
  for (const auto& picture : pictures) report += fmt::format("![{0}]({0}.png)\n\n", picture);
  report += "## Calibrations\n\n" + calibration_lines(request);
  report += "\n## Provenance\n\n```\n" + provenance + "```\n";
  outcome.report = path_in(request.directory, "report.md");
  write_file_atomically(outcome.report, report);
  return outcome;
}

}  // namespace forage::experiments
