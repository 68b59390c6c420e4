// Inputs found by the fuzz targets (tests/fuzz, docs/fuzzing.md) that crashed
// a reader or hit undefined behaviour; each must now be a file:line error.
#include <gtest/gtest.h>

#include "io_test_support.h"
#include "tandem/config/calib_io.h"
#include "tandem/config/config.h"
#include "tandem/io/gnss_reader.h"
#include "tandem/io/trajectory_io.h"

namespace tandem::io {
namespace {

using testing::TempDir;

// calib_report_fuzz: an empty allan.yaml, or one without a drift block, threw YAML::InvalidNode out of the reader (std::terminate).
TEST(FuzzFindings, AllanReportThatIsNotAMapIsAnError) {
  const TempDir dir;
  for (const char* text : {"", "42\n", "- 1\n- 2\n", "~\n", "source: imu.txt\n", "drift: 1\n"}) {
    EXPECT_ERROR_HAS(config::readAllanInstability(dir.write("allan.yaml", text)), "allan.yaml", "no drift block");
  }
}

// calib_report_fuzz: a drift block without one of the four keys threw YAML::InvalidNode.
TEST(FuzzFindings, AllanReportWithoutADriftKeyIsAnError) {
  const TempDir dir;
  const std::string path = dir.write("allan.yaml",
                                     "drift:\n"
                                     "  gyro_instability_deg_h: [1.25, 1.5, 0]\n"
                                     "  accel_rrw_m_s2_sqrt_s: [1.0e-05, 2.0e-05, 0.0]\n");
  EXPECT_ERROR_HAS(config::readAllanInstability(path), "allan.yaml:2:", "drift.accel_instability_mgal",
                   "expected a sequence of 3 numbers");
}

constexpr const char* kPosHeader =
    "%  GPST  latitude(deg) longitude(deg) height(m) Q ns sdn(m) sde(m) sdu(m) sdne(m) sdeu(m) sdun(m) "
    "age(s) ratio\n";
constexpr const char* kPosValues = " 40.1 -105.1 1601.4 1 21 0.01 0.01 0.01 0 0 0 0 0\n";

// gnss_rtklib_fuzz: a year far from the GPS era overflowed the 64-bit ns of the date (UB).
TEST(FuzzFindings, RtklibDateOutsideTheGpsEraIsAnError) {
  const TempDir dir;
  for (const char* date : {"1012/07/08", "1980/01/05", "2201/01/01", "2147483647/01/01"}) {
    const std::string text =
        std::string(kPosHeader) + date + " 19:34:18.499" + kPosValues + "2025/07/08 19:34:18.749" + kPosValues;
    EXPECT_ERROR_HAS(readRtklibPos(dir.write("gnss.pos", text)), "gnss.pos:2:", "expected the time as");
  }
}

// Same for a GPS week number: week * 604800 s in ns overflowed.
TEST(FuzzFindings, RtklibWeekBeyond64BitNanosecondsIsAnError) {
  const TempDir dir;
  const std::string text = std::string(kPosHeader) + "99999999 1000.0" + kPosValues;
  EXPECT_ERROR_HAS(readRtklibPos(dir.write("gnss.pos", text)), "gnss.pos:2:", "week seconds-of-week");
}

// gnss_rtklib_fuzz: ns = 2150000000 was converted to int (out of range: UB).
TEST(FuzzFindings, RtklibQAndNsBeyondIntAreAnError) {
  const TempDir dir;
  for (const char* q_ns : {"1 2150000000", "1e10 21", "1 1000"}) {
    const std::string text = std::string(kPosHeader) + "2025/07/08 19:34:18.499 40.1 -105.1 1601.4 " + q_ns +
                             " 0.01 0.01 0.01 0 0 0 0 0\n";
    EXPECT_ERROR_HAS(readRtklibPos(dir.write("gnss.pos", text)), "gnss.pos:2:", "expected integer Q and ns");
  }
}

// trajectory_nav_fuzz: a week 50000 after the first row's overflowed the row's time.
TEST(FuzzFindings, NavWeekJumpBeyond64BitNanosecondsIsAnError) {
  const TempDir dir;
  const std::string row = " 243258.5 40.1 -105.1 1601.4 0 0 0 0.5 -1.2 170\n";
  const std::string path = dir.write("ref.nav", "2374" + row + "52374" + row);
  EXPECT_ERROR_HAS(readI2navNav(path), "ref.nav:2:", "GPS week", "52374");
}

// A 10-digit time above 9.2e9 s overflowed the exact decimal path of the time parser.
TEST(FuzzFindings, TimeBeyond64BitNanosecondsIsAnError) {
  const TempDir dir;
  const std::string path = dir.write("gnss.txt", "9999999999.5 40.1 -105.1 1601.4 0.01 0.01 0.02\n");
  EXPECT_ERROR_HAS(readGnssI2nav(path), "gnss.txt:1:");
}

// A whole-number key beyond int was converted to int before its range check (UB): the ekf
// and smoother sections of a run config.
TEST(FuzzFindings, WholeNumberKeysBeyondIntAreAnError) {
  const TempDir dir;
  const std::string imu = "imu: {file: imu.txt, rate_hz: 100}\n";
  for (const char* value : {"1e20", "-1e20", "3e9"}) {
    EXPECT_ERROR_HAS(config::loadRunConfig(dir.write("ekf.yaml", imu + "ekf: {gate_reopen_after: " + value + "}\n")),
                     "ekf.yaml:2:", "gate_reopen_after");
    EXPECT_ERROR_HAS(config::loadRunConfig(dir.write("sm.yaml", imu + "smoother: {max_iterations: " + value + "}\n")),
                     "sm.yaml:2:", "max_iterations", "whole number");
  }
}

}  // namespace
}  // namespace tandem::io
