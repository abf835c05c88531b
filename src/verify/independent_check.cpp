#include "verify/independent_check.h"

#include <fmt/format.h>
#include <ogr_api.h>
#include <ogr_geometry.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace dzbrief {

namespace {

constexpr double kG = 9.80665;                  // m/s^2, as in the paper's eq. 3
constexpr double kPiHere = 3.14159265358979323846;
constexpr double kRk4Step = 0.02;               // s: five sub-steps per 0.1 s row
constexpr double kModelToleranceM = 0.5;        // track against its re-flight
constexpr double kModelHeadingToleranceRad = 1.0 * kPiHere / 180.0;
constexpr double kClearanceReportM = 1000.0;    // volumes farther than this from the flight are not listed

double wrap(double a) {  // to (-pi, pi]
  a = std::remainder(a, 2 * kPiHere);
  return a <= -kPiHere ? a + 2 * kPiHere : a;
}

// ---------------------------------------------------------------- the re-flight

struct State {
  double n, e, h, psi;
};

// Eq. 2-3 of the paper, written out here on purpose (not CanopyModel::rates).
State derivative(const State& s, double bank, const CanopyParams& c, const WindProfile& wind) {
  const double gamma = std::atan(-1.0 / (std::cos(bank) * c.glide_ratio));
  const WindVector w = wind.at(s.h);
  return {c.airspeed_ms * std::cos(gamma) * std::cos(s.psi) + w.north,
          c.airspeed_ms * std::cos(gamma) * std::sin(s.psi) + w.east, c.airspeed_ms * std::sin(gamma),
          kG / c.airspeed_ms * std::tan(bank)};
}

State axpy(const State& s, const State& k, double dt) {
  return {s.n + k.n * dt, s.e + k.e * dt, s.h + k.h * dt, s.psi + k.psi * dt};
}

// Whether the bank steps at row i + 1 (rather than ramping from row i): a
// change faster than kStepRateDegS, or one whose rate neither neighbouring
// interval shares nor lies between. A ramp spans many rows at one rate (a
// smooth schedule's pieces) or at a rate that varies smoothly (the
// final-approach law, a pilot's bank catching up with a command); a step is
// a lone change, however small it is: between rows that hold their bank, or
// where one law takes over from another (the hand-over).
std::vector<bool> bankSteps(const std::vector<TrackRow>& track) {
  const size_t n = track.size();
  std::vector<double> rate(n > 0 ? n - 1 : 0);
  for (size_t i = 0; i + 1 < n; ++i) rate[i] = (track[i + 1].bank - track[i].bank) / (track[i + 1].t - track[i].t);
  constexpr double kSameRateAbs = 0.05 * kPiHere / 180.0;  // rad/s: bank_deg's 4 decimals over short rows
  constexpr double kSameRateRel = 0.25;
  auto same = [&](size_t i, size_t j) {
    return std::abs(rate[i] - rate[j]) <= std::max(kSameRateAbs, kSameRateRel * std::abs(rate[i]));
  };
  auto changes = [&](size_t i) { return track[i + 1].bank != track[i].bank; };
  auto between = [&](size_t i) {  // both neighbours change, and rate[i] lies between their rates
    const double lo = std::min(rate[i - 1], rate[i + 1]), hi = std::max(rate[i - 1], rate[i + 1]);
    return changes(i - 1) && changes(i + 1) && rate[i] >= lo - kSameRateAbs && rate[i] <= hi + kSameRateAbs;
  };
  std::vector<bool> step(rate.size(), false);
  for (size_t i = 0; i < rate.size(); ++i) {
    if (!changes(i)) continue;
    const bool before = i > 0, after = i + 1 < rate.size();
    const bool ramp = std::abs(rate[i]) <= kStepRateDegS * kPiHere / 180.0 &&
                      ((before && same(i, i - 1)) || (after && same(i, i + 1)) ||
                       (before && after && between(i)));
    step[i] = !ramp;
  }
  return step;
}

// The track's rows re-flown from the first, with the track's own bank.
std::vector<TrackRow> reFly(const std::vector<TrackRow>& track, const CanopyParams& c, const WindProfile& wind) {
  std::vector<TrackRow> out{track.front()};
  State s{track[0].north, track[0].east, track[0].h, track[0].heading};
  const std::vector<bool> steps = bankSteps(track);
  for (size_t i = 0; i + 1 < track.size(); ++i) {
    const double t0 = track[i].t, dt = track[i + 1].t - t0;
    const double b0 = track[i].bank, b1 = track[i + 1].bank;
    const bool step = steps[i];
    auto bank = [&](double tau) { return step ? b0 : b0 + (b1 - b0) * tau / dt; };
    const int n = std::max(1, static_cast<int>(std::ceil(dt / kRk4Step - 1e-9)));
    const double h = dt / n;
    for (int k = 0; k < n; ++k) {
      const double tau = k * h;
      const State k1 = derivative(s, bank(tau), c, wind);
      const State k2 = derivative(axpy(s, k1, h / 2), bank(tau + h / 2), c, wind);
      const State k3 = derivative(axpy(s, k2, h / 2), bank(tau + h / 2), c, wind);
      const State k4 = derivative(axpy(s, k3, h), bank(tau + h), c, wind);
      s = {s.n + h / 6 * (k1.n + 2 * k2.n + 2 * k3.n + k4.n), s.e + h / 6 * (k1.e + 2 * k2.e + 2 * k3.e + k4.e),
           s.h + h / 6 * (k1.h + 2 * k2.h + 2 * k3.h + k4.h), s.psi + h / 6 * (k1.psi + 2 * k2.psi + 2 * k3.psi + k4.psi)};
    }
    out.push_back({track[i + 1].t, s.n, s.e, s.h, wrap(s.psi), b1});
  }
  return out;
}

// ---------------------------------------------------------------- geometry through GEOS

struct GeosArea {
  std::unique_ptr<OGRGeometry> geometry;  // in the site frame: x = east, y = north
  OGREnvelope envelope;
};

std::unique_ptr<OGRGeometry> toOgr(const Area& area) {
  auto multi = std::make_unique<OGRMultiPolygon>();
  for (const auto& part : area.parts()) {
    OGRPolygon poly;
    auto ring = [](const Polygon2& p) {
      OGRLinearRing r;
      r.setNumPoints(static_cast<int>(p.size()) + 1, FALSE);  // once: growing point by point is quadratic
      int i = 0;
      for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v) r.setPoint(i++, CGAL::to_double(v->x()), CGAL::to_double(v->y()));
      r.setPoint(i, CGAL::to_double(p.vertex(0).x()), CGAL::to_double(p.vertex(0).y()));
      return r;
    };
    OGRLinearRing outer = ring(part.outer_boundary());
    poly.addRing(&outer);
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) {
      OGRLinearRing hole = ring(*h);
      poly.addRing(&hole);
    }
    multi->addGeometry(&poly);
  }
  return multi;
}

