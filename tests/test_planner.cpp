// The SST planner and the dense verifier, on the paper's sample problem.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/diagnostics.h"
#include "core/units.h"
#include "planner/landing_planner.h"
#include "planner/smoother.h"
#include "planner/verifier.h"
#include "site/constraints.h"
#include "paper_sample.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::PaperSample;
using dzbrief::testing::sourcePath;

namespace {

// Flies a schedule through the verifier with the sample's rules.
VerifiedPlan fly(const PlanRequest& in, const BankSchedule& schedule) {
  CanopyModel canopy(in.canopy);
  FlightSimulator sim(canopy, in.wind, in.site->final_approach);
  ConstraintSet constraints(*in.site);
  FlightCheck check(constraints, sim);
  return verifyPlan(sim, check, in.start, schedule);
}

// The site's own request in a steady surface wind, one search thread (the
// site's seed and budget unless the test sets them). `site` must outlive it.
PlanRequest oneSearchIn(const Site& site, double from_deg, double kt) {
  PlanRequest in = PlanRequest::forSite(site);
  in.setWind(WindProfile(WindVector::fromDirection(degToRad(from_deg), knotsToMs(kt))));
  in.settings.threads = 1;
  return in;
}

// One search at `seed` by an iteration budget (the bundled sites' 2000 unless
// given), planned. `site` must outlive the call.
PlanOutcome planOneSearch(const Site& site, double from_deg, double kt, unsigned seed, unsigned iterations = 2000) {
  PlanRequest in = oneSearchIn(site, from_deg, kt);
  in.settings.seed = seed;
  in.settings.iterations = iterations;
  return planLanding(in);
}

}  // namespace

// A site's budget is one or the other: with both, which one planned would be
// a guess (tests/data/sites-invalid/time-and-iterations.json for the schema).
TEST(PlannerSettings, ATimeBudgetWithAnIterationBudgetIsAnError) {
  DiagnosticList diags("site.json");
  readPlannerSettings(nlohmann::json::parse(R"({"time_s": 1.25, "iterations": 2000})"), diags);
  ASSERT_TRUE(diags.hasErrors());
  EXPECT_NE(diags.items().front().str().find("\"planner\": give \"time_s\" or \"iterations\", not both"),
            std::string::npos)
      << diags.items().front().str();
  DiagnosticList one("site.json");
  EXPECT_EQ(readPlannerSettings(nlohmann::json::parse(R"({"iterations": 2000})"), one).iterations, 2000u);
  EXPECT_FALSE(one.hasErrors());
}

TEST_F(PaperSample, FixedSeedAndIterationsGiveAVerifiedExactSolution) {
  for (Method m : kAllMethods) {
    const std::string method = methodName(m);
    in_.settings.method = m;
    in_.settings.iterations = std::string(method) == "sst" ? 20000 : 3000;
    PlanOutcome o = planLanding(in_);
    ASSERT_TRUE(o.search.found) << method;
    ASSERT_TRUE(o.verified()) << method << ": " << o.reason;
    EXPECT_EQ(o.search.iterations, in_.settings.iterations);
    const VerifiedPlan& p = o.plan;
    if (std::string(method) == "sst-smooth") {
      // Polishing only ever lowers the verified cost of the SST plan.
      EXPECT_LT(p.cost, o.sst_cost) << method;
      EXPECT_GT(o.polish_evaluations, 0u);
    } else {
      // The verifier's cost and the tree's agree (both integrate bank^2).
      EXPECT_NEAR(p.cost, o.search.cost, 0.05 * o.search.cost) << method;
    }
    EXPECT_GT(p.cost, 0.0);
    EXPECT_LE(p.max_bank_rad, degToRad(30) + 1e-9);
    EXPECT_DOUBLE_EQ(p.samples.back().state.h, 0.0);
    EXPECT_LE(std::abs(p.samples.back().state.north), 200.0);
    EXPECT_LE(std::abs(p.samples.back().state.east), 200.0);
    for (size_t i = 1; i < p.samples.size(); ++i) ASSERT_LE(p.samples[i].t - p.samples[i - 1].t, 0.1 + 1e-9);
    EXPECT_LT(p.max_chord_error_m, 0.05);
  }
}

