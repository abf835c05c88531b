#include "site/traffic.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dzbrief {

namespace {
// landingConflict skips a track's pieces above vertical_m + this (every point
// before its first lower one), for margins up to it.
constexpr double kLowMarginCapM = 20.0;
}  // namespace

double SeparationRule::groundSeconds() const {
  return touchdown == Touchdown::kSpread ? std::numeric_limits<double>::infinity() : touchdown_interval_s;
}

const char* touchdownModeName(SeparationRule::Touchdown mode) {
  switch (mode) {
    case SeparationRule::Touchdown::kSpread:
      return "spread";
    case SeparationRule::Touchdown::kSequence:
      return "sequence";
  }
  return "?";
}

Traffic::Traffic(SeparationRule rule, std::vector<TrafficTrack> tracks) : rule_(rule), tracks_(std::move(tracks)) {
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), [](const TrafficTrack& k) { return k.points.empty(); }),
                tracks_.end());
  for (const TrafficTrack& k : tracks_) {
    first_t_.push_back(k.points.front().t);
    last_t_.push_back(k.points.back().t);
    size_t low = 0;
    while (low < k.points.size() && k.points[low].h >= rule_.vertical_m + kLowMarginCapM) ++low;
    first_low_.push_back(low);
  }
}

const TrafficTrack* Traffic::conflict(double t, double north, double east, double h, double margin_m) const {
  const double ground_s = rule_.groundSeconds();
  for (size_t k = 0; k < tracks_.size(); ++k) {
    if (t < first_t_[k] || t > last_t_[k] + ground_s) continue;
    const auto& pts = tracks_[k].points;
    double n, e, z, horizontal;
    if (t >= last_t_[k]) {  // landed: on its spot
      n = pts.back().north;
      e = pts.back().east;
      z = 0.0;
      horizontal = rule_.touchdown_spacing_m;
    } else {
      auto it = std::upper_bound(pts.begin(), pts.end(), t,
                                 [](double v, const TrafficTrack::Point& p) { return v < p.t; });
      const TrafficTrack::Point& b = *it;
      const TrafficTrack::Point& a = *(it - 1);
      const double u = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
      n = a.north + u * (b.north - a.north);
      e = a.east + u * (b.east - a.east);
      z = a.h + u * (b.h - a.h);
      horizontal = rule_.horizontal_m;
    }
    const double dz = std::abs(h - z);
    if (!(dz >= rule_.vertical_m + margin_m) && !(std::hypot(north - n, east - e) >= horizontal + margin_m))
      return &tracks_[k];
  }
  return nullptr;
}

bool Traffic::nearATouchdownSpot(double north, double east, double h, double margin_m) const {
  if (rule_.touchdown != SeparationRule::Touchdown::kSpread || !(h < rule_.vertical_m + margin_m)) return false;
  for (const TrafficTrack& k : tracks_)
    if (std::hypot(k.points.back().north - north, k.points.back().east - east) < rule_.touchdown_spacing_m + margin_m)
      return true;
  return false;
}

const TrafficTrack* Traffic::landingConflict(double t_down, double north, double east, double margin_m) const {
  const double t_up = t_down + rule_.groundSeconds();
  const double spacing = rule_.touchdown_spacing_m + margin_m;
  const double low = rule_.vertical_m + margin_m;
  // A spot that is not a number is never called separated (as in `conflict`).
  const bool unknown = !std::isfinite(north) || !std::isfinite(east) || !std::isfinite(t_down);
  for (size_t k = 0; k < tracks_.size(); ++k) {
    if (unknown) return &tracks_[k];
    // Down before this one (then `conflict` asked), or not yet open.
    if (last_t_[k] < t_down || first_t_[k] > t_up) continue;
    const auto& pts = tracks_[k].points;
    // Pieces before the first low point, or flown before t_down, cannot count.
    auto first_after = std::upper_bound(pts.begin(), pts.end(), t_down,
                                        [](double v, const TrafficTrack::Point& p) { return v < p.t; });
    size_t from = std::max<size_t>(1, static_cast<size_t>(first_after - pts.begin()));
    if (low <= rule_.vertical_m + kLowMarginCapM) from = std::max(from, first_low_[k]);
    // Each piece of the track flown while this canopy is on its spot and
    // the other is low: its nearest point to the spot. A piece is linear in
    // time, position and height, so the part of it that counts is one
    // interval of its parameter u.
    for (size_t i = from; i < pts.size(); ++i) {
      const TrafficTrack::Point& a = pts[i - 1];
      const TrafficTrack::Point& b = pts[i];
      if (a.t > t_up) break;
      double u0 = 0.0, u1 = 1.0;
      if (b.t > a.t) {
        u0 = std::max(u0, (t_down - a.t) / (b.t - a.t));
        u1 = std::min(u1, (t_up - a.t) / (b.t - a.t));
      }
      if (a.h != b.h) {  // where the height is below `low`
        const double u_low = (low - a.h) / (b.h - a.h);
        if (b.h < a.h) u0 = std::max(u0, u_low);
        else u1 = std::min(u1, u_low);
      } else if (a.h >= low) {
        continue;
      }
      if (!(u0 <= u1)) continue;
      const double dn = b.north - a.north, de = b.east - a.east;
      const double len2 = dn * dn + de * de;
      double u = len2 > 0.0 ? ((north - a.north) * dn + (east - a.east) * de) / len2 : u0;
      u = std::clamp(u, u0, u1);
      if (std::hypot(a.north + u * dn - north, a.east + u * de - east) < spacing) return &tracks_[k];
    }
  }
  return nullptr;
}

}  // namespace dzbrief
