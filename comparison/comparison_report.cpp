// The files of forage compare --out DIR: tables, pictures and summary.json, each written atomically.
#include "comparison/comparison_report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "analysis/plots.hpp"
#include "core/atomic_file.hpp"
#include "core/build_info.hpp"

namespace forage::evaluators {

namespace {

constexpr const char* kDash = "\u2014";  // the reference's own p value

const char* name_of(sim::Distribution distribution) { return sim::distribution_name(distribution); }

std::string p_value_text(const AlgorithmStatistics& algorithm) {
  return algorithm.against_reference ? analysis::format_p_value(algorithm.against_reference->p_two_tailed) : kDash;
}

// NaN and infinities become JSON null (nlohmann would do so silently; say it).
nlohmann::json number(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

std::string percent(double share) { return std::isfinite(share) ? fmt::format("{:.1f}%", 100.0 * share) : "n/a"; }

std::string percent_interval(const analysis::Share& share) {
  if (!std::isfinite(share.ci95_low)) return "n/a";
  return fmt::format("[{:.1f}%, {:.1f}%]", 100.0 * share.ci95_low, 100.0 * share.ci95_high);
}

std::string interval(double low, double high) {
  if (!std::isfinite(low) || !std::isfinite(high)) return "n/a";
  return fmt::format("[{:.2f}, {:.2f}]", low, high);
}

std::string fixed(double value, int decimals = 2) {
  return std::isfinite(value) ? fmt::format("{:.{}f}", value, decimals) : "n/a";
}

// Pads to `width` display columns (the em dash is one column, three bytes).
std::string pad_left(const std::string& text, std::size_t width) {
  std::size_t columns = 0;
  for (const unsigned char c : text) columns += (c & 0xC0) != 0x80;
  return columns >= width ? text : std::string(width - columns, ' ') + text;
}

std::string p_text_of(double p) { return std::isnan(p) ? kDash : analysis::format_p_value(p); }

std::string p_phrase(double p) {
  const std::string text = analysis::format_p_value(p);
  return text.front() == '<' ? "< " + text.substr(1) : "= " + text;
}

std::string paired_t_text(const AlgorithmStatistics& algorithm) {
  return algorithm.paired_t ? p_text_of(algorithm.paired_t_holm) : kDash;
}

std::string wilcoxon_text(const AlgorithmStatistics& algorithm) {
  return algorithm.wilcoxon ? p_text_of(algorithm.wilcoxon_holm) + (algorithm.wilcoxon->exact ? "" : "*") : kDash;
}

std::string difference_text(const AlgorithmStatistics& algorithm) {
  if (!algorithm.difference) return kDash;
  const auto& d = *algorithm.difference;
  return fmt::format("{:+.2f} [{:+.2f}, {:+.2f}]", d.mean_difference, d.ci95.low, d.ci95.high);
}

std::string indistinguishable_text(const DistributionStatistics& row) {
  std::string names;
  for (const auto index : row.indistinguishable_from_best)
    names += (names.empty() ? "" : ", ") + row.algorithms[index].algorithm;
  if (!row.can_tell_apart_from_best)
    return fmt::format("{} (too few runs to tell: {} needed)", names.empty() ? "none" : names,
                       row.runs_needed_to_tell_apart);
  return names.empty() ? "none" : names;
}

std::string best_sentence(const ComparisonStatistics& statistics, const DistributionStatistics& row) {
  const auto& best = row.algorithms[row.best];
  std::string sentence = fmt::format("best: {} (mean {:.2f}); statistically indistinguishable from it (Holm-adjusted "
                                     "Wilcoxon signed-rank p >= {}): {}",
                                     best.algorithm, best.delivered.mean, statistics.alpha, indistinguishable_text(row));
  if (!best.wilcoxon) return sentence;  // the reference itself
  return sentence + fmt::format("; {} from {} (Holm-adjusted Wilcoxon p {})",
                                row.best_differs_from_reference ? "differs significantly" : "not significantly different",
                                statistics.reference, p_phrase(best.wilcoxon_holm));
}

// What each column of the tables is, in one sentence each.
std::string columns_legend(const ComparisonStatistics& statistics) {
  return fmt::format(
      "95% CI: bootstrap percentile interval of the mean (10000 resamples; never outside the data). "
      "Welch p: two-tailed Welch t-test against {0}, unadjusted (the published protocol). "
      "paired t p: two-tailed paired t-test against {0} (run r of every algorithm shares seed r), Holm-adjusted "
      "across this distribution's comparisons. Wilcoxon p: two-tailed Wilcoxon signed-rank test against {0}, "
      "exact, or * the tie-corrected normal approximation with continuity correction, Holm-adjusted likewise. "
      "difference: mean minus {0}'s mean with a 95% bootstrap interval over the paired runs. alpha {1}.",
      statistics.reference, statistics.alpha);
}

nlohmann::json scenario_json(const std::string& yaml) {
  // scenario_to_yaml writes "key: number" lines, and text for resources_file and its hash.
  nlohmann::json json = nlohmann::json::object();
  const YAML::Node root = YAML::Load(yaml);
  const auto& text_keys = sim::scenario_text_keys();
  for (const auto& entry : root) {
    const auto key = entry.first.as<std::string>();
    const auto text = entry.second.as<std::string>();
    const bool whole = text.find_first_not_of("-0123456789") == std::string::npos;
    if (std::find(text_keys.begin(), text_keys.end(), key) != text_keys.end())
      json[key] = text;
    else if (whole)
      json[key] = entry.second.as<long long>();
    else
      json[key] = entry.second.as<double>();
  }
  return json;
}

std::string box_plot_name(sim::Distribution distribution, const char* extension) {
  return fmt::format("boxplot_{}.{}", name_of(distribution), extension);
}

std::string deliveries_plot_name(sim::Distribution distribution, const char* extension) {
  return fmt::format("deliveries_{}.{}", name_of(distribution), extension);
}

// Mean cumulative deliveries per minute of each algorithm on distribution d,
// with the runs' interquartile range as the band.
void deliveries_plot(const ComparisonPlan& plan, const ComparisonResults& results, std::size_t d,
                     const ComparisonRecord& record, const std::string& png, const std::string& svg) {
  std::vector<analysis::Series> series;
  std::size_t minutes = 0;
  for (std::size_t a = 0; a < plan.algorithms.size(); ++a)
    for (const auto* run : results.runs_of(d, a, plan)) minutes = std::max(minutes, run->result.delivered_by_minute.size());
  if (minutes == 0) return;
  std::vector<double> x = {0.0};  // every run starts with nothing delivered
  for (std::size_t m = 0; m < minutes; ++m) x.push_back(static_cast<double>(m + 1));
  for (std::size_t a = 0; a < plan.algorithms.size(); ++a) {
    analysis::Series line{plan.algorithms[a].name, {0.0}, {0.0}, {0.0}};
    const auto runs = results.runs_of(d, a, plan);
    for (std::size_t m = 0; m < minutes; ++m) {
      std::vector<double> values;
      for (const auto* run : runs) {
        const auto& by_minute = run->result.delivered_by_minute;
        if (!by_minute.empty()) values.push_back(by_minute[std::min(m, by_minute.size() - 1)]);
      }
      const auto summary = analysis::summarise(values);
      line.values.push_back(summary.mean);
      line.band_low.push_back(summary.q1);
      line.band_high.push_back(summary.q3);
    }
    series.push_back(std::move(line));
  }
  analysis::line_plot(fmt::format("Cumulative deliveries over time, {} distribution ({} robots, {} runs each)",
                                  name_of(plan.distributions[d]), record.scenario.robots, plan.runs),
                      "simulated minute", "resources delivered so far (mean; band: Q1 to Q3 of the runs)", x, series,
                      png, svg, {1200, 700});
}

}  // namespace

OutputProvenance comparison_provenance(const ComparisonPlan& plan, const ComparisonRecord& record) {
  OutputProvenance provenance;
  provenance.command = record.command;
  provenance.scenario_source = record.scenario_source.empty() ? "built-in default" : record.scenario_source;
  provenance.overrides = record.settings;
  provenance.scenario = record.scenario;
  provenance.seeds = fmt::format(
      "seed {}; run r of distribution D uses derive_seed(distribution_seed, r) for every algorithm, "
      "distribution_seed = derive_seed({}, index of D in uniform, clustered, powerlaw, jumble, mystery)",
      plan.seed, plan.seed);
  for (const auto& algorithm : plan.algorithms)
    provenance.strategies.push_back(
        {algorithm.name, sim::algorithm_name(algorithm.strategy), algorithm.files, algorithm.hashes});
  return provenance;
}

std::string comparison_runs_csv(const ComparisonPlan& plan, const ComparisonResults& results,
                                const ComparisonRecord& record) {
  std::string csv = provenance_comment(comparison_provenance(plan, record)) + run_csv_header();
  for (const auto& run : results.runs)
    csv += run_csv_row(name_of(run.distribution), plan.algorithms.at(run.algorithm).name, run.run, run.seed,
                       run.result);
  return csv;
}

std::string comparison_minutes_csv(const ComparisonPlan& plan, const ComparisonResults& results,
                                   const ComparisonRecord& record) {
  std::string csv = provenance_comment(comparison_provenance(plan, record)) + minute_csv_header();
  for (const auto& run : results.runs)
    csv += minute_csv_rows(name_of(run.distribution), plan.algorithms.at(run.algorithm).name, run.run, run.result);
  return csv;
}

std::string comparison_summary_json(const ComparisonPlan& plan, const ComparisonStatistics& statistics,
                                    const StrategyShare& share, const ComparisonRecord& record) {
  nlohmann::json json;
  json["format"] = "forage-comparison";
  json["format_version"] = 2;
  json["provenance"] = provenance_json(comparison_provenance(plan, record));
  json["seed"] = plan.seed;
  json["seed_rule"] =
      "run r of distribution D uses derive_seed(distribution_seed, r) for every algorithm, where distribution_seed = "
      "derive_seed(seed, index of D in uniform, clustered, powerlaw, jumble, mystery); forage evaluate --seed "
      "distribution_seed reproduces the runs";
  json["runs"] = plan.runs;
  json["reference"] = statistics.reference;
  json["alpha"] = statistics.alpha;
  json["tests"] = {
      {"ci95", "95% bootstrap percentile interval of the mean (10000 resamples of the runs)"},
      {"p_value", "two-tailed Welch t-test against the reference, unadjusted (the published protocol)"},
      {"paired_t_p_holm", "two-tailed paired t-test against the reference (runs share seeds), Holm-adjusted across "
                          "the distribution's comparisons"},
      {"wilcoxon_p_holm", "two-tailed Wilcoxon signed-rank test against the reference (exact without ties and up to "
                          "50 non-zero differences, else the tie-corrected normal approximation with continuity "
                          "correction), Holm-adjusted across the distribution's comparisons"},
      {"difference", "mean(algorithm) - mean(reference) with a 95% bootstrap percentile interval resampling the "
                     "paired runs"},
      {"indistinguishable_from_best", "algorithms whose Holm-adjusted Wilcoxon signed-rank p against the best is at "
                                      "least alpha"}};
  json["scenario_source"] = record.scenario_source.empty() ? "built-in default" : record.scenario_source;
  json["settings"] = nlohmann::json::object();
  for (const auto& [key, value] : record.settings) json["settings"][key] = value;
  json["scenario"] = scenario_json(sim::scenario_to_yaml(record.scenario));
  json["command"] = record.command;
  json["algorithms"] = nlohmann::json::array();
  for (const auto& algorithm : plan.algorithms)
    json["algorithms"].push_back({{"name", algorithm.name},
                                  {"algorithm", sim::algorithm_name(algorithm.strategy)},
                                  {"strategy_file", algorithm.strategy_file}});
  json["distributions"] = nlohmann::json::array();
  for (const auto& row : statistics.distributions) {
    nlohmann::json distribution;
    distribution["distribution"] = name_of(row.distribution);
    distribution["distribution_seed"] = distribution_seed(plan.seed, row.distribution);
    distribution["best"] = row.algorithms[row.best].algorithm;
    distribution["best_differs_from_reference"] = row.best_differs_from_reference;
    distribution["can_tell_apart_from_best"] = row.can_tell_apart_from_best;
    distribution["runs_needed_to_tell_apart"] = row.runs_needed_to_tell_apart;
    distribution["indistinguishable_from_best"] = nlohmann::json::array();
    for (const auto index : row.indistinguishable_from_best)
      distribution["indistinguishable_from_best"].push_back(row.algorithms[index].algorithm);
    distribution["algorithms"] = nlohmann::json::array();
    for (const auto& algorithm : row.algorithms) {
      const auto& s = algorithm.delivered;
      nlohmann::json entry = {
          {"algorithm", algorithm.algorithm}, {"n", s.count},
          {"mean", number(s.mean)},           {"sd", number(s.sd)},
          {"ci95_low", number(algorithm.bootstrap_ci95.low)},   {"ci95_high", number(algorithm.bootstrap_ci95.high)},
          {"median", number(s.median)},       {"q1", number(s.q1)},
          {"q3", number(s.q3)},               {"min", number(s.min)},
          {"max", number(s.max)},             {"p_value_text", p_value_text(algorithm)},
      };
      if (algorithm.against_reference) {
        const auto& w = *algorithm.against_reference;
        entry["p_value"] = number(w.p_two_tailed);
        entry["t"] = number(w.t);
        entry["degrees_of_freedom"] = number(w.degrees_of_freedom);
        entry["mean_difference"] = number(w.mean_difference);
        entry["significant"] = w.p_two_tailed < statistics.alpha;
        entry["paired_t"] = number(algorithm.paired_t->t);
        entry["paired_t_p"] = number(algorithm.paired_t->p_two_tailed);
        entry["paired_t_p_holm"] = number(algorithm.paired_t_holm);
        entry["wilcoxon_w_plus"] = number(algorithm.wilcoxon->w_plus);
        entry["wilcoxon_exact"] = algorithm.wilcoxon->exact;
        entry["wilcoxon_p"] = number(algorithm.wilcoxon->p_two_tailed);
        entry["wilcoxon_p_holm"] = number(algorithm.wilcoxon_holm);
        entry["difference"] = number(algorithm.difference->mean_difference);
        entry["difference_ci95"] = {number(algorithm.difference->ci95.low), number(algorithm.difference->ci95.high)};
      } else {
        entry["p_value"] = nullptr;  // the reference itself
      }
      entry["wilcoxon_p_holm_against_best"] = number(algorithm.wilcoxon_against_best_holm);
      distribution["algorithms"].push_back(std::move(entry));
    }
    json["distributions"].push_back(std::move(distribution));
  }
  if (share.rows.empty()) {
    json["strategy_share"] = nullptr;
    json["strategy_share_omitted_because"] = share.omitted_because;
  } else {
    json["strategy_share"] = nlohmann::json::array();
    for (const auto& row : share.rows)
      json["strategy_share"].push_back({
          {"distribution", name_of(row.distribution)},
          {"uniform_strategy_choices", row.uniform_strategy_share.successes},
          {"decisions", row.uniform_strategy_share.trials},
          {"uniform_strategy_share", number(row.uniform_strategy_share.share)},
          {"uniform_strategy_share_ci95", {number(row.uniform_strategy_share.ci95_low), number(row.uniform_strategy_share.ci95_high)}},
          {"uniform_strategy_share_per_run_mean", number(row.per_run_uniform_strategy_share.mean)},
          {"uniform_strategy_share_per_run_sd", number(row.per_run_uniform_strategy_share.sd)},
          {"initially_isolated_resources", row.isolated_resources.successes},
          {"initial_resources", row.isolated_resources.trials},
          {"isolated_share", number(row.isolated_resources.share)},
          {"isolated_share_ci95", {number(row.isolated_resources.ci95_low), number(row.isolated_resources.ci95_high)}},
      });
  }
  return json.dump(2) + "\n";
}

std::string comparison_tables(const ComparisonPlan& plan, const ComparisonStatistics& statistics,
                              const StrategyShare& share) {
  std::string text;
  for (const auto& row : statistics.distributions) {
    text += fmt::format("{}: resources delivered, {} runs per algorithm, tests against {}\n",
                        name_of(row.distribution), plan.runs, statistics.reference);
    text += fmt::format("  {:<12} {:>4} {:>8} {:>8} {:>18} {:>7} {:>8} {:>9} {:>9} {:>28}\n", "algorithm", "n", "mean",
                        "SD", "95% CI", "median", "Welch p", "paired p", "Wilcoxon", "difference [95% CI]");
    for (const auto& algorithm : row.algorithms) {
      const auto& s = algorithm.delivered;
      text += fmt::format("  {:<12} {:>4} {:>8} {:>8} {:>18} {:>7} {} {} {} {}\n", algorithm.algorithm, s.count,
                          fixed(s.mean), fixed(s.sd), interval(algorithm.bootstrap_ci95.low, algorithm.bootstrap_ci95.high),
                          fixed(s.median, 1), pad_left(p_value_text(algorithm), 8), pad_left(paired_t_text(algorithm), 9),
                          pad_left(wilcoxon_text(algorithm), 9), pad_left(difference_text(algorithm), 28));
    }
    text += "  " + best_sentence(statistics, row) + "\n\n";
  }
  text += columns_legend(statistics) + "\n\n";
  if (share.rows.empty()) {
    text += "ADMA strategy share: not drawn (" + share.omitted_because + ")\n";
  } else {
    text += "ADMA strategy share (pooled over runs; Wilson 95% intervals)\n";
    text += fmt::format("  {:<10} {:>18} {:>18} {:>10} {:>18} {:>18}\n", "", "CPFA_u choices", "95% CI", "decisions",
                        "isolated at start", "95% CI");
    for (const auto& row : share.rows)
      text += fmt::format("  {:<10} {:>18} {:>18} {:>10} {:>18} {:>18}\n", name_of(row.distribution),
                          percent(row.uniform_strategy_share.share), percent_interval(row.uniform_strategy_share),
                          row.uniform_strategy_share.trials, percent(row.isolated_resources.share),
                          percent_interval(row.isolated_resources));
  }
  return text;
}

std::string comparison_report_markdown(const ComparisonPlan& plan, const ComparisonStatistics& statistics,
                                       const StrategyShare& share, const ComparisonRecord& record) {
  std::string md = "# Foraging comparison\n\n";
  md += fmt::format("Resources delivered by each algorithm on each distribution, {} runs per algorithm and "
                    "distribution. Run r of a distribution uses the same seed for every algorithm, so all "
                    "algorithms see the same placements; each distribution has its own base seed (below), and "
                    "`forage evaluate FILE -d DISTRIBUTION --seed BASE --trials {}` with the same scenario and "
                    "the algorithm's strategy file (listed below) reproduces its runs exactly.\n\n",
                    plan.runs, plan.runs);
  md += fmt::format("- Reproduce: `{}`\n", record.command);
  md += fmt::format("- Seed: {}\n", plan.seed);
  md += fmt::format("- Scenario: {}", record.scenario_source.empty() ? "built-in default" : "`" + record.scenario_source + "`");
  if (!record.settings.empty()) {
    md += " with";
    for (const auto& [key, value] : record.settings) md += fmt::format(" `{}={}`", key, value);
  }
  md += " (every setting below and in `scenario.yaml`)\n";
  md += "- Algorithms:";
  for (std::size_t i = 0; i < plan.algorithms.size(); ++i)
    md += fmt::format("{} {} (`{}`)", i == 0 ? "" : ",", plan.algorithms[i].name,
                      std::filesystem::path(plan.algorithms[i].strategy_file).filename().string());
  md += "\n";
  md += "- forage " + std::string(forage_version()) + ", commit " + forage_commit() + "\n";
  md += "- Strategy files (content hash):";
  for (const auto& algorithm : plan.algorithms)
    for (std::size_t i = 0; i < algorithm.files.size(); ++i)
      md += fmt::format(" `{}` {}{}", algorithm.files[i], i < algorithm.hashes.size() ? algorithm.hashes[i] : "",
                        &algorithm == &plan.algorithms.back() && i + 1 == algorithm.files.size() ? "" : ";");
  md += "\n";
  md += "- Statistics: mean, sample SD, median; " + columns_legend(statistics) +
        " \"<0.0001\" below that. Box plots: box Q1 to Q3 with the median, Tukey whiskers (1.5 IQR), outliers as "
        "circles, the mean as a diamond.\n\n";

  md += "## Summary\n\n| distribution | best (mean) | statistically indistinguishable from the best | best vs " +
        statistics.reference + " |\n| --- | --- | --- | --- |\n";
  for (const auto& row : statistics.distributions) {
    const auto& best = row.algorithms[row.best];
    md += fmt::format("| {} | {} ({}) | {} | {} |\n", name_of(row.distribution), best.algorithm,
                      fixed(best.delivered.mean), indistinguishable_text(row),
                      !best.wilcoxon ? "is the reference"
                                     : (row.best_differs_from_reference ? "differs, Wilcoxon p " : "no significant "
                                                                                                   "difference, Wilcoxon p ") +
                                           p_phrase(best.wilcoxon_holm));
  }
  md += "\n\"Indistinguishable\": Holm-adjusted Wilcoxon signed-rank p against the best of at least " +
        fmt::format("{}", statistics.alpha) + ".\n\n";

  for (const auto& row : statistics.distributions) {
    md += fmt::format("## {}\n\nBase seed {}.\n\n", name_of(row.distribution),
                      distribution_seed(plan.seed, row.distribution));
    md += fmt::format("| algorithm | n | mean | SD | 95% CI (bootstrap) | median | Welch p | paired t p (Holm) | "
                      "Wilcoxon p (Holm) | difference vs {} [95% CI] |\n",
                      statistics.reference);
    md += "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (std::size_t a = 0; a < row.algorithms.size(); ++a) {
      const auto& algorithm = row.algorithms[a];
      const auto& s = algorithm.delivered;
      const std::string mean = a == row.best ? "**" + fixed(s.mean) + "**" : fixed(s.mean);
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", algorithm.algorithm, s.count, mean,
                        fixed(s.sd), interval(algorithm.bootstrap_ci95.low, algorithm.bootstrap_ci95.high),
                        fixed(s.median, 1), p_value_text(algorithm), paired_t_text(algorithm), wilcoxon_text(algorithm),
                        difference_text(algorithm));
    }
    std::string best = best_sentence(statistics, row);
    best[0] = 'B';
    md += "\n" + best + ".\n\n";
    md += fmt::format("![Resources delivered on {0}]({1})\n\n[SVG]({2})\n\n", name_of(row.distribution),
                      box_plot_name(row.distribution, "png"), box_plot_name(row.distribution, "svg"));
    md += fmt::format("![Mean cumulative deliveries over time on {0}, the runs' interquartile range shaded]({1})\n\n"
                      "[SVG]({2}); per-minute data of every run in `deliveries_by_minute.csv`.\n\n",
                      name_of(row.distribution), deliveries_plot_name(row.distribution, "png"),
                      deliveries_plot_name(row.distribution, "svg"));
  }

