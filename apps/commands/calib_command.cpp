#include "commands/calib_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <ostream>

#include "commands/output_paths.h"
#include "commands/python_script.h"
#include "tandem/calib/allan_fit.h"
#include "tandem/calib/multi_position.h"
#include "tandem/calib/rate_table.h"
#include "tandem/calib/segments.h"
#include "tandem/core/units.h"
#include "tandem/imu/imu_conversion.h"
#include "tandem/config/calib_io.h"
#include "tandem/io/imu_reader.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
namespace u = units;
constexpr double kProvisionalRateHz = 200.0;
constexpr std::int64_t kMinAllanSamples = 100;

struct Loaded {
  imu::ImuLog log;                        // increments (rates converted by the trapezoid)
  std::vector<imu::ImuRateSample> rates;  // the rate samples when format = rates
  double rate_hz = 0.0;
  bool rate_from_data = false;
  io::ReadReport report;
};

Result<Loaded> loadOnce(const CalibInput& in, double rate_hz) {
  Loaded out;
  out.rate_hz = rate_hz;
  if (in.format == "rates") {
    auto rates = io::readImuRatesCsv(in.file, rate_hz, &out.report);
    if (!rates) return rates.error();
    out.rates = std::move(rates.value());
    if (out.rates.size() >= 2) out.log = imu::incrementsFromRates(out.rates);
  } else if (in.format == "increments") {
    auto log = io::readImuIncrements(in.file, rate_hz, &out.report);
    if (!log) return log.error();
    out.log = std::move(log.value());
  } else {
    return Error{"--format: expected increments or rates, found \"" + in.format + "\""};
  }
  if (out.log.size() < 2) return fileError(in.file, 0, "fewer than two IMU samples");
  return out;
}

// Reads the log; without --rate-hz, the nominal rate is 1 / median interval.
Result<Loaded> load(const CalibInput& in) {
  if (in.rate_hz) return loadOnce(in, *in.rate_hz);
  auto first = loadOnce(in, kProvisionalRateHz);
  if (!first) return first;
  const double median = in.format == "rates" ? imu::medianSampleInterval(first.value().rates)
                                             : imu::medianSampleInterval(first.value().log);
  if (!(median > 0.0)) return fileError(in.file, 0, "cannot find the sampling interval");
  const double rate = 1.0 / median;
  if (std::abs(rate - kProvisionalRateHz) <= 0.01 * kProvisionalRateHz) {
    first.value().rate_from_data = true;
    return first;
  }
  auto again = loadOnce(in, rate);
  if (again) again.value().rate_from_data = true;
  return again;
}

void printReport(const Loaded& l, const CalibInput& in, std::ostream& out) {
  out << in.file << ": " << l.log.size() << " samples at " << l.rate_hz << " Hz"
      << (l.rate_from_data ? " (rate from the median interval)" : "");
  if (l.report.gaps > 0) out << ", " << l.report.gaps << " gaps";
  out << "\n";
}

config::CalibSource sourceOf(const CalibInput& in, const Loaded& l, std::optional<double> lat,
                         double h) {
  config::CalibSource s;
  s.file = in.file;
  s.format = in.format;
  s.rate_hz = l.rate_hz;
  s.log_start = calib::logStart(l.log);
  s.lat = lat;
  s.h = h;
  return s;
}

std::string fmt(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", value);
  return text;
}

std::string findPlotScript(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const char* rel : {"../../scripts/plot_allan.py", "../scripts/plot_allan.py",
                          "../share/tandem/plot_allan.py", "scripts/plot_allan.py"}) {
    const fs::path p = (ec ? fs::path(rel) : exe_dir / rel).lexically_normal();
    if (fs::exists(p)) return p.string();
  }
  return "";
}

// Runs the plot script; a message when it could not plot.
std::optional<std::string> plot(const std::string& script, const std::string& dir) {
  if (script.empty()) return "scripts/plot_allan.py not found (give --plot-script)";
  const ScriptRun run = runPythonScript(script, {dir});
  if (run.ok()) return std::nullopt;
  return run.message;
}

