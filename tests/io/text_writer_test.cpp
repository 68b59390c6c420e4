// The writers' number formatting (internal to io): byte-identical to the text the writers have always
// produced (the previous formatter is kept here as the reference), through block flushes.
#include "tandem/io/text_writer.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <random>

#include "io_test_support.h"

namespace tandem::io::detail {
namespace {

// The fixed-point formatter of commit 54faf94 (its digits one per division instead of two).
std::string referenceFixed(double value, int decimals) {
  static constexpr double kPow10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9,
                                      1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16};
  if (decimals >= 0 && decimals <= 16 && std::isfinite(value) && std::abs(value) * kPow10[decimals] < 9e15) {
    const double scaled_value = value * kPow10[decimals];
    const long long scaled = static_cast<long long>(scaled_value < 0 ? scaled_value - 0.5 : scaled_value + 0.5);
    unsigned long long magnitude = static_cast<unsigned long long>(scaled < 0 ? -scaled : scaled);
    char text[32];
    char* p = text + sizeof(text);
    for (int i = 0; i < decimals; ++i) {
      *--p = static_cast<char>('0' + magnitude % 10);
      magnitude /= 10;
    }
    if (decimals > 0) *--p = '.';
    do {
      *--p = static_cast<char>('0' + magnitude % 10);
      magnitude /= 10;
    } while (magnitude > 0);
    if (scaled < 0) *--p = '-';
    return std::string(p, text + sizeof(text));
  }
  char text[64];
  const auto result = std::to_chars(text, text + sizeof(text), value, std::chars_format::fixed, decimals);
  if (result.ec != std::errc()) return exactText(value);
  return std::string(text, result.ptr);
}

TEST(AppendFixed, SameTextAsTheReferenceFormatterThroughBlockFlushes) {
  testing::TempDir dir;
  const std::string path = (dir.path() / "fixed.txt").string();
  std::vector<std::pair<double, int>> cases;
  const double edges[] = {0.0, -0.0, 0.5, -0.5, 1e-7, -1e-7, 4e-7, -6e-7, 9.999999, -9.9999995, 180.0,
                          -179.9999999999, 30.49999989585, 114.29999970881, 8.99e14, 9.1e14, 1e300,
                          -1e300, std::numeric_limits<double>::infinity(), std::nan(""), 123456789.123456789};
  for (const double v : edges) {
    for (int d = 0; d <= 17; ++d) cases.emplace_back(v, d);
  }
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> exponent(-12.0, 12.0);
  std::uniform_int_distribution<int> decimals(0, 16);
  for (int k = 0; k < 200000; ++k) {  // > 1 MiB of text: several block flushes
    const double v = std::pow(10.0, exponent(rng)) * (k % 2 ? -1.0 : 1.0);
    cases.emplace_back(v, decimals(rng));
  }
  std::string expected;
  {
    auto file = AtomicTextFile::open(path);
    ASSERT_TRUE(file);
    for (const auto& [v, d] : cases) {
      file.value().appendFixed(v, d);
      file.value().appendChar(' ');
      file.value().appendExact(v);
      file.value().endLine();
      expected += referenceFixed(v, d) + " " + exactText(v) + "\n";
    }
    ASSERT_TRUE(file.value().commit());
  }
  const std::string written = testing::readAll(path);
  ASSERT_EQ(written.size(), expected.size());
  EXPECT_TRUE(written == expected);
}

TEST(AtomicTextFile, LongAppendsAndSecondsRoundTrip) {
  testing::TempDir dir;
  const std::string path = (dir.path() / "long.txt").string();
  const std::string big(3 << 20, 'x');  // larger than a block: written as a block of its own
  auto file = AtomicTextFile::open(path);
  ASSERT_TRUE(file);
  file.value().append("head ");
  file.value().append(big);
  file.value().appendSeconds(Timestamp::fromNanoseconds(-100000200000000));
  file.value().appendChar(' ');
  file.value().appendInt(-42);
  file.value().endLine();
  ASSERT_TRUE(file.value().commit());
  EXPECT_EQ(testing::readAll(path), "head " + big + "-100000.200 -42\n");
}

}  // namespace
}  // namespace tandem::io::detail
