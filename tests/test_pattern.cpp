// A flown trajectory in a pilot's terms (pattern/), the holding area at the
// decision height, and the site's rules that keep turns high.

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"
#include "pattern/pattern.h"
#include "planner/holding_area.h"
#include "planner/landing_planner.h"
#include "planner/verifier.h"
#include "site/constraints.h"
#include "paper_sample.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::PaperSample;
using dzbrief::testing::sourcePath;

namespace {

// A canopy flown by hand: rules with a low hand-over, so that the schedule
// flies nearly to the ground, and the final on 000 in calm air.
struct HandFlight {
  CanopyParams params;
  CanopyModel canopy{params};
  WindProfile wind;
  FinalApproachRules rules;
  HandFlight(WindVector w = {}) : wind(w) {
    rules.handover_m = 30;
    rules.final_m = 20;
    rules.calm_heading_rad = 0;
    rules.landing_headings_rad = {0.0};
  }
  std::vector<FlightSample> fly(double heading_deg, const BankSchedule& s) const {
    FlightSimulator sim(canopy, wind, rules);
    return sim.trajectory({0, 0, 900, degToRad(heading_deg), 0}, s, 0.1);
  }
  // Seconds of constant bank that turn the canopy by `deg`.
  double secondsToTurn(double deg, double bank_deg) const {
    return degToRad(deg) / canopy.turnRate(degToRad(bank_deg));
  }
};

}  // namespace

TEST(Pattern, ABoxPatternIsDownwindBaseFinalWithTwoLeftTurns) {
  const HandFlight h;
  const double quarter = h.secondsToTurn(90, 20);
  // Downwind on 180, left onto base (090), left onto final (000).
  const auto s = h.fly(180, {{0, 0, 25}, {-degToRad(20), -degToRad(20), quarter}, {0, 0, 15},
                             {-degToRad(20), -degToRad(20), quarter}, {0, 0, 600}});
  const PatternDescription p = describePattern(s, 0.0);
  ASSERT_EQ(p.turns.size(), 2u);
  for (const Turn& t : p.turns) {
    EXPECT_FALSE(t.right);
    EXPECT_NEAR(radToDeg(t.heading_change_rad), 90, 2.0);  // the samples either side of the bank
    EXPECT_NEAR(radToDeg(t.max_bank_rad), 20, 1e-9);
    EXPECT_GT(t.start_h_m, t.end_h_m);
    EXPECT_NEAR(radToDeg(std::abs(t.crab_after_rad)), 0, 0.5);  // calm: the nose is on the track
  }
  EXPECT_NEAR(headingDeg(p.turns[0].track_before_rad), 180, 1.0);
  EXPECT_NEAR(headingDeg(p.turns[0].track_after_rad), 90, 3.0);
  EXPECT_NEAR(headingDeg(p.turns[1].track_after_rad), 0, 3.0);
  ASSERT_TRUE(p.standard);
  EXPECT_TRUE(p.left_hand);
  ASSERT_EQ(p.legs.size(), 3u);
  EXPECT_EQ(p.legs[0].name, "downwind");
  EXPECT_EQ(p.legs[1].name, "base");
  EXPECT_EQ(p.legs[2].name, "final");
  EXPECT_EQ(p.words().rfind("Left-hand pattern: downwind from 2953 ft (900 m) on a 180\u00b0 track, base from", 0), 0u) << p.words();
}

