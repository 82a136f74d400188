#include "ga/checkpoint.hpp"

#include <xxhash.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"

namespace forage::ga {

namespace {

// magic + version + payload size; the trailer is the checksum. Both are the
// same in every format version, so another version is recognised as such.
constexpr std::size_t header_size = 8 + 4 + 8;
constexpr std::size_t trailer_size = 8;

class Writer {
 public:
  void u64(std::uint64_t value) {
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<char>((value >> (8 * i)) & 0xffU));
  }
  void u32(std::uint32_t value) {
    for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<char>((value >> (8 * i)) & 0xffU));
  }
  void i64(std::int64_t value) { u64(static_cast<std::uint64_t>(value)); }
  void real(double value) { u64(std::bit_cast<std::uint64_t>(value)); }
  void text(std::string_view value) {
    u64(value.size());
    bytes_.append(value);
  }
  void vector(const Eigen::VectorXd& values) {
    u64(static_cast<std::uint64_t>(values.size()));
    for (Eigen::Index i = 0; i < values.size(); ++i) real(values(i));
  }
  void matrix(const Eigen::MatrixXd& values) {  // row-major
    u64(static_cast<std::uint64_t>(values.rows()));
    u64(static_cast<std::uint64_t>(values.cols()));
    for (Eigen::Index r = 0; r < values.rows(); ++r)
      for (Eigen::Index c = 0; c < values.cols(); ++c) real(values(r, c));
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

// Reads the payload; every read checks the bytes left first.
class Reader {
 public:
  Reader(std::string_view bytes, const std::string& source) : bytes_(bytes), source_(source) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw_input_error(source_, 0, fmt::format("corrupted checkpoint: {} (at byte {} of the payload)", what, position_));
  }
  std::size_t left() const { return bytes_.size() - position_; }
  std::uint64_t u64(const char* what) {
    if (left() < 8) fail(fmt::format("it ends inside {}", what));
    std::uint64_t value = 0;
    for (int i = 0; i < 8; ++i)
      value |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes_[position_ + static_cast<std::size_t>(i)]))
               << (8 * i);
    position_ += 8;
    return value;
  }
  std::int64_t i64(const char* what) { return static_cast<std::int64_t>(u64(what)); }
  double real(const char* what) { return std::bit_cast<double>(u64(what)); }
  // A count of items of `item_bytes` each, refused if they cannot all be there.
  std::size_t count(const char* what, std::size_t item_bytes) {
    const std::uint64_t value = u64(what);
    if (value > left() / item_bytes) fail(fmt::format("{} claims {} items, more than the file holds", what, value));
    return static_cast<std::size_t>(value);
  }
  std::string text(const char* what) {
    const std::size_t size = count(what, 1);
    std::string value(bytes_.substr(position_, size));
    position_ += size;
    return value;
  }
  void vector(const char* what, Eigen::VectorXd& values) {
    const std::size_t size = count(what, 8);
    values.resize(static_cast<Eigen::Index>(size));
    for (Eigen::Index i = 0; i < values.size(); ++i) values(i) = real(what);
  }
  void matrix(const char* what, Eigen::MatrixXd& values) {
    const std::uint64_t rows = u64(what);
    const std::uint64_t cols = u64(what);
    // Neither dimension may exceed the values left, even when the other is 0:
    // 2^62 rows of nothing would take the loop below forever (found by fuzzing).
    const std::uint64_t values_left = left() / 8;
    if (rows > values_left || cols > values_left || (rows != 0 && cols > values_left / rows))
      fail(fmt::format("{} claims {} x {} values, more than the file holds", what, rows, cols));
    values.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (Eigen::Index r = 0; r < values.rows(); ++r)
      for (Eigen::Index c = 0; c < values.cols(); ++c) values(r, c) = real(what);
  }
  bool done() const { return position_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  const std::string& source_;
  std::size_t position_ = 0;
};

