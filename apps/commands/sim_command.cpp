#include "commands/sim_command.h"

#include <algorithm>
#include <ostream>

#include "commands/output_paths.h"
#include "commands/sim_calibration_command.h"
#include "tandem/core/rotation.h"
#include "tandem/core/units.h"
#include "tandem/config/calib_scenario_config.h"
#include "tandem/config/config.h"
#include "tandem/io/gnss_reader.h"
#include "tandem/io/imu_reader.h"
#include "tandem/config/scenario_config.h"
#include "tandem/io/trajectory_io.h"
#include "tandem/sim/simulator.h"

namespace tandem::app {
namespace {

Status writeTruth(const std::string& path, io::TrajectoryWriter::Format format,
                  const std::vector<NavState>& truth) {
  auto writer = io::TrajectoryWriter::open(path, format);
  if (!writer) return writer.error();
  for (const NavState& s : truth) writer.value().write(s);
  return writer.value().commit();
}

config::RunConfig runConfigFor(const sim::Scenario& scenario, const sim::SimOutput& output) {
  config::RunConfig c;
  c.imu.file = "imu.txt";
  c.imu.format = config::ImuConfig::Format::kIncrements;
  c.imu.rate_hz = scenario.imu_rate_hz;
  // The estimators assume what was injected (preset plus any YAML overrides).
  if (scenario.imu_errors) c.imu.noise = imu::noiseFromErrorModel(*scenario.imu_errors);
  if (scenario.gnss.enabled) {
    config::GnssConfig g;
    g.file = "gnss.txt";
    g.format = config::GnssConfig::Format::kI2nav;
    g.p_b_a_b = scenario.gnss.p_b_a_b;
    g.use_velocity = scenario.gnss.with_velocity;
    c.gnss = g;
  }
  const NavState& s0 = output.truth.front();
  c.initial.time_s = s0.t.seconds();
  c.initial.p_llh = s0.p_llh;
  c.initial.v_n = s0.v_eb_n;
  c.initial.rpy = eulerFromQuat(s0.q_n_b);
  return c;
}

}  // namespace

int simCommand(const SimOptions& options, std::ostream& out, std::ostream& err) {
  auto kind = config::loadScenarioKind(options.scenario_path);
  if (!kind) {
    err << "tandem sim: " << kind.error().message << "\n";
    return 1;
  }
  if (kind.value() != config::ScenarioKind::kDrive) return simCalibrationCommand(options, out, err);
  auto scenario = config::loadScenario(options.scenario_path);
  if (!scenario) {
    err << "tandem sim: " << scenario.error().message << "\n";
    return 1;
  }
  auto output = sim::simulate(scenario.value());
  if (!output) {
    err << "tandem sim: " << options.scenario_path << ": " << output.error().message << "\n";
    return 1;
  }
  const sim::SimOutput& o = output.value();
  const std::vector<std::string> inputs = {options.scenario_path};
  const auto path = [&](const std::string& name) { return outputPath(options.out_dir, name, inputs); };
  Status status = Ok{};
  auto imu_path = path("imu.txt");
  auto gnss_path = path("gnss.txt");
  auto nav_path = path("truth.nav");
  auto csv_path = path("truth.csv");
  auto cfg_path = path("config.yaml");
  for (const Result<std::string>* p : {&imu_path, &gnss_path, &nav_path, &csv_path, &cfg_path}) {
    if (!*p) {
      err << "tandem sim: " << p->error().message << "\n";
      return 1;
    }
  }
  status = io::writeImuIncrements(imu_path.value(), o.imu_measured);
  if (status && scenario.value().gnss.enabled) status = io::writeGnssI2nav(gnss_path.value(), o.gnss);
  if (status) status = writeTruth(nav_path.value(), io::TrajectoryWriter::Format::kI2navNav, o.truth);
  if (status) status = writeTruth(csv_path.value(), io::TrajectoryWriter::Format::kTandemCsv, o.truth);
  if (status) status = config::writeRunConfig(cfg_path.value(), runConfigFor(scenario.value(), o));
  if (!status) {
    err << "tandem sim: " << status.error().message << "\n";
    return 1;
  }
  const double duration = secondsBetween(o.truth.front().t, o.truth.back().t);
  out << "sim " << scenario.value().name << ": " << duration << " s, " << o.imu_measured.size()
      << " IMU samples, " << o.gnss.size() << " GNSS epochs -> " << options.out_dir
      << " (imu.txt gnss.txt truth.nav truth.csv config.yaml)\n";
  const double misalignment =
      std::max(o.errors.gyro_misalignment.cwiseAbs().maxCoeff(), o.errors.accel_misalignment.cwiseAbs().maxCoeff());
  if (misalignment > 0.0) {
    err << "tandem sim: warning: the IMU data has axis misalignment (up to " << misalignment * units::kRadToDeg
        << " deg), which the estimators do not model (docs/ekf.md#what-is-not-modelled): expect over-confident "
           "covariances, or set imu.gyro_misalignment_std_deg and imu.accel_misalignment_std_deg to 0\n";
  }
  return 0;
}

}  // namespace tandem::app
