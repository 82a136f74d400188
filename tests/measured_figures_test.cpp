// docs/measured.md's figures are what their commands give today: the cheap
// ones are re-run here, so a change to the model that moves them fails until
// the page is remade (the page names each command). The dear ones (evolutions,
// studies) are left to their own tests (evolved_library_test, ...).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"

namespace forage {
namespace {

std::string measured_page() { return read_whole_file(std::string(FORAGE_SOURCE_DIR) + "/docs/measured.md"); }

// The summary line `forage evaluate` prints: "mean M  SD S  95% CI [L, H]".
std::string evaluate_summary(const std::string& arguments) {
  const std::string log = std::filesystem::temp_directory_path() / ("forage_measured_" + std::to_string(::getpid()));
  const std::string command = "cd " + std::string(FORAGE_SOURCE_DIR) + " && " + FORAGE_BINARY + " evaluate " +
                              arguments + " --threads 2 > " + log + " 2>/dev/null";
  const int raw = std::system(command.c_str());
  const std::string output = read_whole_file(log);
  std::filesystem::remove(log);
  EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << command << "\n" << output;
  return output;
}

// "mean 25.50 ... 95% CI [18.88, 32.65]" as the page writes it: "25.5 [18.9, 32.7]".
std::string as_written(const std::string& output) {
  double mean = 0, sd = 0, low = 0, high = 0;
  const auto at = output.find("resources delivered: mean ");
  if (at == std::string::npos) return "(no summary)";
  std::sscanf(output.c_str() + at, "resources delivered: mean %lf SD %lf 95%% CI [%lf, %lf]", &mean, &sd, &low, &high);
  char text[96];
  std::snprintf(text, sizeof text, "%.1f [%.1f, %.1f]", mean, low, high);
  return text;
}

TEST(MeasuredFigures, PublishedCpfaCOnClusteredAtFifteenMinutes) {
  const std::string page = measured_page();
  ASSERT_NE(page.find("forage evaluate CPFA_c -d clustered --trials 40 --set duration=900 --seed 7"), std::string::npos);
  const std::string figure = as_written(evaluate_summary("CPFA_c -d clustered --trials 40 --set duration=900 --seed 7"));
  EXPECT_NE(page.find(figure + " for the published CPFA_c"), std::string::npos)
      << "docs/measured.md should say CPFA_c delivers " << figure << " at 900 s";
}

TEST(MeasuredFigures, PublishedCpfaUOnUniformAtHalfAnHour) {
  const std::string page = measured_page();
  const std::string figure = as_written(evaluate_summary("CPFA_u -d uniform --trials 40 --set duration=1800 --seed 7"));
  EXPECT_NE(page.find(figure + " for the published CPFA_u"), std::string::npos)
      << "docs/measured.md should say CPFA_u delivers " << figure << " at 1800 s";
}

}  // namespace
}  // namespace forage
