// Reading forage's own CSV files back: fields split at every comma with empty
// ones kept, comment and empty lines skipped.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/csv.hpp"

namespace forage {
namespace {

using Fields = std::vector<std::string>;

TEST(Csv, EveryCommaSplitsAndEmptyFieldsAreKept) {
  EXPECT_EQ(csv_fields("a,b,c"), (Fields{"a", "b", "c"}));
  EXPECT_EQ(csv_fields("a,,b,"), (Fields{"a", "", "b", ""}));  // a run without minutes ends in an empty field
  EXPECT_EQ(csv_fields(",x"), (Fields{"", "x"}));
  EXPECT_EQ(csv_fields(""), (Fields{""}));
  EXPECT_EQ(csv_fields("final generation rank 2"), (Fields{"final generation rank 2"}));
}

TEST(Csv, CommentAndEmptyLinesAreSkipped) {
  const std::string text = "# forage 0.1.0 commit abc\n# scenario: default\nstage,wall_seconds\n\nevolve,1.5\nexport,2";
  EXPECT_EQ(csv_lines(text), (Fields{"stage,wall_seconds", "evolve,1.5", "export,2"}));
  EXPECT_EQ(csv_lines("a,b\n"), (Fields{"a,b"}));
  EXPECT_TRUE(csv_lines("").empty());
  EXPECT_TRUE(csv_lines("# only a comment\n").empty());
  // A field may hold a '#' past the first character of its line.
  EXPECT_EQ(csv_lines("x,#1\n"), (Fields{"x,#1"}));
}

}  // namespace
}  // namespace forage
