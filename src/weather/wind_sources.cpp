#include "weather/wind_sources.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <map>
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

std::string stripBom(const std::string& s) { return s.rfind("\xEF\xBB\xBF", 0) == 0 ? s.substr(3) : s; }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    out.push_back(l);
  }
  return out;
}

// Decimal numbers only: strtod alone would also take "0x10E" (270), "inf" and "nan".
double decimal(const std::string& file, const std::string& where, const std::string& text) {
  static const std::regex kDecimal(R"([+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?)");
  const std::string t = trim(text);
  if (!std::regex_match(t, kDecimal)) fail(file, where + ": \"" + t + "\" is not a decimal number");
  const double v = std::strtod(t.c_str(), nullptr);
  if (!std::isfinite(v)) fail(file, where + ": \"" + t + "\" is too large");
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

std::string baseName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// For file names: letters, digits and '-' only.
std::string fileSafe(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '+') c = '-';
  return s;
}

std::string localStamp(UtcTime t, const std::string& zone) { return formatInZone(t, zone, "%Y-%m-%d-%H%M"); }

std::string utcAndLocal(UtcTime t, const std::string& zone) {
  return formatInZone(t, "UTC", "%Y-%m-%d %H:%MZ") + " (" + formatInZone(t, zone, "%H:%M %Z") + ")";
}

std::string knots(double ms) { return std::to_string(static_cast<int>(std::lround(msToKnots(ms)))) + " kt"; }

}  // namespace

// ---------------------------------------------------------------- profile CSV

WindCondition parseProfileCsv(const std::string& text, const std::string& file) {
  const std::vector<std::string> rows = lines(text);
  size_t i = 0;
  while (i < rows.size() && trim(rows[i]).empty()) ++i;
  if (i == rows.size() || stripBom(trim(rows[i])) != "alt_ft,from_deg,speed_kt")
    fail(file, "line " + std::to_string(i + 1) + ": the header must be alt_ft,from_deg,speed_kt");
  std::vector<WindLevel> levels;
  for (++i; i < rows.size(); ++i) {
    const std::string t = trim(rows[i]);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream cs(t);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    const std::string where = "line " + std::to_string(i + 1);
    if (cells.size() != 3) fail(file, where + ": expected 3 values, got " + std::to_string(cells.size()));
    const double alt = decimal(file, where + ", alt_ft", cells[0]);
    if (alt < 0 || alt > 60000) fail(file, where + ": alt_ft must be 0-60000 ft above the landing area");
    levels.push_back({feetToMetres(alt), fromDirection(file, where, decimal(file, where + ", from_deg", cells[1]),
                                                      knotsToMs(decimal(file, where + ", speed_kt", cells[2])))});
  }
  WindCondition c;
  c.wind = profileOf(file, std::move(levels));
  c.label = "profile-" + fileSafe(std::filesystem::path(file).stem().string());
  c.source = "wind profile " + baseName(file) + " (no valid time)";
  c.coverage = WindCoverage::kProfile;
  c.surface_measured = c.wind.levels().front().height_m == 0.0;
  return c;
}

// ---------------------------------------------------------------- METAR

