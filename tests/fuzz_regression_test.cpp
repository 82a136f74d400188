// Every seed of the fuzz corpus and every input a fuzzer ever found a bug with
// (fuzz/regressions/TARGET/) goes through the fuzz targets' entry points in
// the ordinary suite, so a fixed bug stays fixed in every build (and under the
// sanitizers in CI).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "fuzz/fuzz_entries.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_in(const fs::path& directory, const std::string& extension = "") {
  std::vector<fs::path> files;
  if (!fs::is_directory(directory)) return files;
  for (const auto& entry : fs::directory_iterator(directory))
    if (entry.is_regular_file() && (extension.empty() || entry.path().extension() == extension))
      files.push_back(entry.path());
  return files;
}

void replay(const std::vector<fs::path>& files, void (*entry)(const std::uint8_t*, std::size_t)) {
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const std::string bytes = read_whole_file(file.string());
    entry(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
}

// The seed corpus of fuzz target `target` and every input kept from it.
std::vector<fs::path> seeds_and_kept(const std::string& target) {
  auto files = files_in(FORAGE_SOURCE_DIR "/fuzz/corpus/" + target);
  const auto kept = files_in(FORAGE_SOURCE_DIR "/fuzz/regressions/" + target);
  files.insert(files.end(), kept.begin(), kept.end());
  return files;
}

TEST(FuzzRegressions, YamlReadersTakeEverySeedAndEveryKeptCrash) {
  auto files = files_in(FORAGE_SOURCE_DIR "/params", ".yaml");
  const auto kept = files_in(FORAGE_SOURCE_DIR "/fuzz/regressions/yaml_inputs");
  files.insert(files.end(), kept.begin(), kept.end());
  ASSERT_GE(files.size(), 9u);
  replay(files, fuzz::yaml_inputs);
}

TEST(FuzzRegressions, CheckpointReaderTakesEverySeedAndEveryKeptCrash) {
  const auto files = seeds_and_kept("checkpoint");
  ASSERT_GE(files.size(), 2u);
  replay(files, fuzz::checkpoint);
}

TEST(FuzzRegressions, TheCheckpointSeedIsARealCheckpoint) {
  // The seed must reach the field parser, or the fuzzer explores only the checksum.
  const std::string bytes = read_whole_file(FORAGE_SOURCE_DIR "/fuzz/corpus/checkpoint/run.bin");
  EXPECT_GE(ga::parse_state(bytes, "seed").generation, 1);
}

TEST(FuzzRegressions, ReplayReaderTakesEverySeedAndEveryKeptCrash) {
  const auto files = seeds_and_kept("replay");
  ASSERT_GE(files.size(), 1u);
  replay(files, fuzz::replay);
}

TEST(FuzzRegressions, TheReplaySeedIsARealReplay) {
  // The seed must reach the record checks, or the fuzzer explores only the checksum.
  const std::string bytes = read_whole_file(FORAGE_SOURCE_DIR "/fuzz/corpus/replay/short.replay");
  EXPECT_GE(sim::parse_replay(bytes, "seed").frames.size(), 2u);
}

TEST(FuzzRegressions, FinishedTrialsReaderTakesEverySeedAndEveryKeptCrash) {
  const auto files = seeds_and_kept("finished_trials");
  ASSERT_GE(files.size(), 2u);
  replay(files, fuzz::finished_trials);
}

// A seed as it is and one after kRowsToHash must both reach the row checks, or
// the fuzzer explores only the hash.
std::string rows_file_of(const fs::path& path) {
  const std::string bytes = read_whole_file(path.string());
  return fuzz::rows_file(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

TEST(FuzzRegressions, TheFinishedTrialsSeedsAreRealFinishedTrials) {
  const fs::path corpus = FORAGE_SOURCE_DIR "/fuzz/corpus/finished_trials";
  for (const char* seed : {"compare.csv", "rows-to-hash.bin"}) {
    SCOPED_TRACE(seed);
    EXPECT_GE(evaluators::parse_finished_trial_rows(rows_file_of(corpus / seed), seed).size(), 4u);
  }
}

TEST(FuzzRegressions, StudyRecordReadersTakeEverySeedAndEveryKeptCrash) {
  const auto files = seeds_and_kept("study_records");
  ASSERT_GE(files.size(), 4u);
  replay(files, fuzz::study_records);
}

TEST(FuzzRegressions, TheStudyRecordSeedsAreRealRecords) {
  const fs::path corpus = FORAGE_SOURCE_DIR "/fuzz/corpus/study_records";
  EXPECT_GE(experiments::parse_record_rows(rows_file_of(corpus / "stages.csv"), "seed", experiments::kStagesHeader).size(), 5u);
  EXPECT_GE(experiments::parse_record_rows(rows_file_of(corpus / "sessions.csv"), "seed", experiments::kSessionsHeader).size(), 1u);
  EXPECT_GE(experiments::parse_record_rows(rows_file_of(corpus / "stages-rows-to-hash.bin"), "seed",
                                           experiments::kStagesHeader).size(), 5u);
  const std::string settings = read_whole_file((corpus / "reproduce.yaml").string());
  EXPECT_NE(experiments::check_study_settings(settings, "seed").find("\nscale: "), std::string::npos);
}

}  // namespace
}  // namespace forage