TEST_F(PaperSample, SmoothPlansAreContinuousAndFarCheaperThanSst) {
  PlanOutcome o = planLanding(in_);  // default method: sst-smooth
  ASSERT_TRUE(o.verified()) << o.reason;
  // Seed 1, 3000 iterations, 3000 polishing flights (deterministic): 0.386 in
  // tests/golden/plans.txt with one search; a smoother even 4% worse fails here.
  // The paper's SST plans cost about 10.
  EXPECT_LT(o.plan.cost, 0.40);
  EXPECT_LT(o.plan.cost, 0.2 * o.sst_cost);
  // No jumps between discrete bank angles; only the hand-over to the law,
  // which the smoother aims to reach already on the final heading, may step.
  double max_step = 0, handover_step = 0;
  for (size_t i = 1; i < o.plan.samples.size(); ++i) {
    double step = std::abs(o.plan.samples[i].bank - o.plan.samples[i - 1].bank);
    if (o.plan.samples[i].final_approach && !o.plan.samples[i - 1].final_approach)
      handover_step = step;
    else
      max_step = std::max(max_step, step);
  }
  EXPECT_LT(max_step, degToRad(1.0));
  EXPECT_LT(handover_step, degToRad(10.0));
}

TEST_F(PaperSample, TheWitnessCapBoundsTheTreeAndStillPlans) {
  in_.settings.method = Method::kSstGate;
  in_.settings.iterations = 6000;
  PlanOutcome uncapped = planLanding(in_);
  in_.settings.max_witnesses = 300;
  PlanOutcome capped = planLanding(in_);
  ASSERT_TRUE(capped.verified()) << capped.reason;
  EXPECT_EQ(capped.search.witnesses, 300u);
  EXPECT_GT(uncapped.search.witnesses, 1000u);
  // Each witness holds one active node; only ancestors of active nodes survive pruning.
  EXPECT_LT(capped.search.tree_states, uncapped.search.tree_states / 2);
}

TEST_F(PaperSample, ASeedGivesTheSamePlan) {
  PlanOutcome a = planLanding(in_);
  PlanOutcome b = planLanding(in_);
  ASSERT_TRUE(a.verified());
  ASSERT_EQ(a.search.schedule.size(), b.search.schedule.size());
  for (size_t i = 0; i < a.search.schedule.size(); ++i) {
    EXPECT_EQ(a.search.schedule[i].bank_start, b.search.schedule[i].bank_start);
    EXPECT_EQ(a.search.schedule[i].duration_s, b.search.schedule[i].duration_s);
  }
  in_.settings.seed = 2;
  PlanOutcome c = planLanding(in_);
  ASSERT_TRUE(c.verified()) << c.reason;  // else a cost of 0 would differ trivially
  EXPECT_NE(a.plan.cost, c.plan.cost);
}

TEST_F(PaperSample, ParallelSearchesAreDeterministicAndNeverWorse) {
  in_.settings.iterations = 1500;
  in_.settings.polish_evaluations = 1500;
  PlanOutcome one = planLanding(in_);
  in_.settings.threads = 2;
  PlanOutcome a = planLanding(in_);
  PlanOutcome b = planLanding(in_);
  ASSERT_TRUE(one.verified() && a.verified() && b.verified());
  EXPECT_EQ(a.plan.cost, b.plan.cost);
  EXPECT_EQ(a.search_seed, b.search_seed);
  EXPECT_LE(a.plan.cost, one.plan.cost);  // search 0 is the single-thread search itself
  EXPECT_TRUE(a.search_seed == in_.settings.seed || a.search_seed == in_.settings.seed + kSeedStride);
}

