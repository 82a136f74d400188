// tools/ship_reproduction.sh on a tiny study, into a copy of the repository's
// params/ and docs/: the evolved library, its histories, the calibration and
// the Figure-2 fit on the published sets and the report land where the docs
// say, the report's pictures are all there, the shipped strategies run to the
// study's numbers, the ADMA study's page is linked and left alone, and a
// refused run changes nothing. Then tools/ship_adma_study.sh on a tiny ADMA
// study run in two parts: docs/adma-study.md and its pictures, and its refusals.
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "sim/strategy.hpp"
#include "tests/support/forage_process.hpp"

namespace forage {
namespace {

using namespace test_support;
namespace fs = std::filesystem;

const std::string kTinyScenario =
    " --set robots=6 --set duration=60 --set arena_size=8 --set resources=96 --set jumble_period=20";

Result run_shell(const std::string& command) {
  const fs::path log = process_directory() / "shell.log";
  const int raw = std::system((command + " > " + log.string() + " 2>&1").c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_whole_file(log.string())};
}

Result ship(const std::string& arguments) {
  return run_shell(std::string("bash ") + FORAGE_SOURCE_DIR + "/tools/ship_reproduction.sh " + arguments);
}

// forage with LIBRARY as its strategy library (FORAGE_PARAMS).
Result forage_in_library(const fs::path& library, const std::string& arguments) {
  return run_shell("FORAGE_PARAMS=" + library.string() + " " + FORAGE_BINARY + " " + arguments);
}

// Every file under DIR, by its path relative to DIR.
std::set<std::string> files_under(const fs::path& dir) {
  std::set<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file()) files.insert(fs::relative(entry.path(), dir).string());
  return files;
}

// A file's lines that are not '#' provenance (which names paths and commands).
std::string without_comments(const std::string& text) {
  std::istringstream lines(text);
  std::string kept, line;
  while (std::getline(lines, line))
    if (line.rfind("#", 0) != 0) kept += line + "\n";
  return kept;
}

class ShipReproduction : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    study_ = new fs::path(scratch("study"));
    const Result run = forage("reproduce --out " + study_->string() + " --scale tiny --seed 3 --threads 2");
    ASSERT_EQ(run.status, 0) << run.output;
  }
  static void TearDownTestSuite() { delete study_; }

  // A repository as far as the script is concerned: the shipped params/ and an empty docs/.
  fs::path make_repository(const std::string& name) {
    const fs::path repository = scratch(name);
    fs::create_directories(repository);
    fs::copy(std::string(FORAGE_SOURCE_DIR) + "/params", repository / "params", fs::copy_options::recursive);
    fs::remove_all(repository / "params" / "evolved");
    fs::remove(repository / "params" / "ADMA_calibrated.yaml");
    fs::remove(repository / "params" / "ADMA_paper.yaml");
    fs::create_directories(repository / "docs");
    return repository;
  }

  static fs::path* study_;
};

fs::path* ShipReproduction::study_ = nullptr;