WindCondition parseMetar(const std::string& text, const std::string& file, const WindSourceOptions& o) {
  // [METAR|SPECI] CCCC DDHHMMZ [AUTO|COR] dddff[Gff]KT [dddVddd] ...
  static const std::regex kStation(R"([A-Z][A-Z0-9]{3})");
  static const std::regex kTime(R"((\d{2})(\d{2})(\d{2})Z)");
  static const std::regex kWind(R"((\d{3}|VRB)(\d{2,3})(?:G(\d{2,3}))?(KT|MPS))");
  static const std::regex kVariable(R"((\d{3})V(\d{3}))");
  static const std::regex kFetchStamp(R"(\d{4}/\d{2}/\d{2} \d{2}:\d{2})");  // NOAA's one-line file header
  struct Report {
    std::string station, wind, variable;
    UtcTime time;
    size_t line;
    std::string no_wind;  ///< why the report gives no wind ("" when it does)
  };
  std::vector<Report> reports;
  const std::vector<std::string> rows = lines(text);
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string t = stripBom(trim(rows[i]));
    if (t.empty() || std::isspace(static_cast<unsigned char>(rows[i][0])) || std::regex_match(t, kFetchStamp))
      continue;  // blank, a wrapped continuation, or the fetch time stamp
    std::istringstream ts(t);
    std::vector<std::string> tok;
    for (std::string w; ts >> w;) tok.push_back(w);
    size_t k = (tok[0] == "METAR" || tok[0] == "SPECI") ? 1 : 0;
    const std::string where = "line " + std::to_string(i + 1);
    std::smatch m;
    if (tok.size() < k + 2 || !std::regex_match(tok[k], kStation) || !std::regex_match(tok[k + 1], m, kTime))
      fail(file, where + ": not a METAR report (expected [METAR] STATION DDHHMMZ dddffKT ..., e.g. "
                         "\"METAR KF70 121853Z 28012G18KT\")");
    auto time = resolveDayTime(std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]), o.reference_utc);
    if (!time) fail(file, where + ": \"" + tok[k + 1] + "\" is not a day and time");
    size_t w = k + 2;
    if (w < tok.size() && (tok[w] == "AUTO" || tok[w] == "COR")) ++w;
    // A report without its wind is kept as such: a day's file of hourly
    // reports stays usable when one of them lacks it (see below).
    if (w < tok.size() && tok[w].rfind("/////", 0) == 0) {
      reports.push_back({tok[k], "", "", *time, i + 1,
                         "the report has no wind (\"" + tok[w] + "\": the station's wind sensor gave nothing)"});
      continue;
    }
    if (w >= tok.size() || !std::regex_match(tok[w], kWind)) {
      reports.push_back({tok[k], "", "", *time, i + 1, "no wind group (dddffKT, dddffGggKT, VRBffKT) after the time"});
      continue;
    }
    Report r{tok[k], tok[w], "", *time, i + 1, ""};
    if (w + 1 < tok.size() && std::regex_match(tok[w + 1], kVariable)) r.variable = tok[w + 1];
    reports.push_back(r);
  }
  if (reports.empty()) fail(file, "no METAR report found");
  // A file fetched for several airports (aviationweather.gov takes a list)
  // holds several stations: the newest report of any of them is no
  // measure of the site's wind, so the station must be named. A single
  // station's file ignores the option (it may name an FB bulletin's station).
  std::vector<std::string> stations;
  for (const Report& r : reports)
    if (std::find(stations.begin(), stations.end(), r.station) == stations.end()) stations.push_back(r.station);
  if (stations.size() > 1) {
    const std::string list = fmt::format("{}", fmt::join(stations, ", "));
    if (o.station.empty())
      fail(file, fmt::format("holds reports from {} stations ({}) and does not say which is the site's{}", stations.size(),
                             list, o.station_advice));
    if (std::find(stations.begin(), stations.end(), o.station) == stations.end())
      fail(file, fmt::format("holds reports from {} stations ({}), none of them {}: name one of these, or keep only the "
                             "site's reports in the file",
                             stations.size(), list, o.station));
    reports.erase(std::remove_if(reports.begin(), reports.end(), [&](const Report& r) { return r.station != o.station; }),
                  reports.end());
  }
  auto older = [](const Report& a, const Report& b) { return a.time < b.time; };
  const Report& latest = *std::max_element(reports.begin(), reports.end(), older);
  // The newest report that gives a wind; an older one only with a warning
  // that says how much older, which the sheet prints beside its time.
  std::vector<Report> with_wind;
  std::copy_if(reports.begin(), reports.end(), std::back_inserter(with_wind),
               [](const Report& r) { return r.no_wind.empty(); });
  if (with_wind.empty())
    fail(file, "line " + std::to_string(latest.line) + ": " + latest.no_wind +
                   (reports.size() > 1 ? ", and no other report in the file gives one" : "") +
                   "; use a report with a wind, or give the wind with --wind-from and --wind-speed");
  auto newest = std::max_element(with_wind.begin(), with_wind.end(), older);
  WindCondition c;
  c.coverage = WindCoverage::kSurface;
  c.surface_measured = true;
  c.valid_utc = newest->time;
  c.label = "metar-" + newest->station + "-" + localStamp(newest->time, o.time_zone);
  c.source = "METAR " + newest->station + " observed " + utcAndLocal(newest->time, o.time_zone);
  if (latest.time > newest->time) {
    const auto minutes = std::chrono::duration_cast<std::chrono::minutes>(latest.time - newest->time).count();
    c.warnings.push_back(fmt::format("the newest report (line {}, {}) gives no wind: {}. The newest one that does "
                                     "(line {}, {} min older) is used",
                                     latest.line, formatInZone(latest.time, "UTC", "%H:%MZ"), latest.no_wind,
                                     newest->line, minutes));
  } else if (reports.size() > 1) {
    c.warnings.push_back(baseName(file) + " holds " + std::to_string(reports.size()) +
                         " reports: the newest (line " + std::to_string(newest->line) + ") is used");
  }
  std::smatch m;
  std::regex_match(newest->wind, m, kWind);
  const std::string where = "line " + std::to_string(newest->line) + ", wind group " + newest->wind;
  const double unit = m[4] == "MPS" ? 1.0 : kMsPerKnot;
  const double speed = std::stoi(m[2]) * unit;
  if (m[3].matched) {
    c.spread.gust_ms = std::stoi(m[3]) * unit;
    if (c.spread.gust_ms < speed) fail(file, where + ": the gust is below the mean wind");
    c.warnings.push_back("gusting " + knots(c.spread.gust_ms) + ": the limits are checked against the gust as well");
  }
  if (m[1] == "VRB") {
    c.spread.any_direction = true;
    c.spread.variable_speed_ms = speed;
    c.wind = WindProfile(WindVector{});
    c.warnings.push_back("variable direction (VRB) at " + knots(speed) +
                         ": no mean direction, so the pattern is planned as calm if the site accepts that speed");
  } else {
    const double dir = std::stoi(m[1]);
    if (speed > 0 && dir == 0) fail(file, where + ": direction 000 with a wind (north is 360)");
    c.wind = WindProfile(fromDirection(file, where, dir, speed));
  }
  if (!newest->variable.empty()) {
    const double lo = std::stoi(newest->variable.substr(0, 3)), hi = std::stoi(newest->variable.substr(4, 3));
    if (lo > 360 || hi > 360) fail(file, where + ": variable directions " + newest->variable + " are not 0-360");
    c.spread.from_range_rad = std::make_pair(degToRad(lo), degToRad(hi));
    c.warnings.push_back("direction varies " + newest->variable.substr(0, 3) + "\u00b0-" + newest->variable.substr(4, 3) +
                         "\u00b0: the crosswind limit is checked over the whole range");
  }
  return c;
}