TEST_F(PaperSample, TheTouchdownMarginIsPlannedForAndEnforced) {
  PlanOutcome free = planLanding(in_);
  ASSERT_TRUE(free.verified()) << free.reason;
  const FlightState& td = free.plan.samples.back().state;
  const double edge = 200.0 - std::max(std::abs(td.north), std::abs(td.east));  // the square's nearest edge
  ASSERT_LT(edge, 25.0) << "the cheapest touchdown lies near an edge";
  site_->landing_rules.touchdown_margin_m = 30.0;
  VerifiedPlan same = fly(in_, free.search.schedule);
  EXPECT_FALSE(same.verified);
  EXPECT_NE(same.failure.find("within 30 m of its edge"), std::string::npos) << same.failure;
  PlanOutcome kept = planLanding(in_);
  ASSERT_TRUE(kept.verified()) << kept.reason;
  const FlightState& k = kept.plan.samples.back().state;
  EXPECT_GE(200.0 - std::max(std::abs(k.north), std::abs(k.east)), 30.0);
}

TEST_F(PaperSample, VerifierRejectsFlyingThroughTheBand) {
  in_.start = {-400, 0, 320, 0.0, 0};  // straight north: over the area at about 240 m
  VerifiedPlan p = fly(in_, {{0.0, 0.0, 200.0}});
  EXPECT_FALSE(p.verified);
  EXPECT_NE(p.failure.find("no-fly volume 1"), std::string::npos) << p.failure;
}

TEST_F(PaperSample, VerifierRejectsLandingOutsideTheArea) {
  in_.start = {-1400, -1400, 400, degToRad(45), 0};
  VerifiedPlan p = fly(in_, {{0.0, 0.0, 200.0}});
  EXPECT_FALSE(p.verified);
  EXPECT_NE(p.failure.find("outside the landing area"), std::string::npos) << p.failure;
}

TEST_F(PaperSample, VerifierRejectsAScheduleThatNeverReachesTheHandover) {
  VerifiedPlan p = fly(in_, {{0.0, 0.0, 10.0}});
  EXPECT_FALSE(p.verified);
  EXPECT_NE(p.failure.find("above the hand-over"), std::string::npos) << p.failure;
}

TEST_F(PaperSample, VerifierRejectsLeavingTheWorkspace) {
  in_.start = {1400, 0, 1000, 0, 0};  // heading north, 100 m from the edge
  VerifiedPlan p = fly(in_, {{0.0, 0.0, 100.0}});
  EXPECT_FALSE(p.verified);
  EXPECT_NE(p.failure.find("leaves the workspace"), std::string::npos) << p.failure;
}

TEST_F(PaperSample, WindAtTheAirspeedHasNoSafePlan) {
  in_.wind = WindProfile(WindVector::fromDirection(degToRad(270), 19.0));
  PlanOutcome o = planLanding(in_);
  EXPECT_FALSE(o.verified());
  EXPECT_NE(o.reason.find("at or above the canopy's airspeed"), std::string::npos) << o.reason;
}

TEST_F(PaperSample, StartsInsideAVolumeOrUnderGroundAreInputErrors) {
  in_.start = {0, 0, 200, 0, 0};
  EXPECT_THROW(planLanding(in_), InputError);
  in_.start = {-1000, 0, -5, 0, 0};
  EXPECT_THROW(planLanding(in_), InputError);
  in_.start = {-1000, 0, std::nan(""), 0, 0};
  EXPECT_THROW(planLanding(in_), InputError);
}