void selectWindow(Loaded& l, std::optional<double> from_s, std::optional<double> to_s) {
  if (!from_s && !to_s) return;
  const Timestamp start = calib::logStart(l.log);
  const Timestamp t0 = start.plusSeconds(from_s.value_or(0.0));
  const Timestamp t1 = to_s ? start.plusSeconds(*to_s) : l.log.back().t;
  const auto outside = [&](const auto& s) { return s.t <= t0 || s.t > t1; };
  l.log.erase(std::remove_if(l.log.begin(), l.log.end(), outside), l.log.end());
  const auto outside_rate = [&](const auto& s) { return s.t < t0 || s.t > t1; };
  l.rates.erase(std::remove_if(l.rates.begin(), l.rates.end(), outside_rate), l.rates.end());
}

}  // namespace

int calibAllanCommand(const CalibAllanOptions& o, std::ostream& out, std::ostream& err) {
  auto loaded = load(o.input);
  if (!loaded) {
    err << "tandem calib allan: " << loaded.error().message << "\n";
    return 1;
  }
  Loaded& l = loaded.value();
  selectWindow(l, o.from_s, o.to_s);
  printReport(l, o.input, out);
  const calib::AllanCurves curves =
      o.input.format == "rates" ? calib::allanDeviation(l.rates) : calib::allanDeviation(l.log);
  if (curves.samples < kMinAllanSamples || curves.points.size() < 9) {
    err << "tandem calib allan: " << o.input.file
        << ": too short for an Allan analysis: " << curves.samples << " samples over "
        << fmt(curves.duration) << " s (at least " << kMinAllanSamples
        << " samples, and tau up to a quarter of the log over two octaves)\n";
    return 1;
  }
  const calib::ImuAllanFit fit = calib::fitAllan(curves);
  auto yaml = outputPath(o.input.out_dir, "allan.yaml", {o.input.file});
  if (!yaml) {
    err << "tandem calib allan: " << yaml.error().message << "\n";
    return 1;
  }
  if (Status s = config::writeAllanReport(o.input.out_dir, sourceOf(o.input, l, std::nullopt, 0.0),
                                      curves, fit);
      !s) {
    err << "tandem calib allan: " << s.error().message << "\n";
    return 1;
  }
  const auto mark = [](const calib::TermFit& t) {
    return t.status == calib::FitStatus::kFit ? "" : "<";
  };
  out << "tau " << fmt(curves.points.front().tau) << "-" << fmt(curves.points.back().tau)
      << " s ('<' = upper bound)\n";
  for (int a = 0; a < 3; ++a) {
    const calib::AxisAllanFit& g = fit.gyro[a];
    const calib::AxisAllanFit& f = fit.accel[a];
    out << "  "
        << "xyz"[a] << ": ARW " << mark(g.white)
        << fmt(g.white.value / u::kDegPerSqrtHourToRadPerSqrtSec) << " deg/sqrt(h), BI "
        << mark(g.bias_instability) << fmt(g.bias_instability.value / u::kDegPerHourToRadPerSec)
        << " deg/h, RRW " << mark(g.random_walk)
        << fmt(g.random_walk.value * u::kSqrtSecondsPerHour / u::kDegPerHourToRadPerSec)
        << " deg/h/sqrt(h) | VRW " << mark(f.white)
        << fmt(f.white.value / u::kMPerSecPerSqrtHourToMPerSecPerSqrtSec) << " m/s/sqrt(h), BI "
        << mark(f.bias_instability) << fmt(f.bias_instability.value / u::kMilliGalToMPerSec2)
        << " mGal, RW " << mark(f.random_walk) << fmt(f.random_walk.value) << " m/s^2/sqrt(s)\n";
  }
  out << "-> " << o.input.out_dir << " (allan.yaml allan_gyro.csv allan_accel.csv)\n";
  if (o.plot) {
    if (auto why = plot(findPlotScript(o.plot_script), o.input.out_dir)) {
      out << "no plot (the numbers are written): " << *why << "\n";
    } else {
      out << "plot: " << (fs::path(o.input.out_dir) / "allan.png").string() << "\n";
    }
  }
  return 0;
}