TEST_F(ShipReproduction, PutsTheLibraryHistoriesCalibrationAndReportWhereTheDocsSay) {
  const fs::path repository = make_repository("repository");
  // The ADMA study's page is tools/ship_adma_study.sh's: linked, never overwritten.
  const std::string adma_page = "# Does ADMA's flexibility hold?\n\nsentinel\n";
  write_file_atomically((repository / "docs" / "adma-study.md").string(), adma_page);
  const Result run = ship(study_->string() + " --repository " + repository.string() + " --any-scale");
  ASSERT_EQ(run.status, 0) << run.output;

  // The study's files, but naming no directory of the machine that made them (issue 33, cut 6:
  // shipped provenance named the development machine's paths): the study is STUDY, forage's params/ params/.
  const std::string study_path = fs::canonical(*study_).string(), params_path = std::string(FORAGE_SOURCE_DIR) + "/params/";
  const auto as_shipped = [&](std::string text) {
    for (std::size_t at; (at = text.find(study_path)) != std::string::npos;) text.replace(at, study_path.size(), "STUDY");
    for (std::size_t at; (at = text.find(params_path)) != std::string::npos;) text.replace(at, params_path.size(), "params/");
    return text;
  };
  const fs::path evolved = repository / "params" / "evolved";
  std::vector<fs::path> shipped_text = {repository / "params" / "ADMA_calibrated.yaml",
                                        repository / "params" / "ADMA_paper.yaml"};
  for (const char* name : {"CPFA_u", "CPFA_c", "CPFA_p", "CPFA_j", "CPFA_m", "ADMA", "ADMA_calibrated", "ADMA_paper"}) {
    const std::string file = std::string(name) + ".yaml";
    ASSERT_TRUE(fs::exists(evolved / file)) << file;
    EXPECT_EQ(read_whole_file((evolved / file).string()),
              as_shipped(read_whole_file((*study_ / "library" / file).string())))
        << file;
    shipped_text.push_back(evolved / file);
  }
  for (const char* distribution : {"uniform", "clustered", "powerlaw", "jumble", "mystery"}) {
    const fs::path history = evolved / "history" / (std::string(distribution) + ".csv");
    EXPECT_EQ(read_whole_file(history.string()),
              as_shipped(read_whole_file((*study_ / "evolve" / distribution / "history.csv").string())))
        << distribution;
    shipped_text.push_back(history);
  }
  bool names_the_study = false;
  for (const auto& file : shipped_text) {
    const std::string text = read_whole_file(file.string());
    EXPECT_EQ(text.find(study_path), std::string::npos) << file;
    EXPECT_EQ(text.find(params_path), std::string::npos) << file;
    names_the_study |= text.find("STUDY/") != std::string::npos;
  }
  EXPECT_TRUE(names_the_study) << "no shipped file says where in the study it came from";

  // Every picture the shipped report shows is in docs/reproduction/, and nothing else is.
  const std::string report = read_whole_file((repository / "docs" / "reproduction.md").string());
  std::set<std::string> shown;
  for (std::size_t at = report.find("](reproduction/"); at != std::string::npos;
       at = report.find("](reproduction/", at + 1)) {
    const std::size_t start = at + 2;
    shown.insert(report.substr(start, report.find(')', start) - start));
  }
  EXPECT_EQ(shown.size(), 15u) << report;  // 5 fitness curves, 5 + 5 box plots
  std::set<std::string> shipped;
  for (const auto& file : files_under(repository / "docs" / "reproduction")) shipped.insert("reproduction/" + file);
  EXPECT_EQ(shown, shipped);
  EXPECT_EQ(report.find("](evolve/"), std::string::npos) << report;
  EXPECT_EQ(report.find("](compare/"), std::string::npos) << report;
  EXPECT_NE(report.find("## Flexibility"), std::string::npos) << report;
  EXPECT_NE(report.find("--scale tiny"), std::string::npos) << report;
  EXPECT_NE(report.find("](adma-study.md)"), std::string::npos) << report;
  EXPECT_NE(report.find("`params/ADMA_paper.yaml`"), std::string::npos) << report;
  EXPECT_EQ(read_whole_file((repository / "docs" / "adma-study.md").string()), adma_page);
  for (const auto& entry : fs::directory_iterator(repository))
    EXPECT_EQ(entry.path().filename().string().rfind(".ship_reproduction", 0), std::string::npos) << entry.path();
}