// Issue #3: verified Elsinore plans for winds from 000, 090, 180 and 270 at
// 10 kt, V = 15 m/s, L/D = 3 (the paper's real-flight canopy), deterministic
// with seed 1 (a second seed where the first finds nothing, as dzbrief brief
// does) and an iteration budget.
TEST(Elsinore, FourWindDirectionsAt10KnotsVerify) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  for (double from : {0.0, 90.0, 180.0, 270.0}) {
    PlanRequest in = PlanRequest::forSite(*site);
    in.canopy.airspeed_ms = 15.0;
    in.canopy.glide_ratio = 3.0;
    in.setWind(WindProfile(WindVector::fromDirection(degToRad(from), knotsToMs(10))));
    in.settings.iterations = 6000;
    in.settings.polish_evaluations = 600;
    PlanOutcome o = planLandingWithRetries(in, 2);
    ASSERT_TRUE(o.verified()) << "wind from " << from << ": " << o.reason;
    EXPECT_EQ(o.volumes_checked, 5u);  // two runways, two raceways, the power line
    const FlightSample& td = o.plan.samples.back();
    EXPECT_TRUE(ConstraintSet(*site).landingAreaAt(td.state.north, td.state.east));
  }
}

// Issue #16: a larger budget runs the same rounds and more, so its plan is
// never costlier. At Elsinore, where the first structured starts end in
// costlier basins than the later ones.
TEST(Elsinore, MoreIterationsNeverGiveACostlierPlan) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  PlanRequest in = oneSearchIn(*site, 180, 5);
  in.settings.polish_evaluations = 400;
  double previous = std::numeric_limits<double>::infinity();
  std::vector<PlanOutcome::Improvement> shorter;
  for (unsigned iterations : {1000u, 2000u, 6000u}) {
    in.settings.iterations = iterations;
    const PlanOutcome o = planLanding(in);
    ASSERT_TRUE(o.verified()) << iterations << " iterations: " << o.reason;
    EXPECT_LE(o.plan.cost, previous) << iterations << " iterations";
    previous = o.plan.cost;
    // Each improvement is cheaper than the one before, the last is the plan,
    // and a shorter run's improvements are the first of a longer run's.
    ASSERT_FALSE(o.improvements.empty());
    for (size_t i = 1; i < o.improvements.size(); ++i)
      EXPECT_LT(o.improvements[i].cost, o.improvements[i - 1].cost);
    EXPECT_EQ(o.improvements.back().cost, o.plan.cost);
    ASSERT_GE(o.improvements.size(), shorter.size());
    for (size_t i = 0; i < shorter.size(); ++i) EXPECT_EQ(o.improvements[i].cost, shorter[i].cost) << i;
    shorter = o.improvements;
  }
  EXPECT_GT(shorter.size(), 1u) << "the longest run should improve on its first plan";
}

// Issue #16: nearby winds give nearby plans. A costly verified plan for
// Elsinore at 180 deg 5 kt (sst-gate's, unpolished: whatever the smoother
// finds on its own, this one stays costly) polished from the plan for
// 135 deg 5 kt becomes a cheaper verified one, and a start that cannot
// help leaves the plan as it was. (Not 180 deg 10 kt's: its plan now goes
// round the runways' far ends, and no descent from it in 5 kt ended safe.)
TEST(Elsinore, APolishFromANeighboursPlanKeepsOnlyACheaperVerifiedPlan) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  auto request = [&](double from_deg, double kt) {
    PlanRequest in = oneSearchIn(*site, from_deg, kt);
    in.settings.iterations = 2000;
    in.settings.polish_evaluations = 800;
    return in;
  };
  const PlanRequest here = request(180, 5);
  PlanRequest unpolished = here;
  unpolished.settings.method = Method::kSstGate;
  unpolished.settings.iterations = 10000;  // its first solution comes after 5000
  const PlanOutcome own = planLanding(unpolished);
  const PlanOutcome neighbour = planLanding(request(135, 5));
  ASSERT_TRUE(own.verified() && neighbour.verified()) << own.reason << neighbour.reason;
  const PlanOutcome warm = polishFrom(here, own, {{neighbour.search.schedule, false}});
  ASSERT_TRUE(warm.verified());
  EXPECT_LT(warm.plan.cost, 0.9 * own.plan.cost) << "own " << own.plan.cost;
  EXPECT_EQ(warm.improvements.back().cost, warm.plan.cost);
  // The winner is a plan for this wind: the verifier passes its schedule here.
  EXPECT_TRUE(fly(here, warm.search.schedule).verified);
  // A start that only loses keeps the plan as it was.
  const PlanOutcome same = polishFrom(here, warm, {{{{degToRad(25), degToRad(25), 300.0}}, false}});
  EXPECT_EQ(same.plan.cost, warm.plan.cost);
  EXPECT_EQ(same.search.schedule.size(), warm.search.schedule.size());
}

