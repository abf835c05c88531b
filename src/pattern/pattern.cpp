#include "pattern/pattern.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/unit_words.h"
#include "core/units.h"

namespace dzbrief {

namespace {

/// Runs of one bank sign closer than this merge: a schedule that eases off
/// for a moment mid-turn is still one turn to the pilot. The smoother's
/// knots are 6 s apart, so a long gentle turn can ease to wings level for
/// a few seconds between two knots: Prairie Strip 045 deg/5 kt, one right
/// turn of 3-5 deg bank, was six turns on the sheet with 2 s. A straight
/// leg of a pattern (a base) is longer than this.
constexpr double kMergeGapS = 6.0;
/// A leg shorter than this is a pause between turns, not a leg with a name.
constexpr double kMinLegS = 4.0;
/// How long before and after a turn its ground tracks and speed are measured.
constexpr double kTrackWindowS = 1.0;

/// Where a leg's ground track puts it relative to the landing direction.
constexpr double kFinalWithinDeg = 30.0;     ///< final: within this of the landing heading
constexpr double kDownwindWithinDeg = 30.0;  ///< downwind: within this of its reciprocal
constexpr double kBaseWithinDeg = 35.0;      ///< base: within this of square to it

struct Run {
  size_t first, last;  // sample indices
  int sign;
};

int bankSign(double bank) {
  const double threshold = degToRad(kTurnBankDeg);
  return bank > threshold ? 1 : bank < -threshold ? -1 : 0;
}

/// Ground track and speed over kTrackWindowS before (direction -1) or after
/// (+1) sample i: the straight flight either side of a turn.
void groundVelocity(const std::vector<FlightSample>& s, size_t i, int direction, double& track, double& speed) {
  size_t a = i, b = i;
  if (direction < 0)
    while (a > 0 && s[i].t - s[a].t < kTrackWindowS) --a;
  if (direction > 0 || a == i)  // a turn from the very first sample: its first second
    while (b + 1 < s.size() && s[b].t - s[i].t < kTrackWindowS) ++b;
  const double dn = s[b].state.north - s[a].state.north, de = s[b].state.east - s[a].state.east;
  const double dt = s[b].t - s[a].t;
  track = std::atan2(de, dn);
  speed = dt > 0 ? std::hypot(dn, de) / dt : 0.0;
}

/// Runs of one bank sign, with short gaps of the same sign merged.
std::vector<Run> bankRuns(const std::vector<FlightSample>& s) {
  std::vector<Run> runs;
  for (size_t i = 0; i < s.size(); ++i) {
    const int sign = bankSign(s[i].bank);
    if (sign == 0) continue;
    if (!runs.empty() && runs.back().sign == sign &&
        (runs.back().last + 1 == i || s[i].t - s[runs.back().last].t < kMergeGapS)) {
      runs.back().last = i;
    } else {
      runs.push_back({i, i, sign});
    }
  }
  return runs;
}

double headingChange(const std::vector<FlightSample>& s, size_t first, size_t last) {
  double change = 0;
  for (size_t i = first; i < last; ++i) change += wrapPi(s[i + 1].state.heading - s[i].state.heading);
  return change;
}


}  // namespace

PatternDescription describePattern(const std::vector<FlightSample>& s, double landing_heading_rad) {
  PatternDescription out;
  if (s.size() < 2) return out;
  for (const Run& r : bankRuns(s)) {
    // The bank of a sample holds until the next one: the turn runs from the
    // first banked sample to the first sample after the last banked one.
    const size_t first = r.first, last = std::min(r.last + 1, s.size() - 1);
    const double change = headingChange(s, first, last);
    if (std::abs(change) < degToRad(kMinTurnDeg)) continue;
    Turn t;
    t.start_t_s = s[first].t;
    t.end_t_s = s[last].t;
    t.start_h_m = s[first].state.h;
    t.end_h_m = s[last].state.h;
    t.start_north_m = s[first].state.north;
    t.start_east_m = s[first].state.east;
    t.right = change > 0;
    t.heading_change_rad = std::abs(change);
    for (size_t i = first; i <= last; ++i) t.max_bank_rad = std::max(t.max_bank_rad, std::abs(s[i].bank));
    double speed_before = 0;
    groundVelocity(s, first, -1, t.track_before_rad, speed_before);
    groundVelocity(s, last, +1, t.track_after_rad, t.ground_speed_after_ms);
    t.crab_after_rad = wrapPi(s[last].state.heading - t.track_after_rad);
    out.turns.push_back(t);
  }
  // The legs: what lies between the turns, from the opening to touchdown.
  auto at = [&](double t) {
    auto it = std::lower_bound(s.begin(), s.end(), t, [](const FlightSample& a, double v) { return a.t < v; });
    return it == s.end() ? s.back() : *it;
  };
  auto addLeg = [&](double t0, double t1) {
    if (t1 - t0 < kMinLegS) return;
    const FlightSample a = at(t0), b = at(t1);
    Leg leg;
    leg.start_t_s = a.t;
    leg.end_t_s = b.t;
    leg.start_h_m = a.state.h;
    leg.end_h_m = b.state.h;
    leg.track_rad = std::atan2(b.state.east - a.state.east, b.state.north - a.state.north);
    out.legs.push_back(leg);
  };
  double from = s.front().t;
  for (const Turn& t : out.turns) {
    addLeg(from, t.start_t_s);
    from = t.end_t_s;
  }
  addLeg(from, s.back().t);
  // Name the legs backwards from touchdown while they fit a pattern.
  const size_t n = out.legs.size();
  auto off = [](const Leg& l, double reference) { return radToDeg(std::abs(wrapPi(l.track_rad - reference))); };
  if (n >= 1 && off(out.legs[n - 1], landing_heading_rad) <= kFinalWithinDeg) {
    out.legs[n - 1].name = "final";
    if (n >= 2 && std::abs(off(out.legs[n - 2], landing_heading_rad) - 90.0) <= kBaseWithinDeg) {
      out.legs[n - 2].name = "base";
      if (n >= 3 && off(out.legs[n - 3], landing_heading_rad + kPi) <= kDownwindWithinDeg) {
        out.legs[n - 3].name = "downwind";
        out.standard = true;
        out.left_hand = wrapPi(out.legs[n - 1].track_rad - out.legs[n - 2].track_rad) < 0;
      }
    }
  }
  return out;
}

std::string PatternDescription::words() const {
  // "track": over the ground, which differs from the heading by the crab
  // (the sheet's final heading is the canopy's).
  auto legWords = [](const Leg& l) {
    return fmt::format("{} from {} on a {:03.0f}\u00b0 track", l.name, heightWords(l.start_h_m), headingDeg(l.track_rad));
  };
  if (standard) {
    const size_t n = legs.size();
    return fmt::format("{} pattern: {}, {}, {}.", left_hand ? "Left-hand" : "Right-hand", legWords(legs[n - 3]),
                       legWords(legs[n - 2]), legWords(legs[n - 1]));
  }
  std::string text = turns.empty() ? std::string("No turns: straight in")
                                   : fmt::format("Not a downwind-base-final pattern: fly it by its {} turn{} (table)",
                                                 turns.size(), turns.size() == 1 ? "" : "s");
  if (!legs.empty() && legs.back().name == "final") text += "; " + legWords(legs.back());
  return text + ".";
}

std::string offsetInWords(double north_m, double east_m) {
  const long n = std::lround(north_m), e = std::lround(east_m);
  std::string text;
  if (n != 0) text = fmt::format("{} m {}", std::labs(n), n > 0 ? "N" : "S");
  if (e != 0) text += fmt::format("{}{} m {}", text.empty() ? "" : ", ", std::labs(e), e > 0 ? "E" : "W");
  return text.empty() ? "at the origin" : text;
}

}  // namespace dzbrief
