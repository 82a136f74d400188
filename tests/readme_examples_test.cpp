// Every `forage ...` example in the sh blocks of README.md and of the user
// guide's pages (docs/guide.md and every page it links to) is run, and every
// command's --help. Examples that run a paper-scale job get settings that make
// them small (the only change: a setting the example gives has its value
// replaced, since a setting may be given once; the others are appended), so the test
// checks each example parses, reads its inputs and runs to exit status 0.
// A fenced block in those pages is sh (run here), python (docs/python.md,
// run by python/tests/test_readme.py) or text (output, not a command); an sh
// line that is not a forage command must be one another test runs (below).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = FORAGE_SOURCE_DIR;

// README.md, docs/guide.md and the pages of docs/ that the guide links to.
std::vector<fs::path> documents() {
  std::vector<fs::path> pages{kSource / "README.md", kSource / "docs" / "guide.md"};
  const std::string guide = read_whole_file(pages.back().string());
  const std::regex link(R"(\]\(([a-z_-]+\.md)[)#])");
  std::set<std::string> seen;
  for (auto it = std::sregex_iterator(guide.begin(), guide.end(), link); it != std::sregex_iterator(); ++it)
    if (seen.insert((*it)[1]).second) pages.push_back(kSource / "docs" / (*it)[1].str());
  return pages;
}

// sh lines that are not forage commands, and the test that runs each.
bool run_elsewhere(const std::string& line) {
  for (const char* prefix : {
           "bash tools/quickstart.sh",  // .ci/run and tools/quickstart.sh itself (the main job)
           "bash tools/run_tests.sh",   // .ci/run
           "chromium ",                 // tests/viewer_test.cpp (drive_browser: the still)
           "mpirun ",                   // tests/mpi_backend_test.cpp
       })
    if (line.rfind(prefix, 0) == 0) return true;
  return false;
}

struct Examples {
  std::vector<std::string> commands;  // "forage ..." lines, continuation lines joined, "# comments" removed
  std::vector<std::string> problems;  // blocks or lines no test runs
};

Examples examples_of(const fs::path& page) {
  std::istringstream lines(read_whole_file(page.string()));
  Examples found;
  std::string line, pending, language;
  bool in_block = false;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    const std::string where = page.filename().string() + ":" + std::to_string(number);
    if (line.rfind("```", 0) == 0) {
      in_block = !in_block;
      language = in_block ? line.substr(3) : "";
      if (in_block && language != "sh" && language != "text" && !(language == "python" && page.filename() == "python.md"))
        found.problems.push_back(where + ": a block must be ```sh (run), ```text (output) or, in python.md, ```python");
      continue;
    }
    if (!in_block || language != "sh") continue;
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
    if (text.rfind("forage ", 0) == 0)
      found.commands.push_back(text);
    else if (!text.empty() && text[0] != '#' && !run_elsewhere(text))
      found.problems.push_back(where + ": no test runs this line: " + text);
  }
  return found;
}

// Every page's examples, in page order.
std::vector<std::string> readme_examples() {
  std::vector<std::string> examples;
  for (const auto& page : documents()) {
    const auto found = examples_of(page);
    examples.insert(examples.end(), found.commands.begin(), found.commands.end());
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

// The example with its reductions: a `--set key=value` of the reductions
// replaces the example's own value for that key, anything else is appended.
std::string made_small(const std::string& example) {
  std::string arguments = example, appended;
  std::istringstream words(reductions(example));
  for (std::string word; words >> word;) {
    if (word != "--set") {
      appended += " " + word;
      continue;
    }
    std::string setting;
    words >> setting;
    const std::string key = setting.substr(0, setting.find('='));
    const std::regex given("--set " + key + "=[^ ]*");
    if (std::regex_search(arguments, given))
      arguments = std::regex_replace(arguments, given, "--set " + setting);
    else
      appended += " --set " + setting;
  }
  return arguments + appended;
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

// The pages the examples are taken from: the README and the whole guide.
TEST(ReadmeExamplePages, TheGuideAndItsChaptersAreReadAndEveryBlockIsRunSomewhere) {
  const auto pages = documents();
  std::set<std::string> names;
  for (const auto& page : pages) {
    EXPECT_TRUE(fs::is_regular_file(page)) << page;
    names.insert(page.filename().string());
  }
  for (const char* chapter : {"commands.md", "watching.md", "evolving.md", "comparing.md", "python.md", "outputs.md",
                              "measured.md"})
    EXPECT_TRUE(names.count(chapter)) << chapter << " is not a chapter of docs/guide.md";
  for (const auto& page : pages)
    for (const auto& problem : examples_of(page).problems) ADD_FAILURE() << problem;
  const std::string readme = read_whole_file((kSource / "README.md").string());
  EXPECT_LE(std::count(readme.begin(), readme.end(), '\n'), 200)
      << "README.md is a front door: at most 200 lines";
}

// Each page's examples run in order in a directory of their own (a page's
// later examples may use what its earlier ones made).
TEST_F(ReadmeExamples, EveryExampleRuns) {
  ASSERT_GE(readme_examples().size(), 30u) << "the README's and the guide's examples were not found";
  for (const auto& page : documents()) {
    SetUp();  // a fresh directory with its own copy of params/
    for (const auto& example : examples_of(page).commands) {
      std::string output;
      // render, record and view draw or record one run on one thread.
      const std::string command = example.substr(7, example.find(' ', 7) - 7);
      const bool threaded = command != "render" && command != "record" && command != "view";
      const std::string arguments = made_small(example).substr(7) + (threaded ? " --threads 2" : "");
      EXPECT_EQ(run(arguments, output), 0) << page.filename().string() << ": " << example << "\n" << output;
    }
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
