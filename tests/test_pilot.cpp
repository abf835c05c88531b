// The pilot model (a pilot who follows the plan's track) and the wind
// envelope it flies (src/pilot).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "pilot/pilot_model.h"
#include "pilot/wind_envelope.h"
#include "planner/landing_planner.h"
#include "site/site.h"
#include "verify/independent_check.h"
#include "paper_sample.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::sourcePath;

namespace {

// Horizontal distance from each flown sample to the plan at the same height.
double maxOffTrack(const std::vector<FlightSample>& plan, const std::vector<FlightSample>& flown, double below_h = 1e9) {
  double worst = 0;
  for (const FlightSample& f : flown) {
    if (f.state.h > below_h) continue;
    size_t i = 0;
    while (i + 1 < plan.size() && plan[i + 1].state.h > f.state.h) ++i;
    if (i + 1 >= plan.size()) continue;
    const FlightSample &a = plan[i], &b = plan[i + 1];
    const double u = (a.state.h - f.state.h) / std::max(1e-9, a.state.h - b.state.h);
    const double n = a.state.north + u * (b.state.north - a.state.north), e = a.state.east + u * (b.state.east - a.state.east);
    worst = std::max(worst, std::hypot(f.state.north - n, f.state.east - e));
  }
  return worst;
}

// The sample problem with its plan.
class PaperSamplePlan : public dzbrief::testing::PaperSample {
 protected:
  void SetUp() override {
    PaperSample::SetUp();
    outcome_ = planLanding(in_);
    ASSERT_TRUE(outcome_.verified()) << outcome_.reason;
  }
  PlanOutcome outcome_;
};

// Largest distance from a flown sample above `above_h` to the plan's path.
double maxCrossTrack(const std::vector<FlightSample>& plan, const std::vector<FlightSample>& flown, double above_h,
                     double below_h = 1e9) {
  double worst = 0;
  for (const FlightSample& f : flown) {
    if (f.state.h <= above_h || f.state.h > below_h) continue;
    double best = 1e18;
    for (size_t i = 1; i < plan.size(); ++i) {
      const double ax = plan[i - 1].state.east, ay = plan[i - 1].state.north;
      const double dx = plan[i].state.east - ax, dy = plan[i].state.north - ay;
      const double len2 = dx * dx + dy * dy;
      const double u = len2 > 0 ? std::clamp(((f.state.east - ax) * dx + (f.state.north - ay) * dy) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(f.state.east - ax - u * dx, f.state.north - ay - u * dy));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

TEST_F(PaperSamplePlan, InThePlannedWindThePilotFliesThePlan) {
  const CanopyModel canopy(in_.canopy);
  const FinalApproachRules& r = site_->final_approach;
  const auto flown = flyLikeAPilot(outcome_.plan.samples, in_.wind, canopy, in_.wind, r, r.finalHeading(in_.wind.surface()));
  ASSERT_GT(flown.size(), 100u);
  EXPECT_NEAR(flown.back().state.h, 0.0, 1e-9);
  // Within 15 m of the track all the way, and touching down within 15 m of the plan's touchdown.
  EXPECT_LT(maxOffTrack(outcome_.plan.samples, flown), 15.0);
  const auto& td = outcome_.plan.samples.back().state;
  EXPECT_LT(std::hypot(flown.back().state.north - td.north, flown.back().state.east - td.east), 15.0);
  for (const FlightSample& s : flown) EXPECT_LE(std::abs(s.bank), canopy.maxBank() + 1e-12);
}

TEST(Pilot, ACrosswindStepIsCorrectedBackOntoTheTrack) {
  CanopyParams params;
  const CanopyModel canopy(params);
  FinalApproachRules rules;
  rules.handover_m = 20;
  rules.final_m = 10;
  // The plan: a straight glide north in calm air from 900 m.
  const WindProfile calm(WindVector{});
  FlightSimulator calm_sim(canopy, calm, rules);
  const auto plan = calm_sim.trajectory({0, 0, 900, 0, 0}, {{0, 0, 600}}, 0.1);
  // The day: calm above 600 m, 5 m/s from the west below it.
  const WindProfile step({{599.0, WindVector::fromDirection(degToRad(270), 5.0)}, {601.0, WindVector{}}});
  PilotParams keeps_the_handover;  // this test is of the track's following alone
  keeps_the_handover.adjust_handover = false;
  keeps_the_handover.lineup_s = 0.0;
  const auto flown = flyLikeAPilot(plan, calm, canopy, step, rules, 0.0, keeps_the_handover);
  const double worst = maxCrossTrack(plan, flown, rules.handover_m);
  EXPECT_GT(worst, 0.5) << "the step pushes the canopy off the track";
  EXPECT_LT(worst, 10.0);
  // 30 s of descent after the step it is back within 0.2 m, and stays there to the hand-over.
  EXPECT_LT(maxCrossTrack(plan, flown, rules.handover_m, 600.0 - 30 * canopy.sinkRate(0.0)), 0.2);
}

// On final the pilot flies the law on the final heading, turned by at most
// 8 deg towards the plan's own final track: in a crosswind that starts at
// the hand-over it drifts less than a pilot who holds the heading, and never
// turns further off the final heading than the correction allows (and the
// bank's lag), inside the 10 deg tolerance.
TEST(Pilot, OnFinalACrosswindIsCorrectedWithinTheHeadingTolerance) {
  CanopyParams params;
  const CanopyModel canopy(params);
  FinalApproachRules rules;  // hand-over 160 m, final 100 m, heading tolerance 10 deg
  const WindProfile calm(WindVector{});
  FlightSimulator calm_sim(canopy, calm, rules);
  const auto plan = calm_sim.trajectory({0, 0, 400, 0, 0}, {{0, 0, 600}}, 0.1);  // straight north, final north
  const WindProfile step({{rules.handover_m - 1.0, WindVector::fromDirection(degToRad(270), 3.0)},
                          {rules.handover_m + 1.0, WindVector{}}});
  PilotParams corrects;  // this test is of the correction on final alone
  corrects.adjust_handover = false;
  PilotParams holds = corrects;
  holds.final_correction_deg = 0.0;
  const auto corrected = flyLikeAPilot(plan, calm, canopy, step, rules, 0.0, corrects);
  const auto held = flyLikeAPilot(plan, calm, canopy, step, rules, 0.0, holds);
  const double td_corrected = std::abs(corrected.back().state.east - plan.back().state.east);
  const double td_held = std::abs(held.back().state.east - plan.back().state.east);
  EXPECT_GT(td_held, 60.0);  // 3 m/s for about 32 s
  EXPECT_LT(td_corrected, 0.75 * td_held);
  for (const FlightSample& f : corrected)
    if (f.final_approach) EXPECT_LE(std::abs(wrapPi(f.state.heading)), degToRad(8.5)) << f.t;  // 8 deg and the lag
}

// A pilot who finds a crosswind of 2 m/s at the windsock, which the
// forecast did not have, hands over upwind of the plan's hand-over point, so
// that the final's drift ends on the plan's touchdown line: within 5 m of it,
// where a pilot who keeps the plan's hand-over point lands 20 m or more
// downwind (the final's 32 s of drift, less what the 8 deg correction
// takes back). Along the line a straight glide cannot make up what the crab
// costs, so only the crosswind miss is measured.
TEST(Pilot, ACrosswindAtTheWindsockMovesTheHandoverUpwind) {
  CanopyParams params;
  const CanopyModel canopy(params);
  FinalApproachRules rules;  // hand-over 160 m
  const WindProfile calm(WindVector{});
  FlightSimulator calm_sim(canopy, calm, rules);
  const auto plan = calm_sim.trajectory({0, 0, 600, 0, 0}, {{0, 0, 600}}, 0.1);  // straight north, final north
  const WindProfile day(WindVector::fromDirection(degToRad(270), 2.0));
  PilotParams keeps;
  keeps.adjust_handover = false;
  const auto moved = flyLikeAPilot(plan, calm, canopy, day, rules, 0.0);
  const auto kept = flyLikeAPilot(plan, calm, canopy, day, rules, 0.0, keeps);
  const auto handover_east = [](const std::vector<FlightSample>& f) {
    for (const FlightSample& s : f)
      if (s.final_approach) return s.state.east;
    return f.back().state.east;
  };
  EXPECT_LT(handover_east(moved), -40.0) << "upwind of the plan's hand-over";
  EXPECT_NEAR(handover_east(kept), 0.0, 10.0);  // lining up, it crabs less in the last 10 s
  EXPECT_LT(std::abs(moved.back().state.east - plan.back().state.east), 5.0);
  EXPECT_GT(kept.back().state.east - plan.back().state.east, 20.0);
}

// A pilot's track re-flies within centimetres (the independent check's
// model rule, 0.5 m): handing over 50 deg off the final heading, the
// pilot's bank catches up with the law's command at a rate that changes
// from row to row. Read as steps, such rows drifted 0.5 m from their
// re-flight in the planned wind (prairie-strip, 090 deg at 5 kt, seed 5),
// and the envelope called the plan unsafe in its own wind.
TEST(Pilot, ATrackWhoseBankCatchesUpWithTheLawReFliesWithinCentimetres) {
  const std::unique_ptr<Site> site = loadSiteOrThrow(sourcePath("sites/paper-sample.json"));
  const PlanRequest in = PlanRequest::forSite(*site);
  const CanopyModel canopy(in.canopy);
  const FinalApproachRules& rules = site->final_approach;
  const WindProfile calm(WindVector{});
  FlightSimulator calm_sim(canopy, calm, rules);
  const auto plan = calm_sim.trajectory({0, 0, 600, 0, 0}, {{0, 0, 600}}, 0.1);  // straight north
  const double final_heading = degToRad(50.0);
  const auto flown = flyLikeAPilot(plan, calm, canopy, calm, rules, final_heading);
  std::vector<TrackRow> rows;
  double fastest_change = 0.0;  // deg/s
  for (size_t i = 0; i < flown.size(); ++i) {
    const FlightSample& f = flown[i];
    rows.push_back({f.t, f.state.north, f.state.east, f.state.h, f.state.heading, f.bank});
    if (i > 0) fastest_change = std::max(fastest_change, radToDeg(std::abs(f.bank - flown[i - 1].bank)) / (f.t - flown[i - 1].t));
  }
  ASSERT_GT(fastest_change, 5.0) << "the law's turn onto the final";
  EXPECT_LE(fastest_change, PilotParams{}.max_roll_rate_deg_s + 1e-6);
  // On the final heading, turned by at most the 8 deg correction towards the plan's track.
  EXPECT_LE(std::abs(radToDeg(wrapPi(flown.back().state.heading - final_heading))), 8.0 + 0.1);
  const IndependentVerdict v = checkTrackIndependently(*site, in.canopy, calm, rows);
  EXPECT_LT(v.max_track_deviation_m, 0.01);  // 0.06 m with those rows read as steps
}

// Issue #16: a brief warm-starts a condition from a neighbour's track flown
// by the pilot in its wind (studies/briefing.cpp), as a schedule. The
// simulator flying that schedule repeats the pilot's flight to the hand-over:
// the bank is linear between the pilot's samples, as the pilot flew it.
TEST_F(PaperSamplePlan, APilotsFlightAsAScheduleReFliesItToTheHandover) {
  const CanopyModel canopy(in_.canopy);
  const FinalApproachRules& r = site_->final_approach;
  const WindProfile stronger(WindVector{in_.wind.surface().north + 2.0, in_.wind.surface().east - 1.0});
  const auto flown = flyLikeAPilot(outcome_.plan.samples, in_.wind, canopy, stronger, r, r.finalHeading(stronger.surface()));
  const auto handover = [](const std::vector<FlightSample>& f) {
    return *std::find_if(f.begin(), f.end(), [](const FlightSample& s) { return s.final_approach; });
  };
  const BankSchedule schedule = scheduleOf(flown);
  ASSERT_GT(schedule.size(), 100u);
  const FlightSimulator sim(canopy, stronger, r);
  const FlightSample by_pilot = handover(flown);
  const FlightSample by_schedule = handover(sim.trajectory(flown.front().state, schedule, 0.1));
  EXPECT_NEAR(by_schedule.t, by_pilot.t, 0.11);
  EXPECT_LT(std::hypot(by_schedule.state.north - by_pilot.state.north, by_schedule.state.east - by_pilot.state.east), 1.0);
  // Held after the hand-over, and nothing from an empty flight.
  EXPECT_EQ(schedule.back().bank_start, schedule.back().bank_end);
  EXPECT_TRUE(scheduleOf({}).empty());
}

// Issue #16: Elsinore 180 deg/10 kt at seed 5. Its own search ends in a
// left spiral east of the motocross track (0.715); the cheap way round is a
// right-hand loop round the runways' far ends (0.642 best known), which the
// 5 kt plan flies. That plan's schedule flown in 10 kt drifts off its way
// round, and no round from it ends safe; its track flown by the pilot in
// 10 kt keeps the loop, and the polish from it comes within 5% of the best
// known, with the bank still smooth (no steps).
namespace {
// Elsinore 180 deg/10 kt and 5 kt planned at one seed, and the 5 kt plan's
// track as the pilot model flies it in 10 kt (moving the hand-over).
struct ElsinoreSouth10 {
  explicit ElsinoreSouth10(unsigned seed) : site(loadSiteOrThrow(sourcePath("sites/elsinore.json"))) {
    auto request = [&](double kt) {
      PlanRequest in = PlanRequest::forSite(*site);
      in.setWind(WindProfile(WindVector::fromDirection(degToRad(180), knotsToMs(kt))));
      in.settings.threads = 1;
      in.settings.seed = seed;
      in.settings.iterations = 2000;
      return in;
    };
    here = request(10);
    there = request(5);
    own = planLanding(here);
    neighbour = planLanding(there);
    const FinalApproachRules& rules = site->final_approach;
    track = {scheduleOf(flyLikeAPilot(neighbour.plan.samples, there.wind, CanopyModel(here.canopy), here.wind, rules,
                                      rules.finalHeading(here.wind.surface()))),
             true};
  }
  std::unique_ptr<Site> site;
  PlanRequest here, there;
  PlanOutcome own, neighbour;
  WarmStart track;
  static constexpr double kBestKnown = 0.642561;  // bench/best-known/elsinore.csv
};
}  // namespace

TEST(Elsinore, ThePolishFromANeighboursTrackFlownHereFindsTheCheapWayRound) {
  const ElsinoreSouth10 e(5);
  const PlanOutcome& own = e.own;
  ASSERT_TRUE(own.verified() && e.neighbour.verified()) << own.reason << e.neighbour.reason;
  const PlanOutcome by_schedule = polishFrom(e.here, own, {{e.neighbour.search.schedule, false}});
  const PlanOutcome by_track = polishFrom(e.here, own, {e.track});
  ASSERT_TRUE(by_track.verified());
  const double best_known = ElsinoreSouth10::kBestKnown;
  EXPECT_GT(own.plan.cost, 1.05 * best_known) << "seed 5's own plan is no longer the costly one; pick a seed whose is";
  EXPECT_GT(by_schedule.plan.cost, 1.05 * best_known);
  EXPECT_LT(by_track.plan.cost, 1.05 * best_known);
  // Smooth: the bank changes by at most 2 deg/s before the hand-over (0.64
  // now; a descent on the track's own 0.1 s pieces would leave steps).
  double steepest = 0.0;
  const std::vector<FlightSample>& f = by_track.plan.samples;
  for (size_t i = 1; i < f.size() && !f[i].final_approach; ++i)
    steepest = std::max(steepest, radToDeg(std::abs(f[i].bank - f[i - 1].bank)) / (f[i].t - f[i - 1].t));
  EXPECT_LT(steepest, 2.0);
}

// At seed 7 the 5 kt plan's track flown in 10 kt is the same loop, but the
// round on it ends just unsafe: a graded round from there (as a stuck start
// gets) finds the cheap way round.
TEST(Elsinore, APolishFromATrackThatEndsUnsafeGoesOnGraded) {
  const ElsinoreSouth10 e(7);
  ASSERT_TRUE(e.own.verified() && e.neighbour.verified()) << e.own.reason << e.neighbour.reason;
  EXPECT_GT(e.own.plan.cost, 1.05 * ElsinoreSouth10::kBestKnown) << "seed 7's own plan is no longer the costly one";
  const PlanOutcome by_track = polishFrom(e.here, e.own, {e.track});
  ASSERT_TRUE(by_track.verified());
  EXPECT_LT(by_track.plan.cost, 1.05 * ElsinoreSouth10::kBestKnown);
}

TEST(WindEnvelope, PerturbedWindTurnsAndOffsetsEveryLevel) {
  const WindProfile p({{0.0, WindVector::fromDirection(degToRad(270), 5.0)}, {500.0, WindVector::fromDirection(degToRad(300), 10.0)}});
  const WindProfile q = perturbedWind(p, degToRad(20), knotsToMs(-2));
  EXPECT_NEAR(headingDeg(q.at(0).fromRad()), 290, 1e-9);
  EXPECT_NEAR(q.at(0).speed(), 5.0 - knotsToMs(2), 1e-9);
  EXPECT_NEAR(headingDeg(q.at(500).fromRad()), 320, 1e-9);
  EXPECT_TRUE(perturbedWind(p, 0.0, -20.0).at(0).isCalm());  // never below calm
}

// Golden values, to 1e-9 m/s: the shear's offset is linear in height, and
// held above its top; a gust multiplies only the wind below its height.
TEST(WindEnvelope, ShearAndGustChangeTheSpeedWithHeightAndKeepTheDirection) {
  const WindProfile constant(WindVector::fromDirection(degToRad(270), 5.0));
  const WindProfile sheared = shearedWind(constant, 2.0, 1000.0);
  const double heights[] = {0.0, 250.0, 500.0, 975.0, 1000.0, 2000.0};
  const double speeds[] = {3.0, 4.0, 5.0, 6.9, 7.0, 7.0};
  for (size_t i = 0; i < std::size(heights); ++i) {
    EXPECT_NEAR(sheared.at(heights[i]).speed(), speeds[i], 1e-9) << heights[i];
    EXPECT_NEAR(headingDeg(sheared.at(heights[i]).fromRad()), 270.0, 1e-9) << heights[i];
  }
  // The reverse: stronger at the ground, and never below calm aloft.
  EXPECT_NEAR(shearedWind(constant, -6.0, 1000.0).at(0.0).speed(), 11.0, 1e-9);
  EXPECT_TRUE(shearedWind(constant, -6.0, 1000.0).at(1000.0).isCalm());

  // A profile that turns with height keeps each level's direction.
  const WindProfile turning({{0.0, WindVector::fromDirection(degToRad(270), 4.0)},
                             {600.0, WindVector::fromDirection(degToRad(300), 8.0)}});
  const WindProfile gusted = gustedWind(turning, 1.5, 160.0);
  EXPECT_NEAR(gusted.at(0.0).speed(), 6.0, 1e-9);
  EXPECT_NEAR(gusted.at(160.0).speed(), 1.5 * turning.at(160.0).speed(), 1e-9);
  EXPECT_NEAR(headingDeg(gusted.at(160.0).fromRad()), headingDeg(turning.at(160.0).fromRad()), 1e-9);
  for (const double h : {170.0, 300.0, 600.0, 900.0}) {
    EXPECT_NEAR(gusted.at(h).north, turning.at(h).north, 1e-9) << h;
    EXPECT_NEAR(gusted.at(h).east, turning.at(h).east, 1e-9) << h;
  }
}

// A calm level has no direction to shear: it takes that of the nearest level
// with a wind. It took the surface's, and a calm surface's is north.
TEST(WindEnvelope, AShearOfACalmSurfaceTakesTheDirectionAloft) {
  const WindProfile calm_below({{0.0, WindVector{}}, {900.0, WindVector::fromDirection(degToRad(250), 6.0)}});
  const WindProfile sheared = shearedWind(calm_below, -2.0, 1000.0);
  EXPECT_NEAR(sheared.at(0.0).speed(), 2.0, 1e-9);
  EXPECT_NEAR(headingDeg(sheared.at(0.0).fromRad()), 250.0, 1e-9);
}

// Golden values, to 1e-9 m/s: the added wind is linear in height between
// the ground and the top, held above it, and added to each level's vector.
TEST(WindEnvelope, AnAddedShearGrowsFromTheGroundToItsTop) {
  const WindProfile still{WindVector{}};
  const WindProfile rising = addedShear(still, degToRad(180), 0.0, 2.0, 1000.0);
  const double heights[] = {0.0, 250.0, 500.0, 1000.0, 3000.0};
  const double speeds[] = {0.0, 0.5, 1.0, 2.0, 2.0};
  for (size_t i = 0; i < std::size(heights); ++i) EXPECT_NEAR(rising.at(heights[i]).speed(), speeds[i], 1e-9);
  EXPECT_NEAR(headingDeg(rising.at(500.0).fromRad()), 180.0, 1e-9);
  const WindProfile falling = addedShear(WindProfile(WindVector::fromDirection(0.0, 1.0)), degToRad(180), 3.0, 0.0, 1000.0);
  EXPECT_NEAR(falling.at(0.0).speed(), 2.0, 1e-9);  // 1 m/s from north and 3 from south
  EXPECT_NEAR(headingDeg(falling.at(0.0).fromRad()), 180.0, 1e-9);
  EXPECT_NEAR(falling.at(1000.0).speed(), 1.0, 1e-9);
  EXPECT_NEAR(headingDeg(falling.at(1000.0).fromRad()), 0.0, 1e-9);
}

// A gust far beyond the default's is flown, fails, and is named in red words.
TEST_F(PaperSamplePlan, AStrongGustOnFinalIsFlownAndItsFailureNamed) {
  EnvelopeGrid grid;
  grid.levels = 0;  // the forecast alone, then the stresses
  grid.gust_factor = 4.0;
  const WindEnvelope env = windEnvelope(in_, outcome_, grid);
  ASSERT_EQ(env.stresses.size(), 4u);
  EXPECT_EQ(env.flights, 1u + 4u);
  EXPECT_FALSE(env.stressesSafe());
  const StressFlight& gust = env.stresses[2];
  EXPECT_NE(gust.what.find("gust"), std::string::npos) << gust.what;
  EXPECT_FALSE(gust.safe);
  EXPECT_EQ(env.stressWords().rfind("Not safe in ", 0), 0u) << env.stressWords();
}

TEST_F(PaperSamplePlan, TheEnvelopeIsTheLargestSafeBoxAndNamesTheFirstFailure) {
  const WindEnvelope env = windEnvelope(in_, outcome_);
  ASSERT_TRUE(env.computed);
  EXPECT_GE(env.level, 0) << env.words();  // the pilot model flies the plan safely in the planned wind
  EXPECT_NEAR(env.from_deg, headingDeg(in_.wind.surface().fromRad()), 1e-9);
  if (env.failed) {
    EXPECT_LT(env.level, 3);
    EXPECT_FALSE(env.words().empty());
  } else {
    EXPECT_EQ(env.level, 3);
    EXPECT_EQ(env.flights, 49u + 4u);  // the box's 7 x 7, then the shears, the gust and the lull
  }
  ASSERT_EQ(env.stresses.size(), 4u);
  EXPECT_FALSE(env.stressWords().empty());
  EXPECT_NE(env.words().find("pilot model"), std::string::npos) << env.words();
  // A plan is re-judged in each wind: the same plan in a much stronger wind fails.
  PlanRequest strong = in_;
  EnvelopeGrid wide;
  wide.speed_step_kt = 15;
  wide.levels = 1;
  const WindEnvelope far = windEnvelope(strong, outcome_, wide);
  EXPECT_TRUE(far.failed) << far.words();
  EXPECT_EQ(far.level, 0);
}

