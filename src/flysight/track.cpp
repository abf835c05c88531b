#include "flysight/track.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/units.h"
#include "site/geo_frame.h"

namespace dzbrief {

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& msg) { throw InputError(file + ": " + msg); }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) out.push_back(c);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// Seconds since midnight from "...THH:MM:SS.sssZ" (tracks do not span days in practice).
bool secondsOf(const std::string& iso, double& out) {
  auto t = iso.find('T');
  if (t == std::string::npos || iso.size() < t + 9) return false;
  int hh, mm;
  double ss;
  if (std::sscanf(iso.c_str() + t + 1, "%2d:%2d:%lf", &hh, &mm, &ss) != 3) return false;
  out = hh * 3600.0 + mm * 60.0 + ss;
  return true;
}

}  // namespace

Track parseFlySight(const std::string& text, const std::string& file) {
  Track track;
  track.file = file;
  std::istringstream in(text);
  std::string line;
  std::map<std::string, size_t> col;
  bool fs2 = false;
  size_t line_no = 0;
  double t0 = 0, day = 0, last = -1;
  auto need = {"time", "lat", "lon", "hMSL", "velN", "velE", "velD"};
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line_no == 1) fs2 = line.rfind("$FLYS", 0) == 0;
    std::vector<std::string> cells = split(line);
    if (col.empty()) {
      if (fs2) {
        if (cells.size() > 2 && cells[0] == "$COL" && cells[1] == "GNSS")
          for (size_t i = 2; i < cells.size(); ++i) col[cells[i]] = i - 1;  // data rows keep "$GNSS" at 0
        else if (line_no > 50)
          break;
        continue;
      }
      for (size_t i = 0; i < cells.size(); ++i) col[cells[i]] = i;
      for (const char* c : need)
        if (!col.count(c))
          fail(file, std::string("not a FlySight track: the header has no \"") + c + "\" column");
      continue;
    }
    if (fs2) {
      if (line.rfind("$GNSS,", 0) != 0) continue;  // $DATA, $VAR, other sensors
    } else if (cells[0].empty() || cells[0][0] == '(' || line[0] == ',') {
      continue;  // FlySight 1 units line
    }
    auto value = [&](const char* name, double& out) {
      size_t i = col[name];
      if (i >= cells.size()) return false;
      char* end = nullptr;
      out = std::strtod(cells[i].c_str(), &end);
      return !cells[i].empty() && *end == '\0' && std::isfinite(out);
    };
    TrackPoint p;
    double secs;
    size_t ti = col["time"];
    auto drop = [&](const char* reason) {
      if (track.dropped_rows[reason]++ == 0) track.first_dropped_line[reason] = line_no;
    };
    if (ti >= cells.size() || !secondsOf(cells[ti], secs)) {
      drop("no readable time");
      continue;
    }
    if (!value("lat", p.lat) || !value("lon", p.lon) || !value("hMSL", p.h_msl) || !value("velN", p.vel_n) ||
        !value("velE", p.vel_e) || !value("velD", p.vel_d)) {
      drop("a value that is not a number");
      continue;
    }
    if (std::abs(p.lat) > 90 || std::abs(p.lon) > 180 || std::abs(p.h_msl) > 20000 || std::abs(p.vel_n) > 150 ||
        std::abs(p.vel_e) > 150 || std::abs(p.vel_d) > 150) {
      drop("impossible coordinates or speeds");
      continue;
    }
    if (track.points.empty()) {
      t0 = secs;
      track.start_time = cells[ti];
    }
    if (last >= 0 && secs + day < last - 43200) day += 86400;  // past midnight
    p.t = secs + day - t0;
    if (!track.points.empty() && p.t <= track.points.back().t) {
      drop("time not after the row before");
      continue;
    }
    last = secs + day;
    track.points.push_back(p);
  }
  if (col.empty()) fail(file, fs2 ? "not a FlySight 2 track: no $COL,GNSS line" : "not a FlySight track: no header");
  track.format = fs2 ? "FlySight 2" : "FlySight 1";
  if (fs2)
    for (const char* c : need)
      if (!col.count(c)) fail(file, std::string("not a FlySight 2 track: $COL,GNSS has no \"") + c + "\"");
  const size_t backwards = track.dropped_rows.count("time not after the row before")
                               ? track.dropped_rows.at("time not after the row before")
                               : 0;
  if (backwards > track.points.size())
    fail(file, "time goes backwards in " + std::to_string(backwards) + " rows (first: line " +
                   std::to_string(track.first_dropped_line.at("time not after the row before")) +
                   "): the rows are out of time order; sort the file by its time column");
  if (track.points.size() < 50) {
    std::string why = "too short: " + std::to_string(track.points.size()) + " valid rows";
    for (const auto& n : track.droppedRowNotes()) why += "; " + n;
    fail(file, why);
  }
  return track;
}

std::vector<std::string> Track::droppedRowNotes() const {
  std::vector<std::string> out;
  for (const auto& [reason, n] : dropped_rows)
    out.push_back(std::to_string(n) + (n == 1 ? " row" : " rows") + " left out for " + reason + " (first: line " +
                  std::to_string(first_dropped_line.at(reason)) + ")");
  return out;
}

Track loadFlySight(const std::string& path) {
  std::string text, error;
  if (!readTextFile(path, text, error, 128u << 20)) throw InputError(error);
  if (text.empty()) fail(path, "the file is empty");
  return parseFlySight(text, path);
}

