#include "bench/csv.h"

#include "gtest/gtest.h"

namespace palletplan::bench {
namespace {

TEST(Csv, PlainFieldsStayAsTheyAre) {
  EXPECT_EQ(CsvField("rnd05"), "rnd05");
  EXPECT_EQ(CsvField(""), "");
}

TEST(Csv, FieldsWithCommasQuotesOrLineBreaksAreQuoted) {
  EXPECT_EQ(CsvField("a, b"), "\"a, b\"");
  EXPECT_EQ(CsvField("value \"UP\""), "\"value \"\"UP\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvField("cr\rlf"), "\"cr\rlf\"");
}

TEST(Csv, AnErrorLineHasThreeFields) {
  EXPECT_EQ(CsvErrorLine("saw-01", "INVALID_ARGUMENT: bins.count: must be >= 1, got 0"),
            "saw-01,ERROR,\"INVALID_ARGUMENT: bins.count: must be >= 1, got 0\"");
  EXPECT_EQ(CsvErrorLine("a,b", "x"), "\"a,b\",ERROR,x");
}

}  // namespace
}  // namespace palletplan::bench