struct OgrPreparedDeleter {
  void operator()(OGRPreparedGeometryH p) const { OGRDestroyPreparedGeometry(p); }
};

struct Segment2D {
  double x0, y0, x1, y1;
};

// The part of the 3-D segment a-b inside the band [floor, ceiling], or none.
std::optional<Segment2D> clipToBand(const TrackRow& a, const TrackRow& b, const AltitudeBand& band) {
  double t0 = 0, t1 = 1;
  const double dh = b.h - a.h;
  if (std::abs(dh) < 1e-12) {
    if (a.h < band.floor_m || a.h > band.ceiling_m) return std::nullopt;
  } else {
    double lo = (band.floor_m - a.h) / dh, hi = std::isinf(band.ceiling_m) ? (dh > 0 ? 1e300 : -1e300) : (band.ceiling_m - a.h) / dh;
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(0.0, lo);
    t1 = std::min(1.0, hi);
    if (t0 > t1) return std::nullopt;
  }
  return Segment2D{a.east + (b.east - a.east) * t0, a.north + (b.north - a.north) * t0, a.east + (b.east - a.east) * t1,
                   a.north + (b.north - a.north) * t1};
}

double finalHeadingFor(const Site& site, const WindProfile& wind) {
  const FinalApproachRules& r = site.final_approach;
  const WindVector w = wind.at(0.0);
  const double speed = std::hypot(w.north, w.east);
  const double into = speed <= kCalmWindMs ? r.calm_heading_rad : std::atan2(-w.east, -w.north);
  if (r.landing_headings_rad.empty()) return wrap(into);
  double best = r.landing_headings_rad.front();
  for (double h : r.landing_headings_rad)
    if (std::abs(wrap(h - into)) < std::abs(wrap(best - into)) - 1e-12) best = h;
  return wrap(best);
}

