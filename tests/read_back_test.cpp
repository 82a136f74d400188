// Issue 32, group 4: files forage writes and reads back are checked like any
// input. finished_trials.csv ends with the hash of its rows (an edit is
// refused, not reported) and each row must be a possible trial (checked
// apart from the hash: a row re-hashed after the edit is refused too); the
// study's records (stages.csv, sessions.csv, reproduce.yaml) are refused with
// their file and line when edited or damaged; an edited rescored.csv is not
// believed (the re-scoring is done again); random bytes over an ADMA file (as
// the study's library/ADMA.yaml) are refused with the file and line, never
// echoed raw, never a hang.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

using namespace test_support;
namespace fs = std::filesystem;

const std::string kWorld = " --set robots=6 --set resources=96 --set arena_size=8 --set duration=120 --threads 2";

// A comparison stopped after its first slice (its third file creation fails
// like a full disk): compare_plan.json and finished_trials.csv are left.
fs::path unfinished_comparison(const std::string& name) {
  const fs::path dir = scratch(name);
  ::setenv("FORAGE_FAIL_AT_CREATE", "3:full", 1);
  const Result stopped =
      forage("compare --out " + dir.string() + " --runs 4 --distributions uniform,clustered --algorithms CPFA_u,DDSA" +
             kWorld);
  ::unsetenv("FORAGE_FAIL_AT_CREATE");
  EXPECT_EQ(stopped.status, 1) << stopped.output;
  EXPECT_TRUE(fs::exists(dir / "finished_trials.csv")) << stopped.output;
  return dir;
}

// The file with field `field` of its second trial row set to `value`, its hash
// recomputed when `rehash`.
std::string edited(const std::string& text, std::size_t field, const std::string& value, bool rehash) {
  std::string body;
  check_rows_hash(text, &body);
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < body.size();) {
    const std::size_t end = body.find('\n', start);
    lines.push_back(body.substr(start, end - start));
    start = end + 1;
  }
  std::vector<std::string> fields = csv_fields(lines.at(2));
  fields.at(field) = value;
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + fields[i];
  lines[2] = line;
  std::string result;
  for (const auto& each : lines) result += each + "\n";
  if (rehash) return with_rows_hash(result);
  return result + text.substr(body.size());
}

TEST(ReadBack, AnEditedOrImpossibleFinishedTrialIsRefusedWithItsFileAndLine) {
  const fs::path dir = unfinished_comparison("read_back_compare");
  const fs::path trials = dir / "finished_trials.csv";
  const std::string original = read_whole_file(trials.string());
  struct Case {
    std::size_t field;
    std::string value;
  };
  // resources_delivered, deliveries_per_minute, distance_driven, delivered_by_minute, collisions, initial_resources
  const std::vector<Case> impossible = {{2, "-5"},   {2, "1000000000"}, {3, "nan"}, {3, "-1"}, {7, "inf"},
                                        {7, "-3"},   {14, ""},          {14, "1 0 2"}, {4, "-1"}, {11, "-2"},
                                        {14, "0 1"}, {10, "100000"}};
  int refused = 0, tried = 0;
  for (const bool rehash : {false, true})
    for (const auto& change : impossible) {
      ++tried;
      write_file_atomically(trials.string(), edited(original, change.field, change.value, rehash));
      const Result resumed = forage("compare --resume " + dir.string() + " --threads 2");
      // A re-hashed edit is refused on its own line; a kept hash is refused on the hash line.
      const bool named =
          resumed.output.find(rehash ? "finished_trials.csv:3:" : "finished_trials.csv:") != std::string::npos;
      EXPECT_EQ(resumed.status, 2) << change.field << "=" << change.value << " rehash " << rehash << ": "
                                   << resumed.output;
      EXPECT_TRUE(named) << resumed.output;
      if (resumed.status == 2 && named) ++refused;
    }
  // A plausible edit is caught by the hash alone.
  write_file_atomically(trials.string(), edited(original, 4, "7", false));
  const Result plausible = forage("compare --resume " + dir.string() + " --threads 2");
  EXPECT_EQ(plausible.status, 2) << plausible.output;
  EXPECT_NE(plausible.output.find("hash"), std::string::npos) << plausible.output;
  // Cut short (the hash line lost).
  write_file_atomically(trials.string(), original.substr(0, original.rfind("# rows")));
  EXPECT_EQ(forage("compare --resume " + dir.string() + " --threads 2").status, 2);
  EXPECT_EQ(refused, tried);
  // The file as written resumes.
  write_file_atomically(trials.string(), original);
  const Result resumed = forage("compare --resume " + dir.string() + " --threads 2");
  EXPECT_EQ(resumed.status, 0) << resumed.output;
}