// Issue #16: where the cheap plans hand over just short of a strip the
// final must clear. Prairie Strip 090 deg 5 kt: the slow loops end with a
// final across Runway 18/36, and aimed at the area's centre their descent
// stayed across it (1.00 at seed 1, against 0.476 best known); aimed to
// land long, they reach the loop basin. Elsinore 180 deg 5 kt: the stuck
// loop that ends nearly safe needed more rounds (2.48, against 0.596).
TEST(StuckStarts, AFinalThatMustClearAStripReachesTheCheapBasin) {
  struct Case {
    const char* site;
    double from_deg, best_known;
  };
  for (const Case c : {Case{"sites/prairie-strip.json", 90, 0.476}, Case{"sites/elsinore.json", 180, 0.596}}) {
    auto site = loadSiteOrThrow(sourcePath(c.site));
    const PlanOutcome o = planOneSearch(*site, c.from_deg, 5, 1);
    ASSERT_TRUE(o.verified()) << c.site << ": " << o.reason;
    EXPECT_LT(o.plan.cost, 1.35 * c.best_known) << c.site;  // 1.10 and 1.26 when recorded
  }
}

// Issue #16: Elsinore 180 deg 5 kt. The cheap plans loop right, round the
// north-west ends of both runways; the slow right loop's first round cuts
// across Runway 11R/29L 200 m short of its end, and grading how deep it
// is there is flat along the strip: the graded round climbed to 1.26 (seed
// 1, at the time budget) or found nothing at all (seed 4, 1000
// iterations). A detour past the runway's corner, then past the other
// runway's, reaches the basin.
TEST(StuckStarts, ALoopAcrossBothRunwaysGoesRoundTheirEnds) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  for (unsigned seed : {1u, 4u}) {
    const PlanOutcome o = planOneSearch(*site, 180, 5, seed, 1000);
    ASSERT_TRUE(o.verified()) << "seed " << seed << ": " << o.reason;
    EXPECT_LT(o.plan.cost, 1.10 * 0.562) << "seed " << seed;  // 0.564 and 0.562 when recorded; 0.751 and none before
  }
}

// Issue #16: Prairie Strip 045 deg 5 kt. The cheap plan passes 1 m from
// the farm buildings by the opening. Without a step that slides along them
// the descent stalled there and the random moves left the bank wavy (0.457
// at seed 1, 2000 iterations; 0.40 to 0.54 over seeds 1-8, against 0.400
// best known); a restart's Gauss-Newton step that keeps clear of them
// reaches one steady turn (0.394 at seeds 1-5 and 8).
TEST(KeepingClear, APlanPressedAgainstABuildingSlidesAlongItToOneSteadyTurn) {
  auto site = loadSiteOrThrow(sourcePath("sites/prairie-strip.json"));
  const PlanOutcome o = planOneSearch(*site, 45, 5, 1);
  ASSERT_TRUE(o.verified()) << o.reason;
  EXPECT_LT(o.plan.cost, 1.03 * 0.400);  // 0.394 when recorded; 0.457 before
}

// Issue #16: Prairie Strip 090 deg 10 kt, seed 4. The first safe plans
// cost 0.78 (a straight glide) and 0.83; the first two restarts' noise put
// their descents where no round got back to a safe plan, and two rounds
// that "took nothing off" ended the restarts. A round that never got safe
// is not counted: the next restarts reach 0.40 (0.398 best known).
TEST(Restarts, ARoundThatNeverGotSafeDoesNotEndThem) {
  auto site = loadSiteOrThrow(sourcePath("sites/prairie-strip.json"));
  const PlanOutcome o = planOneSearch(*site, 90, 10, 4);
  ASSERT_TRUE(o.verified()) << o.reason;
  EXPECT_LT(o.plan.cost, 1.05 * 0.398);
}