TEST(Pattern, AnSTurnIsTwoTurnsAndAFlatSpotMidTurnIsOne) {
  const HandFlight h;
  const double b = degToRad(15);
  const auto s = h.fly(0, {{0, 0, 10}, {b, b, 6}, {-b, -b, 6}, {0, 0, 600}});
  const PatternDescription p = describePattern(s, 0.0);
  ASSERT_EQ(p.turns.size(), 2u);
  EXPECT_TRUE(p.turns[0].right);
  EXPECT_FALSE(p.turns[1].right);
  EXPECT_FALSE(p.standard);
  EXPECT_NE(p.words().find("fly it by its 2 turns"), std::string::npos) << p.words();

  // Easing to 1 deg for a second mid-turn does not split the turn.
  const auto eased = h.fly(0, {{0, 0, 10}, {b, b, 3}, {degToRad(1), degToRad(1), 1}, {b, b, 3}, {-b, -b, 6}, {0, 0, 600}});
  const PatternDescription e = describePattern(eased, 0.0);
  ASSERT_EQ(e.turns.size(), 2u);
  EXPECT_TRUE(e.turns[0].right);
  EXPECT_NEAR(e.turns[0].end_t_s - e.turns[0].start_t_s, 7.0, 0.25);
  // Nor does easing to wings level for 5 s in a long gentle turn (the
  // smoother's knots are 6 s apart); a 15 s straight does (the box pattern).
  const double g = degToRad(4);
  const auto gentle = h.fly(0, {{0, 0, 10}, {g, g, 20}, {0, 0, 5}, {g, g, 20}, {0, 0, 600}});
  const PatternDescription one = describePattern(gentle, 0.0);
  ASSERT_FALSE(one.turns.empty());
  EXPECT_NEAR(one.turns[0].start_t_s, 10.0, 0.25);
  EXPECT_NEAR(one.turns[0].end_t_s, 55.0, 0.25);
  // (The only other turn is the final-approach law's, near the ground.)
  for (size_t k = 1; k < one.turns.size(); ++k) EXPECT_GT(one.turns[k].start_t_s, 150.0) << one.words();
  EXPECT_NEAR(radToDeg(one.turns[0].heading_change_rad), 2 * radToDeg(h.canopy.turnRate(g)) * 20, 2.0);
  // A wiggle that turns less than kMinTurnDeg is no turn.
  const auto wiggle = h.fly(0, {{0, 0, 10}, {degToRad(3), degToRad(3), h.secondsToTurn(10, 3)}, {0, 0, 600}});
  EXPECT_TRUE(describePattern(wiggle, 0.0).turns.empty());
}

TEST(Pattern, CrabAndGroundSpeedInACrosswind) {
  // Wind from the east at 5 m/s; after a right turn from 270 onto 000 the
  // canopy drifts west: the nose points right of the ground track.
  const HandFlight h(WindVector::fromDirection(degToRad(90), 5.0));
  const auto s = h.fly(270, {{0, 0, 10}, {degToRad(20), degToRad(20), h.secondsToTurn(90, 20)}, {0, 0, 600}});
  const PatternDescription p = describePattern(s, 0.0);
  ASSERT_EQ(p.turns.size(), 1u);
  const Turn& t = p.turns[0];
  EXPECT_TRUE(t.right);
  const double air = h.canopy.horizontalAirspeed(0.0);
  EXPECT_NEAR(radToDeg(t.crab_after_rad), radToDeg(std::atan2(5.0, air)), 1.0);
  EXPECT_NEAR(t.ground_speed_after_ms, std::hypot(air, 5.0), 0.2);
}

TEST(Pattern, OffsetsInWords) {
  EXPECT_EQ(offsetInWords(0, -600), "600 m W");
  EXPECT_EQ(offsetInWords(120.4, 35), "120 m N, 35 m E");
  EXPECT_EQ(offsetInWords(-0.2, 0.4), "at the origin");
  EXPECT_EQ(offsetInWords(-80, 0), "80 m S");
}

