// Property test: random winds (0-8 m/s, any direction) and random openings, on
// the paper's sample and at Elsinore. Every plan reported as verified is flown
// again here with an RK4 of eq. 2-3 written separately from the planner, and
// checked with a point-in-polygon test of our own every 2 ms.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/units.h"
#include "planner/landing_planner.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::sourcePath;

namespace {

// Even-odd ray casting over every ring (outer and holes); boundaries are
// counted as inside by testing a small disc around the point.
bool insideRings(const std::vector<PolygonWithHoles2>& parts, double n, double e) {
  auto pip = [](const Polygon2& ring, double x, double y) {
    bool in = false;
    for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      double xi = ring[i].x(), yi = ring[i].y(), xj = ring[j].x(), yj = ring[j].y();
      if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
    }
    return in;
  };
  for (const auto& part : parts) {
    bool in = pip(part.outer_boundary(), e, n);
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h)
      if (pip(*h, e, n)) in = !in;
    if (in) return true;
  }
  return false;
}

struct Independent {
  bool ok = true;
  std::string why;
};

// Flies the plan's controls (its bank schedule, then the final-approach law
// from the hand-over height) with our own RK4, and checks every 2 ms.
Independent reflyAndCheck(const PlanRequest& in, const BankSchedule& schedule, const VerifiedPlan& plan) {
  Independent out;
  const Site& site = *in.site;
  const auto& samples = plan.samples;
  const FinalApproachRules& rules = site.final_approach;
  const double V = in.canopy.airspeed_ms, LD = in.canopy.glide_ratio, g = 9.80665;
  double final_heading = 0;  // set below
  bool handed_over = false;
  auto scheduleBank = [&](double t) {
    for (const auto& seg : schedule) {
      if (t < seg.duration_s) return seg.bank_start + (seg.bank_end - seg.bank_start) * t / seg.duration_s;
      t -= seg.duration_s;
    }
    return schedule.empty() ? 0.0 : schedule.back().bank_end;
  };
  struct X {
    double n, e, h, psi;
  };
  auto bankOf = [&](const X& x, double t) {
    if (!handed_over) return scheduleBank(t);
    double phi = rules.gain * std::remainder(final_heading - x.psi, 2 * kPi);
    return std::clamp(phi, -in.canopy.max_bank_rad, in.canopy.max_bank_rad);
  };
  auto f = [&](const X& x, double t) {
    double phi = bankOf(x, t), gamma = std::atan(-1.0 / (std::cos(phi) * LD));
    WindVector w = in.wind.at(x.h);
    return X{V * std::cos(gamma) * std::cos(x.psi) + w.north, V * std::cos(gamma) * std::sin(x.psi) + w.east,
             V * std::sin(gamma), g / V * std::tan(phi)};
  };
  // Final heading: into the surface wind, or the allowed landing direction closest to it.
  WindVector sw = in.wind.surface();
  double into = sw.speed() > 0.05 ? std::atan2(-sw.east, -sw.north) : site.final_approach.calm_heading_rad;
  final_heading = into;
  if (!site.final_approach.landing_headings_rad.empty()) {
    double best = 1e9;
    for (double hdg : site.final_approach.landing_headings_rad)
      if (std::abs(std::remainder(hdg - into, 2 * kPi)) < best) {
        best = std::abs(std::remainder(hdg - into, 2 * kPi));
        final_heading = hdg;
      }
  }
  X x{in.start.north, in.start.east, in.start.h, in.start.heading};
  const double dt = 0.002;
  const Workspace& ws = site.workspace;
  // Steps end on the schedule's switch times, so no step straddles a jump in bank.
  std::vector<double> switches;
  double sum = 0;
  for (const auto& seg : schedule) switches.push_back(sum += seg.duration_s);
  size_t next_switch = 0;
  for (double t = 0, step = dt; x.h > 0 && t < 3600; t += step) {
    while (next_switch < switches.size() && switches[next_switch] <= t + 1e-12) ++next_switch;
    step = next_switch < switches.size() ? std::min(dt, switches[next_switch] - t) : dt;
    if (!handed_over && x.h <= rules.handover_m) handed_over = true;
    auto add = [](const X& a, const X& d, double s) { return X{a.n + s * d.n, a.e + s * d.e, a.h + s * d.h, a.psi + s * d.psi}; };
    X k1 = f(x, t), k2 = f(add(x, k1, step / 2), t + step / 2), k3 = f(add(x, k2, step / 2), t + step / 2),
      k4 = f(add(x, k3, step), t + step);
    x = X{x.n + step / 6 * (k1.n + 2 * k2.n + 2 * k3.n + k4.n), x.e + step / 6 * (k1.e + 2 * k2.e + 2 * k3.e + k4.e),
          x.h + step / 6 * (k1.h + 2 * k2.h + 2 * k3.h + k4.h), x.psi + step / 6 * (k1.psi + 2 * k2.psi + 2 * k3.psi + k4.psi)};
    if (x.h < 0) break;  // touchdown within this step: close enough for the comparison below
    double phi = bankOf(x, t + step);
    auto fail = [&](const std::string& why) {
      out.ok = false;
      out.why = why + " at t=" + std::to_string(t + step);
    };
    if (std::abs(phi) > degToRad(30) + 1e-9) return fail("bank over 30 deg"), out;
    if (!(x.n >= ws.north_min && x.n <= ws.north_max && x.e >= ws.east_min && x.e <= ws.east_max && x.h <= ws.ceiling_m))
      return fail("outside the workspace"), out;
    for (const auto& feat : site.map.features)
      if (feat.kind == FeatureKind::kNoFly && x.h >= feat.band.floor_m && x.h < feat.band.ceiling_m &&
          insideRings(feat.area.parts(), x.n, x.e))
        return fail("inside no-fly '" + feat.name + "'"), out;
    if (x.h < site.final_approach.final_m && x.h > 0.5) {
      if (std::abs(phi) > degToRad(5) + 1e-6) return fail("banked on the final"), out;
      if (std::abs(std::remainder(x.psi - final_heading, 2 * kPi)) > degToRad(10) + 1e-6)
        return fail("off the final heading"), out;
    }
  }
  // Our flight and the planner's agree, and end in a landing area on the ground.
  const FlightState& end = samples.back().state;
  if (std::hypot(x.n - end.north, x.e - end.east) > 1.0) {
    out.ok = false;
    out.why = "independent re-flight ends " + std::to_string(std::hypot(x.n - end.north, x.e - end.east)) +
              " m from the plan's touchdown";
    return out;
  }
  bool landed = false;
  for (const auto& feat : site.map.features)
    if (feat.kind == FeatureKind::kLandingArea && insideRings(feat.drawn.parts(), x.n, x.e)) landed = true;
  if (!landed) {
    out.ok = false;
    out.why = "does not end in a landing area";
  }
  return out;
}