CanopyPhase findCanopyPhase(const Track& track) {
  const auto& p = track.points;
  auto window = [&](size_t i, double seconds, auto pred) {  // pred holds for `seconds` from i
    for (size_t j = i; j < p.size() && p[j].t - p[i].t <= seconds; ++j)
      if (!pred(p[j])) return false;
    return p.back().t - p[i].t >= seconds;
  };
  auto speed = [](const TrackPoint& q) { return std::hypot(q.vel_n, q.vel_e); };
  CanopyPhase out;
  size_t i = 0;
  // Freefall: descending faster than 25 m/s for 3 s.
  for (; i < p.size(); ++i)
    if (window(i, 3.0, [](const TrackPoint& q) { return q.vel_d > 25.0; })) break;
  if (i < p.size()) {
    out.had_freefall = true;
    // Deployment: the first moment after freefall descending slower than 12 m/s for 3 s.
    for (; i < p.size(); ++i)
      if (window(i, 3.0, [](const TrackPoint& q) { return q.vel_d < 12.0; })) break;
  } else {
    // No freefall: the track starts under canopy if it starts flying and descending.
    for (i = 0; i < p.size(); ++i)
      if (window(i, 3.0, [&](const TrackPoint& q) { return q.vel_d > 1.5 && q.vel_d < 12.0 && speed(q) > 5.0; })) break;
  }
  if (i >= p.size()) fail(track.file, "no canopy flight found (no descent under canopy)");
  out.deploy = i;
  // Landing: moving slower than 3 m/s and no longer descending, for 3 s.
  size_t j = i;
  for (; j < p.size(); ++j)
    if (window(j, 3.0, [&](const TrackPoint& q) { return speed(q) < 3.0 && std::abs(q.vel_d) < 1.0; })) break;
  if (j >= p.size()) j = p.size() - 1;
  out.land = j;
  if (p[out.land].t - p[out.deploy].t < 30.0)
    fail(track.file, "the canopy flight is too short (" + std::to_string(static_cast<int>(p[out.land].t - p[out.deploy].t)) + " s)");
  return out;
}

CanopyFlight analyseCanopyFlight(const Track& track, const CanopyPhase& phase) {
  CanopyFlight f;
  const auto& p = track.points;
  const TrackPoint& land = p[phase.land];
  f.landing_lat = land.lat;
  f.landing_lon = land.lon;
  f.landing_h_msl = land.h_msl;
  LocalFrame frame({land.lat, land.lon});
  // Skip the first seconds after deployment (the canopy is still opening) and
  // the last ones (flare and landing) when estimating.
  const size_t a = phase.deploy, b = phase.land;
  std::vector<size_t> use;
  for (size_t i = a; i <= b; ++i)
    if (p[i].t - p[a].t > 5.0 && p[b].t - p[i].t > 5.0) use.push_back(i);
  if (use.size() < 20) fail(track.file, "the canopy flight is too short to estimate the wind");
  // Wind: ground velocity = air velocity + wind, with a constant horizontal
  // airspeed s: |g|^2 = 2 g.w + (s^2 - |w|^2), linear least squares in (w, c).
  Eigen::MatrixXd A(use.size(), 3);
  Eigen::VectorXd y(use.size());
  for (size_t k = 0; k < use.size(); ++k) {
    const TrackPoint& q = p[use[k]];
    A(k, 0) = 2 * q.vel_n;
    A(k, 1) = 2 * q.vel_e;
    A(k, 2) = 1.0;
    y(k) = q.vel_n * q.vel_n + q.vel_e * q.vel_e;
  }
  Eigen::Vector3d x = A.colPivHouseholderQr().solve(y);
  f.wind = {x(0), x(1)};
  double horizontal = std::sqrt(std::max(1.0, x(2) + x(0) * x(0) + x(1) * x(1)));
  std::vector<double> sinks;
  for (size_t i : use) sinks.push_back(p[i].vel_d);
  std::nth_element(sinks.begin(), sinks.begin() + sinks.size() / 2, sinks.end());
  double sink = std::max(0.5, sinks[sinks.size() / 2]);
  f.airspeed_ms = std::hypot(horizontal, sink);
  f.glide_ratio = horizontal / sink;

  // The trajectory, air-relative heading, bank from the turn rate, cost.
  for (size_t i = a; i <= b; ++i) {
    LocalPoint lp = frame.toLocal({p[i].lat, p[i].lon});
    f.t.push_back(p[i].t - p[a].t);
    f.north.push_back(lp.north);
    f.east.push_back(lp.east);
    f.h.push_back(p[i].h_msl - land.h_msl);
    double psi = std::atan2(p[i].vel_e - f.wind.east, p[i].vel_n - f.wind.north);
    if (!f.heading.empty()) psi = f.heading.back() + wrapPi(psi - f.heading.back());  // unwrapped
    f.heading.push_back(psi);
  }
  const size_t n = f.t.size();
  std::vector<double> rate(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    size_t lo = i > 0 ? i - 1 : i, hi = i + 1 < n ? i + 1 : i;
    if (f.t[hi] > f.t[lo]) rate[i] = (f.heading[hi] - f.heading[lo]) / (f.t[hi] - f.t[lo]);
  }
  // Smooth the turn rate over about 1 s.
  f.bank.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    double sum = 0;
    int count = 0;
    for (size_t j = i; j-- > 0 && f.t[i] - f.t[j] <= 0.5;) sum += rate[j], ++count;
    for (size_t j = i; j < n && f.t[j] - f.t[i] <= 0.5; ++j) sum += rate[j], ++count;
    double smoothed = sum / std::max(count, 1);
    f.bank[i] = std::atan(smoothed * f.airspeed_ms / kGravity);
  }
  f.cost.assign(n, 0.0);
  for (size_t i = 1; i < n; ++i)
    f.cost[i] = f.cost[i - 1] + 0.5 * (f.bank[i] * f.bank[i] + f.bank[i - 1] * f.bank[i - 1]) * (f.t[i] - f.t[i - 1]);
  return f;
}

}  // namespace dzbrief