// ---------------------------------------------------------------- FB winds aloft

namespace {

struct Token {
  std::string text;
  size_t start, end;  ///< columns
};

std::vector<Token> tokensOf(const std::string& line) {
  std::vector<Token> out;
  for (size_t i = 0; i < line.size();) {
    if (std::isspace(static_cast<unsigned char>(line[i]))) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    out.push_back({line.substr(i, j - i), i, j});
    i = j;
  }
  return out;
}

/// The header level of each group. Each group stands under its level's column
/// (a station omits the levels within 1500 ft of its elevation, and a cut line
/// loses the high ones), so a group belongs to the header level whose column
/// ends nearest its start. A full line is read in order, which also holds for
/// a reflowed one.
std::vector<size_t> levelsOfGroups(const std::vector<Token>& header, const std::vector<Token>& groups,
                                   const std::string& file, const std::string& station) {
  std::vector<size_t> level_of(groups.size());
  for (size_t g = 0; g < groups.size(); ++g) {
    if (groups.size() == header.size()) {
      level_of[g] = g;
      continue;
    }
    size_t best = 0;
    for (size_t h = 1; h < header.size(); ++h)
      if (std::labs(static_cast<long>(header[h].end) - static_cast<long>(groups[g].start)) <
          std::labs(static_cast<long>(header[best].end) - static_cast<long>(groups[g].start)))
        best = h;
    level_of[g] = best;
    if (g > 0 && level_of[g] <= level_of[g - 1])
      fail(file, "station " + station + ": the groups do not line up under the FT header's columns, so their "
                 "levels are unknown (keep the bulletin's spacing, or give every level)");
  }
  return level_of;
}

/// One DDff, DDff+TT or DDffTT group at level_ft MSL, as a level above the
/// landing area; nullopt below it.
std::optional<WindLevel> fbGroup(const std::string& group, int level_ft, const std::string& file,
                                 const WindSourceOptions& o, std::vector<std::string>& warnings) {
  static const std::regex kGroup(R"((\d{2})(\d{2})([+-]\d{2}|\d{2})?)");
  const std::string where = "station " + o.station + ", " + std::to_string(level_ft) + " ft group \"" + group + "\"";
  std::smatch m;
  if (!std::regex_match(group, m, kGroup)) fail(file, where + ": not DDff, DDff+TT or DDffTT");
  int dd = std::stoi(m[1]), ff = std::stoi(m[2]);
  const double h_m = feetToMetres(level_ft) - o.field_elevation_m;
  if (h_m < 0) return std::nullopt;  // below the landing area
  if (dd == 99 && ff == 0) {
    warnings.push_back(std::to_string(level_ft) + " ft MSL: light and variable (9900), taken as calm");
    return WindLevel{h_m, WindVector{}};
  }
  if (dd >= 51 && dd <= 86) {  // 100 kt or more
    dd -= 50;
    ff += 100;
  }
  if (dd < 1 || dd > 36) fail(file, where + ": direction " + std::to_string(dd * 10) + " is not 010-360");
  return WindLevel{h_m, fromDirection(file, where, dd * 10.0, knotsToMs(ff))};
}

/// The bulletin's times: DATA BASED ON, VALID and FOR USE.
struct FbTimes {
  std::optional<UtcTime> based, valid;
  std::string for_use;
  void read(const std::string& line, const WindSourceOptions& o) {
    static const std::regex kBased(R"(DATA BASED ON (\d{2})(\d{2})(\d{2})Z)");
    static const std::regex kValid(R"(VALID (\d{2})(\d{2})(\d{2})Z\s+FOR USE (\d{4})-(\d{4})Z)");
    std::smatch m;
    if (std::regex_search(line, m, kBased))
      based = resolveDayTime(std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]), o.reference_utc);
    if (std::regex_search(line, m, kValid)) {
      valid = resolveDayTime(std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]), o.reference_utc);
      for_use = m[4].str().substr(0, 2) + ":" + m[4].str().substr(2) + "-" + m[5].str().substr(0, 2) + ":" +
                m[5].str().substr(2) + "Z";
    }
  }
};