  md += "## ADMA strategy choices\n\n";
  if (share.rows.empty()) {
    md += "Not drawn: " + share.omitted_because + ".\n\n";
  } else {
    md += "Share of ADMA's recorded decisions (both decision points) that chose CPFA_u, beside the share of "
          "resources that were isolated at the start (no other resource within the survey radius), pooled over "
          "the runs. The Wilson 95% intervals treat pooled counts as independent; the per-run mean and SD show "
          "the spread between runs.\n\n";
    md += "| distribution | CPFA_u choices | 95% CI | per run (mean ± SD) | decisions | isolated at start | 95% CI |\n";
    md += "| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const auto& row : share.rows)
      md += fmt::format("| {} | {} | {} | {} ± {} | {} | {} | {} |\n", name_of(row.distribution),
                        percent(row.uniform_strategy_share.share), percent_interval(row.uniform_strategy_share),
                        percent(row.per_run_uniform_strategy_share.mean), percent(row.per_run_uniform_strategy_share.sd),
                        row.uniform_strategy_share.trials, percent(row.isolated_resources.share),
                        percent_interval(row.isolated_resources));
    md += "\n![ADMA's CPFA_u share beside the share of isolated resources](strategy_share.png)\n\n"
          "[SVG](strategy_share.svg)\n\n";
  }

