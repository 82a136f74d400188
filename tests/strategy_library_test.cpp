// Finding strategies: names (any case, exact spelling first), files,
// directories, lists with duplicate labels refused, content hashes recorded.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/input_error.hpp"
#include "sim/strategy_library.hpp"

namespace forage::sim {
namespace {

namespace fs = std::filesystem;

const std::string kParams = std::string(FORAGE_SOURCE_DIR) + "/params";

class StrategyLibrary : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("forage_library_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path write(const std::string& name, const std::string& text) {
    const auto path = root_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path;
  }
  fs::path root_;
};

std::string cpfa(const std::string& name) {
  return "name: " + name +
         "\nalgorithm: cpfa\nprobability_of_switching_to_search: 0.5\nprobability_of_returning_to_nest: 0.01\n"
         "uninformed_search_variation: 0.1\nrate_of_informed_search_decay: 0.2\nrate_of_site_fidelity: 1\n"
         "rate_of_laying_pheromone: 1\nrate_of_pheromone_decay: 0.1\n";
}

TEST_F(StrategyLibrary, NamesMatchFileNamesIgnoringCase) {
  EXPECT_EQ(find_strategy("ADMA", kParams, "test").file.name, "ADMA");  // adma.yaml
  EXPECT_EQ(find_strategy("cpfa_U", kParams, "test").file.name, "CPFA_u");
  EXPECT_EQ(find_strategy("DDSA", kParams, "test").path, kParams + "/ddsa.yaml");
  // An exact spelling wins over a case-insensitive one; two inexact matches are ambiguous.
  write("lib/Mine.yaml", cpfa("upper"));
  write("lib/mine.yaml", cpfa("lower"));
  EXPECT_EQ(find_strategy("mine", (root_ / "lib").string(), "test").file.name, "lower");
  EXPECT_THROW(find_strategy("MINE", (root_ / "lib").string(), "test"), InputError);
  try {
    find_strategy("CPFA_x", kParams, "--algorithms");
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("--algorithms CPFA_x"), std::string::npos) << message;
    EXPECT_NE(message.find("did you mean"), std::string::npos) << message;
  }
}

TEST_F(StrategyLibrary, FilesAndDirectories) {
  const auto file = write("set/b.yaml", cpfa("B"));
  write("set/a.yaml", cpfa("A"));
  write("set/scenario.yaml", "robots: 6\n");  // not a strategy file: skipped
  write("set/notes.txt", "hello\n");
  EXPECT_EQ(find_strategy(file.string(), kParams, "test").file.name, "B");
  const auto all = find_strategies((root_ / "set").string(), kParams, "test");
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].file.name, "A");  // sorted by file name
  EXPECT_EQ(all[1].file.name, "B");
  EXPECT_THROW(find_strategy((root_ / "set").string(), kParams, "test"), InputError);  // two where one is wanted
  EXPECT_THROW(find_strategies((root_ / "missing/x.yaml").string(), kParams, "test"), InputError);
  fs::create_directories(root_ / "empty");
  EXPECT_THROW(find_strategies((root_ / "empty").string(), kParams, "test"), InputError);
}

TEST_F(StrategyLibrary, SubLibrariesAreNamedByTheirDirectory) {
  // A library with a sub-library, as params/ holds the shipped evolved one in evolved/.
  write("lib/CPFA_u.yaml", cpfa("CPFA_u"));
  write("lib/evolved/CPFA_u.yaml", cpfa("CPFA_u_evolved"));
  write("lib/evolved/CPFA_c.yaml", cpfa("CPFA_c_evolved"));
  write("lib/notes/readme.yaml", "title: not a strategy\n");
  const std::string library = (root_ / "lib").string();
  EXPECT_EQ(find_strategy("CPFA_u", library, "test").file.name, "CPFA_u");
  EXPECT_EQ(find_strategy("evolved/CPFA_u", library, "test").file.name, "CPFA_u_evolved");
  EXPECT_EQ(find_strategy("evolved/cpfa_C", library, "test").file.name, "CPFA_c_evolved");
  const auto all = find_strategies("evolved", library, "test");
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].file.name, "CPFA_c_evolved");
  // A directory without strategy files is no sub-library: "notes" is an unknown name.
  EXPECT_THROW(find_strategies("notes", library, "test"), InputError);
  EXPECT_THROW(find_strategies("notes/readme", library, "test"), InputError);
  // Names stay inside the library.
  EXPECT_THROW(find_strategies("../lib/CPFA_u", library, "test"), InputError);
  try {
    find_strategy("evolved/CPFA_x", library, "--algorithms");
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find((root_ / "lib/evolved").string()), std::string::npos) << message;
    EXPECT_NE(message.find("CPFA_c, CPFA_u"), std::string::npos) << message;
  }
  try {
    find_strategy("CPFA_x", library, "--algorithms");
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("sub-library evolved/ (name one as evolved, a strategy in it as evolved/NAME)"),
              std::string::npos)
        << message;
  }
}