WindCondition fbStation(const std::vector<Token>& header, const std::vector<Token>& groups, const FbTimes& times,
                        const std::string& file, const WindSourceOptions& o) {
  const std::vector<size_t> level_of = levelsOfGroups(header, groups, file, o.station);
  WindCondition c;
  std::vector<WindLevel> out;
  for (size_t g = 0; g < groups.size(); ++g)
    if (auto l = fbGroup(groups[g].text, std::atoi(header[level_of[g]].text.c_str()), file, o, c.warnings))
      out.push_back(*l);
  c.wind = profileOf(file, std::move(out));
  c.coverage = WindCoverage::kAloft;
  c.valid_utc = times.valid;
  c.source = "FB winds aloft " + o.station;
  if (times.based) c.source += ", based on " + formatInZone(*times.based, "UTC", "%d %b %H:%MZ");
  if (times.valid) c.source += ", valid " + formatInZone(*times.valid, "UTC", "%d %H:%MZ");
  if (!times.for_use.empty()) c.source += ", for use " + times.for_use;
  if (!times.valid) c.warnings.push_back(baseName(file) + " has no VALID line: the bulletin's time is unknown");
  c.label = "fb-" + o.station + (times.valid ? "-" + localStamp(*times.valid, o.time_zone) : "");
  return c;
}

}  // namespace

