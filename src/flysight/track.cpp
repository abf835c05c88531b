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

namespace {

const char* const kNeededColumns[] = {"time", "lat", "lon", "hMSL", "velN", "velE", "velD"};
const char* const kBackwards = "time not after the row before";

/// Reads a FlySight 1 or 2 file line by line into a Track.
class FlySightReader {
 public:
  explicit FlySightReader(const std::string& file) { track_.file = file; }

  void line(std::string text, size_t line_no) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty()) return;
    if (line_no == 1) fs2_ = text.rfind("$FLYS", 0) == 0;
    const std::vector<std::string> cells = split(text);
    if (col_.empty()) return header(cells, line_no);
    if (fs2_) {
      if (text.rfind("$GNSS,", 0) != 0) return;  // $DATA, $VAR, other sensors
    } else if (cells[0].empty() || cells[0][0] == '(' || text[0] == ',') {
      return;  // FlySight 1 units line
    }
    row(cells, line_no);
  }
  /// FlySight 2 puts its header within the first lines: past them, give up.
  bool gaveUp() const { return gave_up_; }

  Track finish() {
    const std::string& file = track_.file;
    if (col_.empty()) fail(file, fs2_ ? "not a FlySight 2 track: no $COL,GNSS line" : "not a FlySight track: no header");
    track_.format = fs2_ ? "FlySight 2" : "FlySight 1";
    if (fs2_)
      for (const char* c : kNeededColumns)
        if (!col_.count(c)) fail(file, std::string("not a FlySight 2 track: $COL,GNSS has no \"") + c + "\"");
    const size_t backwards = track_.dropped_rows.count(kBackwards) ? track_.dropped_rows.at(kBackwards) : 0;
    if (backwards > track_.points.size())
      fail(file, "time goes backwards in " + std::to_string(backwards) + " rows (first: line " +
                     std::to_string(track_.first_dropped_line.at(kBackwards)) +
                     "): the rows are out of time order; sort the file by its time column");
    if (track_.points.size() < 50) {
      std::string why = "too short: " + std::to_string(track_.points.size()) + " valid rows";
      for (const auto& n : track_.droppedRowNotes()) why += "; " + n;
      fail(file, why);
    }
    return std::move(track_);
  }

 private:
  void header(const std::vector<std::string>& cells, size_t line_no) {
    if (fs2_) {
      if (cells.size() > 2 && cells[0] == "$COL" && cells[1] == "GNSS")
        for (size_t i = 2; i < cells.size(); ++i) col_[cells[i]] = i - 1;  // data rows keep "$GNSS" at 0
      else
        gave_up_ = line_no > 50;
      return;
    }
    for (size_t i = 0; i < cells.size(); ++i) col_[cells[i]] = i;
    for (const char* c : kNeededColumns)
      if (!col_.count(c)) fail(track_.file, std::string("not a FlySight track: the header has no \"") + c + "\" column");
  }

  bool value(const std::vector<std::string>& cells, const char* name, double& out) {
    const size_t i = col_[name];
    if (i >= cells.size()) return false;
    char* end = nullptr;
    out = std::strtod(cells[i].c_str(), &end);
    return !cells[i].empty() && *end == '\0' && std::isfinite(out);
  }

  void drop(const char* reason, size_t line_no) {
    if (track_.dropped_rows[reason]++ == 0) track_.first_dropped_line[reason] = line_no;
  }

  void row(const std::vector<std::string>& cells, size_t line_no) {
    TrackPoint p;
    double secs;
    const size_t ti = col_["time"];
    if (ti >= cells.size() || !secondsOf(cells[ti], secs)) return drop("no readable time", line_no);
    if (!value(cells, "lat", p.lat) || !value(cells, "lon", p.lon) || !value(cells, "hMSL", p.h_msl) ||
        !value(cells, "velN", p.vel_n) || !value(cells, "velE", p.vel_e) || !value(cells, "velD", p.vel_d))
      return drop("a value that is not a number", line_no);
    if (std::abs(p.lat) > 90 || std::abs(p.lon) > 180 || std::abs(p.h_msl) > 20000 || std::abs(p.vel_n) > 150 ||
        std::abs(p.vel_e) > 150 || std::abs(p.vel_d) > 150)
      return drop("impossible coordinates or speeds", line_no);
    if (track_.points.empty()) {
      t0_ = secs;
      track_.start_time = cells[ti];
    }
    if (last_ >= 0 && secs + day_ < last_ - 43200) day_ += 86400;  // past midnight
    p.t = secs + day_ - t0_;
    if (!track_.points.empty() && p.t <= track_.points.back().t) return drop(kBackwards, line_no);
    last_ = secs + day_;
    track_.points.push_back(p);
  }

  Track track_;
  std::map<std::string, size_t> col_;
  bool fs2_ = false;
  bool gave_up_ = false;
  double t0_ = 0, day_ = 0, last_ = -1;
};

}  // namespace

Track parseFlySight(const std::string& text, const std::string& file) {
  FlySightReader reader(file);
  std::istringstream in(text);
  size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    reader.line(line, ++line_no);
    if (reader.gaveUp()) break;
  }
  return reader.finish();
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
