#pragma once
// What the fuzz targets feed their bytes to, shared by the libFuzzer targets
// (fuzz/*_fuzzer.cpp, built with clang by tools/fuzz.sh) and by the ordinary
// suite (tests/fuzz_regression_test.cpp), which replays every seed and every
// input a fuzzer ever crashed on (fuzz/regressions/) in each build.
//
// A reader may refuse its input (forage::InputError: the user's error) and
// must do nothing else: any other exception, a crash, a hang or a sanitizer
// report is a bug.
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "comparison/finished_trials.hpp"
#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/input_error.hpp"
#include "core/yaml_reader.hpp"
#include "experiments/study_records.hpp"
#include "ga/checkpoint.hpp"
#include "ga/settings.hpp"
#include "sim/replay.hpp"
#include "sim/scenario.hpp"
#include "sim/strategy.hpp"

namespace forage::fuzz {

// The bytes as each YAML file a person gives forage: a scenario, a strategy
// (from a file, so ADMA's references to other files, itself included, are
// followed), GA settings, and --set overrides made of its lines.
inline void yaml_inputs(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  static const std::filesystem::path directory = [] {
    auto path = std::filesystem::temp_directory_path() / ("forage_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  const std::string path = (directory / "input.yaml").string();
  { std::ofstream(path, std::ios::binary | std::ios::trunc) << text; }
  try {
    sim::load_scenario(path, nullptr);
  } catch (const InputError&) {
  }
  try {
    sim::load_strategy(path);
  } catch (const InputError&) {
  }
  try {
    ga::load_ga_settings_text(text, "fuzz input");
  } catch (const InputError&) {
  }
  try {
    std::vector<std::string> assignments;
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t end = std::min(text.find('\n', start), text.size());
      assignments.push_back(text.substr(start, end - start));
      start = end + 1;
    }
    Overrides overrides(assignments);
    sim::default_scenario(&overrides);
    overrides.reject_unused(sim::scenario_keys());
  } catch (const InputError&) {
  }
}

// The bytes as a checkpoint file, and (first byte odd) as a payload wrapped in
// a correct header and checksum, so mutations reach the field parser instead
// of stopping at the checksum.
inline void checkpoint(const std::uint8_t* data, std::size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  std::string framed;
  if (size > 0 && (data[0] & 1)) {
    const auto le = [&](std::uint64_t value, int count) {
      for (int i = 0; i < count; ++i) framed.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
    };
    framed.append(ga::checkpoint_magic);
    le(ga::checkpoint_format_version, 4);
    le(size - 1, 8);
    framed.append(bytes.substr(1));
    le(ga::checkpoint_checksum(framed), 8);
    bytes = framed;
  }
  try {
    const ga::GaState state = ga::parse_state(bytes, "fuzz input");
    // What was accepted must survive a round trip unchanged.
    if (ga::serialise_state(state) != ga::serialise_state(ga::parse_state(ga::serialise_state(state), "again")))
      __builtin_trap();
  } catch (const InputError&) {
  }
}

// The bytes as a replay file, and (first byte odd) with a correct checksum
// written over their last 24 bytes but 8, so mutations reach the header and
// record checks instead of stopping at the checksum.
inline void replay(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (size > 25 && (data[0] & 1) != 0) {
    bytes.erase(0, 1);
    const std::size_t checksum_at = bytes.size() - 24;
    bytes.replace(checksum_at, 16, content_hash(std::string_view(bytes).substr(0, checksum_at)).substr(6));
  }
  try {
    const sim::Replay replay = sim::parse_replay(bytes, "fuzz input");
    // What was accepted agrees with its header.
    if (replay.frames.size() != replay.header["frames"].get<std::size_t>()) __builtin_trap();
    for (const auto& frame : replay.frames)
      if (frame.robots.size() != replay.header["world"]["robots"].get<std::size_t>()) __builtin_trap();
  } catch (const InputError&) {
  }
}

// The bytes of a file that ends with a rows hash (core/csv.hpp) as they are,
// or, after a first byte kRowsToHash, the rows that follow it with a correct
// hash line added, so mutations reach the row checks instead of stopping at
// the hash. (Not "an odd first byte", as for the checkpoint: every real file's
// first letter, 'i' and 's', is odd.)
inline constexpr std::uint8_t kRowsToHash = 0x01;
inline std::string rows_file(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  if (size == 0 || data[0] != kRowsToHash) return text;
  text.erase(0, 1);
  if (!text.empty() && text.back() != '\n') text += '\n';
  return with_rows_hash(text);
}

// The bytes as finished_trials.csv (forage compare --resume), see rows_file.
inline void finished_trials(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = rows_file(data, size);
  try {
    const auto rows = evaluators::parse_finished_trial_rows(bytes, "fuzz input");
    // What was accepted, written as forage writes it, reads back the same.
    std::string lines;
    for (const auto& row : rows) lines += evaluators::finished_trial_line(row.index, row.seed, row.result);
    const auto again = evaluators::parse_finished_trial_rows(evaluators::finished_trials_text(lines), "again");
    std::string lines_again;
    for (const auto& row : again) lines_again += evaluators::finished_trial_line(row.index, row.seed, row.result);
    if (lines_again != lines) __builtin_trap();
  } catch (const InputError&) {
  }
}

// The bytes as the study's records: stages.csv and sessions.csv (see
// rows_file), and reproduce.yaml (as they are).
inline void study_records(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const std::string records = rows_file(data, size);
  for (const std::string header : {experiments::kStagesHeader, experiments::kSessionsHeader}) {
    try {
      // What was accepted fits the report's tables: a cell a column, printable, no '|'.
      for (const auto& row : experiments::parse_record_rows(records, "fuzz input", header)) {
        if (row.size() != csv_fields(header).size()) __builtin_trap();
        for (const auto& cell : row)
          for (const char c : cell)
            if (std::isprint(static_cast<unsigned char>(c)) == 0 || c == '|') __builtin_trap();
      }
    } catch (const InputError&) {
    }
  }
  try {
    // What was accepted echoes no control byte into a report or a terminal.
    for (const char c : experiments::check_study_settings(bytes, "fuzz input"))
      if (c != '\n' && std::isprint(static_cast<unsigned char>(c)) == 0) __builtin_trap();
  } catch (const InputError&) {
  }
}

}  // namespace forage::fuzz
