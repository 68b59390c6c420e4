#include "commands/outage_shard_files.h"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "commands/outage_study_outputs.h"
#include "commands/output_paths.h"
#include "tandem/eval/json_text.h"
#include "tandem/config/flat_document.h"
#include "tandem/io/text_file.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormat = "tandem outage shard 1";
constexpr const char* kRowsHeader = "placement,length_s,run,t0_ns,t1_ns,estimator,covered,max_h_m";

// Shortest text that reads back to exactly `value` (std::to_chars round trip).
std::string exact(double value) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

template <typename T>
bool parseNumber(const std::string& text, T* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && !text.empty();
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1) {
    fields.push_back(line.substr(start, comma - start));
  }
  fields.push_back(line.substr(start));
  return fields;
}

// One manifest field as T; false when it is missing or malformed.
template <typename T>
bool field(const config::FlatDocument& doc, const char* key, T* value) {
  const auto it = doc.scalars.find(key);
  if (it == doc.scalars.end()) return false;
  if constexpr (std::is_same_v<T, std::string>) {
    *value = it->second;
    return true;
  } else {
    return parseNumber(it->second, value);
  }
}

Result<ShardManifest> readManifest(const std::string& path) {
  const auto bad = [&](const std::string& what) { return fileError(path, 0, what); };
  auto doc = config::readFlatDocument(path);
  if (!doc) return bad("not a shard manifest (" + doc.error().message + ")");
  const config::FlatDocument& root = doc.value();
  std::string format;
  if (!field(root, "format", &format) || format != kFormat) {
    return bad(std::string("not a shard manifest (expected \"format\": \"") + kFormat + "\")");
  }
  ShardManifest m;
  std::int64_t first_ns = 0, last_ns = 0;
  const bool scalars = field(root, "config", &m.config_path) && field(root, "config_fnv1a64", &m.config_fnv1a64) &&
                       field(root, "reference", &m.reference_path) &&
                       field(root, "reference_description", &m.reference_description) &&
                       field(root, "runs", &m.runs) && field(root, "margin_start_s", &m.margin_start_s) &&
                       field(root, "margin_end_s", &m.margin_end_s) && field(root, "first_usable_ns", &first_ns) &&
                       field(root, "last_usable_ns", &last_ns) && field(root, "placements", &m.placements) &&
                       field(root, "shard", &m.shard.index) && field(root, "shards", &m.shard.count) &&
                       field(root, "wall_time_s", &m.wall_s);
  if (!scalars) return bad("a field is missing or malformed");
  m.first_usable = Timestamp::fromNanoseconds(first_ns);
  m.last_usable = Timestamp::fromNanoseconds(last_ns);
  if (m.shard.index < 1 || m.shard.index > m.shard.count) return bad("shard K/N out of range");
  const auto lengths = root.lists.find("lengths_s");
  const auto estimators = root.lists.find("estimators");
  if (lengths == root.lists.end() || estimators == root.lists.end()) return bad("lengths_s and estimators must be lists");
  for (const std::string& l : lengths->second) {
    double v = 0.0;
    if (!parseNumber(l, &v)) return bad("lengths_s: not a number");
    m.lengths_s.push_back(v);
  }
  m.estimators = estimators->second;
  return m;
}

Result<std::vector<ShardRow>> readRows(const std::string& path) {
  std::ifstream in(path);
  if (!in) return fileError(path, 0, "cannot open");
  std::string line;
  if (!std::getline(in, line) || line != kRowsHeader) {
    return fileError(path, 1, std::string("expected the header ") + kRowsHeader);
  }
  std::vector<ShardRow> rows;
  for (long number = 2; std::getline(in, line); ++number) {
    const std::vector<std::string> f = splitCsv(line);
    ShardRow row;
    eval::PlacementResult& r = row.result;
    std::int64_t t0 = 0, t1 = 0;
    const bool ok = f.size() == 8 && parseNumber(f[0], &row.placement) && parseNumber(f[1], &r.placement.length_s) &&
                    parseNumber(f[2], &r.placement.run) && parseNumber(f[3], &t0) && parseNumber(f[4], &t1) &&
                    !f[5].empty() && (f[6] == "0" || f[6] == "1") && parseNumber(f[7], &r.max_h_m);
    if (!ok) return fileError(path, number, "expected " + std::string(kRowsHeader));
    r.placement.interval = {Timestamp::fromNanoseconds(t0), Timestamp::fromNanoseconds(t1)};
    r.estimator = f[5];
    r.covered = f[6] == "1";
    rows.push_back(row);
  }
  if (in.bad()) return fileError(path, 0, "read error");
  return rows;
}

}  // namespace

