// Plans for a box of winds (src/robust): the spec's text, the box's winds,
// and a robust plan that survives a denser grid of winds than it was
// planned with, each flight judged by the independent check.

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/units.h"
#include "pilot/wind_envelope.h"
#include "planner/landing_planner.h"
#include "robust/robust_planner.h"
#include "site/site.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::CommandResult;
using dzbrief::testing::readAll;
using dzbrief::testing::runDzbrief;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;

TEST(RobustSpec, ReadsASpeedAndADirectionSpreadInEitherOrder) {
  struct Case {
    const char* text;
    double speed_kt, direction_deg;
  };
  for (const Case& c : {Case{"4kt,20deg", 4, 20}, Case{"20deg,4kt", 4, 20}, Case{"4kt", 4, 0}, Case{"15deg", 0, 15},
                        Case{" 2.5kt , 10deg ", 2.5, 10}, Case{"none", 0, 0}, Case{"0", 0, 0}}) {
    const RobustSpec s = parseRobustSpec(c.text);
    EXPECT_DOUBLE_EQ(s.speed_kt, c.speed_kt) << c.text;
    EXPECT_DOUBLE_EQ(s.direction_deg, c.direction_deg) << c.text;
  }
  EXPECT_EQ(parseRobustSpec("20deg,4kt").text(), "4kt,20deg");
  EXPECT_TRUE(parseRobustSpec("none").empty());
}

