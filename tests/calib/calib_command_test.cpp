// `tandem calib` wiring (apps/commands/calib_command.cpp): end to end on the
// real drive's static start and on simulated calibration logs written to disk,
// and the messages for bad arguments.
#include "commands/calib_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "../io/io_test_support.h"
#include "tandem/core/units.h"
#include "tandem/io/imu_reader.h"
#include "tandem/sim/calibration_logs.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
using units::degToRad;

using io::testing::TempDir;

const std::string kDrive = std::string(TANDEM_SOURCE_DIR) + "/data/drive_0708/imu.csv";

TEST(CalibCommand, AllanOnTheDriveStaticStartWritesTheReport) {
  const TempDir dir;
  CalibAllanOptions o;
  o.input.file = kDrive;
  o.input.format = "rates";
  o.input.out_dir = dir.file("out");
  o.to_s = 37.0;
  o.plot_script = std::string(TANDEM_SOURCE_DIR) + "/scripts/plot_allan.py";
  std::ostringstream out, err;
  ASSERT_EQ(calibAllanCommand(o, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("rate from the median interval"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("100 Hz"), std::string::npos);
  for (const char* name : {"allan.yaml", "allan_gyro.csv", "allan_accel.csv"}) {
    EXPECT_TRUE(fs::exists(dir.file("out/") + name)) << name;
  }
  // The plot is optional (matplotlib may be missing), and says so.
  EXPECT_TRUE(fs::exists(dir.file("out/allan.png")) ||
              out.str().find("no plot (the numbers are written)") != std::string::npos)
      << out.str();
  EXPECT_EQ(out.str().find("nan"), std::string::npos);
}

TEST(CalibCommand, TooShortAndMissingInputsAreClearErrors) {
  const TempDir dir;
  CalibAllanOptions o;
  o.input.file = kDrive;
  o.input.format = "rates";
  o.input.rate_hz = 100.0;
  o.input.out_dir = dir.file("out");
  o.to_s = 0.2;
  o.plot = false;
  std::ostringstream out, err;
  EXPECT_EQ(calibAllanCommand(o, out, err), 1);
  EXPECT_NE(err.str().find("too short for an Allan analysis"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(dir.file("out/allan.yaml")));
  o.input.file = dir.file("missing.csv");
  o.to_s.reset();
  std::ostringstream out2, err2;
  EXPECT_EQ(calibAllanCommand(o, out2, err2), 1);
  EXPECT_NE(err2.str().find("missing.csv"), std::string::npos) << err2.str();
  // A rates file read as increments: the reader's file:line message.
  o.input.file = kDrive;
  o.input.format = "increments";
  std::ostringstream out3, err3;
  EXPECT_EQ(calibAllanCommand(o, out3, err3), 1);
  EXPECT_NE(err3.str().find("imu.csv:"), std::string::npos) << err3.str();
}

TEST(CalibCommand, RateTableAndMultiPositionOnSimulatedLogs) {
  const TempDir dir;
  sim::RateTableLogOptions table;
  table.rates = {degToRad(20.0), degToRad(-20.0), degToRad(90.0), degToRad(-90.0)};
  table.common.rate_hz = 100.0;
  table.common.errors.model = imu::errorModelPreset(imu::ImuGrade::kAutomotive);
  ASSERT_TRUE(
      io::writeImuIncrements(dir.file("table.txt"), sim::rateTableLog(table).measured).ok());
  CalibRateTableOptions r;
  r.input.file = dir.file("table.txt");
  r.input.rate_hz = 100.0;
  r.input.out_dir = dir.file("out");
  r.rates = "20,-20,90,-90";
  r.lat_deg = 45.0;
  std::ostringstream out, err;
  ASSERT_EQ(calibRateTableCommand(r, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("z: scale"), std::string::npos) << out.str();
  EXPECT_TRUE(fs::exists(dir.file("out/rate_table.yaml")));
  r.rates = "20,-20,abc";
  std::ostringstream out2, err2;
  EXPECT_EQ(calibRateTableCommand(r, out2, err2), 1);
  EXPECT_NE(err2.str().find("--rates: item 3 \"abc\""), std::string::npos) << err2.str();
  r.rates = "20,-20";
  r.axis = "w";
  std::ostringstream out3, err3;
  EXPECT_EQ(calibRateTableCommand(r, out3, err3), 1);
  EXPECT_NE(err3.str().find("--axis"), std::string::npos);

  sim::MultiPositionLogOptions mp;
  mp.common.rate_hz = 100.0;
  mp.common.errors.model = imu::errorModelPreset(imu::ImuGrade::kAutomotive);
  ASSERT_TRUE(io::writeImuIncrements(dir.file("six.txt"), sim::multiPositionLog(mp).measured).ok());
  CalibMultiPositionOptions m;
  m.input.file = dir.file("six.txt");
  m.input.out_dir = dir.file("out");
  m.positions = "xup,xdown,yup,ydown,zup,zdown";
  m.lat_deg = 45.0;
  std::ostringstream out4, err4;
  ASSERT_EQ(calibMultiPositionCommand(m, out4, err4), 0) << err4.str();
  EXPECT_TRUE(fs::exists(dir.file("out/multi_position.yaml")));
  m.positions = "xup,xdown";
  std::ostringstream out5, err5;
  EXPECT_EQ(calibMultiPositionCommand(m, out5, err5), 1);
  EXPECT_NE(err5.str().find("2 positions given but 6 static segments detected"), std::string::npos)
      << err5.str();
}

}  // namespace
}  // namespace tandem::app