  md += "## Scenario\n\n```yaml\n" + sim::scenario_to_yaml(record.scenario) + "```\n";
  return md;
}

std::vector<std::string> comparison_file_names(const ComparisonPlan& plan, const StrategyShare& share) {
  std::vector<std::string> names = {"runs.csv", "deliveries_by_minute.csv", "summary.json", "scenario.yaml",
                                     "report.md"};
  for (const auto distribution : plan.distributions) {
    names.push_back(box_plot_name(distribution, "png"));
    names.push_back(box_plot_name(distribution, "svg"));
    names.push_back(deliveries_plot_name(distribution, "png"));
    names.push_back(deliveries_plot_name(distribution, "svg"));
  }
  if (!share.rows.empty()) {
    names.push_back("strategy_share.png");
    names.push_back("strategy_share.svg");
  }
  return names;
}

std::vector<std::string> all_comparison_file_names() {
  ComparisonPlan every;
  for (const auto& name : sim::distribution_names()) every.distributions.push_back(sim::parse_distribution(name));
  StrategyShare drawn;
  drawn.rows.resize(1);
  return comparison_file_names(every, drawn);
}

std::vector<std::string> write_comparison_report(const std::string& directory, const ComparisonPlan& plan,
                                                 const ComparisonResults& results,
                                                 const ComparisonStatistics& statistics,
                                                 const StrategyShare& share, const ComparisonRecord& record) {
  namespace fs = std::filesystem;
  const auto path = [&](const std::string& name) { return (fs::path(directory) / name).string(); };
  std::vector<std::string> written;
  const auto write = [&](const std::string& name, const std::string& contents) {
    write_file_atomically(path(name), contents);
    written.push_back(path(name));
  };

  // report.md goes first out of the way and comes back last: a directory
  // holding report.md holds a complete set.
  const auto wanted = comparison_file_names(plan, share);
  for (const auto& name : all_comparison_file_names())
    if (name == "report.md" || std::find(wanted.begin(), wanted.end(), name) == wanted.end())
      fs::remove(path(name));

  write("runs.csv", comparison_runs_csv(plan, results, record));
  write("deliveries_by_minute.csv", comparison_minutes_csv(plan, results, record));
  write("scenario.yaml", provenance_comment(comparison_provenance(plan, record)) + sim::scenario_to_yaml(record.scenario));

  const analysis::PlotSize size{1200, 700};
  const std::string minutes = fmt::format("{:g}", record.scenario.duration / 60.0);
  for (std::size_t d = 0; d < plan.distributions.size(); ++d) {
    const auto distribution = plan.distributions[d];
    std::vector<analysis::BoxGroup> groups;
    for (std::size_t a = 0; a < plan.algorithms.size(); ++a) {
      analysis::BoxGroup group{plan.algorithms[a].name, {}};
      for (const auto* run : results.runs_of(d, a, plan)) group.samples.push_back(run->result.resources_delivered);
      groups.push_back(std::move(group));
    }
    analysis::box_plot(fmt::format("Resources delivered, {} distribution ({} robots, {} min, {} runs each)",
                                   name_of(distribution), record.scenario.robots, minutes, plan.runs),
                       "resources delivered per run", groups, path(box_plot_name(distribution, "png")),
                       path(box_plot_name(distribution, "svg")), size);
    written.push_back(path(box_plot_name(distribution, "png")));
    written.push_back(path(box_plot_name(distribution, "svg")));
    deliveries_plot(plan, results, d, record, path(deliveries_plot_name(distribution, "png")),
                    path(deliveries_plot_name(distribution, "svg")));
    written.push_back(path(deliveries_plot_name(distribution, "png")));
    written.push_back(path(deliveries_plot_name(distribution, "svg")));
  }

  if (!share.rows.empty()) {
    std::vector<std::string> categories;
    analysis::Series choices{"ADMA decisions choosing CPFA_u", {}};
    analysis::Series isolated{"resources isolated at the start", {}};
    for (const auto& row : share.rows) {
      categories.push_back(name_of(row.distribution));
      choices.values.push_back(row.uniform_strategy_share.share);
      isolated.values.push_back(row.isolated_resources.share);
    }
    analysis::grouped_bar_plot(fmt::format("ADMA: CPFA_u choices and isolated resources ({} robots, {} min, {} runs each)",
                                           record.scenario.robots, minutes, plan.runs),
                               "share of decisions / of resources", categories, {choices, isolated}, path("strategy_share.png"),
                               path("strategy_share.svg"), size);
    written.push_back(path("strategy_share.png"));
    written.push_back(path("strategy_share.svg"));
  }

  write("summary.json", comparison_summary_json(plan, statistics, share, record));
  write("report.md", comparison_report_markdown(plan, statistics, share, record));
  return written;
}

}  // namespace forage::evaluators