class Checker {
 public:
  Checker(const Site& site, const CanopyParams& canopy, const WindProfile& wind)
      : site_(site), canopy_(canopy), final_heading_(finalHeadingFor(site, wind)) {
    const WindVector w = wind.at(0.0);
    const double speed = std::hypot(w.north, w.east);
    if (speed > kCalmWindMs) {
      const double off = wrap(final_heading_ - std::atan2(-w.east, -w.north));
      crosswind_ms_ = speed * std::abs(std::sin(off));
      tailwind_ = std::cos(off) < 0;
    }
  }

  // The first rule `rows` break, if any; `chord` grows no-fly areas.
  std::optional<SafetyViolation> check(const std::vector<TrackRow>& rows, double chord,
                                       std::map<std::string, double>* clearance) const {
    std::optional<SafetyViolation> first;
    auto note = [&](SafetyRule rule, const TrackRow& at, std::string detail) {
      if (!first || at.t < first->t_s) first = SafetyViolation{rule, at.t, at.north, at.east, at.h, std::move(detail)};
    };
    const FinalApproachRules& r = site_.final_approach;
    const LandingRules& policy = site_.landing_rules;
    const Workspace& ws = site_.workspace;
    if (crosswind_ms_ > policy.max_crosswind_ms + 1e-9 || tailwind_)
      note(SafetyRule::kCrosswind, rows.front(),
           fmt::format("{:.1f} kt across the final{}", crosswind_ms_ * 3600 / 1852, tailwind_ ? ", and a tailwind" : ""));
    bool handed_over = false;
    for (const TrackRow& p : rows) {
      if (r.low_bank_height_m > 0 && p.h < r.low_bank_height_m && std::abs(p.bank) > r.low_bank_limit_rad + 1e-9)
        note(SafetyRule::kLowBank, p, fmt::format("{:.1f} deg below {:.0f} ft, limit {:.0f} deg", std::abs(p.bank) * 180 / kPiHere,
                                                  r.low_bank_height_m / 0.3048, r.low_bank_limit_rad * 180 / kPiHere));
      // The first row at or below the hand-over height: where the law takes over.
      if (!handed_over && p.h <= r.handover_m + 1e-6 && &p != &rows.front()) {
        handed_over = true;
        const double off = std::abs(wrap(p.heading - final_heading_));
        if (off > r.handover_heading_tolerance_rad + 1e-9)
          note(SafetyRule::kHandoverHeading, p, fmt::format("{:.1f} deg off the final heading, limit {:.0f} deg",
                                                            off * 180 / kPiHere, r.handover_heading_tolerance_rad * 180 / kPiHere));
      }
      if (std::abs(p.bank) > canopy_.max_bank_rad + 1e-9)
        note(SafetyRule::kBankLimit, p, fmt::format("{:.1f} deg, limit {:.0f} deg", std::abs(p.bank) * 180 / kPiHere,
                                                    canopy_.max_bank_rad * 180 / kPiHere));
      if (p.north < ws.north_min || p.north > ws.north_max || p.east < ws.east_min || p.east > ws.east_max ||
          p.h > ws.ceiling_m || p.h < -0.01)
        note(SafetyRule::kWorkspace, p, "");
      if (p.h < r.final_m) {
        if (std::abs(wrap(p.heading - final_heading_)) > r.heading_tolerance_rad + 1e-9)
          note(SafetyRule::kFinalHeading, p, fmt::format("{:.1f} deg off the final heading {:03.0f}",
                                                         std::abs(wrap(p.heading - final_heading_)) * 180 / kPiHere,
                                                         std::fmod(final_heading_ * 180 / kPiHere + 360, 360)));
        if (std::abs(p.bank) > r.bank_tolerance_rad + 1e-9)
          note(SafetyRule::kFinalBank, p, fmt::format("{:.1f} deg", std::abs(p.bank) * 180 / kPiHere));
      }
    }
    checkVolumes(rows, chord, clearance, note);
    const TrackRow& last = rows.back();
    if (last.h > r.goal_height_m) {
      note(SafetyRule::kNoTouchdown, last, fmt::format("ends {:.1f} m up", last.h));
    } else if (!insideLandingArea(last.north, last.east)) {
      note(SafetyRule::kTouchdown, last,
           policy.touchdown_margin_m > 0
               ? fmt::format("outside the landing area or within {:.0f} m of its edge", policy.touchdown_margin_m)
                                    : std::string("outside the landing area"));
    }
    return first;
  }

