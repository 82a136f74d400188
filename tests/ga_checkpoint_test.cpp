// Checkpoints: exact round trip, resume equals an uninterrupted run, damaged
// files are refused with a clear message (never a crash), changed configs are
// named. Also the history CSV.
#include <bit>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "optimisers/test_problems.hpp"
#include "ga/checkpoint.hpp"
#include "ga/history.hpp"

namespace forage::ga {
namespace {

using evaluators::NoisyProblem;
using evaluators::RastriginProblem;

std::string temporary_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("forage_ga_checkpoint_" + name)).string();
}

GaSettings test_settings(int generations) {
  GaSettings settings;
  settings.population = 12;
  settings.generations = generations;
  settings.trials = 3;
  settings.elites = 2;
  settings.seed = 77;
  return settings;
}

// Two states equal in every field, bit for bit (wall-clock fields excluded
// when `with_wall_clock` is false).
void expect_same_state(const GaState& a, const GaState& b, bool with_wall_clock) {
  EXPECT_EQ(a.settings, b.settings);
  EXPECT_EQ(a.context, b.context);
  EXPECT_EQ(a.gene_names, b.gene_names);
  EXPECT_EQ(a.generation, b.generation);
  EXPECT_EQ(a.population.genomes, b.population.genomes);
  EXPECT_EQ(a.population.fitness, b.population.fitness);
  EXPECT_EQ(a.population.trial_scores, b.population.trial_scores);
  EXPECT_EQ(a.population.step_sizes, b.population.step_sizes);
  EXPECT_EQ(a.population.trial_counts, b.population.trial_counts);
  EXPECT_EQ(a.trial_seeds, b.trial_seeds);
  EXPECT_EQ(a.random.state(), b.random.state());
  EXPECT_EQ(a.best_genome, b.best_genome);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a.best_fitness), std::bit_cast<std::uint64_t>(b.best_fitness));
  EXPECT_EQ(a.best_generation, b.best_generation);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.optimizer_state, b.optimizer_state);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    HistoryRow x = a.history[i], y = b.history[i];
    if (!with_wall_clock) {
      x.evaluations_per_second = y.evaluations_per_second = 0.0;
      x.wall_seconds = y.wall_seconds = 0.0;
    }
    EXPECT_EQ(x, y) << "history row " << i;
  }
  if (with_wall_clock) {
    EXPECT_EQ(a.wall_seconds, b.wall_seconds);
  }
}

GaState evolved_state(int generations) {
  static RastriginProblem rastrigin;
  static NoisyProblem noisy(rastrigin, 0.5);
  GeneticAlgorithm ga(GaState::start(test_settings(generations), "distribution: clustered\n"));
  ga.run(noisy);
  return ga.state();
}

// The message of the InputError parse_state throws for `bytes`.
std::string refusal(const std::string& bytes) {
  try {
    parse_state(bytes, "run/checkpoint.bin");
  } catch (const InputError& error) {
    return error.what();
  }
  return "(accepted)";
}

// Re-seals `bytes` with a correct checksum (to reach the parser behind it).
std::string reseal(std::string bytes) {
  const std::uint64_t checksum = checkpoint_checksum(std::string_view(bytes).substr(0, bytes.size() - 8));
  for (int i = 0; i < 8; ++i) bytes[bytes.size() - 8 + static_cast<std::size_t>(i)] = static_cast<char>(checksum >> (8 * i));
  return bytes;
}

TEST(GaCheckpoint, RoundTripIsExact) {
  const GaState state = evolved_state(4);
  const std::string path = temporary_path("round_trip.bin");
  save_checkpoint(path, state);
  const GaState loaded = load_checkpoint(path);
  expect_same_state(state, loaded, true);
  EXPECT_EQ(serialise_state(loaded), serialise_state(state));
  // Also before the first generation.
  const GaState fresh = GaState::start(test_settings(3));
  expect_same_state(parse_state(serialise_state(fresh), "fresh"), fresh, true);
}

TEST(GaCheckpoint, SixStraightEqualsThreeThenSaveLoadThenThree) {
  RastriginProblem rastrigin;
  NoisyProblem noisy(rastrigin, 0.5);

  GeneticAlgorithm straight(GaState::start(test_settings(6)));
  straight.run(noisy);

  GeneticAlgorithm first_half(GaState::start(test_settings(6)));
  first_half.run(noisy, [](const GaState& state) { return state.generation < 3; });
  ASSERT_EQ(first_half.state().generation, 3);
  const std::string path = temporary_path("resume.bin");
  save_checkpoint(path, first_half.state());

  GeneticAlgorithm resumed(load_checkpoint(path));
  EXPECT_EQ(resumed.run(noisy), StopReason::generations);
  expect_same_state(straight.state(), resumed.state(), false);
}

