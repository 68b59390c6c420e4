#include "tandem/eval/kml.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "tandem/core/units.h"

namespace tandem::eval {
namespace {

void appendCoordinates(const std::vector<Eigen::Vector3d>& p_llh, std::string& s) {
  char buf[96];
  bool any = false;
  for (const Eigen::Vector3d& p : p_llh) {
    if (!p.allFinite()) continue;
    any = true;  // never "nan" in a KML (the estimators stop before a NaN state anyway)
    const double lon_deg = std::remainder(p.y(), 2.0 * units::kPi) * units::kRadToDeg;  // (-180, 180]
    std::snprintf(buf, sizeof buf, "%.8f,%.8f,%.2f ", lon_deg, p.x() * units::kRadToDeg, p.z());
    s += buf;
  }
  if (any) s.pop_back();
}

std::string styleId(const std::string& prefix, std::size_t i) { return prefix + std::to_string(i); }

void appendLineStyle(const std::string& id, const KmlLine& line, std::string& s) {
  char width[32];
  std::snprintf(width, sizeof width, "%.1f", line.width);
  s += "    <Style id=\"" + id + "\"><LineStyle><color>" + line.color_aabbggrr + "</color><width>" + width +
       "</width></LineStyle></Style>\n";
}

void appendLine(const std::string& style, const KmlLine& line, std::string& s) {
  s += "      <Placemark>\n        <name>" + xmlEscape(line.name) + "</name>\n";
  if (!line.description.empty()) s += "        <description>" + xmlEscape(line.description) + "</description>\n";
  s += "        <styleUrl>#" + style + "</styleUrl>\n";
  std::vector<const std::vector<Eigen::Vector3d>*> pieces;
  for (const auto& seg : line.segments) {
    if (seg.size() >= 2) pieces.push_back(&seg);
  }
  if (pieces.size() != 1) s += "        <MultiGeometry>\n";
  for (const auto* seg : pieces) {
    s += "        <LineString><tessellate>1</tessellate><altitudeMode>clampToGround</altitudeMode><coordinates>";
    appendCoordinates(*seg, s);
    s += "</coordinates></LineString>\n";
  }
  if (pieces.size() != 1) s += "        </MultiGeometry>\n";
  s += "      </Placemark>\n";
}

}  // namespace

std::string xmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string kmlColor(const std::string& rgb_hex, double opacity) {
  const std::string hex = rgb_hex.size() == 7 && rgb_hex[0] == '#' ? rgb_hex.substr(1) : std::string("ff0000");
  char alpha[3];
  std::snprintf(alpha, sizeof alpha, "%02x", static_cast<int>(std::lround(std::clamp(opacity, 0.0, 1.0) * 255.0)));
  std::string bgr = hex.substr(4, 2) + hex.substr(2, 2) + hex.substr(0, 2);
  std::transform(bgr.begin(), bgr.end(), bgr.begin(), [](unsigned char c) { return std::tolower(c); });
  return std::string(alpha) + bgr;
}

std::string kmlText(const KmlDocument& doc) {
  std::string s;
  s += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n  <Document>\n";
  s += "    <name>" + xmlEscape(doc.name) + "</name>\n";
  if (!doc.description.empty()) s += "    <description>" + xmlEscape(doc.description) + "</description>\n";
  for (std::size_t i = 0; i < doc.tracks.size(); ++i) appendLineStyle(styleId("track", i), doc.tracks[i], s);
  for (std::size_t i = 0; i < doc.outage_lines.size(); ++i) {
    appendLineStyle(styleId("outage", i), doc.outage_lines[i], s);
  }
  s += "    <Style id=\"outage_mark\"><IconStyle><color>ff0000ff</color><scale>0.8</scale></IconStyle>"
       "<LabelStyle><scale>0.8</scale></LabelStyle></Style>\n";
  s += "    <Folder>\n      <name>Tracks</name>\n";
  for (std::size_t i = 0; i < doc.tracks.size(); ++i) appendLine(styleId("track", i), doc.tracks[i], s);
  s += "    </Folder>\n";
  if (!doc.outage_lines.empty() || !doc.outage_marks.empty()) {
    s += "    <Folder>\n      <name>Outages</name>\n";
    for (std::size_t i = 0; i < doc.outage_lines.size(); ++i) {
      appendLine(styleId("outage", i), doc.outage_lines[i], s);
    }
    for (const KmlMark& m : doc.outage_marks) {
      s += "      <Placemark>\n        <name>" + xmlEscape(m.name) + "</name>\n";
      if (!m.description.empty()) s += "        <description>" + xmlEscape(m.description) + "</description>\n";
      s += "        <styleUrl>#outage_mark</styleUrl>\n        <Point><altitudeMode>clampToGround</altitudeMode>"
           "<coordinates>";
      appendCoordinates({m.p_llh}, s);
      s += "</coordinates></Point>\n      </Placemark>\n";
    }
    s += "    </Folder>\n";
  }
  s += "  </Document>\n</kml>\n";
  return s;
}

}  // namespace tandem::eval
