#include "verify/separation_check.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/units.h"

namespace dzbrief {

namespace {

// Where a canopy is at one instant of the load's clock.
struct Where {
  enum class Phase { kNotYet, kFlying, kLanded, kGone } phase = Phase::kNotYet;
  double north = 0, east = 0, h = 0;
};

// The track at each instant k * step: linear between its rows (0.1 s apart
// or less in a plan.csv), on its touchdown spot for `ground_s` after it.
std::vector<Where> sampled(const LoadTrackRows& track, double step, size_t instants, double ground_s) {
  std::vector<Where> out(instants);
  const auto& rows = track.rows;
  if (rows.empty()) return out;
  const double t_open = track.opening_clock_s + rows.front().t;
  const double t_down = track.opening_clock_s + rows.back().t;
  size_t r = 0;
  for (size_t k = 0; k < instants; ++k) {
    const double t = k * step;
    Where& w = out[k];
    if (t < t_open) continue;
    if (t >= t_down) {
      w.phase = t <= t_down + ground_s ? Where::Phase::kLanded : Where::Phase::kGone;
      w.north = rows.back().north;
      w.east = rows.back().east;
      w.h = 0.0;
      continue;
    }
    const double local = t - track.opening_clock_s;
    while (r + 1 < rows.size() && rows[r + 1].t <= local) ++r;
    const TrackRow& a = rows[r];
    const TrackRow& b = rows[std::min(r + 1, rows.size() - 1)];
    const double u = b.t > a.t ? std::clamp((local - a.t) / (b.t - a.t), 0.0, 1.0) : 0.0;
    w.phase = Where::Phase::kFlying;
    w.north = a.north + u * (b.north - a.north);
    w.east = a.east + u * (b.east - a.east);
    w.h = a.h + u * (b.h - a.h);
  }
  return out;
}

}  // namespace

const PairSeparation* SeparationVerdict::closest() const {
  const PairSeparation* best = nullptr;
  for (const PairSeparation& p : pairs)
    if (!best || p.min_horizontal_m < best->min_horizontal_m ||
        (std::isinf(p.min_horizontal_m) && std::isinf(best->min_horizontal_m) && p.min_distance_m < best->min_distance_m))
      best = &p;
  return best;
}

SeparationVerdict checkSeparationIndependently(const std::vector<LoadTrackRows>& tracks, const SeparationRule& rule,
                                               double step_s) {
  SeparationVerdict v;
  v.step_s = step_s;
  double end = 0.0;
  for (const LoadTrackRows& k : tracks)
    if (!k.rows.empty()) end = std::max(end, k.opening_clock_s + k.rows.back().t);
  // On the ground a canopy holds its spot for the interval, or (spread) to the end of the load.
  const bool spread = rule.touchdown == SeparationRule::Touchdown::kSpread;
  const double ground_s = spread ? 1e9 : rule.touchdown_interval_s;
  v.instants = static_cast<size_t>(std::ceil(end / step_s)) + 1;
  std::vector<std::vector<Where>> at;
  for (const LoadTrackRows& k : tracks) at.push_back(sampled(k, step_s, v.instants, ground_s));

  using Phase = Where::Phase;
  for (size_t a = 0; a < tracks.size(); ++a)
    for (size_t b = a + 1; b < tracks.size(); ++b) {
      PairSeparation p;
      p.a = a;
      p.b = b;
      for (size_t k = 0; k < v.instants; ++k) {
        const Where& x = at[a][k];
        const Where& y = at[b][k];
        const bool x_here = x.phase == Phase::kFlying || x.phase == Phase::kLanded;
        const bool y_here = y.phase == Phase::kFlying || y.phase == Phase::kLanded;
        if (!x_here || !y_here) continue;
        const double horizontal = std::hypot(x.north - y.north, x.east - y.east);
        const double vertical = std::abs(x.h - y.h);
        const bool both_flying = x.phase == Phase::kFlying && y.phase == Phase::kFlying;
        const double t = k * step_s;
        if (both_flying) {
          const double d = std::hypot(horizontal, vertical);
          if (d < p.min_distance_m) {
            p.min_distance_m = d;
            p.min_distance_t_s = t;
          }
          if (vertical < rule.vertical_m && horizontal < p.min_horizontal_m) {
            p.min_horizontal_m = horizontal;
            p.min_horizontal_t_s = t;
            p.min_horizontal_north_m = (x.north + y.north) / 2;
            p.min_horizontal_east_m = (x.east + y.east) / 2;
            p.min_horizontal_h_m = (x.h + y.h) / 2;
          }
        }
        const double needed = both_flying ? rule.horizontal_m : rule.touchdown_spacing_m;
        if (p.separated && vertical < rule.vertical_m && horizontal < needed) {
          p.separated = false;
          p.failure = fmt::format(
              "{} and {} at {:.1f} s of the load: {:.0f} m ({:.0f} ft) apart over the ground and {:.0f} m ({:.0f} ft) "
              "in height, {}",
              tracks[a].name, tracks[b].name, t, horizontal, metresToFeet(horizontal), vertical, metresToFeet(vertical),
              both_flying ? fmt::format("where the rule asks {:.0f} m over the ground or {:.0f} m in height",
                                        rule.horizontal_m, rule.vertical_m)
                          : fmt::format("one on the ground, where the rule asks {:.0f} m from its touchdown spot",
                                        rule.touchdown_spacing_m));
        }
      }
      v.separated = v.separated && p.separated;
      v.pairs.push_back(p);
    }
  return v;
}

}  // namespace dzbrief
