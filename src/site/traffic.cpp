#include "site/traffic.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dzbrief {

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

}  // namespace dzbrief