 private:
  template <typename Note>
  void checkVolumes(const std::vector<TrackRow>& rows, double chord, std::map<std::string, double>* clearance,
                    Note& note) const {
    OGREnvelope track;
    for (const auto& p : rows) track.Merge(p.east, p.north);
    for (const auto& f : site_.map.features) {
      if (f.kind != FeatureKind::kNoFly) continue;
      const CGAL::Bbox_2& b = f.area.bbox();
      const double gap = std::max({b.xmin() - track.MaxX, track.MinX - b.xmax(), b.ymin() - track.MaxY, track.MinY - b.ymax(), 0.0});
      if (gap > kClearanceReportM) continue;  // far from the whole flight: neither hit nor worth listing
      OGRMultiLineString inside_band;
      std::vector<std::pair<size_t, Segment2D>> pieces;
      for (size_t i = 1; i < rows.size(); ++i)
        if (auto s = clipToBand(rows[i - 1], rows[i], f.band)) {
          OGRLineString line;
          line.addPoint(s->x0, s->y0);
          line.addPoint(s->x1, s->y1);
          inside_band.addGeometry(&line);
          pieces.emplace_back(i, *s);
        }
      const std::string key = clearanceKey(f);
      if (pieces.empty()) continue;  // never within the volume's band
      const std::unique_ptr<OGRGeometry> exact = toOgr(f.area);
      // The site's own clearance beyond every volume counts as part of it.
      const double site_clearance = site_.landing_rules.volume_clearance_m;
      const double reach = chord + site_clearance;
      // How near the flight comes, from below: GEOS's distance is brute
      // force, so a very detailed outline is first simplified by kSimplifyM
      // and the result lowered by as much, a lower bound, never an
      // overstatement. It is the summary's clearance, and it spares the
      // piece-by-piece test below every volume the whole flight keeps
      // farther than `reach` from (each piece grown by GEOS's buffer lies
      // within `reach` of it, so none of them could touch the volume).
      constexpr size_t kExactUpTo = 5000;
      constexpr double kSimplifyM = 0.5;
      size_t vertices = 0;
      for (const auto& part : f.area.parts()) vertices += part.outer_boundary().size();
      double nearest = 0.0;
      if (vertices <= kExactUpTo) {
        nearest = exact->Distance(&inside_band);
      } else {
        std::unique_ptr<OGRGeometry> coarse(exact->SimplifyPreserveTopology(kSimplifyM));
        nearest = (coarse ? coarse.get() : exact.get())->Distance(&inside_band) - kSimplifyM;
      }
      nearest = std::max(0.0, nearest);  // GEOS's error (-1) included: the test below then runs
      if (clearance) (*clearance)[key] = nearest;
      constexpr double kRoundingM = 1e-6;  // GEOS's buffer vertices lie on the circle of radius `reach`, up to rounding
      if (nearest > reach + kRoundingM) continue;
      // The verdict: GEOS's prepared (indexed) test of each piece, grown by
      // the chord bound, against the exact volume.
      std::unique_ptr<std::remove_pointer_t<OGRPreparedGeometryH>, OgrPreparedDeleter> prepared(
          OGRCreatePreparedGeometry(OGRGeometry::ToHandle(exact.get())));
      for (const auto& [i, s] : pieces) {
        if (std::min(s.x0, s.x1) - reach > b.xmax() || std::max(s.x0, s.x1) + reach < b.xmin() ||
            std::min(s.y0, s.y1) - reach > b.ymax() || std::max(s.y0, s.y1) + reach < b.ymin())
          continue;  // outside the volume's box, even grown by the chord bound and the clearance
        OGRLineString line;
        line.addPoint(s.x0, s.y0);
        line.addPoint(s.x1, s.y1);
        std::unique_ptr<OGRGeometry> grown(reach > 0 ? line.Buffer(reach, 2) : line.clone());
        if (OGRPreparedGeometryIntersects(prepared.get(), OGRGeometry::ToHandle(grown.get()))) {
          note(SafetyRule::kVolume, rows[i - 1],
               site_clearance > 0 ? fmt::format("{} (or within the site's {:.0f} m clearance of it)", key, site_clearance)
                                  : key);
          if (clearance) (*clearance)[key] = 0.0;
          break;
        }
      }
    }
  }