TEST(GaCheckpoint, ResumeCanExtendTheGenerationCount) {
  RastriginProblem rastrigin;
  GeneticAlgorithm straight(GaState::start(test_settings(5)));
  straight.run(rastrigin);
  GeneticAlgorithm shorter(GaState::start(test_settings(2)));
  shorter.run(rastrigin);
  GeneticAlgorithm resumed(parse_state(serialise_state(shorter.state()), "memory"));
  resumed.set_generation_limit(5);
  resumed.run(rastrigin);
  // Same as an uninterrupted 5-generation run apart from the recorded setting.
  GaState expected = straight.state();
  expect_same_state(expected, resumed.state(), false);
}

TEST(GaCheckpoint, TruncatedCheckpointIsRefusedAtEveryLength) {
  const std::string bytes = serialise_state(evolved_state(2));
  for (std::size_t length = 0; length < bytes.size(); ++length) {
    const std::string message = refusal(bytes.substr(0, length));
    ASSERT_NE(message, "(accepted)") << "length " << length;
    ASSERT_NE(message.find("run/checkpoint.bin"), std::string::npos) << message;
    if (length >= 28) {
      ASSERT_NE(message.find("truncated"), std::string::npos) << message;
    }
  }
  EXPECT_NE(refusal("").find("empty file"), std::string::npos);
  EXPECT_NE(refusal(bytes + "x").find("corrupted"), std::string::npos);
}

TEST(GaCheckpoint, EveryBitFlipIsRefused) {
  const std::string bytes = serialise_state(evolved_state(2));
  for (std::size_t position = 0; position < bytes.size(); ++position)
    for (int bit = 0; bit < 8; ++bit) {
      std::string damaged = bytes;
      damaged[position] = static_cast<char>(damaged[position] ^ (1 << bit));
      const std::string message = refusal(damaged);
      ASSERT_NE(message, "(accepted)") << "byte " << position << " bit " << bit;
      ASSERT_NE(message.find("run/checkpoint.bin: "), std::string::npos) << message;
    }
  std::string damaged = bytes;
  damaged[bytes.size() / 2] ^= 0x10;
  EXPECT_NE(refusal(damaged).find("checksum mismatch"), std::string::npos) << refusal(damaged);
  EXPECT_NE(refusal("PK\x03\x04 a zip file").find("not a forage GA checkpoint"), std::string::npos);
}

TEST(GaCheckpoint, GarbageBehindAValidChecksumIsRefusedWithoutCrashing) {
  // Damage the payload but fix the checksum, so the structural parser itself
  // is fed garbage: it must refuse (or accept a consistent state), never crash.
  const std::string bytes = serialise_state(evolved_state(2));
  Random random(99);
  int refused = 0;
  for (int round = 0; round < 4000; ++round) {
    std::string damaged = bytes;
    const int flips = 1 + static_cast<int>(random.below(4));
    for (int f = 0; f < flips; ++f) {
      const std::size_t position = 20 + random.below(bytes.size() - 28);
      damaged[position] = static_cast<char>(random.below(256));
    }
    const std::string message = refusal(reseal(damaged));
    if (message != "(accepted)") {
      ++refused;
      ASSERT_NE(message.find("run/checkpoint.bin: "), std::string::npos) << message;
    }
  }
  EXPECT_GT(refused, 0);
  // Lengths that claim more than the file holds.
  std::string huge = bytes;
  for (int i = 0; i < 8; ++i) huge[20 + static_cast<std::size_t>(i)] = static_cast<char>(0xff);  // settings text length
  EXPECT_NE(refusal(reseal(huge)).find("more than the file holds"), std::string::npos) << refusal(reseal(huge));
}

TEST(GaCheckpoint, WrongFormatVersionIsRefusedByName) {
  std::string bytes = serialise_state(evolved_state(1));
  bytes[8] = static_cast<char>(checkpoint_format_version + 1);  // version field (little-endian u32 after the magic)
  const std::string newer = refusal(reseal(bytes));
  EXPECT_NE(newer.find(fmt::format("run/checkpoint.bin: checkpoint format version {}, written by a newer forage; this "
                                   "forage reads version {}",
                                   checkpoint_format_version + 1, checkpoint_format_version)),
            std::string::npos)
      << newer;
  // An older file lacks the GA's per-individual state: refused, saying why and what to do.
  bytes[8] = static_cast<char>(checkpoint_format_version - 1);
  const std::string older = refusal(reseal(bytes));
  EXPECT_NE(older.find(fmt::format("checkpoint format version {}, written by an older forage; this forage reads version {}",
                                   checkpoint_format_version - 1, checkpoint_format_version)),
            std::string::npos)
      << older;
  EXPECT_NE(older.find("step sizes and trial counts"), std::string::npos) << older;
  EXPECT_NE(older.find("forage evolve --force"), std::string::npos) << older;
}