TEST_F(ShipReproduction, ShippedStrategiesRunByNameToTheStudysNumbers) {
  const fs::path repository = make_repository("repository_run");
  ASSERT_EQ(ship(study_->string() + " --repository " + repository.string() + " --any-scale").status, 0);
  const fs::path library = repository / "params";
  const std::string trials = " -d clustered --trials 2 --threads 1 --csv -" + kTinyScenario;
  // The evolved calibrated ADMA by its sub-library name, against the study's own file.
  const Result shipped = forage_in_library(library, "evaluate evolved/ADMA_calibrated" + trials);
  const Result original = forage("evaluate " + (*study_ / "library" / "ADMA_calibrated.yaml").string() + trials);
  ASSERT_EQ(shipped.status, 0) << shipped.output;
  ASSERT_EQ(original.status, 0) << original.output;
  EXPECT_EQ(without_comments(shipped.output), without_comments(original.output));
  // The published calibration by its name, now beside the published sets it runs.
  const auto calibrated = sim::load_strategy((library / "ADMA_calibrated.yaml").string());
  const auto& adma = std::get<sim::AdmaSettings>(calibrated.strategy);
  EXPECT_EQ(fs::canonical(adma.uniform_strategy_file), fs::canonical(library / "CPFA_u.yaml"));
  EXPECT_EQ(fs::canonical(adma.clustered_strategy_file), fs::canonical(library / "CPFA_c.yaml"));
  for (const char* name : {"ADMA_calibrated", "ADMA_paper"}) {
    const std::string stage = std::string(name) == "ADMA_paper" ? "paper-published" : "published";
    const Result published = forage_in_library(library, std::string("evaluate ") + name + trials);
    const Result study_published =
        forage("evaluate " + (*study_ / "calibrate" / stage / (std::string(name) + ".yaml")).string() + trials);
    ASSERT_EQ(published.status, 0) << published.output;
    ASSERT_EQ(study_published.status, 0) << study_published.output;
    EXPECT_EQ(without_comments(published.output), without_comments(study_published.output)) << name;
  }
  // ADMA_paper keeps its reading and its fitted thresholds, beside the published sets.
  const auto paper = sim::load_strategy((library / "ADMA_paper.yaml").string());
  const auto study_paper = sim::load_strategy((*study_ / "calibrate" / "paper-published" / "ADMA_paper.yaml").string());
  EXPECT_EQ(std::get<sim::AdmaSettings>(paper.strategy).pickup_threshold,
            std::get<sim::AdmaSettings>(study_paper.strategy).pickup_threshold);
  EXPECT_EQ(fs::canonical(std::get<sim::AdmaSettings>(paper.strategy).uniform_strategy_file),
            fs::canonical(library / "CPFA_u.yaml"));
}

// A section written by hand in docs/reproduction.md (between the kept lines) is
// not the study's: shipping another study keeps it, once, before "## Cost".
TEST_F(ShipReproduction, KeepsTheHandWrittenSectionsOfThePageItReplaces) {
  const fs::path repository = make_repository("repository_kept");
  const fs::path page = repository / "docs" / "reproduction.md";
  const std::string kept =
      "<!-- kept by tools/ship_reproduction.sh: written by hand -->\n"
      "## Why it is so\n\nBecause. ![picture](elsewhere/why.png)\n"
      "<!-- end of the section kept by tools/ship_reproduction.sh -->\n";
  const std::string second =
      "<!-- kept by tools/ship_reproduction.sh -->\nA second one.\n"
      "<!-- end of the section kept by tools/ship_reproduction.sh -->\n";
  write_file_atomically(page.string(), "# the old report\n\nold figures\n\n" + kept + "\n## Cost\n\nold cost\n\n" +
                                           second + "\n## Sessions\n");
  for (int shipping = 1; shipping <= 2; ++shipping) {  // the second ships onto the page the first wrote
    const Result run = ship(study_->string() + " --repository " + repository.string() + " --any-scale");
    ASSERT_EQ(run.status, 0) << run.output;
    const std::string report = read_whole_file(page.string());
    const auto at = report.find(kept + "\n" + second);
    ASSERT_NE(at, std::string::npos) << "shipping " << shipping << ":\n" << report;
    EXPECT_EQ(report.find(kept, at + 1), std::string::npos) << "kept twice:\n" << report;
    EXPECT_LT(report.find("## Flexibility"), at) << report;
    EXPECT_EQ(report.find("\n## Cost\n"), at + kept.size() + second.size() + 1) << report;
    EXPECT_EQ(report.find("old figures"), std::string::npos) << report;
    EXPECT_EQ(report.find("old cost"), std::string::npos) << report;
    EXPECT_EQ(report.rfind("# forage reproduce", 0), 0u) << report;  // the study's own report around it
  }

  // An unclosed (or nested) section is refused before anything changes.
  for (const std::string& broken : {std::string("# old\n\n<!-- kept by tools/ship_reproduction.sh -->\nno end\n"),
                                    kept.substr(0, kept.find('\n') + 1) + kept}) {  // nested
    write_file_atomically(page.string(), broken);
    const std::set<std::string> before = files_under(repository);
    const Result refused = ship(study_->string() + " --repository " + repository.string() + " --any-scale");
    EXPECT_EQ(refused.status, 2) << refused.output;
    EXPECT_NE(refused.output.find("docs/reproduction.md: a kept section opens with"), std::string::npos)
        << refused.output;
    EXPECT_EQ(read_whole_file(page.string()), broken);
    EXPECT_EQ(files_under(repository), before);
  }
}

