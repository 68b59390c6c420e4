// The shared field splitter and number parsers (internal to io).
#include "../../src/io/text_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "tandem/io/text_writer.h"
#include "io_test_support.h"

namespace tandem::io::detail {
namespace {

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string_view> fields;
  splitFields(line, fields);
  return std::vector<std::string>(fields.begin(), fields.end());
}

TEST(SplitFields, WhitespaceAndCommasAreBothSeparators) {
  EXPECT_EQ(split("1 2\t3"), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(split("1,2,3"), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_EQ(split("  1 , 2 ,3  \r"), (std::vector<std::string>{"1", "2", "3"}));
  EXPECT_TRUE(split("").empty());
  EXPECT_TRUE(split("   ").empty());
}

TEST(SplitFields, EmptyCommaFieldsAreKeptNotSkipped) {
  EXPECT_EQ(split("1,,3"), (std::vector<std::string>{"1", "", "3"}));
  EXPECT_EQ(split(",2"), (std::vector<std::string>{"", "2"}));
  EXPECT_EQ(split("1,2,"), (std::vector<std::string>{"1", "2", ""}));
}

TEST(ParseTimeNs, DecimalTextIsExactInNanoseconds) {
  EXPECT_EQ(parseTimeNs("243261.8540"), std::optional<std::int64_t>(243261854000000LL));
  EXPECT_EQ(parseTimeNs("456300.005"), std::optional<std::int64_t>(456300005000000LL));
  EXPECT_EQ(parseTimeNs("0.000000001"), std::optional<std::int64_t>(1));
  EXPECT_EQ(parseTimeNs("-1.5"), std::optional<std::int64_t>(-1500000000LL));
  EXPECT_EQ(parseTimeNs("12"), std::optional<std::int64_t>(12000000000LL));
  EXPECT_EQ(parseTimeNs("1.0000000004"), std::optional<std::int64_t>(1000000000LL));  // rounds
  EXPECT_EQ(parseTimeNs("1.0000000005"), std::optional<std::int64_t>(1000000001LL));
  EXPECT_EQ(parseTimeNs("1.5e2"), std::optional<std::int64_t>(150000000000LL));  // via double
}

TEST(ParseTimeNs, RejectsNonNumbersAndNonFinite) {
  for (const char* bad : {"", "abc", "1.2.3", "nan", "inf", "12s", "-", "."}) {
    EXPECT_FALSE(parseTimeNs(bad).has_value()) << bad;
  }
}

TEST(ParseDouble, WholeFieldOnly) {
  EXPECT_DOUBLE_EQ(*parseDouble("-1.25e-3"), -1.25e-3);
  EXPECT_DOUBLE_EQ(*parseDouble("+2"), 2.0);
  EXPECT_TRUE(std::isnan(*parseDouble("nan")));
  EXPECT_FALSE(parseDouble("1.0x").has_value());
  EXPECT_FALSE(parseDouble("").has_value());
  EXPECT_TRUE(std::isinf(*parseDouble("1e999")));  // overflow: a value the callers reject as non-finite
  EXPECT_EQ(*parseDouble("1e-320"), 1e-320);  // denormal: a value, not an error
}

// The general path's reading of a row: the fields the splitter finds, the time and six finite numbers.
bool generalRow(std::string_view line, std::int64_t& t_ns, double* values) {
  std::vector<std::string_view> fields;
  splitFields(line, fields);
  if (fields.size() != 7) return false;
  const std::optional<std::int64_t> t = parseTimeNs(fields[0]);
  if (!t || parseFiniteColumns(fields, 1, 6, nullptr, values)) return false;
  t_ns = *t;
  return true;
}

TEST(ParseTimeAndFiniteNumbers, TakesOnlyRowsTheGeneralPathReadsTheSame) {
  const char* const lines[] = {
      "100000.005 6.188029667353392e-06 -2.6e-06 3.6e-06 0.000122 0.00016 -0.0485",
      "  1.5\t1 2 3 4 5 6  ", "1.5 1 2 3 4 5 6\r", "1 -0 0.0 1e300 -1e-300 4.9e-324 17",
      "1 1 2 3 4 5", "1 1 2 3 4 5 6 7", "1,1,2,3,4,5,6", "1 1 2 3 4 5 ,6", "1 +1 2 3 4 5 6",
      "1 nan 2 3 4 5 6", "1 inf 2 3 4 5 6", "1 1e999 2 3 4 5 6", "1 1x 2 3 4 5 6", "1 1e 2 3 4 5 6",
      "x 1 2 3 4 5 6", "# 1 2 3 4 5 6", "", "   ", "1e2 1 2 3 4 5 6", "1 .5 2. 3 4 5 6", "1 - 2 3 4 5 6"};
  for (const char* text : lines) {
    std::int64_t fast_t = 0, general_t = 0;
    double fast[6], general[6];
    if (!parseTimeAndFiniteNumbers(text, 6, fast_t, fast)) continue;  // the general path decides
    ASSERT_TRUE(generalRow(text, general_t, general)) << text;
    EXPECT_EQ(fast_t, general_t) << text;
    for (int k = 0; k < 6; ++k) EXPECT_EQ(std::memcmp(&fast[k], &general[k], sizeof(double)), 0) << text;
  }
  std::int64_t t = 0;
  double v[6];
  EXPECT_TRUE(parseTimeAndFiniteNumbers(lines[0], 6, t, v));  // the common row is taken
  EXPECT_EQ(t, 100000005000000LL);
  for (const char* rejected : {"1,1,2,3,4,5,6", "1 +1 2 3 4 5 6", "1 nan 2 3 4 5 6", "1 1 2 3 4 5 6 7", ""}) {
    EXPECT_FALSE(parseTimeAndFiniteNumbers(rejected, 6, t, v)) << rejected;
  }
}

TEST(FormatSeconds, TrimsToAtLeastThreeDecimals) {
  EXPECT_EQ(formatSeconds(Timestamp::fromNanoseconds(243261854000000LL)), "243261.854");
  EXPECT_EQ(formatSeconds(Timestamp::fromNanoseconds(1000000001LL)), "1.000000001");
  EXPECT_EQ(formatSeconds(Timestamp::fromNanoseconds(-500000000LL)), "-0.500");
}

TEST(ExactText, RoundTripsEveryDouble) {
  for (double value : {0.1, 1.0 / 3.0, -2.5e-17, 6.02214076e23, 5e-324, 243261.854}) {
    EXPECT_EQ(*parseDouble(exactText(value)), value);
  }
}

TEST(LineReader, HandlesCrlfBomAndMissingFinalNewline) {
  testing::TempDir dir;
  const std::string path = dir.write("lines.txt", "\xEF\xBB\xBF" "a\r\nb\n\nc");
  Result<LineReader> reader = LineReader::open(path);
  ASSERT_TRUE(reader.ok());
  std::string_view line;
  std::vector<std::string> lines;
  while (reader.value().next(line)) lines.emplace_back(line);
  EXPECT_EQ(lines, (std::vector<std::string>{"a", "b", "", "c"}));
  EXPECT_EQ(reader.value().lineNumber(), 4);
}

TEST(LineReader, SmallFileBlockGrowsForLongLinesAndAppendedData) {
  testing::TempDir dir;
  const std::string first(10000, 'x');
  const std::string path = dir.write("grows.txt", first + "\n");
  Result<LineReader> reader = LineReader::open(path);  // a block for the 10001 bytes
  ASSERT_TRUE(reader.ok());
  const std::string second(3 << 20, 'y');  // appended after open, longer than 1 MiB
  std::ofstream(path, std::ios::app | std::ios::binary) << second << "\nz";
  std::string_view line;
  std::vector<std::string> lines;
  while (reader.value().next(line)) lines.emplace_back(line);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], first);
  EXPECT_EQ(lines[1], second);
  EXPECT_EQ(lines[2], "z");
}

TEST(LineReader, MissingFileNamesThePath) {
  const Result<LineReader> reader = LineReader::open("/nonexistent/dir/imu.txt");
  EXPECT_ERROR_HAS(reader, "/nonexistent/dir/imu.txt", "cannot open");
}

}  // namespace
}  // namespace tandem::io::detail