 public:
  /// How far (north, east) lies inside the drawn edge of the landing area
  /// holding it (the nearest edge, holes included); none outside every area.
  std::optional<double> insideEdgeBy(double north, double east) const {
    OGRPoint p(east, north);
    std::optional<double> best;
    for (const auto& f : site_.map.features) {
      if (f.kind != FeatureKind::kLandingArea) continue;
      const std::unique_ptr<OGRGeometry> area = toOgr(f.drawn);
      if (!area->Intersects(&p)) continue;
      std::unique_ptr<OGRGeometry> boundary(area->Boundary());
      const double d = boundary ? boundary->Distance(&p) : 0.0;
      if (!best || d > *best) best = d;
    }
    return best;
  }

 private:
  bool insideLandingArea(double north, double east) const {
    OGRPoint p(east, north);
    for (const auto& f : site_.map.features) {
      if (f.kind != FeatureKind::kLandingArea) continue;
      const double inset = site_.landing_rules.touchdown_margin_m + f.edge_deviation_m;
      const std::unique_ptr<OGRGeometry> area = toOgr(f.drawn);
      if (inset <= 0) {
        if (area->Intersects(&p)) return true;  // the edge belongs to the area
        continue;
      }
      // Inside, and at least `inset` from every edge (outer and holes).
      if (!area->Contains(&p)) continue;
      std::unique_ptr<OGRGeometry> boundary(area->Boundary());
      if (boundary && boundary->Distance(&p) >= inset) return true;
    }
    return false;
  }

  const Site& site_;
  const CanopyParams& canopy_;
  double final_heading_;
  double crosswind_ms_ = 0;
  bool tailwind_ = false;
};

}  // namespace

const char* safetyRuleName(SafetyRule rule) {
  switch (rule) {
    case SafetyRule::kModel: return "model";
    case SafetyRule::kBankLimit: return "bank_limit";
    case SafetyRule::kLowBank: return "low_bank";
    case SafetyRule::kHandoverHeading: return "handover_heading";
    case SafetyRule::kWorkspace: return "workspace";
    case SafetyRule::kVolume: return "volume";
    case SafetyRule::kFinalHeading: return "final_heading";
    case SafetyRule::kFinalBank: return "final_bank";
    case SafetyRule::kNoTouchdown: return "no_touchdown";
    case SafetyRule::kTouchdown: return "touchdown";
    case SafetyRule::kCrosswind: return "crosswind";
    case SafetyRule::kMalformed: return "malformed";
  }
  return "unknown";
}

