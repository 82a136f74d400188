#include "experiments/shared_specialist_runs.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/csv.hpp"
#include "core/input_error.hpp"

namespace forage::experiments {

namespace fs = std::filesystem;

namespace {

constexpr const char* kHeader = "specialist,distribution,run,delivered";

// The block's key, one '# key' line each: what a stored block must have been
// made from (the forage build too: another model may deliver otherwise).
std::string key_text(const SpecialistBlock& block) {
  std::string key = fmt::format("# key forage {} commit {}\n# key seed {} runs {}\n# key distributions", forage_version(),
                                forage_commit(), block.seed, block.runs);
  for (const auto distribution : block.distributions) key += fmt::format(" {}", sim::distribution_name(distribution));
  key += "\n";
  for (const auto& specialist : *block.specialists) {
    key += "# key specialist " + specialist.file.name;
    for (const auto& hash : specialist.hashes) key += " " + hash;
    key += "\n";
  }
  const std::string scenario = sim::scenario_to_yaml(*block.scenario);
  std::size_t start = 0;
  while (start < scenario.size()) {
    const std::size_t end = std::min(scenario.find('\n', start), scenario.size());
    key += "# key scenario " + scenario.substr(start, end - start) + "\n";
    start = end + 1;
  }
  return key;
}

int line_of(const std::string& text, std::size_t offset) {
  return static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n')) + 1;
}

}  // namespace

std::string SharedSpecialistRuns::path_of(const SpecialistBlock& block) const {
  const std::string hash = content_hash(key_text(block));
  return (fs::path(directory_) / (hash.substr(hash.find(':') + 1) + ".csv")).string();
}

std::optional<SpecialistDelivered> SharedSpecialistRuns::find(const SpecialistBlock& block) const {
  const std::string path = path_of(block);
  if (!fs::exists(path)) return std::nullopt;
  const std::string text = read_whole_file(path);
  std::string body;
  if (check_rows_hash(text, &body) != RowsHash::matches)
    throw_input_error(path, line_of(text, body.size()),
                      "expected the rows hash of a block of specialists' runs that forage wrote (the file was edited "
                      "or damaged; remove it and the study runs the block again)");
  const std::string key = key_text(block);
  const std::size_t key_at = body.find("# key ");
  if (key_at == std::string::npos || body.compare(key_at, key.size(), key) != 0)
    throw_input_error(path, key_at == std::string::npos ? 1 : line_of(body, key_at),
                      "expected the '# key' lines of this block (scenario, specialists, seed, runs); the file holds "
                      "another block (remove it and the study runs the block again)");
  const std::size_t header_at = body.find(std::string("\n") + kHeader + "\n", key_at);
  if (header_at == std::string::npos)
    throw_input_error(path, line_of(body, key_at + key.size()), fmt::format("expected the header '{}'", kHeader));
  SpecialistDelivered delivered(block.specialists->size());
  std::size_t at = header_at + 1 + std::string(kHeader).size() + 1;
  for (std::size_t k = 0; k < block.specialists->size(); ++k) {
    delivered[k].resize(block.distributions.size());
    for (std::size_t d = 0; d < block.distributions.size(); ++d)
      for (int r = 0; r < block.runs; ++r) {
        const std::size_t end = body.find('\n', at);
        const std::string line = body.substr(at, end == std::string::npos ? std::string::npos : end - at);
        const auto fields = csv_fields(line);
        const std::string expected =
            fmt::format("{},{},{},", (*block.specialists)[k].file.name, sim::distribution_name(block.distributions[d]), r);
        int value = -1;
        const bool parsed = fields.size() == 4 && line.rfind(expected, 0) == 0 &&
                            std::from_chars(fields[3].data(), fields[3].data() + fields[3].size(), value).ec ==
                                std::errc{} &&
                            value >= 0 && std::to_string(value) == fields[3];
        if (at >= body.size() || !parsed)
          throw_input_error(path, line_of(body, std::min(at, body.size())),
                            fmt::format("expected the row '{}DELIVERED' (a whole number); the file was edited or damaged",
                                        expected));
        delivered[k][d].push_back(value);
        at = end == std::string::npos ? body.size() : end + 1;
      }
  }
  if (at < body.size())
    throw_input_error(path, line_of(body, at), "expected the end of the block: it has more rows than its key says");
  return delivered;
}

void SharedSpecialistRuns::store(const SpecialistBlock& block, const SpecialistDelivered& delivered) const {
  fs::create_directories(directory_);
  std::string text = "# forage: specialists' runs of a calibration's re-scoring, shared by the calibrations of one "
                     "forage adma-study library (experiments/shared_specialist_runs.hpp)\n" +
                     key_text(block) + kHeader + "\n";
  for (std::size_t k = 0; k < delivered.size(); ++k)
    for (std::size_t d = 0; d < delivered[k].size(); ++d)
      for (std::size_t r = 0; r < delivered[k][d].size(); ++r)
        text += fmt::format("{},{},{},{}\n", (*block.specialists)[k].file.name,
                            sim::distribution_name(block.distributions[d]), r, delivered[k][d][r]);
  write_file_atomically(path_of(block), with_rows_hash(text));
}

}  // namespace forage::experiments
