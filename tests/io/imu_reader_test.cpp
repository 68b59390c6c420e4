#include "tandem/io/imu_reader.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io_test_support.h"

namespace tandem::io {
namespace {

using testing::TempDir;

TEST(ReadImuIncrements, ReadsWhitespaceAndCommaRowsWithExtraColumns) {
  TempDir dir;
  const std::string path = dir.write("imu.txt",
                                     "# i2Nav increments\n"
                                     "100.000 1e-5 2e-5 3e-5 0.001 0.002 -0.049 7.5\n"
                                     "100.005,1e-5,2e-5,3e-5,0.001,0.002,-0.049,7.5\n"
                                     "\n"
                                     "100.010 1e-5 2e-5 3e-5 0.001 0.002 -0.049 7.5\n");
  ReadReport report;
  Result<imu::ImuLog> log = readImuIncrements(path, 200.0, &report);
  ASSERT_TRUE(log.ok()) << log.error().message;
  ASSERT_EQ(log.value().size(), 3u);
  EXPECT_EQ(report.rows, 3u);
  EXPECT_EQ(report.comment_lines, 1u);
  EXPECT_EQ(report.gaps, 0u);
  const imu::ImuSample& s = log.value()[1];
  EXPECT_EQ(s.t.ns(), 100005000000LL);
  EXPECT_DOUBLE_EQ(s.dt, 0.005);
  EXPECT_DOUBLE_EQ(s.dtheta_b.y(), 2e-5);
  EXPECT_DOUBLE_EQ(s.dv_b.z(), -0.049);
  EXPECT_DOUBLE_EQ(log.value()[0].dt, 1.0 / 200.0);  // first row: the nominal period
}

TEST(ReadImuIncrements, GapsAreCountedAndNotedNotErrors) {
  TempDir dir;
  const std::string path = dir.write("gap.txt",
                                     "1.000 0 0 0 0 0 0\n"
                                     "1.005 0 0 0 0 0 0\n"
                                     "1.025 0 0 0 0 0 0\n"
                                     "1.030 0 0 0 0 0 0\n");
  ReadReport report;
  Result<imu::ImuLog> log = readImuIncrements(path, 200.0, &report);
  ASSERT_TRUE(log.ok()) << log.error().message;
  EXPECT_EQ(report.gaps, 1u);
  ASSERT_EQ(report.notes.size(), 1u);
  EXPECT_NE(report.notes[0].find("gap.txt:3"), std::string::npos) << report.notes[0];
  EXPECT_NEAR(log.value()[2].dt, 0.020, 1e-12);
}

struct BadCase {
  const char* name;
  const char* content;
  std::vector<const char*> expected;  // substrings of the message (file name added by the test)
};

class ImuIncrementsBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(ImuIncrementsBadInput, FailsWithFileLineAndExpectation) {
  TempDir dir;
  const BadCase& c = GetParam();
  const std::string path = dir.write("bad_imu.txt", c.content);
  const Result<imu::ImuLog> log = readImuIncrements(path, 200.0);
  ASSERT_FALSE(log.ok()) << c.name;
  EXPECT_NE(log.error().message.find("bad_imu.txt"), std::string::npos) << log.error().message;
  for (const char* part : c.expected) {
    EXPECT_NE(log.error().message.find(part), std::string::npos)
        << c.name << ": '" << log.error().message << "' lacks '" << part << "'";
  }
}

INSTANTIATE_TEST_SUITE_P(
    FailureModes, ImuIncrementsBadInput,
    ::testing::Values(
        BadCase{"nan", "1.000 0 0 0 0 0 0\n1.005 0 nan 0 0 0 0\n", {":2:", "finite number", "column 3", "'nan'"}},
        BadCase{"inf", "1.000 0 0 0 0 0 inf\n", {":1:", "finite number", "column 7"}},
        BadCase{"too_few", "1.000 0 0 0 0 0\n", {":1:", "at least 7 columns", "found 6"}},
        BadCase{"inconsistent", "1.000 0 0 0 0 0 0 0\n1.005 0 0 0 0 0 0\n",
                {":2:", "expected 8 columns (as on line 1)", "found 7"}},
        BadCase{"unparsable", "1.000 0 0 0 0 0 0\n1.005 0 0 0 0x 0 0\n", {":2:", "column 5", "'0x'"}},
        BadCase{"empty_field", "1.000,0,0,,0,0,0\n", {":1:", "column 4", "empty field"}},
        BadCase{"bad_time", "abc 0 0 0 0 0 0\n", {":1:", "time", "column 1", "'abc'"}},
        BadCase{"duplicate", "1.000 0 0 0 0 0 0\n1.005 0 0 0 0 0 0\n1.005 0 0 0 0 0 0\n",
                {":3:", "expected the time to increase", "duplicate", "line 2"}},
        BadCase{"backwards", "1.000 0 0 0 0 0 0\n0.995 0 0 0 0 0 0\n", {":2:", "backwards"}},
        BadCase{"empty_file", "", {"no data rows"}},
        BadCase{"only_comments", "# nothing\n\n", {"no data rows"}}));

TEST(ReadImuIncrements, MissingFileAndBadRate) {
  EXPECT_ERROR_HAS(readImuIncrements("/nonexistent/imu.txt", 200.0), "/nonexistent/imu.txt", "cannot open");
  TempDir dir;
  const std::string path = dir.write("imu.txt", "1 0 0 0 0 0 0\n");
  EXPECT_ERROR_HAS(readImuIncrements(path, 0.0), "imu.txt", "positive nominal IMU rate");
}

TEST(ReadImuRatesCsv, ReadsHeaderAndRows) {
  TempDir dir;
  const std::string path = dir.write("rates.csv",
                                     "t,gx,gy,gz,ax,ay,az\n"
                                     "10.00,0.1,0.2,0.3,1,2,9.8\n"
                                     "10.01,0.1,0.2,0.3,1,2,9.8\n");
  ReadReport report;
  Result<std::vector<imu::ImuRateSample>> rates = readImuRatesCsv(path, 100.0, &report);
  ASSERT_TRUE(rates.ok()) << rates.error().message;
  ASSERT_EQ(rates.value().size(), 2u);
  EXPECT_EQ(report.comment_lines, 1u);
  EXPECT_EQ(rates.value()[1].t.ns(), 10010000000LL);
  EXPECT_DOUBLE_EQ(rates.value()[1].w_ib.z(), 0.3);
  EXPECT_DOUBLE_EQ(rates.value()[1].f_ib.z(), 9.8);
}

TEST(ReadImuRatesCsv, BadRowsFailWithLine) {
  TempDir dir;
  EXPECT_ERROR_HAS(readImuRatesCsv(dir.write("r1.csv", "h\n1,0,0,0,0,0,0\n1,0,0,0,0,0,0\n"), 100.0),
                   "r1.csv:3:", "duplicate");
  EXPECT_ERROR_HAS(readImuRatesCsv(dir.write("r2.csv", "h\n1,0,0,0,0,0\n"), 100.0), "r2.csv:2:",
                   "at least 7 columns");
  EXPECT_ERROR_HAS(readImuRatesCsv(dir.write("r3.csv", "h\n1,0,0,0,0,0,-inf\n"), 100.0), "r3.csv:2:",
                   "finite number", "accel_z");
  EXPECT_ERROR_HAS(readImuRatesCsv(dir.write("r4.csv", "t,gx,gy,gz,ax,ay,az\n"), 100.0), "r4.csv",
                   "no data rows");
}

TEST(ReadImuRatesCsv, HeaderlessFileIsReadWithANote) {
  TempDir dir;
  ReadReport report;
  const auto rates = readImuRatesCsv(dir.write("r.csv", "1,0,0,0,0,0,0\n1.01,0,0,0,0,0,0\n"), 100.0, &report);
  ASSERT_TRUE(rates.ok()) << rates.error().message;
  EXPECT_EQ(rates.value().size(), 2u);
  ASSERT_EQ(report.notes.size(), 1u);
  EXPECT_NE(report.notes[0].find("no header"), std::string::npos);
}

TEST(ReadImuRatesCsv, RealDrive0708Log) {
  ReadReport report;
  const auto rates = readImuRatesCsv(testing::dataPath("data/drive_0708/imu.csv"), 100.0, &report);
  ASSERT_TRUE(rates.ok()) << rates.error().message;
  ASSERT_EQ(rates.value().size(), 54858u);
  EXPECT_EQ(report.rows, 54858u);
  EXPECT_EQ(report.comment_lines, 1u);
  EXPECT_EQ(report.gaps, 0u);  // intervals 8.0 .. 11.1 ms at a nominal 10 ms
  EXPECT_EQ(rates.value().front().t.ns(), 243261854000000LL);
  EXPECT_EQ(rates.value().back().t.ns(), 243810585000000LL);
  EXPECT_DOUBLE_EQ(rates.value().front().w_ib.x(), -0.0062657);
  EXPECT_DOUBLE_EQ(rates.value().front().f_ib.z(), 9.659550);
}

imu::ImuLog syntheticLog(std::size_t n, double rate_hz) {
  imu::ImuLog log(n);
  const std::int64_t period_ns = std::llround(1e9 / rate_hz);
  for (std::size_t k = 0; k < n; ++k) {
    imu::ImuSample& s = log[k];
    s.t = Timestamp::fromNanoseconds(456300000000000LL + static_cast<std::int64_t>(k + 1) * period_ns);
    s.dt = 1.0 / rate_hz;
    const double x = static_cast<double>(k);
    s.dtheta_b = Eigen::Vector3d(1e-5 * std::sin(x), -3.3e-6 * std::cos(0.1 * x), 1.0 / (x + 3.0));
    s.dv_b = Eigen::Vector3d(0.01 * std::sin(0.2 * x), 1e-3 / 3.0, -0.049033 + 1e-7 * x);
  }
  return log;
}

TEST(WriteImuIncrements, RoundTripIsExact) {
  TempDir dir;
  const imu::ImuLog log = syntheticLog(1000, 200.0);
  const std::string path = dir.file("out.txt");
  ASSERT_TRUE(writeImuIncrements(path, log).ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const Result<imu::ImuLog> back = readImuIncrements(path, 200.0);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back.value().size(), log.size());
  for (std::size_t k = 0; k < log.size(); ++k) {
    EXPECT_EQ(back.value()[k].t, log[k].t);
    EXPECT_EQ(back.value()[k].dtheta_b, log[k].dtheta_b) << k;
    EXPECT_EQ(back.value()[k].dv_b, log[k].dv_b) << k;
    EXPECT_DOUBLE_EQ(back.value()[k].dt, log[k].dt);
  }
}

TEST(WriteImuIncrements, UnwritableTargetIsAnErrorAndLeavesNothing) {
  EXPECT_ERROR_HAS(writeImuIncrements("/nonexistent/dir/imu.txt", syntheticLog(3, 200.0)),
                   "/nonexistent/dir/imu.txt", "cannot open for writing");
}

// A 1-hour 200 Hz log (720 000 rows): write and read it back, timed. The
// bounds are loose (a shared CI machine); the measured times are printed.
TEST(ImuIncrementsSpeed, OneHourAt200HzReadsWellUnderASecond) {
  TempDir dir;
  const imu::ImuLog log = syntheticLog(720000, 200.0);
  const std::string path = dir.file("hour.txt");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(writeImuIncrements(path, log).ok());
  const auto t1 = std::chrono::steady_clock::now();
  const Result<imu::ImuLog> back = readImuIncrements(path, 200.0);
  const auto t2 = std::chrono::steady_clock::now();
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back.value().size(), 720000u);
  const double write_s = std::chrono::duration<double>(t1 - t0).count();
  const double read_s = std::chrono::duration<double>(t2 - t1).count();
  std::printf("[ bench    ] 720000-row IMU increments (%.1f MB): write %.3f s, read %.3f s\n",
              static_cast<double>(std::filesystem::file_size(path)) / 1e6, write_s, read_s);
  EXPECT_LT(read_s, 3.0);
  EXPECT_LT(write_s, 3.0);
}

}  // namespace
}  // namespace tandem::io

