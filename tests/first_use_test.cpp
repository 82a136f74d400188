// What a new user meets first (issue 33's paper cuts, tried as a new user
// would): bad input refused with exit 2 and a message that names the option
// and says what to do, before any trial runs and without writing anything.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"

namespace forage {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status;
  std::string text;  // standard output and standard error
};

class FirstUse : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("forage_first_use_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "a_directory");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  Outcome forage(const std::string& arguments) const {
    const auto log = dir_ / "log.txt";
    const std::string command = "cd " + dir_.string() + " && FORAGE_PROGRESS_SECONDS=1000 " + FORAGE_BINARY + " " +
                                arguments + " > " + log.string() + " 2>&1";
    const int raw = std::system(command.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_whole_file(log.string())};
  }
  fs::path dir_;
};

// Cut 1: an output file that is a directory was found only when the file was
// written, after the trials had run (exit 1, "is a directory").
TEST_F(FirstUse, AnOutputFileThatIsADirectoryIsRefusedBeforeAnyTrial) {
  for (const std::string command :
       {"evaluate CPFA_u -d uniform --trials 2 --set duration=30 --csv a_directory",
        "record CPFA_u -d uniform --set duration=30 --out a_directory"}) {
    const auto out = forage(command);
    EXPECT_EQ(out.status, 2) << command << "\n" << out.text;
    EXPECT_NE(out.text.find("a_directory: is a directory"), std::string::npos) << command << "\n" << out.text;
    EXPECT_EQ(out.text.find("done"), std::string::npos) << "trials ran first: " << out.text;
  }
  const auto record = forage("record CPFA_u -d uniform --set duration=30 --out run.replay");
  ASSERT_EQ(record.status, 0) << record.text;
  const auto view = forage("view run.replay --out a_directory");
  EXPECT_EQ(view.status, 2) << view.text;
  EXPECT_NE(view.text.find("--out a_directory: is a directory"), std::string::npos) << view.text;
}

// Cut 10: the viewer's key hint named run.html whatever the page was called.
TEST_F(FirstUse, TheViewersKeyHintNamesItsOwnPage) {
  ASSERT_EQ(forage("record CPFA_u -d uniform --set duration=30 --out run.replay").status, 0);
  const auto out = forage("view run.replay --out arena-tour.html");
  ASSERT_EQ(out.status, 0) << out.text;
  const std::string page = read_whole_file((dir_ / "arena-tour.html").string());
  EXPECT_NE(page.find("arena-tour.html#t=1800"), std::string::npos);
  EXPECT_EQ(page.find("run.html"), std::string::npos);
  EXPECT_EQ(page.find("__FORAGE_PAGE_NAME__"), std::string::npos);
}

// Cut 10: the bench header said "budget small" when --set had overridden it.
TEST_F(FirstUse, TheBenchHeaderNamesABudgetOnlyAsGiven) {
  const auto out = forage("bench --optimizers --optimizer ga --distributions uniform --seeds 2 --rescore-trials 2"
                          " --set population=6 --set generations=1 --set trials=1 --set duration=20 --threads 2");
  ASSERT_EQ(out.status, 0) << out.text;
  EXPECT_NE(out.text.find("Optimiser benchmark, budget custom (--set over small): population 6 x 1"), std::string::npos)
      << out.text;
}

