#include "weather/wind_sources.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <regex>
#include <sstream>

#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/units.h"

namespace dzbrief {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& message) { throw InputError(file + ": " + message); }

std::string trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

double number(const std::string& file, const std::string& where, const std::string& text) {
  char* end = nullptr;
  std::string t = trim(text);
  double v = std::strtod(t.c_str(), &end);
  if (t.empty() || *end != '\0' || !std::isfinite(v)) fail(file, where + ": \"" + t + "\" is not a finite number");
  return v;
}

WindVector fromDirection(const std::string& file, const std::string& where, double from_deg, double speed_ms) {
  if (from_deg < 0 || from_deg > 360) fail(file, where + ": direction " + std::to_string(from_deg) + " is not 0-360");
  if (speed_ms < 0 || speed_ms > 100) fail(file, where + ": speed is not between 0 and 100 m/s");
  return WindVector::fromDirection(degToRad(from_deg), speed_ms);
}

WindProfile profileOf(const std::string& file, std::vector<WindLevel> levels) {
  if (levels.empty()) fail(file, "no wind levels at or above the ground");
  try {
    return WindProfile(std::move(levels));
  } catch (const std::invalid_argument& e) {
    fail(file, e.what());
  }
}

}  // namespace

WindProfile parseProfileCsv(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line) && trim(line).empty()) ++line_no;
  ++line_no;
  std::string header = trim(line);
  if (header.size() >= 3 && header.compare(0, 3, "\xEF\xBB\xBF") == 0) header = header.substr(3);
  if (header != "alt_ft,from_deg,speed_kt")
    fail(file, "line " + std::to_string(line_no) + ": the header must be alt_ft,from_deg,speed_kt");
  std::vector<WindLevel> levels;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    std::string where = "line " + std::to_string(line_no);
    if (cells.size() != 3) fail(file, where + ": expected 3 values, got " + std::to_string(cells.size()));
    double alt = number(file, where, cells[0]);
    if (alt < 0 || alt > 60000) fail(file, where + ": alt_ft must be 0-60000 ft above the landing area");
    levels.push_back({feetToMetres(alt), fromDirection(file, where, number(file, where, cells[1]),
                                                      knotsToMs(number(file, where, cells[2])))});
  }
  return profileOf(file, std::move(levels));
}

WindCondition parseMetar(const std::string& text, const std::string& file) {
  static const std::regex group(R"((?:^|\s)(\d{3}|VRB)(\d{2,3})(?:G(\d{2,3}))?(KT|MPS)(?:\s|$))");
  std::smatch m;
  if (!std::regex_search(text, m, group)) fail(file, "no METAR wind group (dddffKT) found");
  WindCondition c;
  c.label = "METAR";
  double speed = std::stod(m[2]) * (m[4] == "MPS" ? 1.0 : kMsPerKnot);
  if (m[1] == "VRB") {
    c.note = "variable direction at " + m[2].str() + (m[4] == "MPS" ? " m/s" : " kt") + ": treated as calm";
    c.wind = WindProfile(WindVector{});
  } else {
    double dir = std::stod(m[1]);
    c.wind = WindProfile(fromDirection(file, "wind group " + m.str(0), dir == 0 && speed == 0 ? 0 : dir, speed));
  }
  if (m[3].matched) c.note += (c.note.empty() ? "" : "; ") + std::string("gusting ") + m[3].str() + " kt";
  return c;
}

