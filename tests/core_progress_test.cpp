// Progress on standard error: a bar's plain lines without a terminal, and the
// whole job's share and ETA that a long job (forage reproduce) adds to them.
#include <cstdlib>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "core/progress_bar.hpp"

namespace forage {
namespace {

TEST(DurationText, RoundsToWhatAReaderPlansWith) {
  EXPECT_EQ(duration_text(0.4), "0 s");
  EXPECT_EQ(duration_text(59.4), "59 s");
  EXPECT_EQ(duration_text(60), "1 min");
  EXPECT_EQ(duration_text(89), "1 min");
  EXPECT_EQ(duration_text(91), "2 min");
  EXPECT_EQ(duration_text(3599), "1 h 0 min");
  EXPECT_EQ(duration_text(42120), "11 h 42 min");
}

TEST(CountText, GroupsThousands) {
  EXPECT_EQ(count_text(0), "0");
  EXPECT_EQ(count_text(999), "999");
  EXPECT_EQ(count_text(1000), "1,000");
  EXPECT_EQ(count_text(493200), "493,200");
  EXPECT_EQ(count_text(1234567), "1,234,567");
  EXPECT_EQ(count_text(-1234), "-1,234");
  EXPECT_EQ(count_text(-123), "-123");
}

TEST(WholeProgress, CountsEveryBarsStepsAgainstItsEstimate) {
  EXPECT_EQ(WholeProgress::describe(), "") << "no whole job runs";
  {
    WholeProgress whole("study", "trials");
    whole.estimate(440600, 400000);
    EXPECT_EQ(WholeProgress::describe(), "study: 9% of 440,600 trials done, ETA once its first trials have run");
    {
      ProgressBar first("stage one", 100000);
      first.advance(60000);
    }
    ProgressBar second("stage two", 100000);
    second.advance(4000);
    // 400,000 left at the estimate, 64,000 run since: 336,000 left of 440,600.
    const std::string text = WholeProgress::describe();
    EXPECT_EQ(text.substr(0, text.find(" ETA")), "study: 23% of 440,600 trials done,") << text;
    EXPECT_TRUE(std::regex_search(text, std::regex("ETA [0-9]+ (s|min|h [0-9]+ min)$"))) << text;
    // A new estimate (a stage starts) counts from its own figures.
    whole.estimate(440600, 44060);
    EXPECT_NE(WholeProgress::describe().find("study: 90% of 440,600"), std::string::npos) << WholeProgress::describe();
    // More steps than estimated: nothing left, never a negative share.
    second.advance(50000);
    EXPECT_NE(WholeProgress::describe().find("study: 100% of 440,600 trials done, ETA 0 s"), std::string::npos)
        << WholeProgress::describe();
  }
  EXPECT_EQ(WholeProgress::describe(), "") << "the whole job ended";
}

TEST(WholeProgress, AJobWithNothingLeftSaysSoRatherThanAShareOfNothing) {
  WholeProgress whole("study", "trials");  // every stage finished before: no estimate is made
  EXPECT_EQ(WholeProgress::describe(), "study: nothing left to run");
}

TEST(WholeProgress, EndsEveryBarsLine) {
  ::setenv("FORAGE_PROGRESS_SECONDS", "0", 1);
  testing::internal::CaptureStderr();
  {
    WholeProgress whole("study", "trials");
    whole.estimate(10, 10);
    ProgressBar bar("stage", 5);
    bar.set_status("generation 1/2");
    bar.advance(5);
  }
  {
    ProgressBar alone("afterwards", 1);
    alone.advance();
  }
  const std::string lines = testing::internal::GetCapturedStderr();
  ::unsetenv("FORAGE_PROGRESS_SECONDS");
  EXPECT_NE(lines.find("stage: done, 5/5 in 0 s  generation 1/2  (study: 50% of 10 trials done, ETA "),
            std::string::npos)
      << lines;
  EXPECT_NE(lines.find("afterwards: done, 1/1 in 0 s  \n"), std::string::npos) << lines;
}

}  // namespace
}  // namespace forage