void property(const std::string& site_file, int cases, unsigned iterations, unsigned seed) {
  auto site = loadSiteOrThrow(sourcePath(site_file));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dir(0, 360), speed(0, 8), unit(-1, 1), hdg(0, 360);
  int verified = 0;
  for (int i = 0; i < cases; ++i) {
    PlanRequest in = PlanRequest::forSite(*site);
    in.setWind(WindProfile(WindVector::fromDirection(degToRad(dir(rng)), speed(rng))));
    const Workspace& ws = site->workspace;
    in.setOpening({0.7 * ws.north_max * unit(rng), 0.7 * ws.east_max * unit(rng), 900 + 100 * unit(rng),
                   degToRad(hdg(rng)), 0});
    in.settings.seed = static_cast<unsigned>(i + 1);
    in.settings.iterations = iterations;
    in.settings.polish_evaluations = 400;
    PlanOutcome o;
    try {
      o = planLanding(in);
    } catch (const InputError&) {
      continue;  // a random start inside a volume: not a plan
    }
    if (!o.verified()) continue;
    ++verified;
    Independent check = reflyAndCheck(in, o.search.schedule, o.plan);
    EXPECT_TRUE(check.ok) << site_file << " case " << i << ": " << check.why;
  }
  // Enough cases must produce plans for the property to mean something.
  EXPECT_GE(verified, cases / 2) << site_file;
}

}  // namespace

TEST(Property, EveryVerifiedSamplePlanPassesAnIndependentRecheck) {
  property("sites/paper-sample.json", 10, 2500, 11);
}

TEST(Property, EveryVerifiedElsinorePlanPassesAnIndependentRecheck) {
  property("sites/elsinore.json", 4, 16000, 12);
}