std::uint64_t read_le(std::string_view bytes, std::size_t offset, int width) {
  std::uint64_t value = 0;
  for (int i = 0; i < width; ++i)
    value |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[offset + static_cast<std::size_t>(i)]))
             << (8 * i);
  return value;
}

bool all_finite(const Eigen::MatrixXd& values) { return values.array().isFinite().all(); }

// Cross-checks a parsed state: sizes agree with each other and the settings.
void check_consistent(const GaState& state, Reader& reader) {
  const auto genes = static_cast<Eigen::Index>(state.gene_names.size());
  const Population& population = state.population;
  if (state.generation < 0) reader.fail(fmt::format("negative generation {}", state.generation));
  if (state.random.state() == Random::State{}) reader.fail("the random number generator state is all zero");
  if (state.history.size() != static_cast<std::size_t>(state.generation))
    reader.fail(fmt::format("{} history rows for {} generations", state.history.size(), state.generation));
  if (state.generation == 0) {
    if (population.size() != 0 || state.best_generation != -1) reader.fail("results before the first generation");
    return;
  }
  if (genes == 0) reader.fail("no gene names");
  if (population.size() == 0 || population.genomes.cols() != genes)
    reader.fail(fmt::format("population of {} x {} for {} genes", population.genomes.rows(), population.genomes.cols(),
                            genes));
  if (population.fitness.size() != population.size() || population.trial_scores.rows() != population.size() ||
      population.trial_scores.cols() != static_cast<Eigen::Index>(state.trial_seeds.size()) ||
      state.trial_seeds.empty())
    reader.fail("fitness, trial scores and trial seeds do not match the population");
  if (!all_finite(population.genomes) || !all_finite(population.fitness))
    reader.fail("a genome value or score is not a finite number");
  // Trial scores: finite, except that with adaptive trials a genome dropped
  // from the race has NaN (not run) after its first trials.
  for (Eigen::Index i = 0; i < population.size(); ++i) {
    const Eigen::Index run = population.trials_run(i);
    const bool short_allowed = state.settings.adaptive_trials > 0 && run >= state.settings.adaptive_trials;
    if (run < population.trial_scores.cols() && !short_allowed)
      reader.fail(fmt::format("individual {} has a trial score that is not a number", i));
    if (!all_finite(population.trial_scores.row(i).head(run)) ||
        !population.trial_scores.row(i).tail(population.trial_scores.cols() - run).array().isNaN().all())
      reader.fail(fmt::format("individual {} has a trial score that is not a finite number", i));
  }
  for (const Eigen::VectorXd* per_individual : {&population.step_sizes, &population.trial_counts})
    if (per_individual->size() != 0 && per_individual->size() != population.size())
      reader.fail("step sizes or trial counts do not match the population");
  if (!all_finite(population.step_sizes) || (population.step_sizes.size() > 0 && population.step_sizes.minCoeff() < 0.0))
    reader.fail("a step size is negative or not a finite number");
  if (!all_finite(population.trial_counts))
    reader.fail("a trial count is not a finite number");
  for (Eigen::Index i = 0; i < population.trial_counts.size(); ++i)
    if (population.trial_counts(i) < static_cast<double>(population.trials_run(i)))
      reader.fail("a trial count is below the trials of a generation");
  if (state.best_generation < 0 || state.best_generation >= state.generation || state.best_genome.size() != genes ||
      !std::isfinite(state.best_fitness))
    reader.fail("the best-so-far record is inconsistent");
  for (std::size_t i = 0; i < state.history.size(); ++i)
    if (state.history[i].generation != static_cast<int>(i) || state.history[i].best_genome.size() != genes)
      reader.fail(fmt::format("history row {} is inconsistent", i));
}

}  // namespace

std::uint64_t checkpoint_checksum(std::string_view bytes) { return XXH64(bytes.data(), bytes.size(), 0); }