namespace tandem::io {
namespace {

// A large log (beyond the size from which a second thread reads the last half) reads the same rows,
// values, line numbers, notes and errors as line by line: the rows are made here, and every error's
// line is known.
class LargeImuLog : public ::testing::Test {
 protected:
  static constexpr int kRows = 60000;  // ~7 MB of text
  std::string text(const std::string& eol = "\n", int bad_line = 0, const std::string& bad = "") {
    std::string out = "# header" + eol;
    char row[256];
    for (int i = 0; i < kRows; ++i) {
      const int line = i + 2;
      if (line == bad_line) {
        out += bad + eol;
        continue;
      }
      const double t = 1000.0 + 0.005 * i + (i >= 50000 ? 0.5 : 0.0);  // one gap in the tail
      std::snprintf(row, sizeof row, "%.3f %.17g %.17g %.17g %.17g %.17g %.17g", t, value(i, 0), value(i, 1),
                    value(i, 2), value(i, 3), value(i, 4), value(i, 5));
      out += row + eol;
    }
    return out;
  }
  static double value(int i, int k) { return std::sin(0.37 * i + k) * std::pow(10.0, -k - 3) + 1e-9 * i; }
  TempDir dir_;
};

TEST_F(LargeImuLog, ReadsEveryRowAsWritten) {
  for (const std::string eol : {"\n", "\r\n"}) {
    std::string content = text(eol);
    if (eol == "\n") content.pop_back();  // and no final newline
    const std::string path = dir_.write("imu.txt", content);
    ReadReport report;
    Result<imu::ImuLog> log = readImuIncrements(path, 200.0, &report);
    ASSERT_TRUE(log.ok()) << log.error().message;
    ASSERT_EQ(log.value().size(), static_cast<std::size_t>(kRows));
    EXPECT_EQ(report.rows, static_cast<std::size_t>(kRows));
    EXPECT_EQ(report.comment_lines, 1u);
    ASSERT_EQ(report.gaps, 1u);
    ASSERT_FALSE(report.notes.empty());
    EXPECT_NE(report.notes.front().find("imu.txt:50002"), std::string::npos) << report.notes.front();
    for (int i = 0; i < kRows; ++i) {
      const imu::ImuSample& s = log.value()[static_cast<std::size_t>(i)];
      ASSERT_EQ(s.t.ns(), 1'000'000'000'000LL + 5'000'000LL * i + (i >= 50000 ? 500'000'000LL : 0)) << i;
      ASSERT_EQ(s.dtheta_b.x(), value(i, 0)) << i;
      ASSERT_EQ(s.dv_b.z(), value(i, 5)) << i;
      if (i > 0) {
        ASSERT_EQ(s.dt, secondsBetween(log.value()[static_cast<std::size_t>(i - 1)].t, s.t)) << i;
      }
    }
  }
}

TEST_F(LargeImuLog, ErrorsInTheTailNameTheirLine) {
  const struct {
    int line;
    std::string bad, expected;
  } cases[] = {
      {50123, "1250.0 1 2 3 x 5 6", "imu.txt:50123: expected a finite number in column 5"},
      {45001, "1000.0 1e-5 1e-5 1e-5 1e-3 1e-3 1e-3", "imu.txt:45001:"},  // time goes back
      {55555, "1500.0 1 2 3 4 5 6 7", "imu.txt:55555: expected 7 columns (as on line 2), found 8"},
      {58000, "1600.0 1e9 2 3 4 5 6", "imu.txt:58000: not a physical IMU value"},
  };
  for (const auto& c : cases) {
    const std::string path = dir_.write("imu.txt", text("\n", c.line, c.bad));
    Result<imu::ImuLog> log = readImuIncrements(path, 200.0, nullptr);
    ASSERT_FALSE(log.ok()) << c.line;
    EXPECT_NE(log.error().message.find(c.expected), std::string::npos) << log.error().message;
  }
  // A comment and a blank line in the tail are skipped and counted as at the start.
  std::string content = text("\n", 52000, "# a note");
  content.insert(content.rfind('\n', content.size() - 100) + 1, "\n");
  content.insert(content.rfind('\n', content.size() - 1500) + 1, "  \t\n");
  const std::string path = dir_.write("imu.txt", content);
  ReadReport report;
  Result<imu::ImuLog> log = readImuIncrements(path, 200.0, &report);
  ASSERT_TRUE(log.ok()) << log.error().message;
  EXPECT_EQ(report.rows, static_cast<std::size_t>(kRows - 1));
  EXPECT_EQ(report.comment_lines, 2u);
}

}  // namespace
}  // namespace tandem::io
