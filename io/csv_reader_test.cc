#include "io/csv_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace tagfleet::io {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(SplitCsvLineTest, PlainTrimmedAndQuotedFields) {
  std::vector<std::string> f;
  EXPECT_EQ(SplitCsvLine("a, b ,c", f), "");
  EXPECT_THAT(f, ElementsAre("a", "b", "c"));
  EXPECT_EQ(SplitCsvLine("\"x,y\", \"say \"\"hi\"\"\" ,", f), "");
  EXPECT_THAT(f, ElementsAre("x,y", "say \"hi\"", ""));
  EXPECT_EQ(SplitCsvLine("", f), "");
  EXPECT_THAT(f, ElementsAre(""));
}

TEST(SplitCsvLineTest, MalformedQuotes) {
  std::vector<std::string> f;
  EXPECT_THAT(SplitCsvLine("a,\"open", f), HasSubstr("field 2: unterminated quote"));
  EXPECT_THAT(SplitCsvLine("\"a\"b,c", f), HasSubstr("field 1: text after the closing quote"));
}

TEST(CsvReaderTest, FindsColumnsByNameIgnoringExtrasAndOrder) {
  const std::string text =
      "\xEF\xBB\xBF# exported log\r\n"
      "\r\n"
      "quality, y ,x,name\r\n"
      "good,2,1,first\r\n"
      "   \r\n"
      "# a comment\r\n"
      "bad,4,3,second";
  CsvReader reader(text, "f.csv");
  ASSERT_TRUE(reader.ReadHeader({"x", "y"}).ok());
  std::vector<std::pair<double, double>> rows;
  std::vector<int> lines;
  while (true) {
    StatusOr<bool> more = reader.NextRow();
    ASSERT_TRUE(more.ok()) << more.status().message();
    if (!*more) break;
    rows.emplace_back(*reader.FiniteDouble(0), *reader.FiniteDouble(1));
    lines.push_back(reader.line());
  }
  EXPECT_THAT(rows, ElementsAre(std::pair(1.0, 2.0), std::pair(3.0, 4.0)));
  EXPECT_THAT(lines, ElementsAre(4, 7));
}

TEST(CsvReaderTest, MissingAndDuplicateColumns) {
  CsvReader missing("a,b\n1,2\n", "f.csv");
  EXPECT_THAT(missing.ReadHeader({"a", "c"}).message(),
              HasSubstr("f.csv:1: field \"c\": missing column"));
  CsvReader twice("# c\na,b,a\n", "f.csv");
  EXPECT_THAT(twice.ReadHeader({"a"}).message(),
              HasSubstr("f.csv:2: field \"a\": column appears 2 times"));
  CsvReader empty("# only a comment\n", "f.csv");
  EXPECT_THAT(empty.ReadHeader({"a"}).message(), HasSubstr("missing header row"));
}

TEST(CsvReaderTest, RowsWithWrongFieldCount) {
  CsvReader short_row("a,b,c\n1,2\n", "f.csv");
  ASSERT_TRUE(short_row.ReadHeader({"a", "c"}).ok());
  EXPECT_THAT(short_row.NextRow().status().message(),
              HasSubstr("f.csv:2: field \"c\": missing value"));
  CsvReader long_row("a,b\n1,2,3\n", "f.csv");
  ASSERT_TRUE(long_row.ReadHeader({"a"}).ok());
  EXPECT_THAT(long_row.NextRow().status().message(),
              HasSubstr("f.csv:2: row has 3 fields but the header has 2"));
}

TEST(CsvReaderTest, NumberErrorsNameLineAndField) {
  CsvReader reader("t,x\n1,abc\n", "f.csv");
  ASSERT_TRUE(reader.ReadHeader({"t", "x"}).ok());
  ASSERT_TRUE(*reader.NextRow());
  EXPECT_TRUE(reader.FiniteDouble(0).ok());
  EXPECT_EQ(reader.FiniteDouble(1).status().message(),
            "f.csv:2: field \"x\": \"abc\" is not a number");
}

}  // namespace
}  // namespace tagfleet::io