std::string serialise_state(const GaState& state) {
  Writer payload;
  payload.text(canonical_settings_text(state.settings));
  payload.text(state.context);
  payload.u64(state.gene_names.size());
  for (const auto& name : state.gene_names) payload.text(name);
  payload.i64(state.generation);
  for (const std::uint64_t word : state.random.state()) payload.u64(word);
  payload.matrix(state.population.genomes);
  payload.vector(state.population.fitness);
  payload.matrix(state.population.trial_scores);
  payload.vector(state.population.step_sizes);
  payload.vector(state.population.trial_counts);
  payload.u64(state.trial_seeds.size());
  for (const std::uint64_t seed : state.trial_seeds) payload.u64(seed);
  payload.u64(state.history.size());
  for (const HistoryRow& row : state.history) {
    payload.i64(row.generation);
    payload.real(row.best);
    payload.real(row.mean);
    payload.real(row.sd);
    payload.real(row.diversity);
    payload.i64(row.evaluations);
    payload.real(row.evaluations_per_second);
    payload.real(row.wall_seconds);
    payload.vector(row.best_genome);
  }
  payload.vector(state.best_genome);
  payload.real(state.best_fitness);
  payload.i64(state.best_generation);
  payload.i64(state.evaluations);
  payload.real(state.wall_seconds);
  payload.text(state.optimizer_state);

  Writer file;
  file.bytes().append(checkpoint_magic);
  file.u32(checkpoint_format_version);
  file.u64(payload.bytes().size());
  file.bytes().append(payload.bytes());
  file.u64(checkpoint_checksum(file.bytes()));
  return std::move(file.bytes());
}

