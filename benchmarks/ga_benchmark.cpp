// The GA benchmark of forage bench: CPFA generations at several thread counts and the GA's own overhead.
#include "benchmarks/ga_benchmark.hpp"

#include <chrono>

#include "evaluators/backend.hpp"
#include "evaluators/cpfa_problem.hpp"
#include "ga/algorithm.hpp"

namespace forage::evaluators {

std::int64_t ga_benchmark_trials(const GaBenchmarkSettings& settings) {
  return static_cast<std::int64_t>(settings.threads.size()) * settings.population * settings.trials *
         settings.generations;
}

GaBenchmarkResult run_ga_benchmark(const GaBenchmarkSettings& settings,
                                   const std::function<void(const GaBenchmarkFigure&)>& on_figure,
                                   const std::function<void()>& on_trial_done) {
  GaBenchmarkResult result;
  ga::GaSettings ga_settings;
  ga_settings.population = settings.population;
  ga_settings.trials = settings.trials;
  ga_settings.generations = settings.generations;
  ga_settings.seed = settings.seed;
  for (const int threads : settings.threads) {
    const auto runner = make_trial_runner(threads);
    CpfaProblem problem(settings.scenario, settings.distribution, *runner);
    if (on_trial_done) problem.set_on_trial_done(on_trial_done);
    ga::GeneticAlgorithm algorithm(ga::GaState::start(ga_settings));
    double generation_seconds = 0.0;
    for (int generation = 0; generation < settings.generations; ++generation) {
      const auto started = std::chrono::steady_clock::now();
      algorithm.step(problem);
      generation_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    }
    GaBenchmarkFigure figure;
    figure.threads = runner->workers();
    figure.generations = settings.generations;
    figure.seconds_per_generation = generation_seconds / settings.generations;
    figure.simulation_seconds_per_generation = problem.simulation_seconds() / settings.generations;
    figure.overhead_share =
        generation_seconds > 0.0 ? (generation_seconds - problem.simulation_seconds()) / generation_seconds : 0.0;
    figure.trials_per_second = generation_seconds > 0.0 ? problem.trials_run() / generation_seconds : 0.0;
    result.figures.push_back(figure);
    if (on_figure) on_figure(figure);
  }
  if (!result.figures.empty()) {
    const GaBenchmarkFigure& first = result.figures.front();
    const GaBenchmarkFigure& last = result.figures.back();
    result.speedup = last.seconds_per_generation > 0.0 ? first.seconds_per_generation / last.seconds_per_generation : 0.0;
    result.projected_threads = last.threads;
    const double scale = static_cast<double>(settings.paper_population) * settings.paper_trials /
                         (static_cast<double>(settings.population) * settings.trials);
    result.projected_paper_seconds = last.seconds_per_generation * scale * settings.paper_generations;
  }
  return result;
}

}  // namespace forage::evaluators