Result<Shard> parseShard(const std::string& text) {
  const auto bad = [&]() {
    return Error{"--shard '" + text + "': expected K/N with whole numbers 1 <= K <= N <= 100000 (e.g. 3/8)"};
  };
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return bad();
  const std::string k = text.substr(0, slash), n = text.substr(slash + 1);
  Shard s;
  for (const std::string* part : {&k, &n}) {
    if (part->empty() || part->size() > 6 || part->find_first_not_of("0123456789") != std::string::npos) return bad();
  }
  if (!parseNumber(k, &s.index) || !parseNumber(n, &s.count)) return bad();
  if (s.count < 1 || s.count > 100000 || s.index < 1 || s.index > s.count) return bad();
  return s;
}

Result<std::string> fileFingerprint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fileError(path, 0, "cannot open");
  std::uint64_t h = 14695981039346656037ull;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
    h = (h ^ static_cast<unsigned char>(*it)) * 1099511628211ull;
  }
  char hex[20];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string(hex);
}

std::string shardManifestJson(const ShardManifest& m) {
  constexpr int kExact = eval::JsonText::kRoundTrip;
  eval::JsonText j;
  j.beginObject();
  j.key("format").string(kFormat);
  j.key("config").string(m.config_path);
  j.key("config_fnv1a64").string(m.config_fnv1a64);
  j.key("reference").string(m.reference_path);
  j.key("reference_description").string(m.reference_description);
  j.key("lengths_s").numbers(m.lengths_s, kExact);
  j.key("runs").integer(m.runs);
  j.key("margin_start_s").number(m.margin_start_s, kExact);
  j.key("margin_end_s").number(m.margin_end_s, kExact);
  j.key("estimators").strings(m.estimators);
  j.key("first_usable_ns").integer(m.first_usable.ns());
  j.key("last_usable_ns").integer(m.last_usable.ns());
  j.key("placements").integer(static_cast<long long>(m.placements));
  j.key("shard").integer(m.shard.index);
  j.key("shards").integer(m.shard.count);
  j.key("wall_time_s").number(m.wall_s, kExact);
  j.endObject();
  return j.text();
}

std::string shardRowsCsv(const std::vector<std::size_t>& indices, const std::vector<eval::PlacementResult>& results,
                         std::size_t estimators) {
  std::string s = std::string(kRowsHeader) + "\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const eval::PlacementResult& r = results[k];
    s += std::to_string(indices[k / estimators]) + "," + exact(r.placement.length_s) + "," +
         std::to_string(r.placement.run) + "," + std::to_string(r.placement.interval.t0.ns()) + "," +
         std::to_string(r.placement.interval.t1.ns()) + "," + r.estimator + "," + (r.covered ? "1" : "0") + "," +
         exact(r.max_h_m) + "\n";
  }
  return s;
}

Result<std::vector<std::string>> shardOutputPaths(const std::string& dir, const std::vector<std::string>& inputs) {
  std::vector<std::string> paths;
  for (const char* name : {kShardRowsName, kShardManifestName}) {
    auto p = outputPath(dir, name, inputs);
    if (!p) return p.error();
    paths.push_back(p.value());
  }
  return paths;
}

Status writeShardFiles(const std::vector<std::string>& paths, const ShardManifest& manifest,
                       const StudyResult& study) {
  std::error_code ec;
  fs::remove(paths[1], ec);  // until the new rows are complete, the directory holds no finished shard
  if (ec) return fileError(paths[1], 0, "cannot remove the previous manifest: " + ec.message());
  const Status rows =
      io::writeTextFile(paths[0], shardRowsCsv(study.run_indices, study.results, manifest.estimators.size()));
  if (!rows) return rows;
  return io::writeTextFile(paths[1], shardManifestJson(manifest));
}

Result<ShardFiles> readShardDirectory(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return fileError(dir, 0, "no such directory");
  if (!fs::is_directory(dir, ec)) return fileError(dir, 0, "not a directory");
  const std::string manifest_path = (fs::path(dir) / kShardManifestName).string();
  const std::string rows_path = (fs::path(dir) / kShardRowsName).string();
  if (!fs::exists(manifest_path, ec)) {
    return fileError(dir, 0, std::string("no ") + kShardManifestName +
                                 " (not the output of `tandem outage --shard K/N`, or the shard did not finish)");
  }
  auto manifest = readManifest(manifest_path);
  if (!manifest) return manifest.error();
  auto rows = readRows(rows_path);
  if (!rows) return rows.error();
  return ShardFiles{manifest.value(), rows.value()};
}

}  // namespace tandem::app