WindProfile parseWindsAloft(const std::string& text, const std::string& file, const WindSourceOptions& o) {
  if (o.station.empty()) fail(file, "an FB bulletin needs --station (e.g. ONT)");
  std::istringstream in(text);
  std::vector<int> levels_ft;
  std::vector<size_t> columns;
  std::string line;
  while (std::getline(in, line)) {
    std::string t = trim(line);
    if (t.rfind("FT ", 0) == 0) {  // the header: FT  3000    6000 ...
      levels_ft.clear();
      columns.clear();
      std::istringstream hs(t.substr(3));
      for (std::string tok; hs >> tok;) levels_ft.push_back(std::atoi(tok.c_str()));
      continue;
    }
    std::istringstream ls(t);
    std::string id;
    ls >> id;
    if (id != o.station) continue;
    if (levels_ft.empty()) fail(file, "station " + o.station + " appears before the FT header line");
    // Groups follow the header's levels; a station omits levels within 1500 ft
    // of its elevation, so the groups present are the last ones.
    std::vector<std::string> groups;
    for (std::string g; ls >> g;) groups.push_back(g);
    if (groups.empty()) fail(file, "station " + o.station + " has no wind groups");
    if (groups.size() > levels_ft.size()) fail(file, "station " + o.station + " has more groups than levels");
    size_t first = levels_ft.size() - groups.size();
    std::vector<WindLevel> out;
    for (size_t i = 0; i < groups.size(); ++i) {
      const std::string& g = groups[i];
      std::string where = "station " + o.station + ", " + std::to_string(levels_ft[first + i]) + " ft group \"" + g + "\"";
      if (g.size() < 4 || !std::all_of(g.begin(), g.begin() + 4, ::isdigit)) fail(file, where + ": not DDff");
      int dd = std::stoi(g.substr(0, 2)), ff = std::stoi(g.substr(2, 2));
      double h_m = feetToMetres(levels_ft[first + i]) - o.field_elevation_m;
      if (h_m < 0) continue;  // below the landing area
      WindVector w;
      if (dd == 99 && ff == 0) {
        w = {};  // light and variable
      } else {
        if (dd >= 51 && dd <= 86) {  // 100 kt or more
          dd -= 50;
          ff += 100;
        }
        if (dd < 1 || dd > 36) fail(file, where + ": direction " + std::to_string(dd * 10) + " is not 010-360");
        w = fromDirection(file, where, dd * 10.0, knotsToMs(ff));
      }
      out.push_back({h_m, w});
    }
    return profileOf(file, std::move(out));
  }
  fail(file, "station " + o.station + " is not in the bulletin");
}