TEST_F(ShipReproduction, RefusesAnUnfinishedStudyAnotherScaleAndUnknownLinksChangingNothing) {
  const fs::path repository = make_repository("repository_refused");
  const std::set<std::string> before = files_under(repository);

  const Result tiny = ship(study_->string() + " --repository " + repository.string());
  EXPECT_EQ(tiny.status, 2) << tiny.output;
  EXPECT_NE(tiny.output.find("a study at tiny scale"), std::string::npos) << tiny.output;

  const fs::path unfinished = scratch("unfinished");
  fs::copy(*study_, unfinished, fs::copy_options::recursive);
  fs::remove(unfinished / "report.md");
  const Result not_done = ship(unfinished.string() + " --repository " + repository.string() + " --any-scale");
  EXPECT_EQ(not_done.status, 2) << not_done.output;
  EXPECT_NE(not_done.output.find("the study is not finished (no report.md"), std::string::npos) << not_done.output;

  // A picture the script does not know how to ship would be a broken link in a clone.
  const fs::path extra_link = scratch("extra_link");
  fs::copy(*study_, extra_link, fs::copy_options::recursive);
  write_file_atomically((extra_link / "report.md").string(),
                        read_whole_file((*study_ / "report.md").string()) +
                            "\n![share](compare/evolved/strategy_share.png)\n");
  const Result unknown = ship(extra_link.string() + " --repository " + repository.string() + " --any-scale");
  EXPECT_EQ(unknown.status, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("](compare/evolved/strategy_share.png)"), std::string::npos) << unknown.output;

  const Result no_study = ship("--repository " + repository.string());
  EXPECT_EQ(no_study.status, 2) << no_study.output;
  EXPECT_EQ(files_under(repository), before);
}

Result ship_adma_study(const std::string& arguments) {
  return run_shell(std::string("bash ") + FORAGE_SOURCE_DIR + "/tools/ship_adma_study.sh " + arguments);
}

// A tiny ADMA study in two parts, one directory per library, as the final one is run.
class ShipAdmaStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    parts_ = new std::vector<fs::path>;
    for (const char* library : {"published", "evolved"}) {
      parts_->push_back(scratch(std::string("adma_study_") + library));
      const Result run = forage("adma-study --out " + parts_->back().string() + " --libraries " + library +
                                " --readings today --objectives shares --runs 2 --calibration-population 4 "
                                "--calibration-generations 1 --calibration-runs 1 --validation-runs 2 --threads 2" +
                                kTinyScenario);
      ASSERT_EQ(run.status, 0) << run.output;
    }
  }
  static void TearDownTestSuite() { delete parts_; }
  static fs::path repository(const std::string& name) {
    const fs::path path = scratch(name);
    fs::create_directories(path / "docs");
    write_file_atomically((path / "docs" / "reproduction.md").string(), "# reproduction\n");
    return path;
  }
  static std::vector<fs::path>* parts_;
};

std::vector<fs::path>* ShipAdmaStudy::parts_ = nullptr;