// Issue #16: Elsinore 180 deg 10 kt. The cheap plan loops right, round the
// far (north-west) ends of both runways. The detour past the corner
// nearest the right loop's crossing steered it past a vertex halfway along
// Runway 11R/29L, beside the runway, and no round got it safe: seeds 1 and
// 4 ended in the left loop (0.722 and 0.719, against 0.646 best known).
// Round the ends, and rounds of its own, reach the right-hand plan; the
// left loop's plans cost 0.718 to 0.730 at seeds 1-8, above the bound.
TEST(RoundTheEnds, ARightLoopBesideTheRunwaysGoesRoundTheirFarEnds) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  for (unsigned seed : {1u, 4u}) {
    const PlanOutcome o = planOneSearch(*site, 180, 10, seed);
    ASSERT_TRUE(o.verified()) << "seed " << seed << ": " << o.reason;
    EXPECT_LT(o.plan.cost, 1.06 * 0.646) << "seed " << seed;  // 0.680 and 0.678 when recorded
    EXPECT_GT(bankAt(o.search.schedule, 0.0), 0.0) << "seed " << seed << ": the first turn is to the right";
  }
}

// Issue #16: Elsinore 180 deg 5 kt, seed 1. The right-hand plan pressed
// against Runway 11R/29L's north-west end stalled at 0.564 with a wave in
// its bank; the noisy restarts' descents cut across the runways (four of
// six never got safe again) or ended costlier. A restart from its knots
// smoothed takes the wave out (0.527 best known).
TEST(Restarts, ASmoothedRestartTakesTheWaveOutOfAPlanPressedAgainstACorner) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  const PlanOutcome o = planOneSearch(*site, 180, 5, 1);
  ASSERT_TRUE(o.verified()) << o.reason;
  EXPECT_LT(o.plan.cost, 1.03 * 0.527);  // 0.535 when recorded; 0.564 before
}

// Issue #16: Elsinore 180 deg/10 kt, seed 1. The plan passes Runway
// 11L/29R twice: round its north-west end, then along its side to the
// landing area. With one keep-clear row per volume, the least clearance
// jumped from one pass to the other and the Gauss-Newton step pushed the
// other pass into the runway (0.680); with a row per pass the plan gets to
// 0.659 (0.643 best known). Prairie Strip 090 deg/5 kt, seed 1, needed the
// clearance measured beyond the 15 m watch margin as well (0.476, now 0.460;
// 0.450 best known).
TEST(KeepingClear, EachPassNearAVolumeIsKeptClearOnItsOwn) {
  auto elsinore = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  const PlanOutcome o = planOneSearch(*elsinore, 180, 10, 1);
  ASSERT_TRUE(o.verified()) << o.reason;
  EXPECT_LT(o.plan.cost, 1.03 * 0.643);

  const PlanRequest in = oneSearchIn(*elsinore, 180, 10);
  CanopyModel canopy(in.canopy);
  FlightSimulator sim(canopy, in.wind, elsinore->final_approach);
  const ConstraintSet constraints = searchConstraints(in);
  const std::vector<VolumePass> passes = passesNear(sim, constraints, in.start, o.search.schedule, 0.5, 15.0, 5.0);
  ASSERT_FALSE(passes.empty());
  bool a_volume_passed_twice = false;
  for (size_t k = 0; k < passes.size(); ++k) {
    EXPECT_LT(passes[k].from_s, passes[k].to_s);
    if (k > 0 && passes[k].volume == passes[k - 1].volume) {
      EXPECT_GT(passes[k].from_s, passes[k - 1].to_s) << "overlapping passes are one";
      a_volume_passed_twice = true;
    }
  }
  EXPECT_TRUE(a_volume_passed_twice);
  // Nothing near, nothing watched: the same flight with a margin of 0 m.
  EXPECT_TRUE(passesNear(sim, constraints, in.start, o.search.schedule, 0.5, 0.0, 5.0).empty());

  auto prairie = loadSiteOrThrow(sourcePath("sites/prairie-strip.json"));
  const PlanOutcome p = planOneSearch(*prairie, 90, 5, 1);
  ASSERT_TRUE(p.verified()) << p.reason;
  EXPECT_LT(p.plan.cost, 1.03 * 0.450);
}