TEST(ReadBack, TheStudysEditedRecordsAreRefusedWithTheirFileAndLine) {
  const fs::path study = scratch("read_back_study");
  const std::string arguments = " --scale tiny --seed 3 --threads 2";
  ASSERT_EQ(forage("reproduce --out " + study.string() + arguments).status, 0);
  const std::string report = read_whole_file((study / "report.md").string());
  const auto again = [&] {
    fs::remove(study / "report.md");
    return forage("reproduce --out " + study.string() + arguments);
  };
  for (const std::string record : {"stages.csv", "sessions.csv"}) {
    const fs::path path = study / record;
    const std::string original = read_whole_file(path.string());
    std::string damaged = original;
    damaged[damaged.find('\n') + 3] = '|';  // in the first row
    write_file_atomically(path.string(), damaged);
    const Result result = again();
    EXPECT_EQ(result.status, 2) << record << ": " << result.output;
    EXPECT_NE(result.output.find(record), std::string::npos) << result.output;
    write_file_atomically(path.string(), original);
  }
  const fs::path settings = study / "reproduce.yaml";
  const std::string original = read_whole_file(settings.string());
  write_file_atomically(settings.string(), original + "\x01\x02garbage\xff\n");
  const Result garbage = again();
  EXPECT_EQ(garbage.status, 2) << garbage.output;
  EXPECT_NE(garbage.output.find("reproduce.yaml:"), std::string::npos) << garbage.output;
  EXPECT_EQ(garbage.output.find("garbage"), std::string::npos) << "the bytes were echoed: " << garbage.output;
  write_file_atomically(settings.string(), original);
  const Result restored = again();
  ASSERT_EQ(restored.status, 0) << restored.output;
  EXPECT_EQ(read_whole_file((study / "report.md").string()).substr(0, report.find("## Cost")),
            report.substr(0, report.find("## Cost")));
}

// "+100 went into report.md as 100.0 [0.0, 0.0]": export reads rescored.csv
// back; an edited one is now re-scored instead of believed.
TEST(ReadBack, AnEditedRescoringIsNotBelievedByExport) {
  const fs::path run = scratch("read_back_evolve");
  ASSERT_EQ(forage("evolve -d uniform --out " + run.string() + kWorld +
                   " --set population=6 --set trials=2 --set generations=2 --seed 4")
                .status,
            0);
  const fs::path honest = process_directory() / "honest.yaml", after_edit = process_directory() / "after_edit.yaml";
  fs::remove(honest);
  fs::remove(after_edit);
  ASSERT_EQ(forage("export " + run.string() + " --name mine --to " + honest.string()).status, 0);
  const fs::path rescored = run / "rescored.csv";
  std::string text = read_whole_file(rescored.string());
  std::string body;
  ASSERT_EQ(check_rows_hash(text, &body), RowsHash::matches);
  // The first candidate's rescored_mean (field 5) raised by 100, the hash line kept.
  const std::size_t header = body.find('\n', body.find("\ncandidate,") + 1) + 1;
  std::vector<std::string> fields = csv_fields(body.substr(header, body.find('\n', header) - header));
  fields.at(4) = std::to_string(std::stod(fields.at(4)) + 100);
  std::string row;
  for (std::size_t i = 0; i < fields.size(); ++i) row += (i ? "," : "") + fields[i];
  text = body.substr(0, header) + row + body.substr(body.find('\n', header)) + text.substr(body.size());
  write_file_atomically(rescored.string(), text);
  ASSERT_EQ(forage("export " + run.string() + " --name mine --to " + after_edit.string()).status, 0);
  // The same strategy and provenance; only the '# command:' line names the other --to.
  const auto without_command = [](const std::string& text) {
    const std::size_t start = text.find("# command: ");
    return start == std::string::npos ? text : text.substr(0, start) + text.substr(text.find('\n', start) + 1);
  };
  const std::string exported = read_whole_file(honest.string());
  ASSERT_NE(exported.find("provenance_rescored_mean"), std::string::npos) << exported;
  EXPECT_EQ(without_command(read_whole_file(after_edit.string())), without_command(exported));
}