WindCondition parseWindsAloft(const std::string& text, const std::string& file, const WindSourceOptions& o) {
  if (o.station.empty()) fail(file, "an FB bulletin needs its station (e.g. ONT)" + o.station_advice);
  std::vector<Token> header;
  FbTimes times;
  for (const std::string& line : lines(text)) {
    times.read(line, o);
    const std::vector<Token> tok = tokensOf(line);
    if (tok.empty()) continue;
    if (tok[0].text == "FT" && tok.size() > 1) {  // the header: FT  3000    6000 ...
      header.assign(tok.begin() + 1, tok.end());
      for (const Token& h : header)
        if (!std::all_of(h.text.begin(), h.text.end(), ::isdigit)) fail(file, "the FT header has a level \"" + h.text + "\"");
      continue;
    }
    if (tok[0].text != o.station) continue;
    if (header.empty()) fail(file, "station " + o.station + " appears before the FT header line");
    const std::vector<Token> groups(tok.begin() + 1, tok.end());
    if (groups.empty()) fail(file, "station " + o.station + " has no wind groups");
    if (groups.size() > header.size()) fail(file, "station " + o.station + " has more groups than the header has levels");
    return fbStation(header, groups, times, file, o);
  }
  fail(file, "station " + o.station + " is not in the bulletin");
}

// ---------------------------------------------------------------- Open-Meteo

namespace {

/// One Open-Meteo response, read key by key with errors naming the key.
class OpenMeteoReader {
 public:
  using json = nlohmann::json;

  OpenMeteoReader(const std::string& text, const std::string& file, const WindSourceOptions& o) : file_(file), o_(o) {
    try {
      doc_ = json::parse(text);
    } catch (const json::parse_error& e) {
      fail(file, "invalid JSON at byte " + std::to_string(e.byte));
    } catch (const json::exception& e) {  // e.g. a number too large for a double (found by fuzzing)
      fail(file, std::string("invalid JSON: ") + e.what());
    }
    if (!doc_.is_object() || !doc_.contains("hourly") || !doc_["hourly"].is_object())
      fail(file, "not an Open-Meteo response: no \"hourly\" object");
    const json& hourly = doc_["hourly"];
    if (!hourly.contains("time") || !hourly["time"].is_array() || hourly["time"].empty())
      fail(file, "\"hourly.time\" must be a non-empty array");
    hours_ = hourly["time"].size();
    has_units_ = doc_.contains("hourly_units") && doc_["hourly_units"].is_object();
    if (!has_units_) warnings_.push_back("no \"hourly_units\": speeds taken as km/h, Open-Meteo's default");
    if (doc_.contains("utc_offset_seconds") && doc_["utc_offset_seconds"].is_number_integer())
      utc_offset_s_ = doc_["utc_offset_seconds"].get<int>();
    else
      warnings_.push_back("no \"utc_offset_seconds\": forecast times taken as UTC");
    if (doc_.contains("dzbrief_request") && doc_["dzbrief_request"].is_object() &&
        doc_["dzbrief_request"].value("model", json()).is_string())
      model_ = doc_["dzbrief_request"]["model"].get<std::string>();
    findLevels();
  }

  std::vector<WindCondition> conditions() {
    std::vector<WindCondition> out;
    for (size_t i = 0; i < hours_; ++i) out.push_back(conditionAt(i));
    return out;
  }

 private:
  /// Levels: "10m" (above ground) or "925hPa" (with its geopotential height, MSL).
  struct Level {
    std::string suffix;
    bool pressure;
  };

  const json& hourly() const { return doc_["hourly"]; }