GaState parse_state(std::string_view bytes, const std::string& source) {
  const auto refuse = [&](const std::string& what) { throw_input_error(source, 0, what); };
  const std::size_t prefix = std::min(bytes.size(), checkpoint_magic.size());
  if (bytes.substr(0, prefix) != checkpoint_magic.substr(0, prefix) || bytes.empty())
    refuse(bytes.empty() ? "empty file, not a forage GA checkpoint"
                         : "not a forage GA checkpoint (it does not start with FORAGEGA)");
  if (bytes.size() < header_size + trailer_size)
    refuse(fmt::format("truncated checkpoint: {} bytes, shorter than the {}-byte header and checksum", bytes.size(),
                       header_size + trailer_size));
  const auto version = static_cast<std::uint32_t>(read_le(bytes, 8, 4));
  const std::uint64_t payload_size = read_le(bytes, 12, 8);
  const std::size_t available = bytes.size() - header_size - trailer_size;
  if (payload_size > available)
    refuse(fmt::format("truncated checkpoint: {} bytes, the header says {} (the write was cut short?)", bytes.size(),
                       payload_size + header_size + trailer_size));
  if (payload_size < available)
    refuse(fmt::format("corrupted checkpoint: {} bytes, the header says {}", bytes.size(),
                       payload_size + header_size + trailer_size));
  const std::uint64_t stored = read_le(bytes, bytes.size() - trailer_size, 8);
  if (stored != checkpoint_checksum(bytes.substr(0, bytes.size() - trailer_size)))
    refuse("corrupted checkpoint: checksum mismatch (the file was changed or damaged after it was written)");
  if (version < checkpoint_format_version)
    refuse(fmt::format("checkpoint format version {}, written by an older forage; this forage reads version {} "
                       "(version 4 stores the GA's per-individual step sizes and trial counts, which the old file lacks). "
                       "Finish that run with the forage that started it, or start it again with forage evolve --force",
                       version, checkpoint_format_version));
  if (version != checkpoint_format_version)
    refuse(fmt::format("checkpoint format version {}, written by a newer forage; this forage reads version {}", version,
                       checkpoint_format_version));

  Reader reader(bytes.substr(header_size, payload_size), source);
  GaState state;
  const std::string settings_text = reader.text("the settings");
  try {
    state.settings = load_ga_settings_text(settings_text, "settings");
  } catch (const std::exception& error) {
    refuse(fmt::format("corrupted checkpoint: its stored GA settings are unreadable: {}", error.what()));
  }
  state.context = reader.text("the context");
  const std::size_t genes = reader.count("the gene names", 8);
  state.gene_names.reserve(genes);
  for (std::size_t i = 0; i < genes; ++i) state.gene_names.push_back(reader.text("a gene name"));
  const std::int64_t generation = reader.i64("the generation");
  if (generation < 0 || generation > std::numeric_limits<int>::max())
    reader.fail(fmt::format("generation {} is out of range", generation));
  state.generation = static_cast<int>(generation);
  Random::State random_state{};
  for (auto& word : random_state) word = reader.u64("the random state");
  state.random.set_state(random_state);
  reader.matrix("the genomes", state.population.genomes);
  reader.vector("the fitness", state.population.fitness);
  reader.matrix("the trial scores", state.population.trial_scores);
  reader.vector("the step sizes", state.population.step_sizes);
  reader.vector("the trial counts", state.population.trial_counts);
  state.trial_seeds.resize(reader.count("the trial seeds", 8));
  for (auto& seed : state.trial_seeds) seed = reader.u64("a trial seed");
  // A history row is at least 9 fields of 8 bytes.
  const std::size_t rows = reader.count("the history", 9 * 8);
  state.history.resize(rows);
  for (HistoryRow& row : state.history) {
    const std::int64_t row_generation = reader.i64("a history row");
    if (row_generation < 0 || row_generation > std::numeric_limits<int>::max())
      reader.fail("a history row's generation is out of range");
    row.generation = static_cast<int>(row_generation);
    row.best = reader.real("a history row");
    row.mean = reader.real("a history row");
    row.sd = reader.real("a history row");
    row.diversity = reader.real("a history row");
    row.evaluations = reader.i64("a history row");
    row.evaluations_per_second = reader.real("a history row");
    row.wall_seconds = reader.real("a history row");
    reader.vector("a history row's genome", row.best_genome);
  }
  reader.vector("the best genome", state.best_genome);
  state.best_fitness = reader.real("the best fitness");
  const std::int64_t best_generation = reader.i64("the best generation");
  if (best_generation < -1 || best_generation > std::numeric_limits<int>::max())
    reader.fail("the best generation is out of range");
  state.best_generation = static_cast<int>(best_generation);
  state.evaluations = reader.i64("the evaluation count");
  state.wall_seconds = reader.real("the wall time");
  state.optimizer_state = reader.text("the optimizer state");
  if (!reader.done()) reader.fail("unexpected bytes after the last field");
  check_consistent(state, reader);
  return state;
}

void save_checkpoint(const std::string& path, const GaState& state) {
  write_file_atomically(path, serialise_state(state));
}

GaState load_checkpoint(const std::string& path) { return parse_state(read_whole_file(path), path); }

namespace {

std::vector<std::pair<std::string, std::string>> config_lines(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> entries;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    if (line.empty()) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) {
      entries.emplace_back(line, "");
      continue;
    }
    std::size_t value_start = colon + 1;
    while (value_start < line.size() && line[value_start] == ' ') ++value_start;
    entries.emplace_back(line.substr(0, colon), line.substr(value_start));
  }
  return entries;
}

}  // namespace

std::vector<ConfigChange> changed_config_keys(const std::string& before, const std::string& after) {
  const auto old_entries = config_lines(before);
  const auto new_entries = config_lines(after);
  const std::map<std::string, std::string> old_map(old_entries.begin(), old_entries.end());
  const std::map<std::string, std::string> new_map(new_entries.begin(), new_entries.end());
  std::vector<ConfigChange> changes;
  for (const auto& [key, value] : old_entries) {
    const auto found = new_map.find(key);
    if (found == new_map.end())
      changes.push_back({key, value, "(absent)"});
    else if (found->second != value)
      changes.push_back({key, value, found->second});
  }
  for (const auto& [key, value] : new_entries)
    if (!old_map.count(key)) changes.push_back({key, "(absent)", value});
  return changes;
}

}  // namespace forage::ga