// Cut 2: a nest larger than the resource-free disc around it covers resources
// (642.9 delivered with nest_radius=100 in a 30 m arena).
TEST_F(FirstUse, ANestThatWouldCoverResourcesIsRefused) {
  const auto out = forage("evaluate CPFA_u -d uniform --trials 2 --set nest_radius=100");
  EXPECT_EQ(out.status, 2) << out.text;
  EXPECT_NE(out.text.find("nest_radius = 100"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("nest_clearance"), std::string::npos) << out.text;
  const auto fits = forage("evaluate CPFA_u -d uniform --trials 2 --set duration=30 --set nest_radius=0.3");
  EXPECT_EQ(fits.status, 0) << fits.text;
}

// Cut 2: a setting given twice silently kept the last value
// (--set duration=60 --set duration=120 ran 120 s trials).
TEST_F(FirstUse, ASettingGivenTwiceIsRefused) {
  for (const std::string command : {"evaluate CPFA_u -d uniform --trials 2 --set duration=60 --set duration=120",
                                    "evolve -d uniform --out run --set population=4 --set trials=1 --set population=6"}) {
    const auto out = forage(command);
    EXPECT_EQ(out.status, 2) << command << "\n" << out.text;
    EXPECT_NE(out.text.find("is already set by --set "), std::string::npos) << command << "\n" << out.text;
    EXPECT_NE(out.text.find("give each setting once"), std::string::npos) << out.text;
    EXPECT_EQ(out.text.find("done"), std::string::npos) << "trials ran first: " << out.text;
  }
  EXPECT_FALSE(fs::exists(dir_ / "run")) << "a refused evolution made its directory";
  const auto message = forage("evaluate CPFA_u -d uniform --trials 2 --set duration=60 --set duration=120").text;
  EXPECT_NE(message.find("--set duration=120: 'duration' is already set by --set duration=60"), std::string::npos)
      << message;
  // Different keys are still taken together.
  const auto both = forage("evaluate CPFA_u -d uniform --trials 2 --set duration=30 --set robots=3");
  EXPECT_EQ(both.status, 0) << both.text;
}

// Cut 10: an unknown command gets a "did you mean".
TEST_F(FirstUse, AnUnknownCommandGetsTheClosestOne) {
  const auto out = forage("evalute CPFA_u -d uniform");
  EXPECT_EQ(out.status, 2) << out.text;
  EXPECT_NE(out.text.find("'evalute' is not a forage command (did you mean 'evaluate'?)"), std::string::npos)
      << out.text;
}

// Cut 10: compare --distributions takes spaces as bench --distributions does.
TEST_F(FirstUse, CompareTakesDistributionsSeparatedBySpacesOrCommas) {
  const auto spaces = forage("compare --out spaces --runs 2 --algorithms CPFA_u --set duration=20 --threads 2"
                             " --distributions uniform clustered");
  EXPECT_EQ(spaces.status, 0) << spaces.text;
  const auto commas = forage("compare --out commas --runs 2 --algorithms CPFA_u --set duration=20 --threads 2"
                             " --distributions uniform,clustered");
  EXPECT_EQ(commas.status, 0) << commas.text;
  // The same comparison either way: the same runs.
  const auto rows = [&](const char* name) {
    const std::string text = read_whole_file((dir_ / name / "runs.csv").string());
    return text.substr(text.find("\ndistribution,"));  // past the provenance, which names the command
  };
  EXPECT_EQ(rows("spaces"), rows("commas"));
}

// Cut 5: with 3 runs a comparison called DDSA at 7.0 "indistinguishable" from
// the best at 55.3; at that n the signed-rank test cannot reject anything.
TEST_F(FirstUse, AComparisonTooSmallToTellAlgorithmsApartSaysSo) {
  const auto out = forage("compare --out three --runs 3 --algorithms CPFA_u,DDSA --distributions uniform"
                          " --set duration=20 --threads 2");
  ASSERT_EQ(out.status, 0) << out.text;
  const std::string report = read_whole_file((dir_ / "three" / "report.md").string());
  EXPECT_NE(report.find("too few runs to tell: 6 needed"), std::string::npos) << report;
  const std::string summary = read_whole_file((dir_ / "three" / "summary.json").string());
  EXPECT_NE(summary.find("\"can_tell_apart_from_best\": false"), std::string::npos) << summary;

  const auto enough = forage("compare --out six --runs 6 --algorithms CPFA_u,DDSA --distributions uniform"
                             " --set duration=20 --threads 2");
  ASSERT_EQ(enough.status, 0) << enough.text;
  const std::string six = read_whole_file((dir_ / "six" / "report.md").string());
  EXPECT_EQ(six.find("too few runs"), std::string::npos) << six;
}

// Cut 10: render --out pic.jpg wrote PNG bytes under a .jpg name.
TEST_F(FirstUse, AStillWithAnotherExtensionThanPngOrSvgIsRefused) {
  const auto out = forage("render CPFA_u -d uniform --set duration=30 --at 10 --out pic.jpg");
  EXPECT_EQ(out.status, 2) << out.text;
  EXPECT_NE(out.text.find("must end in .png or .svg"), std::string::npos) << out.text;
  EXPECT_FALSE(fs::exists(dir_ / "pic.jpg"));
}

}  // namespace
}  // namespace forage