TEST(PrairieStrip, TheExampleSitePlans) {
  auto site = loadSiteOrThrow(sourcePath("sites/prairie-strip.json"));
  PlanRequest in = PlanRequest::forSite(*site);
  in.settings.iterations = 3000;
  in.settings.polish_evaluations = 1000;
  PlanOutcome o = planLanding(in);
  EXPECT_TRUE(o.verified()) << o.reason;
}

// The smoother's parts, each alone (planner/smoother.h).

TEST(SmootherParts, CoarsePatternsAreAGlideBothSTurnsAndBothLoops) {
  const auto patterns = coarsePatterns(5, 0.1);
  ASSERT_EQ(patterns.size(), 5u);
  for (double v : patterns[0]) EXPECT_EQ(v, 0.0);
  // Left-right: the first half banks one way, the second the other, the last knot level.
  EXPECT_EQ(patterns[1], (std::vector<double>{0.1, 0.1, 0.1, -0.1, 0.0}));
  EXPECT_EQ(patterns[2], (std::vector<double>{-0.1, -0.1, -0.1, 0.1, 0.0}));
  // A slow loop each way, at half the bank.
  EXPECT_EQ(patterns[3], (std::vector<double>{0.05, 0.05, 0.05, 0.05, 0.0}));
  EXPECT_EQ(patterns[4], (std::vector<double>{-0.05, -0.05, -0.05, -0.05, 0.0}));
}