// Expected failures: each is refused with a message that shows the form.
TEST(RobustSpec, RefusesWhatItCannotRead) {
  for (const char* bad : {"", "4", "4kts", "4 knots", "4kt,4kt", "20deg,10deg", "4kt,20deg,3kt", "-4kt", "nankt", "infkt",
                          "4kt;20deg", "25kt", "100deg", "4kt,", ",20deg", "4kt,20\xc2\xb0", "0kt,0deg", "0kt",
                          "0.0deg"}) {
    try {
      parseRobustSpec(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(m.find("4kt,20deg") != std::string::npos || m.find("more than") != std::string::npos ||
                  m.find("twice") != std::string::npos)
          << bad << ": " << m;
    }
  }
}

namespace {

class ElsinoreRobust : public ::testing::Test {
 protected:
  void SetUp() override {
    site_ = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
    in_ = PlanRequest::forSite(*site_);
    in_.settings.iterations = 4000;
    in_.settings.threads = 1;
  }
  void wind(double from_deg, double kt) { in_.setWind(WindProfile(WindVector::fromDirection(degToRad(from_deg), knotsToMs(kt)))); }
  std::unique_ptr<Site> site_;
  PlanRequest in_;
};

}  // namespace

// The acceptance check, on one condition: a plan made robust for
// 4 kt and 20 deg passes every flight of a 17 x 17 grid over that box (289
// winds, against the 81 it was accepted with and the 25 of the search), and
// the forecast's own plan does not pass the 25.
TEST_F(ElsinoreRobust, ARobustPlanSurvivesADenserGridThanItWasPlannedWith) {
  wind(270, 5);
  PlanOutcome outcome = planLanding(in_);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  const double nominal = outcome.plan.cost;
  in_.settings.robust = parseRobustSpec("4kt,20deg");
  EXPECT_FALSE(checkUnderWindBox(in_, outcome.plan.samples, in_.settings.robust, kRobustSearchSteps).robust);
  const RobustReport report = makeRobust(in_, outcome);
  ASSERT_TRUE(report.robust) << report.words();
  EXPECT_FALSE(report.nominal_was_robust);
  EXPECT_GE(report.verdict.flights, 81u);  // the grid's, and any between them
  EXPECT_TRUE(outcome.verified());
  EXPECT_GT(outcome.plan.cost, nominal);  // robustness costs bank effort
  EXPECT_DOUBLE_EQ(report.cost, outcome.plan.cost);
  EXPECT_NE(report.words().find("all " + std::to_string(report.verdict.flights) + " winds"), std::string::npos)
      << report.words();
  const RobustVerdict dense = checkUnderWindBox(in_, outcome.plan.samples, in_.settings.robust, 8);
  EXPECT_EQ(dense.flights, 289u);
  EXPECT_TRUE(dense.robust) << dense.failure.describe();
}

// A wind acceptance fails a candidate in joins the search's winds. At
// 045 deg/10 kt, 4kt,20deg, every tightened plan failed acceptance, and the
// search's candidates safe in its 25 winds entered the Raceway at 040 deg
// 12 kt, between them; with those winds added, the last round's candidate
// passes acceptance and the 17 x 17 grid. With one round (the search, then
// acceptance) and 1000 candidates, this condition was NOT ROBUST.
TEST_F(ElsinoreRobust, AWindAcceptanceFailsInJoinsTheSearch) {
  wind(45, 10);
  PlanOutcome outcome = planLanding(in_);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  in_.settings.robust = parseRobustSpec("4kt,20deg");
  const RobustReport report = makeRobust(in_, outcome);
  ASSERT_TRUE(report.robust) << report.words();
  EXPECT_GT(report.winds_added, 0u);
  const RobustVerdict dense = checkUnderWindBox(in_, outcome.plan.samples, in_.settings.robust, 8);
  EXPECT_TRUE(dense.robust) << dense.failure_from_deg << " deg " << dense.failure_speed_kt << " kt: "
                            << dense.failure.describe();
}

// Expected failure of a grid alone: at 045 deg/10 kt, the plan accepted for
// 2kt,10deg when acceptance flew only its grid of 81 winds passed them all,
// and at 039 deg 12 kt, between two of them (040 deg, and 037.5 deg where the
// site lands the other way), it touched down within the margin. Acceptance
// now flies the winds between neighbours whose margins do not cover their
// tracks' spread: whatever it calls robust passes the 17 x 17 grid, and what
// it does not is said to be not robust.
TEST_F(ElsinoreRobust, AcceptanceLooksBetweenTheGridsWinds) {
  wind(45, 10);
  PlanOutcome outcome = planLanding(in_);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  in_.settings.robust = parseRobustSpec("2kt,10deg");
  const RobustReport report = makeRobust(in_, outcome);
  const RobustVerdict dense = checkUnderWindBox(in_, outcome.plan.samples, in_.settings.robust, 8);
  if (report.robust) {
    EXPECT_TRUE(dense.robust) << "called robust, and at " << dense.failure_from_deg << " deg " << dense.failure_speed_kt
                              << " kt: " << dense.failure.describe();
  } else {
    EXPECT_EQ(report.words().rfind("NOT ROBUST", 0), 0u) << report.words();
  }
}

// A box the site cannot cover with one plan: the nominal plan stays, marked
// NOT ROBUST with the first failure; and winds for which the site's rules land
// on the other runway direction are left out of the box, and said to be.
TEST_F(ElsinoreRobust, WithoutARobustPlanTheForecastsPlanStaysMarkedNotRobust) {
  wind(45, 10);
  in_.settings.robust_evaluations = 50;
  PlanOutcome outcome = planLanding(in_);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  const double nominal = outcome.plan.cost;
  in_.settings.robust = parseRobustSpec("6kt,30deg");
  const RobustReport report = makeRobust(in_, outcome);
  ASSERT_FALSE(report.robust);
  EXPECT_TRUE(outcome.verified());
  EXPECT_DOUBLE_EQ(outcome.plan.cost, nominal);
  EXPECT_EQ(report.evaluations, 50u);
  EXPECT_TRUE(report.verdict.failed);
  EXPECT_GT(report.verdict.left_out, 0u);  // 045 deg is almost across the runways (308/128)
  EXPECT_LE(report.verdict.flights + report.verdict.left_out, 81u);  // the grid, up to its first failure
  EXPECT_EQ(report.words().rfind("NOT ROBUST", 0), 0u) << report.words();
  EXPECT_NE(report.words().find("left out"), std::string::npos) << report.words();
}

// The wind envelope judges a plan in the same winds as the robust check: in
// 3 kt from 215 deg the site's rules land on 128 deg, not on the 308 deg this
// plan flies, so that wind is left out and said to be, not counted as this
// plan's failure (it was: "2 kt or 10 deg off it already fails").
TEST_F(ElsinoreRobust, TheEnvelopeLeavesOutTheWindsInWhichTheSiteLandsTheOtherWay) {
  wind(225, 5);
  const double final_rad = site_->final_approach.finalHeading(in_.wind.surface());
  auto from = [](double deg, double kt) { return WindProfile(WindVector::fromDirection(degToRad(deg), knotsToMs(kt))); };
  EXPECT_TRUE(landsOnFinal(*site_, in_.wind, final_rad));
  EXPECT_FALSE(landsOnFinal(*site_, from(215, 3), final_rad));
  EXPECT_FALSE(landsOnFinal(*site_, from(225, 5), wrapTwoPi(final_rad + kPi)));
  const PlanOutcome outcome = planLanding(in_);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  const WindEnvelope env = windEnvelope(in_, outcome);
  EXPECT_GT(env.left_out, 0u);
  EXPECT_NE(env.words().find("winds of the grid are left out"), std::string::npos) << env.words();
  if (env.failed) EXPECT_TRUE(landsOnFinal(*site_, from(env.failure_from_deg, env.failure_speed_kt), final_rad));
}

// The envelope's box reaches as far as it can on each side, in speed and
// direction apart: Elsinore 000 deg/5 kt was "safe only for the planned
// wind" as a square (a 2 kt stronger wind fails), yet it is safe from
// 330 to 030 deg at up to 5 kt. Every wind of the box is flown again here,
// and on each side one more step of the grid holds an unsafe flight (or is
// beyond the grid).
TEST_F(ElsinoreRobust, TheEnvelopesBoxReachesAsFarAsItCanOnEachSide) {
  wind(0, 5);
  const PlanOutcome outcome = planLanding(in_);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  const EnvelopeGrid grid;
  const WindEnvelope env = windEnvelope(in_, outcome, grid);
  ASSERT_GE(env.level, 0) << env.words();
  const int n = grid.levels;
  const double final_rad = site_->final_approach.finalHeading(in_.wind.surface());
  // Whether the wind i speed steps and j direction steps off is flown and unsafe.
  auto unsafe = [&](int i, int j) {
    const WindProfile w = perturbedWind(in_.wind, degToRad(j * grid.direction_step_deg), knotsToMs(i * grid.speed_step_kt));
    if ((i != 0 || j != 0) && !landsOnFinal(*site_, w, final_rad)) return false;  // left out, as the envelope does
    return !judgePilotFlight(in_, outcome.plan.samples, w).verified;
  };
  auto anyUnsafe = [&](int s_lo, int s_hi, int d_lo, int d_hi) {
    for (int i = s_lo; i <= s_hi; ++i)
      for (int j = d_lo; j <= d_hi; ++j)
        if (unsafe(i, j)) return true;
    return false;
  };
  const int s_lo = env.speed_steps_lo, s_hi = env.speed_steps_hi, d_lo = env.direction_steps_lo, d_hi = env.direction_steps_hi;
  EXPECT_FALSE(anyUnsafe(s_lo, s_hi, d_lo, d_hi)) << env.words();
  EXPECT_TRUE(s_lo == -n || anyUnsafe(s_lo - 1, s_lo - 1, d_lo, d_hi)) << env.words();
  EXPECT_TRUE(s_hi == n || anyUnsafe(s_hi + 1, s_hi + 1, d_lo, d_hi)) << env.words();
  EXPECT_TRUE(d_lo == -n || anyUnsafe(s_lo, s_hi, d_lo - 1, d_lo - 1)) << env.words();
  EXPECT_TRUE(d_hi == n || anyUnsafe(s_lo, s_hi, d_hi + 1, d_hi + 1)) << env.words();
  // The forecast's direction alone in speed, and its speed alone in
  // direction: at least the box's, safe, and as far as they go.
  const int a_lo = env.speed_steps_alone_lo, a_hi = env.speed_steps_alone_hi;
  const int b_lo = env.direction_steps_alone_lo, b_hi = env.direction_steps_alone_hi;
  EXPECT_TRUE(a_lo <= s_lo && a_hi >= s_hi && b_lo <= d_lo && b_hi >= d_hi) << env.words();
  EXPECT_FALSE(anyUnsafe(a_lo, a_hi, 0, 0) || anyUnsafe(0, 0, b_lo, b_hi)) << env.words();
  EXPECT_TRUE((a_lo == -n || unsafe(a_lo - 1, 0)) && (a_hi == n || unsafe(a_hi + 1, 0))) << env.words();
  EXPECT_TRUE((b_lo == -n || unsafe(0, b_lo - 1)) && (b_hi == n || unsafe(0, b_hi + 1))) << env.words();
  // Wider than the square box, and said in words with its ends.
  EXPECT_GT((s_hi - s_lo + 1) * (d_hi - d_lo + 1), (2 * env.level + 1) * (2 * env.level + 1)) << env.words();
  EXPECT_NE(env.words().find(fmt::format("from {:03.0f}\u2013{:03.0f}\u00b0", env.fromLo(), env.fromHi())),
            std::string::npos)
      << env.words();
  ASSERT_TRUE(env.failed);
  EXPECT_TRUE(landsOnFinal(*site_, WindProfile(WindVector::fromDirection(degToRad(env.failure_from_deg),
                                                                          knotsToMs(env.failure_speed_kt))),
                           final_rad));
}

// A calm forecast (a METAR's 00000KT) has no direction to turn: its
// envelope adds a wind from every 30 deg, step by step in speed. It read
// "Safe for winds from 330–030° at 0–0 kt", turning calm air into north
// winds only.
TEST_F(ElsinoreRobust, ACalmForecastsEnvelopeTriesAWindFromEveryDirection) {
  in_.setWind(WindProfile(WindVector{}));
  const PlanOutcome outcome = planLanding(in_);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  const EnvelopeGrid grid;
  const WindEnvelope env = windEnvelope(in_, outcome, grid);
  ASSERT_GE(env.level, 0) << env.words();
  EXPECT_TRUE(env.calm());
  EXPECT_NE(env.words().find("calm air"), std::string::npos) << env.words();
  EXPECT_EQ(env.words().find("330"), std::string::npos) << env.words();
  // Every ring up to the first with a failure is flown whole, 12 directions
  // each; then the shears, the gust and the lull.
  const size_t stresses = std::count_if(env.stresses.begin(), env.stresses.end(), [](const StressFlight& f) { return !f.left_out; });
  EXPECT_EQ(env.flights + env.left_out,
            1u + 12u * static_cast<size_t>(std::min(env.level + 1, grid.levels)) + stresses);
  const double final_rad = site_->final_approach.finalHeading(WindVector{});
  for (int k = 1; k <= env.level; ++k)
    for (int d = 0; d < 12; ++d) {
      const WindProfile w = addedWind(in_.wind, degToRad(30.0 * d), knotsToMs(k * grid.speed_step_kt));
      if (landsOnFinal(*site_, w, final_rad))
        EXPECT_TRUE(judgePilotFlight(in_, outcome.plan.samples, w).verified) << 30 * d << " deg " << k << " steps";
    }
  if (env.failed) {
    const WindProfile w = addedWind(in_.wind, degToRad(env.failure_from_deg), knotsToMs(env.failure_speed_kt));
    EXPECT_FALSE(judgePilotFlight(in_, outcome.plan.samples, w).verified) << env.words();
  }
  // Still air has no direction to shear: the stresses are a wind from every
  // 30 deg rising with height and one falling (they were north winds only).
  EXPECT_TRUE(env.stresses_any_direction);
  ASSERT_EQ(env.stresses.size(), 24u);
  EXPECT_NE(env.stresses[6].what.find("from 180\u00b0 that rises from calm"), std::string::npos) << env.stresses[6].what;
  EXPECT_NE(env.stresses[12].what.find("from 000\u00b0 that falls from 4 kt"), std::string::npos)
      << env.stresses[12].what;
  EXPECT_EQ(env.stressWords().find("times the forecast"), std::string::npos) << env.stressWords();
  const double top_m = outcome.plan.samples.front().state.h;
  const WindProfile south_rising = addedShear(in_.wind, degToRad(180), 0.0, knotsToMs(4), top_m);
  if (!env.stresses[6].left_out)
    EXPECT_EQ(env.stresses[6].safe, judgePilotFlight(in_, outcome.plan.samples, south_rising).verified);
}

// A calm forecast's robust box (a VRB03KT METAR's default) is calm air plus
// a wind from any direction: it turned and strengthened calm air, which
// gave winds from north only, and the sheet said "robust ... at 0–3 kt".
// Judged again here by the pilot model, in a 2 kt wind from every 45 deg.
TEST_F(ElsinoreRobust, ACalmForecastsRobustBoxHoldsWindsFromEveryDirection) {
  in_.setWind(WindProfile(WindVector{}));
  in_.settings.robust = parseRobustSpec("2kt");
  in_.settings.robust_evaluations = 0;  // the tightened plans only
  PlanOutcome outcome = planLanding(in_);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  const RobustReport report = makeRobust(in_, outcome);
  ASSERT_TRUE(report.requested);
  EXPECT_NE(report.words().find("in calm air and in winds of up to 2 kt from any direction"), std::string::npos)
      << report.words();
  const double final_rad = site_->final_approach.finalHeading(WindVector{});
  std::vector<double> unsafe_from;
  for (int d = 0; d < 360; d += 45) {
    const WindProfile w = addedWind(in_.wind, degToRad(d), knotsToMs(2));
    if (landsOnFinal(*site_, w, final_rad) && !judgePilotFlight(in_, outcome.plan.samples, w).verified)
      unsafe_from.push_back(d);
  }
  if (report.robust) {
    EXPECT_TRUE(unsafe_from.empty()) << "called robust, yet unsafe in 2 kt from " << unsafe_from.front() << " deg";
  } else {
    ASSERT_TRUE(report.verdict.failed);
    EXPECT_FALSE(judgePilotFlight(in_, outcome.plan.samples, report.verdict.failure_wind).verified) << report.words();
  }
}

// The planner's own plan for the site with tightened rules (volumes further
// off, the touchdown deeper inside the area, the hand-over better lined up)
// is robust at 270 deg/10 kt for 4kt,20deg without a single candidate of the
// search, and passes the 17 x 17 grid. Before the tightened plans, and
// before the pilot cut towards the plan when behind it, this condition was
// NOT ROBUST after 1000 candidates.
TEST_F(ElsinoreRobust, APlanForTightenedRulesIsRobustWithoutTheSearch) {
  wind(270, 10);
  in_.settings.robust = parseRobustSpec("4kt,20deg");
  in_.settings.robust_evaluations = 0;
  PlanOutcome outcome = planLanding(in_);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  const double nominal = outcome.plan.cost;
  const RobustReport report = makeRobust(in_, outcome);
  ASSERT_TRUE(report.robust) << report.words();
  EXPECT_FALSE(report.nominal_was_robust);
  EXPECT_EQ(report.evaluations, 0u);
  EXPECT_GT(outcome.plan.cost, nominal);
  EXPECT_LT(outcome.plan.cost, 1.2 * nominal);  // 1.02x in bench --robust
  const RobustVerdict dense = checkUnderWindBox(in_, outcome.plan.samples, in_.settings.robust, 8);
  EXPECT_EQ(dense.flights, 289u);
  EXPECT_TRUE(dense.robust) << dense.failure.describe();
}

// A box no plan can cover: at 180 deg/10 kt the final on 128 deg runs along
// Runway 11L/29R into the landing area's far edge, and in a wind of the box
// a knot and 5 deg off (185 deg 11 kt, landed on 128 deg by the site's
// rules) no final comes down in the area at all. The report says so, and
// nothing is searched (it flew 3000 candidates for nothing). The planner,
// asked for that wind, finds no final either, by its own coarser gates; and
// at 270 deg/10 kt, where a robust plan exists, every wind of the box has
// a final.
TEST_F(ElsinoreRobust, ABoxHoldingAWindWithoutAFinalIsNotSearched) {
  wind(180, 10);
  PlanOutcome outcome = planLanding(in_);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  const double nominal = outcome.plan.cost;
  in_.settings.robust = parseRobustSpec("4kt,20deg");
  const RobustReport report = makeRobust(in_, outcome);
  ASSERT_FALSE(report.robust);
  ASSERT_TRUE(report.no_final.has_value()) << report.words();
  EXPECT_EQ(report.evaluations, 0u);
  EXPECT_DOUBLE_EQ(outcome.plan.cost, nominal);
  EXPECT_NEAR(report.no_final->final_heading_deg, 128.0, 1e-6);
  EXPECT_LE(std::abs(report.no_final->from_deg - 180.0), 20.0 + 1e-6);
  EXPECT_LE(std::abs(report.no_final->speed_kt - 10.0), 4.0 + 1e-6);
  const std::string words = report.words();
  EXPECT_EQ(words.rfind("NOT ROBUST", 0), 0u) << words;
  EXPECT_NE(words.find("no plan by the site's rules is safe in all of them"), std::string::npos) << words;
  EXPECT_NE(words.find("no final on 128\u00b0 down in the landing area"), std::string::npos) << words;

  PlanRequest there = in_;
  there.settings.robust = {};
  there.setWind(WindProfile(WindVector::fromDirection(degToRad(report.no_final->from_deg),
                                                      knotsToMs(report.no_final->speed_kt))));
  const PlanOutcome none = planLanding(there);
  EXPECT_FALSE(none.verified());
  EXPECT_TRUE(none.no_final_approach) << none.reason;

  wind(270, 10);
  EXPECT_FALSE(windWithoutAFinal(in_, parseRobustSpec("4kt,20deg")).has_value());
}

// On a site that lands into whatever wind there is (the paper's sample), a
// wind turned 20 deg turns the final 20 deg too: acceptance flies each wind
// on its own final, and the pilot moves the hand-over for the final's turn
// through the air. Flown on the forecast's final, every wind turned 10 deg
// or more was "off the final heading below the final height", and no
// condition of the sample was robust.
TEST(PaperSampleRobust, ATurnedWindIsFlownOnItsOwnFinal) {
  const std::unique_ptr<Site> site = loadSiteOrThrow(sourcePath("sites/paper-sample.json"));
  PlanRequest in = PlanRequest::forSite(*site);
  in.settings.iterations = 3000;
  in.settings.threads = 1;
  in.setWind(WindProfile(WindVector::fromDirection(degToRad(270), knotsToMs(10))));
  in.settings.robust = parseRobustSpec("4kt,20deg");
  PlanOutcome outcome = planLanding(in);
  ASSERT_TRUE(outcome.verified()) << outcome.reason;
  const RobustReport report = makeRobust(in, outcome);
  ASSERT_TRUE(report.robust) << report.words();
  const RobustVerdict dense = checkUnderWindBox(in, outcome.plan.samples, in.settings.robust, 8);
  EXPECT_EQ(dense.left_out, 0u);  // a site without landing directions leaves no wind out
  EXPECT_TRUE(dense.robust) << dense.failure_from_deg << " deg " << dense.failure_speed_kt << " kt: "
                            << dense.failure.describe();
}

TEST_F(ElsinoreRobust, TheSearchIsDeterministicForASeed) {
  wind(270, 5);
  in_.settings.robust = parseRobustSpec("4kt,20deg");
  in_.settings.robust_evaluations = 200;
  PlanOutcome a = planLanding(in_), b = a;
  const RobustReport ra = makeRobust(in_, a), rb = makeRobust(in_, b);
  EXPECT_EQ(ra.robust, rb.robust);
  EXPECT_DOUBLE_EQ(a.plan.cost, b.plan.cost);
  EXPECT_EQ(ra.evaluations, rb.evaluations);
}

// Through the commands: --robust on plan and brief, the sheet's red note,
// summary.json's "robust", a bad spec named by its flag, and bench --robust.
TEST(CliRobust, BriefSaysWhetherEachPlanIsRobustAndABadSpecIsRefused) {
  const std::string site = sourcePath("sites/elsinore.json");
  ScratchDir out;
  CommandResult r = runDzbrief("brief --site " + site + " --iterations 1500 --robust 4kt,20deg --out " + out.path() +
                               " --wind-grid 270:270:45@5kt");
  ASSERT_LE(r.status, 1) << r.err;
  const nlohmann::json s = nlohmann::json::parse(readAll(out.file("summary.json")));
  for (const auto& c : s["conditions"]) {
    if (c["status"] != "verified") continue;
    ASSERT_TRUE(c.contains("robust")) << c.dump();
    EXPECT_EQ(c["robust"]["spec"], "4kt,20deg");
    EXPECT_TRUE(c["robust"]["robust"].is_boolean());
    EXPECT_EQ(c["robust"]["words"].get<std::string>().empty(), false);
  }
  EXPECT_NE(r.err.find("robust"), std::string::npos) << r.err;

  ScratchDir one;
  CommandResult p = runDzbrief("plan --site " + site + " --iterations 1500 --robust 2kt --wind-from 270 --wind-speed 5kt --out " +
                               one.path());
  ASSERT_EQ(p.status, 0) << p.err;
  const nlohmann::json ps = nlohmann::json::parse(readAll(one.file("summary.json")));
  EXPECT_EQ(ps["robust"]["spec"], "2kt,0deg");
  EXPECT_NE(p.err.find("2 kt"), std::string::npos) << p.err;

  ScratchDir bad;
  CommandResult e = runDzbrief("plan --site " + site + " --robust 4knots --out " + bad.path() + "/p");
  EXPECT_EQ(e.status, 2) << e.err;
  EXPECT_NE(e.err.find("--robust"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("4kt,20deg"), std::string::npos) << e.err;
  EXPECT_FALSE(std::filesystem::exists(bad.path() + "/p/summary.json"));
}

// --robust forecast: the box is what the forecast itself spreads over.
// Golden boxes; each part rounds up (1 kt, 5 deg) and stops at the spec's limits.
TEST(ForecastSpread, GustsADirectionRangeAndNearbyForecastsWidenTheBox) {
  auto from = [](double deg, double kt) { return WindProfile(WindVector::fromDirection(degToRad(deg), knotsToMs(kt))); };
  const WindProfile forecast = from(270, 10);
  RobustSpec none = forecastSpread(forecast, {}, {});
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(none.from_forecast && none.resolved);
  SurfaceWindSpread gusts;
  gusts.gust_ms = knotsToMs(14);
  RobustSpec g = forecastSpread(forecast, gusts, {});
  EXPECT_DOUBLE_EQ(g.speed_kt, 4.0);
  EXPECT_DOUBLE_EQ(g.direction_deg, 0.0);
  SurfaceWindSpread range;
  range.from_range_rad = std::make_pair(degToRad(250), degToRad(300));
  EXPECT_DOUBLE_EQ(forecastSpread(forecast, range, {}).direction_deg, 30.0);  // the wider side
  const RobustSpec near = forecastSpread(forecast, gusts, {from(280, 12), from(255, 7.8)});
  EXPECT_DOUBLE_EQ(near.speed_kt, 4.0);        // the gust's 4 kt over the neighbours' 2 and 2.2
  EXPECT_DOUBLE_EQ(near.direction_deg, 15.0);  // 255 deg, 15 off
  EXPECT_DOUBLE_EQ(forecastSpread(forecast, {}, {from(281, 12.2)}).speed_kt, 3.0);  // 2.2 kt rounds up
  EXPECT_DOUBLE_EQ(forecastSpread(forecast, {}, {from(281, 12.2)}).direction_deg, 15.0);  // 11 deg rounds up
  EXPECT_DOUBLE_EQ(forecastSpread(forecast, {}, {from(90, 45)}).speed_kt, 20.0);  // held to the limits
  EXPECT_DOUBLE_EQ(forecastSpread(forecast, {}, {from(90, 45)}).direction_deg, 90.0);
  EXPECT_DOUBLE_EQ(forecastSpread(WindProfile(WindVector{}), {}, {from(90, 3)}).direction_deg, 0.0);  // calm: no direction to turn
  EXPECT_NE(near.words().find("(the forecast's spread)"), std::string::npos) << near.words();
  const RobustSpec pending = parseRobustSpec("forecast");
  EXPECT_TRUE(pending.pending());
  EXPECT_FALSE(pending.empty());
  EXPECT_EQ(pending.text(), "forecast");
}

// Through brief: two forecast hours, each boxed by its own gusts and the
// other hour; and a what-if grid, which has no forecast, is refused.
TEST(CliRobust, BriefTakesTheBoxFromTheForecastsSpread) {
  const std::string site = sourcePath("sites/elsinore.json");
  ScratchDir out;
  CommandResult r = runDzbrief("brief --site " + site + " --iterations 1500 --robust forecast --winds " +
                               sourcePath("tests/data/winds/open-meteo-full.json") +
                               " --from 2026-12-15T11:00 --to 2026-12-15T12:00 --out " + out.path());
  ASSERT_LE(r.status, 1) << r.err;
  const nlohmann::json s = nlohmann::json::parse(readAll(out.file("summary.json")));
  ASSERT_EQ(s["conditions"].size(), 2u);
  size_t boxed = 0;
  for (const auto& c : s["conditions"]) {
    if (c["status"] != "verified") continue;
    ASSERT_TRUE(c.contains("robust")) << c.dump();
    EXPECT_TRUE(c["robust"]["from_forecast"].get<bool>());
    EXPECT_GE(c["robust"]["speed_kt"].get<double>(), 1.0) << c["robust"].dump();  // the gusts (14 kt at noon over 9)
    const std::string words = c["robust"]["words"];
    EXPECT_NE(words.find("forecast's spread"), std::string::npos);
    // The box as winds too, to set beside the sheet's wind envelope: "that is from 265–275° at 5–13 kt".
    const double from = c["wind"]["from_deg"], kt = c["wind"]["speed_kt"];
    const double dk = c["robust"]["speed_kt"], dd = c["robust"]["direction_deg"];
    const std::string box =
        dd > 0 ? fmt::format("that is from {:03.0f}\u2013{:03.0f}\u00b0 at ", std::fmod(from - dd + 360, 360), std::fmod(from + dd, 360))
               : fmt::format("that is from {:03.0f}\u00b0 at ", from);
    EXPECT_NE(words.find(box + fmt::format("{:.0f}\u2013{:.0f} kt", std::max(0.0, kt - dk), kt + dk)), std::string::npos)
        << words << " / " << box;
    ++boxed;
  }
  EXPECT_GT(boxed, 0u);

  ScratchDir what_if;
  CommandResult e = runDzbrief("brief --site " + site + " --robust forecast --wind-grid 270:270:45@5kt --out " +
                               what_if.path() + "/b");
  EXPECT_EQ(e.status, 2) << e.err;
  EXPECT_NE(e.err.find("--robust forecast"), std::string::npos) << e.err;
  EXPECT_FALSE(std::filesystem::exists(what_if.path() + "/b/summary.json"));
}

TEST(CliRobust, BenchRobustWritesOneRowPerCondition) {
  ScratchDir out;
  CommandResult r = runDzbrief("bench --robust --site " + sourcePath("sites/elsinore.json") +
                               " --iterations 1500 --directions 270 --speeds 5 --out " + out.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = readAll(out.file("robust.csv"));
  EXPECT_EQ(csv.rfind("condition,nominal_cost,nominal_s,survives_2kt_10deg,survives_4kt_10deg", 0), 0u) << csv;
  EXPECT_NE(csv.find("wind-270-05kt,"), std::string::npos) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2) << csv;
  EXPECT_NE(r.out.find("survived"), std::string::npos) << r.out;
}