int calibRateTableCommand(const CalibRateTableOptions& o, std::ostream& out, std::ostream& err) {
  const auto fail = [&](const std::string& what) {
    err << "tandem calib rate-table: " << what << "\n";
    return 1;
  };
  auto spec = calib::parseRateSpec(o.rates);
  if (!spec) return fail(spec.error().message);
  calib::RateTableOptions options;
  options.axes.clear();
  for (std::string::size_type b = 0; b <= o.axis.size();) {
    const auto e = std::min(o.axis.find(',', b), o.axis.size());
    const auto axis = calib::axisFromName(o.axis.substr(b, e - b));
    if (!axis) return fail("--axis: expected x, y, z or a list of them, found \"" + o.axis + "\"");
    options.axes.push_back(*axis);
    b = e + 1;
  }
  if (o.table_axis != "down" && o.table_axis != "up") {
    return fail("--table-axis: expected down or up, found \"" + o.table_axis + "\"");
  }
  options.direction =
      o.table_axis == "up" ? calib::TableAxisDirection::kUp : calib::TableAxisDirection::kDown;
  if (o.lat_deg) options.lat = *o.lat_deg * u::kDegToRad;
  options.settle_s = o.settle_s;
  auto loaded = load(o.input);
  if (!loaded) return fail(loaded.error().message);
  printReport(loaded.value(), o.input, out);
  auto result = calib::calibrateRateTable(loaded.value().log, spec.value(), options);
  if (!result) return fail(o.input.file + ": " + result.error().message);
  auto path = outputPath(o.input.out_dir, "rate_table.yaml", {o.input.file});
  if (!path) return fail(path.error().message);
  const config::CalibSource source = sourceOf(o.input, loaded.value(), options.lat, 0.0);
  if (Status s = config::writeRateTableReport(path.value(), source, result.value(), options.direction);
      !s) {
    return fail(s.error().message);
  }
  for (const calib::AxisRateFit& f : result.value().axes) {
    out << "  "
        << "xyz"[f.axis] << ": scale " << fmt(f.scale / u::kPpm) << " +- "
        << fmt(f.scale_std / u::kPpm) << " ppm, bias " << fmt(f.bias / u::kDegPerHourToRadPerSec)
        << " +- " << fmt(f.bias_std / u::kDegPerHourToRadPerSec) << " deg/h (" << f.segments
        << " segments)\n";
  }
  for (const std::string& n : result.value().notes) out << "  note: " << n << "\n";
  out << "-> " << path.value() << "\n";
  return 0;
}

int calibMultiPositionCommand(const CalibMultiPositionOptions& o, std::ostream& out,
                              std::ostream& err) {
  const auto fail = [&](const std::string& what) {
    err << "tandem calib multi-position: " << what << "\n";
    return 1;
  };
  auto spec = calib::parsePositionSpec(o.positions);
  if (!spec) return fail(spec.error().message);
  calib::MultiPositionOptions options;
  if (o.lat_deg) options.lat = *o.lat_deg * u::kDegToRad;
  options.h = o.h_m;
  options.settle_s = o.settle_s;
  auto loaded = load(o.input);
  if (!loaded) return fail(loaded.error().message);
  printReport(loaded.value(), o.input, out);
  auto result = calib::calibrateMultiPosition(loaded.value().log, spec.value(), options);
  if (!result) return fail(o.input.file + ": " + result.error().message);
  auto path = outputPath(o.input.out_dir, "multi_position.yaml", {o.input.file});
  if (!path) return fail(path.error().message);
  std::optional<config::InRunInstability> in_run;
  if (!o.allan_yaml.empty()) {
    auto read = config::readAllanInstability(o.allan_yaml);
    if (!read) return fail("--allan: " + read.error().message);
    in_run = read.value();
  }
  const config::CalibSource source = sourceOf(o.input, loaded.value(), options.lat, options.h);
  if (Status s = config::writeMultiPositionReport(path.value(), source, result.value(), in_run); !s) {
    return fail(s.error().message);
  }
  const calib::MultiPositionResult& r = result.value();
  for (int a = 0; a < 3; ++a) {
    out << "  "
        << "xyz"[a] << ": accel bias " << fmt(r.accel_bias[a] / u::kMilliGToMPerSec2) << " +- "
        << fmt(r.accel_bias_std[a] / u::kMilliGToMPerSec2) << " mg, scale "
        << fmt(r.accel_scale[a] / u::kPpm) << " +- " << fmt(r.accel_scale_std[a] / u::kPpm)
        << " ppm, gyro bias " << fmt(r.gyro_bias[a] / u::kDegPerHourToRadPerSec) << " deg/h\n";
  }
  for (const std::string& n : r.notes) out << "  note: " << n << "\n";
  out << "-> " << path.value() << "\n";
  return 0;
}

}  // namespace tandem::app