TEST(GaCheckpoint, ExternalOptimizerStateRoundTripsByteForByte) {
  GaState state = evolved_state(2);
  state.optimizer_state = std::string("pagmo\0state\xff\x01", 13);  // arbitrary bytes, zeros included
  const GaState loaded = parse_state(serialise_state(state), "memory");
  EXPECT_EQ(loaded.optimizer_state, state.optimizer_state);
  EXPECT_EQ(serialise_state(loaded), serialise_state(state));
}

TEST(GaCheckpoint, EveryEarlierFormatVersionIsRefusedAsOlder) {
  // Versions 1-3 lack the GA's step sizes and trial counts (version 3 is the
  // external optimiser's state without them): none can continue exactly.
  std::string bytes = serialise_state(evolved_state(2));
  for (std::uint32_t version = 1; version < checkpoint_format_version; ++version) {
    bytes[8] = static_cast<char>(version);
    const std::string message = refusal(reseal(bytes));
    EXPECT_NE(message.find(fmt::format("checkpoint format version {}, written by an older forage", version)),
              std::string::npos)
        << message;
  }
}

TEST(GaCheckpoint, MissingFileIsAClearError) {
  try {
    load_checkpoint("/nonexistent/run/checkpoint.bin");
    FAIL() << "loaded a missing file";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/run/checkpoint.bin"), std::string::npos);
  }
}

TEST(GaCheckpoint, ChangedConfigNamesTheChangedKeys) {
  const GaState state = evolved_state(1);
  GaSettings changed = state.settings;
  changed.population = 50;
  changed.mutation_rate = 0.2;
  const GaState other = GaState::start(changed, "distribution: uniform\nduration: 900\n");
  const auto changes = changed_config_keys(config_text(state), config_text(other));
  ASSERT_EQ(changes.size(), 4u);
  EXPECT_EQ(changes[0].key, "population");
  EXPECT_EQ(changes[0].before, "12");
  EXPECT_EQ(changes[0].after, "50");
  EXPECT_EQ(changes[1].key, "mutation_rate");
  EXPECT_EQ(changes[2].key, "distribution");
  EXPECT_EQ(changes[2].before, "clustered");
  EXPECT_EQ(changes[3].key, "duration");
  EXPECT_EQ(changes[3].before, "(absent)");
  EXPECT_TRUE(changed_config_keys(config_text(state), config_text(state)).empty());
  // A loaded checkpoint compares equal to the run that wrote it.
  EXPECT_TRUE(changed_config_keys(config_text(parse_state(serialise_state(state), "x")), config_text(state)).empty());
}

TEST(GaCheckpoint, HistoryCsvHasTheDocumentedColumns) {
  const GaState state = evolved_state(3);
  const std::string path = temporary_path("history.csv");
  write_history_csv(path, state.history, state.gene_names);
  const std::string csv = read_whole_file(path);
  const std::string header =
      "generation,best,mean,sd,diversity,evaluations,evaluations_per_second,wall_seconds,x0,x1,x2,x3,x4,x5,x6\n";
  ASSERT_EQ(csv.substr(0, header.size()), header);
  std::size_t lines = 0;
  for (const char c : csv) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 4u);
  // The first row is generation 1 (numbered from 1 in every file) with its exact best fitness.
  const std::string row0 = csv.substr(header.size(), csv.find('\n', header.size()) - header.size());
  EXPECT_EQ(row0.substr(0, row0.find(',', 2)), fmt::format("1,{}", state.history[0].best));
  EXPECT_EQ(std::stod(row0.substr(2)), state.history[0].best);
  // Extra columns go between the fixed ones and the genes; a missing cell is empty.
  const std::string with_extra = history_csv(state.history, state.gene_names, {{"rescored_mean", {"12.5"}}});
  EXPECT_NE(with_extra.find("wall_seconds,rescored_mean,x0"), std::string::npos);
  const auto second_row = with_extra.find('\n', with_extra.find('\n') + 1) + 1;
  const std::string row1 = with_extra.substr(second_row, with_extra.find('\n', second_row) - second_row);
  EXPECT_EQ(row1.rfind("2,", 0), 0u);
  EXPECT_NE(row1.find(",,"), std::string::npos) << row1;  // generation 2 has no rescored_mean
}

}  // namespace
}  // namespace forage::ga