TEST_F(PaperSample, TheHoldingAreaHoldsThePlansOwnPointAndNotTheWholeGrid) {
  const PlanOutcome o = planLanding(in_);
  ASSERT_TRUE(o.verified()) << o.reason;
  const HoldingArea area = holdingArea(in_, o, 50.0, 600.0);
  ASSERT_TRUE(area.found);
  EXPECT_NEAR(area.entry.state.h, site_->decision_height_m, 5.0);
  EXPECT_LE(area.tried, 25u * 25u);
  bool own = false;
  for (const auto& [n, e] : area.cells) own |= std::hypot(n - area.entry.state.north, e - area.entry.state.east) < 1e-6;
  EXPECT_TRUE(own) << "the plan's own decision point is in its holding area";
  EXPECT_GT(area.cells.size(), 1u);
  EXPECT_LT(area.cells.size(), area.tried) << "600 m off, the rest of the plan misses the landing area";
  // Connected: every cell but the plan's own has a neighbour in the area.
  for (const auto& [n, e] : area.cells) {
    bool neighbour = false;
    for (const auto& [m, f] : area.cells) neighbour |= std::max(std::abs(n - m), std::abs(e - f)) < 50.0 + 1e-6 && (n != m || e != f);
    EXPECT_TRUE(neighbour || area.cells.size() == 1) << n << ", " << e;
  }
  // Every cell is one the planner's verifier passes (spot-check the first).
  CanopyModel canopy(in_.canopy);
  FlightSimulator sim(canopy, in_.wind, site_->final_approach);
  ConstraintSet constraints(*site_, kSearchClearanceM);
  FlightCheck check(constraints, sim);
  FlightState from = area.entry.state;
  from.north = area.cells.front().first;
  from.east = area.cells.front().second;
  EXPECT_TRUE(verifyPlan(sim, check, from, scheduleAfter(o.search.schedule, area.entry.t)).verified);
}

TEST(ScheduleAfter, CutsARampAtItsValueThen) {
  const BankSchedule s = {{0.0, 0.2, 10}, {0.2, 0.2, 5}};
  const BankSchedule rest = scheduleAfter(s, 4.0);
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_NEAR(rest[0].bank_start, 0.08, 1e-12);
  EXPECT_NEAR(rest[0].duration_s, 6.0, 1e-12);
  EXPECT_TRUE(scheduleAfter(s, 20.0).empty());
}

TEST_F(PaperSample, ALowTurnRuleIsPlannedForAndTheVerifierEnforcesIt) {
  site_->final_approach.low_bank_height_m = feetToMetres(1000);
  site_->final_approach.low_bank_limit_rad = degToRad(10);
  site_->final_approach.handover_heading_tolerance_rad = degToRad(15);
  in_ = PlanRequest::forSite(*site_);
  in_.settings.iterations = 3000;
  const PlanOutcome o = planLanding(in_);
  ASSERT_TRUE(o.verified()) << o.reason;
  for (const FlightSample& s : o.plan.samples)
    if (s.state.h < feetToMetres(1000)) ASSERT_LE(std::abs(s.bank), degToRad(10) + 1e-9) << "at " << s.t << " s";
  // A schedule that banks 20 deg near the ground fails it, and says so.
  CanopyModel canopy(in_.canopy);
  FlightSimulator sim(canopy, in_.wind, site_->final_approach);
  ConstraintSet constraints(*site_);
  FlightCheck check(constraints, sim);
  const double t_low = [&] {
    for (const FlightSample& s : o.plan.samples)
      if (s.state.h < feetToMetres(900)) return s.t;
    return 0.0;
  }();
  BankSchedule with_turn;  // the plan's schedule up to 900 ft, then a 20 deg turn
  double t = 0;
  for (const BankSegment& seg : o.search.schedule) {
    if (t + seg.duration_s > t_low) break;
    with_turn.push_back(seg);
    t += seg.duration_s;
  }
  with_turn.push_back({degToRad(20), degToRad(20), 600});
  const VerifiedPlan v = verifyPlan(sim, check, in_.start, with_turn);
  ASSERT_FALSE(v.verified);
  EXPECT_NE(v.failure.find("banks more than the site's 10 deg below 1000 ft"), std::string::npos) << v.failure;
}