TEST_F(ShipAdmaStudy, WritesThePageFromEveryPartsReportWithItsPicturesAndNoPathOfThisMachine) {
  const fs::path repo = repository("adma_repository");
  const Result run = ship_adma_study((*parts_)[0].string() + " " + (*parts_)[1].string() + " --repository " + repo.string());
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_EQ(read_whole_file((repo / "docs" / "reproduction.md").string()), "# reproduction\n");
  const std::string page = read_whole_file((repo / "docs" / "adma-study.md").string());
  EXPECT_EQ(page.rfind("# Does ADMA's flexibility hold?", 0), 0u) << page.substr(0, 200);
  for (const char* library : {"published", "evolved"}) {
    EXPECT_NE(page.find(std::string("## Part: the ") + library + " library"), std::string::npos) << page;
    EXPECT_NE(page.find(std::string("- ") + library + " library, shares calibration: holds under "), std::string::npos)
        << "no verdict for " << library;
  }
  EXPECT_NE(page.find("### Verdict"), std::string::npos);
  EXPECT_NE(page.find("### Provenance"), std::string::npos);
  EXPECT_NE(page.find("# forage "), std::string::npos) << "no version and commit";
  // Every picture shown is shipped, and nothing else; each part's table rows are there.
  std::set<std::string> shown;
  for (std::size_t at = page.find("](adma-study/"); at != std::string::npos; at = page.find("](adma-study/", at + 1))
    shown.insert(page.substr(at + 2, page.find(')', at) - at - 2));
  std::set<std::string> shipped;
  for (const auto& file : files_under(repo / "docs" / "adma-study")) shipped.insert("adma-study/" + file);
  EXPECT_EQ(shown, shipped);
  EXPECT_EQ(shown, (std::set<std::string>{"adma-study/ratio_to_best_published_shares.png",
                                          "adma-study/ratio_to_best_evolved_shares.png"}));
  for (const auto& part : *parts_) {
    EXPECT_EQ(page.find(fs::canonical(part).string()), std::string::npos) << "names " << part;
    EXPECT_EQ(page.find(part.string()), std::string::npos) << "names " << part;
  }
  EXPECT_EQ(page.find(std::string(FORAGE_SOURCE_DIR) + "/params"), std::string::npos);
  EXPECT_NE(page.find("--out STUDY"), std::string::npos) << page;
  for (const auto& entry : fs::directory_iterator(repo))
    EXPECT_EQ(entry.path().filename().string().rfind(".ship_adma_study", 0), std::string::npos) << entry.path();
}

TEST_F(ShipAdmaStudy, RefusesUnfinishedStudiesATwiceShippedLibraryAndUnknownLinksChangingNothing) {
  const fs::path repo = repository("adma_repository_refused");
  const std::set<std::string> before = files_under(repo);
  const auto refused = [&](const std::string& arguments, const std::string& says) {
    const Result run = ship_adma_study(arguments + " --repository " + repo.string());
    EXPECT_EQ(run.status, 2) << arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(says), std::string::npos) << run.output;
    EXPECT_EQ(files_under(repo), before) << arguments;
  };
  const fs::path unfinished = scratch("adma_unfinished");
  fs::copy((*parts_)[0], unfinished, fs::copy_options::recursive);
  fs::remove(unfinished / "report.md");
  refused(unfinished.string(), "the study is not finished (no report.md");
  refused((*parts_)[0].string() + " " + (*parts_)[0].string(), "both hold the published library");
  refused(scratch("not_a_study").string(), "not an ADMA study directory (no study.yaml)");
  refused("", "no study given");
  refused("--unknown " + (*parts_)[0].string(), "unknown option --unknown");
  const Result help = ship_adma_study("--help");
  EXPECT_EQ(help.status, 0) << help.output;
  EXPECT_NE(help.output.find("usage: bash tools/ship_adma_study.sh STUDY [STUDY ...] [--repository DIR]"),
            std::string::npos)
      << help.output;
  const fs::path extra_link = scratch("adma_extra_link");
  fs::copy((*parts_)[1], extra_link, fs::copy_options::recursive);
  write_file_atomically((extra_link / "report.md").string(),
                        read_whole_file(((*parts_)[1] / "report.md").string()) + "\n![x](compare/evolved/x.png)\n");
  refused(extra_link.string(), "](compare/evolved/x.png)");
}

}  // namespace
}  // namespace forage