TEST_F(StrategyLibrary, ListsMixKindsAndRefuseDuplicateLabels) {
  const auto mine = write("mine/CPFA_mine.yaml", cpfa("CPFA_mine"));
  const auto list = find_strategy_list("ADMA, " + mine.string() + ",ddsa", kParams, "--algorithms");
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[1].file.name, "CPFA_mine");
  // An ADMA strategy records its own file and its two CPFA files, each hashed.
  ASSERT_EQ(list[0].files.size(), 3u);
  ASSERT_EQ(list[0].hashes.size(), 3u);
  EXPECT_EQ(list[0].hashes[1], content_hash(read_whole_file(list[0].files[1])));
  EXPECT_EQ(list[1].hashes[0].rfind("xxh64:", 0), 0u);
  EXPECT_EQ(list[1].hashes[0].size(), 6u + 16u);
  // The same label twice (here the same file twice) is refused, naming both.
  const auto copy = write("copy/other.yaml", cpfa("CPFA_mine"));
  try {
    find_strategy_list(mine.string() + "," + copy.string(), kParams, "--algorithms");
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(mine.string()), std::string::npos) << message;
    EXPECT_NE(message.find(copy.string()), std::string::npos) << message;
  }
  EXPECT_THROW(find_strategy_list("ADMA,,DDSA", kParams, "--algorithms"), InputError);
  EXPECT_THROW(find_strategy_list("ADMA,adma", kParams, "--algorithms"), InputError);
}

TEST_F(StrategyLibrary, ListsLabelStrategiesFoundThroughASubLibraryWithItsName) {
  // As params/ and params/evolved/: the same names at both levels.
  write("lib/CPFA_u.yaml", cpfa("CPFA_u"));
  write("lib/CPFA_c.yaml", cpfa("CPFA_c"));
  write("lib/evolved/CPFA_u.yaml", cpfa("CPFA_u"));
  write("lib/evolved/CPFA_c.yaml", cpfa("CPFA_c"));
  const std::string library = (root_ / "lib").string();
  const auto labels = [&](const std::string& list) {
    std::vector<std::string> names;
    for (const auto& found : find_strategy_list(list, library, "--algorithms")) names.push_back(found.file.name);
    return names;
  };
  EXPECT_EQ(labels("evolved,CPFA_u"), (std::vector<std::string>{"evolved/CPFA_c", "evolved/CPFA_u", "CPFA_u"}));
  EXPECT_EQ(labels("evolved/,cpfa_c"), (std::vector<std::string>{"evolved/CPFA_c", "evolved/CPFA_u", "CPFA_c"}));
  EXPECT_EQ(labels("evolved/cpfa_u,CPFA_u"), (std::vector<std::string>{"evolved/CPFA_u", "CPFA_u"}));
  // Given as files, the two keep their names: the same label twice, refused.
  EXPECT_THROW(find_strategy_list((root_ / "lib/evolved/CPFA_u.yaml").string() + ",CPFA_u", library, "--algorithms"),
               InputError);
  // A sub-library named twice is still two strategies with one label.
  EXPECT_THROW(find_strategy_list("evolved,evolved/CPFA_u", library, "--algorithms"), InputError);
  // One strategy (evaluate, render, export) keeps its file's name.
  EXPECT_EQ(find_strategy("evolved/CPFA_u", library, "test").file.name, "CPFA_u");
}

}  // namespace
}  // namespace forage::sim