std::string SafetyViolation::describe() const {
  static const std::map<SafetyRule, const char*> what = {
      {SafetyRule::kModel, "the track does not follow the canopy model"},
      {SafetyRule::kBankLimit, "bank above the canopy's limit"},
      {SafetyRule::kLowBank, "banked more than the site allows low down"},
      {SafetyRule::kHandoverHeading, "too far off the final heading at the hand-over"},
      {SafetyRule::kWorkspace, "outside the workspace"},
      {SafetyRule::kVolume, "inside no-fly volume"},
      {SafetyRule::kFinalHeading, "off the final heading below the final height"},
      {SafetyRule::kFinalBank, "banked more than the final-approach tolerance below the final height"},
      {SafetyRule::kNoTouchdown, "does not reach the ground"},
      {SafetyRule::kTouchdown, "touches down"},
      {SafetyRule::kCrosswind, "the surface wind is outside the site's crosswind limit for the final"},
      {SafetyRule::kMalformed, "not a usable track"}};
  return fmt::format("{} ({}) at {:.1f} s, {:.0f} m {} {:.0f} m {} of the origin, {:.0f} ft ({:.0f} m){}", what.at(rule),
                     safetyRuleName(rule), t_s, std::abs(north_m), north_m < 0 ? "S" : "N", std::abs(east_m),
                     east_m < 0 ? "W" : "E", h_m / 0.3048, h_m, detail.empty() ? "" : ": " + detail);
}

std::string clearanceKey(const SiteFeature& volume) { return std::to_string(volume.index) + " " + volume.name; }

IndependentVerdict checkTrackIndependently(const Site& site, const CanopyParams& canopy, const WindProfile& wind,
                                           const std::vector<TrackRow>& track) {
  if (!OGRGeometryFactory::haveGEOS()) throw std::runtime_error("the independent check needs GDAL built with GEOS");
  IndependentVerdict v;
  v.step_s = kRk4Step;
  auto malformed = [&](const TrackRow& at, std::string why) {
    v.failure = SafetyViolation{SafetyRule::kMalformed, at.t, at.north, at.east, at.h, std::move(why)};
    return v;
  };
  if (track.size() < 2) return malformed(track.empty() ? TrackRow{} : track.front(), "fewer than 2 rows");
  for (size_t i = 0; i < track.size(); ++i) {
    const TrackRow& r = track[i];
    if (!std::isfinite(r.t + r.north + r.east + r.h + r.heading + r.bank)) return malformed(r, "a value is not finite");
    if (i > 0 && !(r.t > track[i - 1].t)) return malformed(r, "time does not increase");
  }
  // The re-flight, and how far the track strays from it.
  const std::vector<TrackRow> flown = reFly(track, canopy, wind);
  std::optional<SafetyViolation> model;
  for (size_t i = 0; i < track.size(); ++i) {
    const double d = std::hypot(std::hypot(track[i].north - flown[i].north, track[i].east - flown[i].east), track[i].h - flown[i].h);
    const double dpsi = std::abs(wrap(track[i].heading - flown[i].heading));
    v.max_track_deviation_m = std::max(v.max_track_deviation_m, d);
    if (!model && (d > kModelToleranceM || dpsi > kModelHeadingToleranceRad))
      model = SafetyViolation{SafetyRule::kModel, track[i].t, track[i].north, track[i].east, track[i].h,
                              fmt::format("{:.2f} m and {:.1f} deg from its re-flight (tolerance {} m, 1 deg)", d,
                                          dpsi * 180 / kPiHere, kModelToleranceM)};
  }
  // A chord between two rows strays from the arc by at most L/2 tan(|dpsi|/4)
  // (a circle's sagitta), doubled for the wind's distortion of the ground track.
  for (const auto* rows : {&track, &flown})
    for (size_t i = 1; i < rows->size(); ++i) {
      const TrackRow &a = (*rows)[i - 1], &b = (*rows)[i];
      const double len = std::hypot(b.north - a.north, b.east - a.east);
      v.chord_bound_m = std::max(v.chord_bound_m, len * std::tan(std::abs(wrap(b.heading - a.heading)) / 4));  // 2 x L/2 tan
    }
  const Checker checker(site, canopy, wind);
  std::optional<SafetyViolation> first = checker.check(track, v.chord_bound_m, &v.min_clearance_m);
  std::optional<SafetyViolation> reflown = checker.check(flown, v.chord_bound_m, nullptr);
  for (const auto& candidate : {model, reflown})
    if (candidate && (!first || candidate->t_s < first->t_s)) first = candidate;
  v.failure = first;
  v.verified = !first;
  if (!track.empty()) v.touchdown_inside_edge_m = checker.insideEdgeBy(track.back().north, track.back().east);
  return v;
}

}  // namespace dzbrief
