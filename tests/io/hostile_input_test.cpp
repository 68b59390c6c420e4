// The readers and writers under hostile input (issue 13): each test fails without its fix.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "io_test_support.h"
#include "tandem/core/units.h"
#include "tandem/config/config.h"
#include "tandem/io/gnss_reader.h"
#include "tandem/io/imu_reader.h"
#include "tandem/io/pending_files.h"
#include "tandem/io/table_writer.h"
#include "tandem/io/text_file.h"
#include "tandem/io/trajectory_io.h"

namespace tandem::io {
namespace {

namespace fs = std::filesystem;
using testing::readAll;
using testing::TempDir;

TEST(HostileInput, ADirectoryAsInputSaysSo) {
  const TempDir dir;
  fs::create_directories(dir.file("imu.csv"));
  const auto r = readImuRatesCsv(dir.file("imu.csv"), 100.0);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("is a directory, expected a text file"), std::string::npos) << r.error().message;
}

TEST(HostileInput, BinaryBytesAreShownEscapedNeverEchoedRaw) {
  const TempDir dir;
  const std::string path = dir.write("gnss.txt", std::string("1000 45 7 300 0.1 0.1 0.2\n1001 4\x01\x7f\xff 7 300 0.1 0.1 0.2\n"));
  const auto r = readGnssI2nav(path);
  ASSERT_FALSE(r.ok());
  const std::string& m = r.error().message;
  EXPECT_NE(m.find("gnss.txt:2:"), std::string::npos) << m;
  EXPECT_NE(m.find("'4\\x01\\x7F\\xFF'"), std::string::npos) << m;
  for (const char c : m) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte " << static_cast<int>(c) << " in " << m;
}

TEST(HostileInput, CarriageReturnOnlyLineEndsAreLines) {
  const TempDir dir;
  const std::string lf = dir.write("lf.txt", "1000 45 7 300 0.1 0.1 0.2\n1001 45 7 300 0.1 0.1 0.2\n");
  const std::string cr = dir.write("cr.txt", "1000 45 7 300 0.1 0.1 0.2\r1001 45 7 300 0.1 0.1 0.2\r");
  const auto a = readGnssI2nav(lf);
  const auto b = readGnssI2nav(cr);
  ASSERT_TRUE(a.ok()) << a.error().message;
  ASSERT_TRUE(b.ok()) << b.error().message;
  ASSERT_EQ(b.value().size(), 2u);
  EXPECT_EQ(b.value()[1].t, a.value()[1].t);
}

TEST(HostileInput, AnImpossibleImuValueIsRejectedAtItsLine) {
  const TempDir dir;
  const std::string path = dir.write("imu.csv",
                                     "t,gx,gy,gz,ax,ay,az\n0.00,0,0,0,0,0,-9.8\n0.01,1e20,0,0,0,0,-9.8\n");
  const auto r = readImuRatesCsv(path, 100.0);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("imu.csv:3: not a physical IMU value"), std::string::npos) << r.error().message;
  // A large but possible spike (above every gyro's range) is read: the plausibility check warns about it.
  const std::string spike = dir.write("spike.csv", "t,gx,gy,gz,ax,ay,az\n0.00,0,0,0,0,0,-9.8\n0.01,1000,0,0,0,0,-9.8\n");
  EXPECT_TRUE(readImuRatesCsv(spike, 100.0).ok());
}

TEST(HostileInput, PolarLatitudeAndOverflowingTimesAreConfigErrors) {
  const TempDir dir;
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {"initial: {lat_deg: 90, lon_deg: 0, h_m: 0}\n", "config.yaml:3: initial.lat_deg: expected a latitude in [-89.9, 89.9]"},
           {"initial: {lat_deg: -89.95, lon_deg: 0, h_m: 0}\n", "initial.lat_deg"},
           {"initial: {time_s: 1e20}\n", "config.yaml:3: initial.time_s: expected a time [s]"},
           {"end_time_s: -1e30\n", "config.yaml:3: end_time_s: expected a time [s]"},
       }) {
    const std::string path = dir.write("config.yaml", "imu: {file: imu.txt, rate_hz: 100}\n\n" + text);
    const auto r = config::loadRunConfig(path);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.error().message.find(expected), std::string::npos) << r.error().message;
  }
}

TEST(HostileInput, AnExistingTemporaryIsNeverReplaced) {
  const TempDir dir;
  const std::string path = dir.file("out.txt");
  dir.write("out.txt.tmp", "a user's file");
  ASSERT_TRUE(writeTextFile(path, "result\n").ok());
  EXPECT_EQ(readAll(path), "result\n");
  EXPECT_EQ(readAll(dir.file("out.txt.tmp")), "a user's file");
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 2u) << "the other temporary is gone after the commit";
}

// What a signal handler calls: every temporary being written disappears; final names stay untouched.
TEST(HostileInput, PendingTemporariesAreRemovedOnRequest) {
  const TempDir dir;
  const std::string done = dir.file("done.csv");
  ASSERT_TRUE(writeTextFile(done, "complete\n").ok());
  const std::size_t before = pendingTemporaryCount();
  {
    auto writer = TableWriter::open(dir.file("table.csv"), {"time_s", "x"});
    ASSERT_TRUE(writer.ok());
    writer.value().write({1.0, 2.0});
    EXPECT_TRUE(fs::exists(dir.file("table.csv.tmp")));
    EXPECT_EQ(pendingTemporaryCount(), before + 1);
    removePendingTemporaries();
    EXPECT_FALSE(fs::exists(dir.file("table.csv.tmp")));
  }
  EXPECT_EQ(pendingTemporaryCount(), before);
  EXPECT_FALSE(fs::exists(dir.file("table.csv")));
  EXPECT_EQ(readAll(done), "complete\n");
}

TEST(HostileInput, TimeColumnsAreDecimalSeconds) {
  const TempDir dir;
  auto writer = TableWriter::open(dir.file("t.csv"), {"time_s", "t0_s", "nis"});
  ASSERT_TRUE(writer.ok());
  writer.value().write({1e5, 100000.20000000001, 1e5});
  ASSERT_TRUE(writer.value().commit().ok());
  EXPECT_EQ(readAll(dir.file("t.csv")), "time_s,t0_s,nis\n100000.000,100000.200,1e+05\n");
}

TEST(HostileInput, LongitudeIsWrittenWrappedAtTheAntimeridian) {
  const TempDir dir;
  auto writer = TrajectoryWriter::open(dir.file("t.csv"), TrajectoryWriter::Format::kTandemCsv);
  ASSERT_TRUE(writer.ok());
  NavState s;
  s.p_llh = Eigen::Vector3d(0.5, (180.5) * units::kDegToRad, 10.0);
  writer.value().write(s);
  s.t = s.t.plusSeconds(1.0);
  s.p_llh.y() = -181.0 * units::kDegToRad;
  writer.value().write(s);
  ASSERT_TRUE(writer.value().commit().ok());
  const auto back = readTandemCsv(dir.file("t.csv"));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_NEAR(back.value().rows[0].state.p_llh.y() * units::kRadToDeg, -179.5, 1e-9);
  EXPECT_NEAR(back.value().rows[1].state.p_llh.y() * units::kRadToDeg, 179.0, 1e-9);
}

}  // namespace
}  // namespace tandem::io