std::vector<WindCondition> parseOpenMeteo(const std::string& text, const std::string& file,
                                          const WindSourceOptions& o) {
  using nlohmann::json;
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    fail(file, "invalid JSON at byte " + std::to_string(e.byte));
  } catch (const json::exception& e) {  // e.g. a number too large for a double (found by fuzzing)
    fail(file, std::string("invalid JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("hourly") || !doc["hourly"].is_object())
    fail(file, "not an Open-Meteo response: no \"hourly\" object");
  const json& hourly = doc["hourly"];
  if (!hourly.contains("time") || !hourly["time"].is_array() || hourly["time"].empty())
    fail(file, "\"hourly.time\" must be a non-empty array");
  const size_t hours = hourly["time"].size();
  const json units = doc.value("hourly_units", json::object());
  auto speedFactor = [&](const std::string& key) {
    std::string u = units.contains(key) && units[key].is_string() ? units[key].get<std::string>() : "km/h";
    if (u == "km/h") return kMsPerKmh;
    if (u == "m/s") return 1.0;
    if (u == "kn" || u == "kt") return kMsPerKnot;
    if (u == "mp/h" || u == "mph") return kMsPerMph;
    fail(file, "\"hourly_units." + key + "\": unknown speed unit \"" + u + "\"");
  };
  auto array = [&](const std::string& key) -> const json& {
    const json& a = hourly[key];
    if (!a.is_array() || a.size() != hours)
      fail(file, "\"hourly." + key + "\" must be an array of " + std::to_string(hours) + " values");
    return a;
  };
  // Levels: "10m" (above ground) or "925hPa" (with its geopotential height, MSL).
  struct Level {
    std::string suffix;
    bool pressure;
  };
  std::vector<Level> levels;
  for (auto it = hourly.begin(); it != hourly.end(); ++it) {
    const std::string& k = it.key();
    if (k.rfind("wind_speed_", 0) != 0) continue;
    std::string suffix = k.substr(11);
    bool pressure = suffix.size() > 3 && suffix.compare(suffix.size() - 3, 3, "hPa") == 0;
    bool height = suffix.size() > 1 && suffix.back() == 'm' && std::isdigit(static_cast<unsigned char>(suffix[0]));
    if (!pressure && !height) continue;
    if (!hourly.contains("wind_direction_" + suffix)) fail(file, "\"hourly.wind_speed_" + suffix + "\" has no wind_direction_" + suffix);
    if (pressure && !hourly.contains("geopotential_height_" + suffix))
      fail(file, "\"hourly.wind_speed_" + suffix + "\" needs geopotential_height_" + suffix);
    levels.push_back({suffix, pressure});
  }
  if (levels.empty()) fail(file, "no wind_speed_* / wind_direction_* arrays in \"hourly\"");
  std::vector<WindCondition> out;
  for (size_t i = 0; i < hours; ++i) {
    const json& t = hourly["time"][i];
    if (!t.is_string()) fail(file, "\"hourly.time[" + std::to_string(i) + "]\" must be a string");
    std::string label = t.get<std::string>();
    if (o.hour >= 0) {
      auto colon = label.find('T');
      if (colon == std::string::npos || std::atoi(label.c_str() + colon + 1) != o.hour) continue;
    }
    std::vector<WindLevel> wl;
    for (const auto& l : levels) {
      const json& s = array("wind_speed_" + l.suffix)[i];
      const json& d = array("wind_direction_" + l.suffix)[i];
      if (s.is_null() || d.is_null()) continue;  // no data at this level and hour
      std::string where = "\"hourly.wind_speed_" + l.suffix + "[" + std::to_string(i) + "]\"";
      if (!s.is_number() || !d.is_number()) fail(file, where + ": speed and direction must be numbers");
      double h;
      if (l.pressure) {
        const json& z = array("geopotential_height_" + l.suffix)[i];
        if (!z.is_number()) continue;
        h = z.get<double>() - o.field_elevation_m;
      } else {
        h = std::atof(l.suffix.c_str());
      }
      if (h < 0) continue;  // pressure level below the ground
      wl.push_back({h, fromDirection(file, where, d.get<double>(), s.get<double>() * speedFactor("wind_speed_" + l.suffix))});
    }
    std::sort(wl.begin(), wl.end(), [](const WindLevel& a, const WindLevel& b) { return a.height_m < b.height_m; });
    wl.erase(std::unique(wl.begin(), wl.end(),
                         [](const WindLevel& a, const WindLevel& b) { return std::abs(a.height_m - b.height_m) < 1.0; }),
             wl.end());
    out.push_back({label, profileOf(file + " (" + label + ")", std::move(wl)), ""});
  }
  if (out.empty()) fail(file, "no forecast hour matches --hour " + std::to_string(o.hour));
  return out;
}

std::vector<WindCondition> loadWinds(const std::string& path, const WindSourceOptions& o) {
  std::string text, error;
  if (!readTextFile(path, text, error, 64u << 20)) throw InputError(error);
  std::string t = trim(text);
  if (t.empty()) fail(path, "the file is empty");
  if (t[0] == '{') return parseOpenMeteo(text, path, o);
  if (t.rfind("alt_ft", 0) == 0 || t.rfind("\xEF\xBB\xBF" "alt_ft", 0) == 0)
    return {{"profile", parseProfileCsv(text, path), ""}};
  if (t.find("\nFT ") != std::string::npos || t.rfind("FT ", 0) == 0 || t.find("DATA BASED ON") != std::string::npos)
    return {{"winds aloft " + o.station, parseWindsAloft(text, path, o), ""}};
  if (t.find("METAR") != std::string::npos || t.find("SPECI") != std::string::npos || t.find("KT") != std::string::npos ||
      t.find("MPS") != std::string::npos)
    return {parseMetar(text, path)};
  fail(path, "not a wind file: expected an Open-Meteo JSON, a CSV with header alt_ft,from_deg,speed_kt, an FB "
             "winds-aloft bulletin or a METAR");
}

}  // namespace dzbrief