  double speedFactor(const std::string& key) const {
    const json units = has_units_ ? doc_["hourly_units"] : json::object();
    if (!units.contains(key)) {
      if (has_units_) fail(file_, "\"hourly_units\" has no unit for " + key);
      return kMsPerKmh;
    }
    const std::string u = units[key].is_string() ? units[key].get<std::string>() : "";
    if (u == "km/h") return kMsPerKmh;
    if (u == "m/s") return 1.0;
    if (u == "kn" || u == "kt") return kMsPerKnot;
    if (u == "mp/h" || u == "mph") return kMsPerMph;
    fail(file_, "\"hourly_units." + key + "\": unknown speed unit \"" + u + "\"");
  }

  const json& array(const std::string& key) const {
    const json& a = hourly()[key];
    if (!a.is_array() || a.size() != hours_)
      fail(file_, "\"hourly." + key + "\" must be an array of " + std::to_string(hours_) + " values");
    return a;
  }

  void findLevels() {
    for (auto it = hourly().begin(); it != hourly().end(); ++it) {
      const std::string& k = it.key();
      if (k.rfind("wind_speed_", 0) != 0) continue;
      const std::string suffix = k.substr(11);
      const bool pressure = suffix.size() > 3 && suffix.compare(suffix.size() - 3, 3, "hPa") == 0;
      const bool height = suffix.size() > 1 && suffix.back() == 'm' && std::isdigit(static_cast<unsigned char>(suffix[0]));
      if (!pressure && !height) continue;
      if (!hourly().contains("wind_direction_" + suffix))
        fail(file_, "\"hourly.wind_speed_" + suffix + "\" has no wind_direction_" + suffix);
      if (pressure && !hourly().contains("geopotential_height_" + suffix))
        fail(file_, "\"hourly.wind_speed_" + suffix + "\" needs geopotential_height_" + suffix);
      levels_.push_back({suffix, pressure});
    }
    if (levels_.empty()) fail(file_, "no wind_speed_* / wind_direction_* arrays in \"hourly\"");
  }

  UtcTime validTime(size_t i) const {
    const json& t = hourly()["time"][i];
    const std::string where = "\"hourly.time[" + std::to_string(i) + "]\"";
    if (t.is_number_integer()) return UtcTime(std::chrono::seconds(t.get<long long>()));  // timeformat=unixtime
    if (!t.is_string()) fail(file_, where + " must be a string or a Unix time");
    auto local = parseLocalDateTime(t.get<std::string>(), "UTC");  // the response's own clock, offset below
    if (!local) fail(file_, where + ": \"" + t.get<std::string>() + "\" is not a date and time YYYY-MM-DDTHH:MM");
    return *local - std::chrono::seconds(utc_offset_s_);
  }

  /// Height above the landing area of level l at hour i; nullopt (with a warning) without data.
  std::optional<double> levelHeight(const Level& l, size_t i, std::vector<std::string>& warnings) const {
    if (!l.pressure) return std::atof(l.suffix.c_str());
    const json& z = array("geopotential_height_" + l.suffix)[i];
    if (z.is_null()) {
      warnings.push_back("the " + l.suffix + " level has no height (null) at this hour and was dropped");
      return std::nullopt;
    }
    if (!z.is_number())
      fail(file_, "\"hourly.geopotential_height_" + l.suffix + "[" + std::to_string(i) + "]\" must be a number");
    return z.get<double>() - o_.field_elevation_m;
  }

