#include "studies/flight_comparison.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "planner/landing_planner.h"

namespace dzbrief {

namespace {

/// Value of a series at normalised time tau in [0, 1] (linear between samples).
double atNormalisedTime(const std::vector<double>& t, const std::vector<double>& v, double tau) {
  const double x = tau * t.back();
  auto it = std::lower_bound(t.begin(), t.end(), x);
  if (it == t.begin()) return v.front();
  if (it == t.end()) return v.back();
  const size_t i = it - t.begin();
  const double u = (x - t[i - 1]) / std::max(t[i] - t[i - 1], 1e-9);
  return v[i - 1] + u * (v[i] - v[i - 1]);
}

/// A 100 m square around the landing, with room for the whole flight.
std::unique_ptr<Site> siteAroundLanding(const CanopyFlight& f, const std::string& file) {
  double reach = 500;
  for (size_t i = 0; i < f.t.size(); ++i) reach = std::max({reach, std::abs(f.north[i]) + 500, std::abs(f.east[i]) + 500});
  return squareLandingSite(file, "FlySight comparison (100 m square around the landing point)",
                           {f.landing_lat, f.landing_lon}, f.landing_h_msl, 50.0, reach,
                           *std::max_element(f.h.begin(), f.h.end()) + 300);
}

struct PlannerSeries {
  std::vector<double> t, cost, bank;
};

PlannerSeries seriesOf(const CheckedPlan& p) {
  PlannerSeries s;
  if (p.outcome.verified())
    for (const auto& x : p.outcome.plan.samples) {
      s.t.push_back(x.t);
      s.cost.push_back(x.state.cost);
      s.bank.push_back(x.bank);
    }
  return s;
}

}  // namespace

double FlightComparison::finalRog() const {
  return best.outcome.verified() ? (human_cost - best.outcome.plan.cost) / human_cost : NAN;
}

FlightComparison compareFlight(const std::string& track_path, std::unique_ptr<Site> site, const ComparisonSetup& setup,
                               const std::function<void(unsigned, unsigned, const PlanOutcome&)>& on_run) {
  FlightComparison c;
  c.track = loadFlySight(track_path);
  c.phase = findCanopyPhase(c.track);
  c.human = analyseCanopyFlight(c.track, c.phase);
  FlightState start;
  if (site) {
    const TrackPoint& dp = c.track.points[c.phase.deploy];
    const LocalPoint lp = site->frame->toLocal({dp.lat, dp.lon});
    start = {lp.north, lp.east, dp.h_msl - site->field_elevation_m, c.human.heading.front(), 0};
  } else {
    site = siteAroundLanding(c.human, track_path);
    start = {c.human.north.front(), c.human.east.front(), c.human.h.front(), c.human.heading.front(), 0};
  }
  c.site = std::move(site);
  start.heading = wrapPi(start.heading);

  PlanRequest in = PlanRequest::forSite(*c.site);
  in.canopy.name = setup.estimated_canopy ? "estimated from the track" : "paper Sec. VI (V = 15 m/s, L/D = 3)";
  in.canopy.airspeed_ms = setup.estimated_canopy ? c.human.airspeed_ms : 15.0;
  in.canopy.glide_ratio = setup.estimated_canopy ? c.human.glide_ratio : 3.0;
  in.setOpening(start);
  in.setWind(WindProfile(c.human.wind));
  in.settings.time_s = setup.budget_s;
  in.settings.iterations = 0;

  PlanOutcome best;
  unsigned best_seed = setup.first_seed;
  for (unsigned k = 0; k < setup.runs; ++k) {
    in.settings.seed = setup.first_seed + k;
    PlanOutcome o = planLanding(in);
    if (on_run) on_run(k + 1, in.settings.seed, o);
    if (o.verified() && (!best.verified() || o.plan.cost < best.plan.cost)) {
      best = std::move(o);
      best_seed = in.settings.seed;
    }
  }
  in.settings.seed = best_seed;
  c.best = checkOutcome(in, std::move(best));
  c.request = in;

  const PlannerSeries planner = seriesOf(c.best);
  c.human_cost = c.human.cost.back();
  for (int i = 0; i <= 100; ++i) {
    const double tau = i / 100.0;
    c.tau.push_back(tau);
    c.human_cost_at.push_back(atNormalisedTime(c.human.t, c.human.cost, tau));
    c.planner_cost_at.push_back(planner.t.empty() ? NAN : atNormalisedTime(planner.t, planner.cost, tau));
    c.rog.push_back((c.human_cost_at.back() - c.planner_cost_at.back()) / c.human_cost);
  }
  return c;
}

ComparisonFigure comparisonFigure(const FlightComparison& c, const std::string& title, const std::string& warning) {
  ComparisonFigure f;
  f.title = title;
  f.warning = warning;
  f.human = {c.human.north, c.human.east};
  if (c.best.outcome.verified())
    for (const auto& s : c.best.outcome.plan.samples) {
      f.planner.north.push_back(s.state.north);
      f.planner.east.push_back(s.state.east);
    }
  for (const auto& feat : c.site->map.features)
    if (feat.kind == FeatureKind::kLandingArea) {
      const auto& b = feat.drawn.bbox();
      f.landing_boxes.push_back({b.ymin(), b.ymax(), b.xmin(), b.xmax()});
    }
  f.tau = c.tau;
  f.rog = c.rog;
  const PlannerSeries planner = seriesOf(c.best);
  for (int i = 0; i <= 1000; ++i) {
    const double tau = i / 1000.0;
    f.bank_tau.push_back(tau);
    f.human_bank_deg.push_back(radToDeg(atNormalisedTime(c.human.t, c.human.bank, tau)));
    f.planner_bank_deg.push_back(planner.t.empty() ? NAN : radToDeg(atNormalisedTime(planner.t, planner.bank, tau)));
  }
  return f;
}

}  // namespace dzbrief