TEST(SmootherParts, LeastEffortStepMeetsTheAimWithTheLeastCost) {
  // Q = I, one row [1 1], from x = 0 with a miss of 2: the cheapest p with p1 + p2 = 2 is (1, 1).
  const Eigen::LDLT<Eigen::MatrixXd> q(Eigen::MatrixXd::Identity(2, 2));
  Eigen::MatrixXd rows(1, 2);
  rows << 1, 1;
  const Eigen::VectorXd p = leastEffortStep(q, rows, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_NEAR(p[0], 1.0, 1e-8);
  EXPECT_NEAR(p[1], 1.0, 1e-8);
  // A costlier second parameter takes less of the change: Q = diag(1, 3) gives (1.5, 0.5).
  const Eigen::LDLT<Eigen::MatrixXd> q2(Eigen::Vector2d(1, 3).asDiagonal().toDenseMatrix());
  const Eigen::VectorXd p2 = leastEffortStep(q2, rows, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_NEAR(p2[0], 1.5, 1e-8);
  EXPECT_NEAR(p2[1], 0.5, 1e-8);
}

// The step that keeps clear of a volume: a clearance row binds when the
// least-effort step would cross it, and is let go when it would hold the
// step back from moving clear.
TEST(SmootherParts, KeepingClearHoldsABindingRowAndLetsGoOfOneThatHoldsBack) {
  const Eigen::LDLT<Eigen::MatrixXd> q(Eigen::MatrixXd::Identity(2, 2));
  Eigen::MatrixXd rows(1, 2), keep(1, 2);
  rows << 1, 1;
  keep << 1, 0;
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(2), miss = Eigen::VectorXd::Constant(1, 2.0);
  // p1 >= 1.5 binds: (1.5, 0.5), not the free (1, 1).
  const Eigen::VectorXd held = leastEffortStepKeepingClear(q, rows, x, miss, keep, Eigen::VectorXd::Constant(1, 1.5));
  EXPECT_NEAR(held[0], 1.5, 1e-8);
  EXPECT_NEAR(held[1], 0.5, 1e-8);
  // p1 >= 0 does not (as an equality it would give (0, 2)): the free step.
  const Eigen::VectorXd free = leastEffortStepKeepingClear(q, rows, x, miss, keep, Eigen::VectorXd::Constant(1, 0.0));
  EXPECT_NEAR(free[0], 1.0, 1e-8);
  EXPECT_NEAR(free[1], 1.0, 1e-8);
  // No keep rows: leastEffortStep itself.
  const Eigen::VectorXd none =
      leastEffortStepKeepingClear(q, rows, x, miss, Eigen::MatrixXd(0, 2), Eigen::VectorXd(0));
  EXPECT_NEAR((none - leastEffortStep(q, rows, x, miss)).norm(), 0.0, 1e-12);
}

TEST(SmootherParts, SmoothedKnotsAverageEachInnerKnotWithItsNeighbours) {
  const std::vector<double> out = smoothedKnots({0.0, 4.0, 0.0, 8.0});
  ASSERT_EQ(out.size(), 4u);
  EXPECT_DOUBLE_EQ(out[0], 0.0);  // the ends are kept
  EXPECT_DOUBLE_EQ(out[1], 2.0);  // (0 + 2*4 + 0) / 4
  EXPECT_DOUBLE_EQ(out[2], 3.0);  // (4 + 2*0 + 8) / 4
  EXPECT_DOUBLE_EQ(out[3], 8.0);
  // A steady turn is left as it is; too few knots to have an inner one, too.
  EXPECT_EQ(smoothedKnots({0.1, 0.1, 0.1}), (std::vector<double>{0.1, 0.1, 0.1}));
  EXPECT_TRUE(smoothedKnots({}).empty());
  EXPECT_EQ(smoothedKnots({0.3}), std::vector<double>{0.3});
  EXPECT_EQ(smoothedKnots({0.3, -0.2}), (std::vector<double>{0.3, -0.2}));
}

TEST(SmootherParts, StepSizeFollowsTheOneFifthRuleWithinBounds) {
  SmoothParams p;
  StepSize step(p);
  EXPECT_NEAR(step.sigma(), degToRad(4.0), 1e-12);
  step.success();
  EXPECT_NEAR(step.sigma(), degToRad(6.0), 1e-12);
  for (int i = 0; i < 10; ++i) step.success();
  EXPECT_NEAR(step.sigma(), degToRad(p.max_sigma_deg), 1e-12);
  for (int i = 0; i < 200; ++i) step.failure();
  EXPECT_NEAR(step.sigma(), degToRad(p.min_sigma_deg), 1e-12);
}

TEST(SmootherParts, TheNewestCandidateThatPassesWins) {
  const std::vector<BankSchedule> kept = {{{0.1, 0.1, 1}}, {{0.2, 0.2, 1}}, {{0.3, 0.3, 1}}};
  const BankSchedule* s = newestVerified(kept, [](const BankSchedule& c) { return c[0].bank_start < 0.25; });
  ASSERT_NE(s, nullptr);
  EXPECT_EQ((*s)[0].bank_start, 0.2);
  EXPECT_EQ(newestVerified(kept, [](const BankSchedule&) { return false; }), nullptr);
  EXPECT_EQ(newestVerified({}, [](const BankSchedule&) { return true; }), nullptr);
}

TEST(SmootherParts, KnotsCostIsTheIntegralOfBankSquared) {
  // Bank ramping 0 -> 0.3 rad over 6 s: the integral of phi^2 is 0.09 * 6 / 3 = 0.18.
  const Parametrization knots = knotsEvery(6.0, 2);
  const Eigen::Vector2d x(0.0, 0.3);
  EXPECT_NEAR(x.dot(knots.Q * x), 0.18, 1e-12);
  EXPECT_EQ(knots.schedule({0.0, 0.3}).size(), 2u);  // the ramp, then the hold
}
