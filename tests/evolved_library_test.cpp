// The shipped evolved library, params/evolved/, belongs to the model that
// ships: each of its five CPFA sets, run by name on the seeds its provenance
// names, delivers the mean its study re-scored it at. A change to the
// simulator that moves these numbers makes the library another model's; the
// failure says so, and `forage reproduce --scale paper` makes a new one.
#include <filesystem>
#include <ostream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.hpp"
#include "sim/strategy.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

using namespace test_support;
namespace fs = std::filesystem;

const fs::path kEvolved = fs::path(FORAGE_SOURCE_DIR) / "params" / "evolved";

struct EvolvedSet {
  const char* name;
  const char* distribution;
};

std::ostream& operator<<(std::ostream& stream, const EvolvedSet& set) {
  return stream << set.name << " on " << set.distribution;
}

// The JSON document of `forage evaluate --json`, from output that may begin
// with its progress lines (standard error, on a run of more than a few seconds).
nlohmann::json json_document_of(const std::string& output) {
  const std::size_t start = output.rfind(R"({"evaluations")");
  if (start == std::string::npos) throw std::runtime_error("no JSON document in: " + output);
  return nlohmann::json::parse(output.substr(start));
}

class EvolvedLibrary : public ::testing::TestWithParam<EvolvedSet> {
 protected:
  static sim::StrategyFile shipped_file() {
    return sim::load_strategy((kEvolved / (std::string(GetParam().name) + ".yaml")).string());
  }
};

TEST_P(EvolvedLibrary, IsAPaperScaleEvolutionOnTheDefaultScenario) {
  const auto file = shipped_file();
  EXPECT_EQ(file.name, GetParam().name);
  EXPECT_EQ(file.evolved_for, GetParam().distribution);
  ASSERT_TRUE(file.provenance.has_value());
  EXPECT_EQ(file.provenance->distribution, GetParam().distribution);
  EXPECT_EQ(file.provenance->scenario, "default scenario");
  EXPECT_NE(file.provenance->source.find("100 generations of population 100 completed"), std::string::npos)
      << file.provenance->source;
  EXPECT_NE(file.provenance->source.find("over 8 trials of its generation"), std::string::npos)
      << file.provenance->source;
}

TEST_P(EvolvedLibrary, DeliversItsRescoredMeanInTheModelThatShips) {
  const std::string name = GetParam().name;
  const auto file = shipped_file();
  ASSERT_TRUE(file.provenance.has_value());
  const auto& provenance = *file.provenance;
  ASSERT_FALSE(provenance.rescored_seed.empty());
  const Result run = forage("evaluate evolved/" + name + " -d " + GetParam().distribution + " --seed " +
                            provenance.rescored_seed + " --trials " + provenance.rescored_trials + " --threads 2 --json");
  ASSERT_EQ(run.status, 0) << run.output;
  const auto evaluation = json_document_of(run.output).at("evaluations").at(0);
  EXPECT_EQ(evaluation.at("mean").get<double>(), std::stod(provenance.rescored_mean))
      << "params/evolved/" << name << ".yaml was re-scored at " << provenance.rescored_mean
      << " by the model its study ran; this build's model gives another number, so the shipped library is no "
         "longer this model's (make a new one with forage reproduce --scale paper and tools/ship_reproduction.sh)";
}

INSTANTIATE_TEST_SUITE_P(FiveSets, EvolvedLibrary,
                         ::testing::Values(EvolvedSet{"CPFA_u", "uniform"}, EvolvedSet{"CPFA_c", "clustered"},
                                           EvolvedSet{"CPFA_p", "powerlaw"}, EvolvedSet{"CPFA_j", "jumble"},
                                           EvolvedSet{"CPFA_m", "mystery"}),
                         [](const auto& info) { return std::string(info.param.name); });

// Issue 33, cut 6: the shipped files named the development machine's
// directories (/work/scratch/study-paper/..., a build's params/); they name
// the study as STUDY and forage's library as params/.
TEST(ShippedLibrary, NamesNoDirectoryOfTheMachineThatMadeIt) {
  const std::regex absolute(R"((^|[ "'(=:])/[A-Za-z])");
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(FORAGE_SOURCE_DIR) / "params")) {
    const std::string extension = entry.path().extension().string();
    if (!entry.is_regular_file() || (extension != ".yaml" && extension != ".csv")) continue;
    ++files;
    std::istringstream lines(read_whole_file(entry.path().string()));
    int number = 0;
    for (std::string line; std::getline(lines, line);) {
      ++number;
      EXPECT_FALSE(std::regex_search(line, absolute)) << entry.path() << ":" << number << ": " << line.substr(0, 200);
    }
  }
  EXPECT_GE(files, 15);
}

}  // namespace
}  // namespace forage
