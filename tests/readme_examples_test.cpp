// Every `forage ...` example in README.md's sh blocks is run, and every
// command's --help. Examples that run a paper-scale job get settings appended
// that make them small (the only change; a later --set wins), so the test
// checks each example parses, reads its inputs and runs to exit status 0.
// The cluster examples (mpirun) are left to tests/mpi_backend_test.cpp.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;

// The README's examples: lines in ```sh blocks starting with "forage ",
// continuation lines joined, trailing "# comments" removed.
std::vector<std::string> readme_examples() {
  std::istringstream lines(read_whole_file(std::string(FORAGE_SOURCE_DIR) + "/README.md"));
  std::vector<std::string> examples;
  std::string line, pending;
  bool in_sh = false;
  while (std::getline(lines, line)) {
    if (line.rfind("```", 0) == 0) {
      in_sh = !in_sh && line == "```sh";
      continue;
    }
    if (!in_sh) continue;
    std::string text = pending + line;
    pending.clear();
    if (!text.empty() && text.back() == '\\') {
      text.pop_back();
      pending = text;
      continue;
    }
    const auto comment = text.find(" #");
    if (comment != std::string::npos) text.erase(comment);
    while (!text.empty() && text.back() == ' ') text.pop_back();
    if (text.rfind("forage ", 0) == 0) examples.push_back(text);
  }
  return examples;
}

// What makes a paper-scale example small.
std::string reductions(const std::string& example) {
  const std::string command = example.substr(7, example.find(' ', 7) - 7);
  if (command == "evolve")
    return " --set population=6 --set generations=2 --set trials=1 --set duration=60 --set rescore_trials=2 "  // CMA-ES needs 5
           "--set rescore_finalists=1";
  if (command == "compare")
    return std::string(example.find("--runs") == std::string::npos ? " --runs 2" : "") + " --set duration=60";
  if (command == "refine") return " --set duration=60";
  if (command == "calibrate")
    return " --set robots=6 --set duration=60 --set arena_size=8 --set resources=96 --set population=4 --set generations=2 "
           "--set elites=1 --set calibration_runs=1 --set validation_runs=3 --set calibration_finalists=1";
  if (command == "reproduce") return " --scale tiny";
  if (command == "bench" && example.find("--optimizers") != std::string::npos) {
    // A tiny budget (SADE needs 7 genomes), and fewer seeds, trials and distributions where the example leaves them.
    const auto unless_given = [&](const std::string& option, const std::string& value) {
      return example.find(option + " ") == std::string::npos ? " " + option + " " + value : std::string();
    };
    return " --set population=8 --set generations=2 --set trials=1 --set duration=30" + unless_given("--seeds", "2") +
           unless_given("--rescore-trials", "2") + unless_given("--distributions", "uniform");
  }
  return "";
}

class ReadmeExamples : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("forage_readme_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    // The examples run from the source directory: params/ beside them, and
    // the strategy library is that params/ (where export puts new sets).
    fs::create_directories(root_);
    fs::copy(std::string(FORAGE_SOURCE_DIR) + "/params", root_ / "params", fs::copy_options::recursive);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }

  int run(const std::string& arguments, std::string& output) {
    const auto log = root_ / "log.txt";
    const std::string command = "cd " + root_.string() + " && ASAN_OPTIONS=detect_leaks=0 FORAGE_PARAMS=params " +
                                FORAGE_BINARY + " " +
                                arguments + " > " + log.string() + " 2>&1";
    const int raw = std::system(command.c_str());
    output = read_whole_file(log.string());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  }

  fs::path root_;
};

TEST_F(ReadmeExamples, EveryExampleRuns) {
  const auto examples = readme_examples();
  ASSERT_GE(examples.size(), 10u) << "the README's examples were not found";
  for (const auto& example : examples) {
    std::string output;
    // render, record and view draw or record one run on one thread.
    const std::string command = example.substr(7, example.find(' ', 7) - 7);
    const bool threaded = command != "render" && command != "record" && command != "view";
    const std::string arguments = example.substr(7) + reductions(example) + (threaded ? " --threads 2" : "");
    EXPECT_EQ(run(arguments, output), 0) << example << "\n" << output;
  }
}

TEST_F(ReadmeExamples, EveryHelpRuns) {
  std::string output;
  ASSERT_EQ(run("--help", output), 0) << output;
  for (const auto* command :
       {"evaluate", "render", "record", "view", "bench", "evolve", "resume", "export", "refine", "compare",
        "calibrate", "reproduce", "adma-study"}) {
    EXPECT_EQ(run(std::string(command) + " --help", output), 0) << command << "\n" << output;
    // The example every --set help gives must work as written.
    if (output.find("--set robots=48 --set duration=600") != std::string::npos) {
      std::string example_output;
      EXPECT_EQ(run("evaluate CPFA_u -d uniform --trials 2 --set robots=48 --set duration=600", example_output), 0)
          << example_output;
    }
  }
}

}  // namespace
}  // namespace forage