// `forage ARGUMENTS`, stopped after `seconds` (status 124 then).
Result forage_within(int seconds, const std::string& arguments) {
  fs::create_directories(process_directory());
  const fs::path log = process_directory() / "timed.log";
  const std::string command =
      "timeout " + std::to_string(seconds) + " " + forage_binary() + " " + arguments + " > " + log.string() + " 2>&1";
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_whole_file(log.string())};
}

bool holds_raw_control_bytes(const std::string& text) {
  return std::any_of(text.begin(), text.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return (byte < 0x20 && byte != '\n' && byte != '\t') || byte == 0x7f;
  });
}

// "random bytes in library/ADMA.yaml read as 'no such file'"; and a line
// starting with ',' once sent yaml-cpp's LoadAll into an endless run of empty
// documents that grew until the machine ran out of memory.
TEST(ReadBack, RandomBytesOverAnAdmaFileAreRefusedWithItsLineNeverEchoedRawNeverAHang) {
  const fs::path library = scratch("damaged_library");
  fs::create_directories(library);
  for (const char* set : {"CPFA_u.yaml", "CPFA_c.yaml"})
    fs::copy_file(fs::path(FORAGE_SOURCE_DIR) / "params" / set, library / set);
  const std::string original = read_whole_file(std::string(FORAGE_SOURCE_DIR) + "/params/adma.yaml");
  const fs::path damaged = library / "ADMA.yaml";
  const std::string world = " -d uniform --trials 1 --set robots=4 --set resources=32 --set arena_size=6 --set duration=30";
  const auto run = [&](const std::string& text) {
    write_file_atomically(damaged.string(), text);
    return forage_within(20, "evaluate " + damaged.string() + world);
  };
  ASSERT_EQ(run(original).status, 0);
  const auto first_key = original.find("\nname:") + 1;

  const Result comma = run(original.substr(0, first_key) + "," + original.substr(first_key));
  EXPECT_EQ(comma.status, 2) << comma.output;
  EXPECT_NE(comma.output.find("ADMA.yaml:" + std::to_string(std::count(original.begin(), original.begin() + first_key, '\n') + 1) +
                              ": malformed YAML"),
            std::string::npos)
      << comma.output;

  std::string control = original;
  control.replace(control.find("CPFA_u.yaml"), 11, "CP\x1b[2JFA_u.yaml");
  const Result name = run(control);
  EXPECT_EQ(name.status, 2) << name.output;
  EXPECT_NE(name.output.find("CP\\x1b[2JFA_u.yaml: no such file"), std::string::npos) << name.output;
  EXPECT_NE(name.output.find("looks damaged"), std::string::npos) << name.output;

  std::mt19937 random(32);
  int refused = 0, read = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::string text = original;
    for (int patch = std::uniform_int_distribution<int>(1, 6)(random); patch > 0; --patch) {
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, text.size() - 1)(random);
      for (int k = std::uniform_int_distribution<int>(1, 8)(random); k > 0 && at + k <= text.size(); --k)
        text[at + k - 1] = static_cast<char>(std::uniform_int_distribution<int>(0, 255)(random));
    }
    const Result result = run(text);
    // Read (the damage fell in a comment, or left a value valid), or refused
    // with the file and line; a hang (124) or a crash is neither.
    ASSERT_TRUE(result.status == 0 || result.status == 2) << "trial " << trial << ": " << result.status << result.output;
    EXPECT_FALSE(holds_raw_control_bytes(result.output)) << "trial " << trial << ": " << result.output;
    if (result.status == 0) {
      ++read;
      continue;
    }
    ++refused;
    const std::size_t at = result.output.find("ADMA.yaml:");
    EXPECT_TRUE(at != std::string::npos && std::isdigit(static_cast<unsigned char>(result.output[at + 10])))
        << "trial " << trial << ": " << result.output;
  }
  std::printf("random bytes over an ADMA file: %d refused with the file and line, %d read\n", refused, read);
  EXPECT_GT(refused, 30);
}

}  // namespace
}  // namespace forage