  std::vector<WindLevel> levelsAt(size_t i, std::vector<std::string>& warnings) const {
    std::vector<WindLevel> wl;
    for (const auto& l : levels_) {
      const json& s = array("wind_speed_" + l.suffix)[i];
      const json& d = array("wind_direction_" + l.suffix)[i];
      const std::string where = "\"hourly.wind_speed_" + l.suffix + "[" + std::to_string(i) + "]\"";
      if (s.is_null() || d.is_null()) {
        warnings.push_back("the " + l.suffix + " level has no data (null) at this hour and was dropped");
        continue;
      }
      if (!s.is_number() || !d.is_number()) fail(file_, where + ": speed and direction must be numbers");
      const std::optional<double> h = levelHeight(l, i, warnings);
      if (!h || *h < 0) continue;  // no height, or a pressure level below the ground
      wl.push_back({*h, fromDirection(file_, where, d.get<double>(), s.get<double>() * speedFactor("wind_speed_" + l.suffix))});
    }
    std::sort(wl.begin(), wl.end(), [](const WindLevel& a, const WindLevel& b) { return a.height_m < b.height_m; });
    wl.erase(std::unique(wl.begin(), wl.end(),
                         [](const WindLevel& a, const WindLevel& b) { return std::abs(a.height_m - b.height_m) < 1.0; }),
             wl.end());
    return wl;
  }

  void readGusts(size_t i, WindCondition& c) const {
    if (!hourly().contains("wind_gusts_10m")) return;
    const json& g = array("wind_gusts_10m")[i];
    if (g.is_number()) {
      c.spread.gust_ms = g.get<double>() * speedFactor("wind_gusts_10m");
      if (c.spread.gust_ms > c.wind.surface().speed() + 0.5)
        c.warnings.push_back("gusts to " + knots(c.spread.gust_ms) + " at 10 m: the limits are checked against them");
    } else if (!g.is_null()) {
      fail(file_, "\"hourly.wind_gusts_10m[" + std::to_string(i) + "]\" must be a number");
    }
  }

  WindCondition conditionAt(size_t i) const {
    const UtcTime valid = validTime(i);
    WindCondition c;
    c.warnings = warnings_;
    std::vector<WindLevel> wl = levelsAt(i, c.warnings);
    const std::string stamp = formatInZone(valid, o_.time_zone, "%Y-%m-%d %H:%M %Z");
    c.wind = profileOf(file_ + " (" + stamp + ")", std::move(wl));
    c.coverage = WindCoverage::kProfile;
    c.surface_measured = c.wind.levels().front().height_m <= 10.0;
    c.valid_utc = valid;
    c.label = "open-meteo-" + localStamp(valid, o_.time_zone);
    c.source = "Open-Meteo forecast (" + model_ + ")";
    readGusts(i, c);
    return c;
  }

  const std::string& file_;
  const WindSourceOptions& o_;
  json doc_;
  size_t hours_ = 0;
  bool has_units_ = false;
  int utc_offset_s_ = 0;
  std::string model_ = "best match";
  std::vector<std::string> warnings_;  ///< about the whole file, repeated on every hour
  std::vector<Level> levels_;
};

}  // namespace

std::vector<WindCondition> parseOpenMeteo(const std::string& text, const std::string& file,
                                          const WindSourceOptions& o) {
  return OpenMeteoReader(text, file, o).conditions();
}

// ---------------------------------------------------------------- detection, combination, selection

std::vector<WindCondition> loadWinds(const std::string& path, const WindSourceOptions& o) {
  std::string text, error;
  if (!readTextFile(path, text, error, 64u << 20)) throw InputError(error);
  const std::string t = stripBom(trim(text));
  if (t.empty()) fail(path, "the file is empty");
  if (t[0] == '{') return parseOpenMeteo(text, path, o);
  const std::string first_line = trim(t.substr(0, t.find('\n')));
  if (first_line.rfind("alt_ft", 0) == 0) return {parseProfileCsv(text, path)};
  static const std::regex kFbHeader(R"((^|\n)\s*FT\s+\d{4,5}(\s+\d{4,5})+\s*(\r?\n|$))");
  if (std::regex_search(t, kFbHeader)) return {parseWindsAloft(text, path, o)};
  static const std::regex kMetarStart(R"(((METAR|SPECI)\s+)?[A-Z][A-Z0-9]{3}\s+\d{6}Z\s.*)");
  static const std::regex kFetchStamp(R"(\d{4}/\d{2}/\d{2} \d{2}:\d{2}\s*)");
  if (std::regex_match(first_line, kMetarStart) || std::regex_match(first_line, kFetchStamp))
    return {parseMetar(text, path, o)};
  fail(path, "not a wind file: expected an Open-Meteo JSON, a CSV with header alt_ft,from_deg,speed_kt, an FB "
             "winds-aloft bulletin (with its FT header line) or METAR reports (\"METAR KF70 121853Z 28012KT ...\")");
}

std::vector<WindCondition> combineWinds(const std::vector<std::vector<WindCondition>>& sources,
                                        const std::vector<std::string>& names) {
  const WindCondition* surface = nullptr;
  const std::vector<WindCondition>* upper = nullptr;
  std::string surface_name, upper_name;
  for (size_t i = 0; i < sources.size(); ++i) {
    if (sources[i].empty()) continue;
    const bool is_surface = sources[i].front().coverage == WindCoverage::kSurface;
    if (is_surface ? surface != nullptr : upper != nullptr)
      throw InputError(names[i] + ": give at most one " +
                       (is_surface ? std::string("surface observation (METAR), already given as ") + surface_name
                                   : std::string("forecast or profile, already given as ") + upper_name));
    if (is_surface) {
      surface = &sources[i].front();
      surface_name = names[i];
    } else {
      upper = &sources[i];
      upper_name = names[i];
    }
  }
  if (!upper) {
    if (!surface) throw InputError("no wind conditions in any of the sources");
    return {*surface};
  }
  std::vector<WindCondition> out;
  for (const WindCondition& u : *upper) {
    WindCondition c = u;
    if (surface) {
      constexpr double kReplacedBelowM = 30.48;  // 100 ft: forecast levels this low are the observation's to give
      std::vector<WindLevel> levels{{0.0, surface->wind.surface()}};
      for (const WindLevel& l : u.wind.levels())
        if (l.height_m > kReplacedBelowM) levels.push_back(l);
      c.wind = WindProfile(std::move(levels));
      c.surface_measured = true;
      c.coverage = WindCoverage::kProfile;
      c.spread = surface->spread;
      c.label = surface->label + "+" + u.label;
      c.source = surface->source + "; aloft: " + u.source;
      c.warnings.insert(c.warnings.begin(), surface->warnings.begin(), surface->warnings.end());
      if (surface->valid_utc && u.valid_utc) {
        const double hours = std::chrono::duration<double>(*surface->valid_utc - *u.valid_utc).count() / 3600.0;
        if (std::abs(hours) > 3.0)
          c.warnings.push_back("the METAR was observed " + std::to_string(static_cast<int>(std::lround(std::abs(hours)))) +
                               " h " + (hours < 0 ? "before" : "after") + " the time the winds aloft are valid for");
      }
    } else if (!u.surface_measured) {
      c.warnings.push_back("no surface wind in this source: the lowest level (" +
                           std::to_string(static_cast<int>(std::lround(metresToFeet(u.wind.levels().front().height_m)))) +
                           " ft AGL) is used down to the ground; add a METAR for the surface");
    }
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<WindCondition> selectValidTimes(std::vector<WindCondition> conditions, std::optional<UtcTime> from,
                                            std::optional<UtcTime> to, const std::string& zone) {
  if (!from && !to) return conditions;
  std::vector<WindCondition> out;
  std::optional<UtcTime> first, last;
  for (auto& c : conditions) {
    if (!c.valid_utc) throw InputError(c.source + " has no valid time to select by");
    if (!first || *c.valid_utc < *first) first = c.valid_utc;
    if (!last || *c.valid_utc > *last) last = c.valid_utc;
    if ((!from || *c.valid_utc >= *from) && (!to || *c.valid_utc <= *to)) out.push_back(std::move(c));
  }
  if (out.empty())
    throw InputError("no forecast time between " +
                     (from ? formatInZone(*from, zone) : std::string("the start")) + " and " +
                     (to ? formatInZone(*to, zone) : std::string("the end")) + "; the winds cover " +
                     formatInZone(*first, zone) + " to " + formatInZone(*last, zone));
  return out;
}

}  // namespace dzbrief
