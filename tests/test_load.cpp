// A whole load: the separation rule as moving volumes (site/traffic.h), the
// independent pairwise check (verify/separation_check.h), the load file, the
// load planner, and `dzbrief load` as a user runs it.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/diagnostics.h"
#include "core/units.h"
#include "load/load_file.h"
#include "planner/landing_planner.h"
#include "site/site.h"
#include "site/traffic.h"
#include "studies/checked_plan.h"
#include "studies/load_files.h"
#include "studies/load_planning.h"
#include "test_util.h"
#include "verify/separation_check.h"

namespace {

using namespace dzbrief;
using dzbrief::testing::CommandResult;
using dzbrief::testing::readAll;
using dzbrief::testing::runDzbrief;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;

// A straight track north at `speed` m/s from (north0, east0, h0), sinking at 5 m/s, timed from t0 on the load's clock.
TrafficTrack straightTrack(const std::string& name, double t0, double north0, double east0, double h0, double speed) {
  TrafficTrack k;
  k.name = name;
  for (double t = 0; h0 - 5 * t >= 0; t += 1) k.points.push_back({t0 + t, north0 + speed * t, east0, h0 - 5 * t});
  return k;
}

TEST(Traffic, SeparatedByDistanceOrByHeightAndALandedCanopyHoldsItsSpot) {
  SeparationRule rule;  // 50 m, 30 m, spread, 20 m
  const Traffic traffic(rule, {straightTrack("A", 10, 0, 0, 300, 10)});
  // Before A opens and far from it: clear. At t = 20 A is at 100 m N, 250 m up.
  EXPECT_EQ(traffic.conflict(5, 0, 0, 300, 0), nullptr);
  EXPECT_NE(traffic.conflict(20, 100, 40, 250, 0), nullptr);   // 40 m over the ground, same height
  EXPECT_EQ(traffic.conflict(20, 100, 60, 250, 0), nullptr);   // 60 m over the ground
  EXPECT_EQ(traffic.conflict(20, 100, 0, 215, 0), nullptr);    // 35 m below it
  EXPECT_NE(traffic.conflict(20, 100, 0, 225, 0), nullptr);    // 25 m below it
  EXPECT_NE(traffic.conflict(20, 100, 60, 250, 15), nullptr);  // a search's margin makes 60 m too close
  // A lands at t = 70, 600 m N, and holds the spot for the rest of the load.
  EXPECT_NE(traffic.conflict(500, 610, 0, 2, 0), nullptr);
  EXPECT_EQ(traffic.conflict(500, 625, 0, 2, 0), nullptr);
  EXPECT_EQ(traffic.conflict(500, 610, 0, 40, 0), nullptr);  // above it by more than 30 m
  // NaN positions are never called separated.
  EXPECT_NE(traffic.conflict(20, std::nan(""), 0, 250, 0), nullptr);
}

TEST(Traffic, ASequencedTouchdownFreesItsSpotAfterTheInterval) {
  SeparationRule rule;
  rule.touchdown = SeparationRule::Touchdown::kSequence;
  rule.touchdown_interval_s = 30;
  const Traffic traffic(rule, {straightTrack("A", 0, 0, 0, 100, 10)});  // lands at t = 20, 200 m N
  EXPECT_NE(traffic.conflict(45, 200, 0, 1, 0), nullptr);
  EXPECT_EQ(traffic.conflict(55, 200, 0, 1, 0), nullptr);
  EXPECT_TRUE(Traffic(rule, {TrafficTrack{"empty", {}}}).empty());
}

TEST(Traffic, ACanopyPlannedEarlierThatComesDownLaterIsKeptOffTheSpot) {
  SeparationRule rule;  // spread: a landed canopy holds its spot to the end of the load
  // A flies north from 0 m at 10 m/s from 300 m up, opening at t = 10: it is
  // 30 m up at t = 64 (540 m N) and lands at t = 70, 600 m N.
  const Traffic traffic(rule, {straightTrack("A", 10, 0, 0, 300, 10)});
  EXPECT_NE(traffic.landingConflict(50, 600, 10, 0), nullptr);  // A lands 10 m from this spot later
  EXPECT_NE(traffic.landingConflict(50, 580, 0, 0), nullptr);   // A passes over it 10 m up
  EXPECT_EQ(traffic.landingConflict(50, 600, 25, 0), nullptr);  // 25 m to the side of A's line
  EXPECT_NE(traffic.landingConflict(50, 600, 25, 10), nullptr); // unless a search's margin is added
  EXPECT_EQ(traffic.landingConflict(50, 300, 0, 0), nullptr);   // A passes there 150 m up
  EXPECT_EQ(traffic.landingConflict(80, 600, 0, 0), nullptr);   // A is down first: `conflict` asks that
  EXPECT_NE(traffic.landingConflict(50, std::nan(""), 0, 0), nullptr);
  // Sequenced: a spot held for 10 s from t = 50 is free again when A comes by.
  rule.touchdown = SeparationRule::Touchdown::kSequence;
  rule.touchdown_interval_s = 10;
  EXPECT_EQ(Traffic(rule, {straightTrack("A", 10, 0, 0, 300, 10)}).landingConflict(50, 600, 0, 0), nullptr);
  EXPECT_NE(Traffic(rule, {straightTrack("A", 10, 0, 0, 300, 10)}).landingConflict(62, 600, 0, 0), nullptr);
}

LoadTrackRows rowsOf(const TrafficTrack& k, double opening) {
  LoadTrackRows r{k.name, opening, {}};
  for (const auto& p : k.points) r.rows.push_back({p.t - opening, p.north, p.east, p.h, 0, 0});
  return r;
}

TEST(SeparationCheck, FindsTheFirstLossAndReportsThePairsMinima) {
  SeparationRule rule;
  // B flies 45 m east of A at the same height: lost from the first instant both fly.
  const LoadTrackRows a = rowsOf(straightTrack("A", 0, 0, 0, 300, 10), 0);
  const LoadTrackRows b = rowsOf(straightTrack("B", 2, 0, 45, 310, 10), 2);
  SeparationVerdict v = checkSeparationIndependently({a, b}, rule);
  ASSERT_EQ(v.pairs.size(), 1u);
  EXPECT_FALSE(v.separated);
  EXPECT_NE(v.pairs[0].failure.find("A and B"), std::string::npos) << v.pairs[0].failure;
  // Golden: from t = 2 s, A is 20 m north of B and 20 m lower, so always
  // sqrt(20^2 + 45^2) = 49.244 m apart over the ground, under the 50 m asked.
  EXPECT_NEAR(v.pairs[0].min_horizontal_m, std::sqrt(2425.0), 1e-6);
  EXPECT_NEAR(v.step_s, 0.1, 1e-12);

  // 80 m apart: separated, and the minimum is reported.
  const LoadTrackRows c = rowsOf(straightTrack("C", 2, 0, 80, 310, 10), 2);
  v = checkSeparationIndependently({a, c}, rule);
  EXPECT_TRUE(v.separated);
  EXPECT_NEAR(v.pairs[0].min_horizontal_m, std::sqrt(20.0 * 20.0 + 80.0 * 80.0), 1e-6);
  ASSERT_NE(v.closest(), nullptr);

  // One canopy, or one with no rows: no pair to lose.
  EXPECT_TRUE(checkSeparationIndependently({a}, rule).separated);
  EXPECT_EQ(checkSeparationIndependently({a}, rule).closest(), nullptr);
  EXPECT_TRUE(checkSeparationIndependently({a, LoadTrackRows{"none", 0, {}}}, rule).separated);
  EXPECT_TRUE(checkSeparationIndependently({}, rule).separated);
}

TEST(SeparationCheck, TouchingDownOnALandedCanopysSpotIsLostSeparation) {
  SeparationRule rule;
  const LoadTrackRows a = rowsOf(straightTrack("A", 0, 0, 0, 100, 10), 0);   // lands at 200 m N, t = 20
  const LoadTrackRows b = rowsOf(straightTrack("B", 40, 0, 10, 100, 10), 40);  // lands 10 m from it, t = 60
  SeparationVerdict v = checkSeparationIndependently({a, b}, rule);
  EXPECT_FALSE(v.separated);
  EXPECT_NE(v.pairs[0].failure.find("on the ground"), std::string::npos) << v.pairs[0].failure;
  rule.touchdown = SeparationRule::Touchdown::kSequence;
  rule.touchdown_interval_s = 30;  // A has left its spot when B lands
  EXPECT_TRUE(checkSeparationIndependently({a, b}, rule).separated);
}

TEST(LoadFile, ReadsTheExamplesWithTheSitesCanopyClasses) {
  const auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  const LoadSpec six = loadLoadFile(sourcePath("loads/six-way.json"), *site);
  ASSERT_EQ(six.jumpers.size(), 6u);
  EXPECT_EQ(six.jumpers[0].canopy_class, "student");
  ASSERT_TRUE(six.jumpers[5].canopy.has_value());
  EXPECT_DOUBLE_EQ(six.jumpers[5].canopy->airspeed_ms, 12.0);
  const LoadSpec fifteen = loadLoadFile(sourcePath("loads/fifteen-students-first.json"), *site);
  ASSERT_EQ(fifteen.jumpers.size(), 15u);
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(fifteen.jumpers[i].canopy_class, "student");
}

TEST(LoadFile, OpeningsFollowTheJumpRunAndTheFreefallRule) {
  // Golden: 13500 ft to 3000 ft is 10 s for the first 1000 ft, 5.5 s for
  // each of the other 9500 ft, and 3 s to open: 65.25 s.
  EXPECT_NEAR(freefallSeconds(feetToMetres(13500), feetToMetres(3000)), 65.25, 1e-9);
  EXPECT_NEAR(freefallSeconds(feetToMetres(3000), feetToMetres(3000)), 3.0, 1e-9);
  const auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  const LoadSpec six = loadLoadFile(sourcePath("loads/six-way.json"), *site);
  const std::vector<LoadJumper> j = loadJumpers(six, *site, WindProfile(WindVector::fromDirection(degToRad(270), 5)));
  ASSERT_EQ(j.size(), 6u);
  // The first opening is the clock's zero; Sport A (exit 3, 12 s after the
  // first) opens 1200 ft lower, so 6.6 s more of freefall: at 18.6 s.
  EXPECT_NEAR(j[0].opening_clock_s, 0.0, 1e-9);
  EXPECT_NEAR(j[2].opening_clock_s, 12.0 + 5.5 * 1.2, 1e-9);
  // Into the wind from 270: the jump run heads west, exits 6 s x 70 kt (216 m) apart.
  EXPECT_NEAR(j[1].opening.east - j[0].opening.east, -6 * knotsToMs(70), 1e-6);
  EXPECT_NEAR(j[1].opening.north - j[0].opening.north, 0.0, 1e-6);
  EXPECT_NEAR(headingDeg(j[0].opening.heading), 270.0, 1e-9);
  EXPECT_NEAR(j[0].opening.h, feetToMetres(4500), 1e-9);
}

// Expected failures, each with the file, the jumper, the problem and the fix.
TEST(LoadFile, RefusesBadLoadsNamingTheFileTheJumperAndTheFix) {
  const auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  ScratchDir d;
  auto refused = [&](const std::string& text, const std::vector<std::string>& words) {
    const std::string path = d.write("bad.json", text);
    try {
      loadLoadFile(path, *site);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("bad.json"), std::string::npos) << what;
      for (const std::string& w : words) EXPECT_NE(what.find(w), std::string::npos) << w << " in: " << what;
    }
  };
  refused(R"({"name": "L", "jumpers": [{"name": "Ann", "canopy": "wingsuit", "opening_height_ft": 3000}]})",
          {"Ann", "wingsuit", "student", "airspeed_ms"});
  refused(R"({"name": "L", "jumpers": [{"name": "Ann", "canopy": "sport", "opening_height_ft": 3000},
                                       {"name": "Ann", "canopy": "sport", "opening_height_ft": 3000}]})",
          {"used twice"});
  refused(R"({"name": "L", "jumpers": []})", {"non-empty array"});
  refused(R"({"name": "L"})", {"jumpers"});
  refused(R"({"name": "L", "jumpers": [{"name": "Bo", "canopy": "sport", "opening_height_ft": 9000}]})",
          {"Bo", "ceiling"});
  refused(R"({"name": "L", "jumpers": [{"name": "Bo", "canopy": "sport"}]})", {"opening_height", "required"});
  refused(R"({"name": "L", "exit_spacing_s": -3, "jumpers": [{"name": "Bo", "canopy": "sport", "opening_height_ft": 3000}]})",
          {"exit spacing"});
  refused(R"({"name": "L", "jumpers": [{"name": "Bo", "canopy": {"airspeed_ms": 15, "glide_ratio": 0, "max_bank_deg": 30},
                                        "opening_height_ft": 3000}]})",
          {"glide_ratio"});
  refused(R"({"name": "L", "jump_run": {"heading_deg": "upwind"}, "jumpers": [{"name": "Bo", "canopy": "sport", "opening_height_ft": 3000}]})",
          {"into_wind"});
  refused(R"({"name": "L", "jumpers": [{"name": "Bo", "canopy": "sport", "opening_height_ft": 3000, "colour": "red"}]})",
          {"colour", "not a known key"});
  refused("{\"name\": \"L\", \"jumpers\": [", {"bad.json"});
}

TEST(LoadFile, FolderNamesKeepLettersAndDropWhatAFolderCannotHold) {
  EXPECT_EQ(jumperFolderName(0, "Ann Lee"), "01-Ann-Lee");
  EXPECT_EQ(jumperFolderName(11, "../etc/passwd"), "12-etc-passwd");
  EXPECT_EQ(jumperFolderName(2, "Zoë & <Björn> \"Ø\""), "03-Zoë-&--Björn---Ø-");
  const std::string long_name(30, 'x');
  const std::string cut = jumperFolderName(0, long_name + "\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9\u00e9");
  EXPECT_LE(cut.size(), 3u + 48u);
  EXPECT_EQ(cut.back() & 0xC0, 0x80) << "cut inside a character: " << cut;  // ends on a whole é
  EXPECT_EQ(jumperFolderName(0, "..."), "01-jumper");
}

// "First" and "Second" on sport canopies, opening at the site's opening point `spacing_s` apart.
LoadSpec twoAtTheSiteOpening(const Site& site, double spacing_s) {
  LoadSpec load;
  load.name = "Two in a row";
  const FlightState open = site.openingState(site.wind);
  for (int i = 0; i < 2; ++i) {
    LoadJumperSpec j;
    j.name = i == 0 ? "First" : "Second";
    j.canopy_class = "sport";
    j.opening_height_m = open.h;
    j.opening = LocalPoint{open.north, open.east};
    j.opening_heading_rad = open.heading;
    j.exit_s = spacing_s * i;
    load.jumpers.push_back(j);
  }
  return load;
}

// In a 10 kt wind from 180 the jump run heads south, and the first
// students open over Elsinore Raceway (never flown over). The advice is the
// smallest move of the jump run that puts every opening where a plan can
// start, in the load file's terms; its openings all pass that check.
TEST(LoadPlanner, AnOpeningOverANoFlyAreaIsToldTheJumpRunThatClearsEveryOpening) {
  const auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  const LoadSpec load = loadLoadFile(sourcePath("loads/fifteen-students-first.json"), *site);
  const WindProfile south(WindVector::fromDirection(degToRad(180), knotsToMs(10)));
  const std::vector<LoadJumper> as_given = loadJumpers(load, *site, south);
  EXPECT_NE(openingProblem(*site, as_given[0].opening).find("Elsinore Raceway"), std::string::npos);

  const std::optional<JumpRunMove> move = clearJumpRun(load, *site, south);
  ASSERT_TRUE(move.has_value());
  EXPECT_NE(move->change.find("\"offset_m\""), std::string::npos) << move->change;
  for (const LoadJumper& j : loadJumpers(move->moved, *site, south))
    EXPECT_EQ(openingProblem(*site, j.opening), "") << j.name;
  // The smallest move: none of half its size clears them all.
  LoadSpec half = load;
  half.jump_run_offset_m += (move->moved.jump_run_offset_m - load.jump_run_offset_m) / 2;
  bool all_clear = true;
  for (const LoadJumper& j : loadJumpers(half, *site, south)) all_clear &= openingProblem(*site, j.opening).empty();
  EXPECT_FALSE(all_clear);

  // planLoad states it for a refused jumper, without planning them (here
  // the load is the first student alone, whose opening a smaller move clears).
  LoadSpec first = load;
  first.jumpers.resize(1);
  PlanRequest base = PlanRequest::forSite(*site);
  base.settings.iterations = 200;
  base.setWind(south);
  const LoadPlan plan = planLoad(base, first, {});
  EXPECT_EQ(plan.jumpers[0].plan.outcome.status, PlanStatus::kRuledOut);
  EXPECT_NE(plan.jumpers[0].advice.find("Elsinore Raceway"), std::string::npos) << plan.jumpers[0].advice;
  const std::optional<JumpRunMove> for_first = clearJumpRun(first, *site, south);
  ASSERT_TRUE(for_first.has_value());
  EXPECT_NE(plan.jumpers[0].advice.find(for_first->change), std::string::npos) << plan.jumpers[0].advice;
}

// Two jumpers who would collide if each were planned alone: the same canopy
// opening at the same point 8 s apart (about 100 m: separated at the
// opening) fly the same plan, so the second touches down on the first one's
// spot. Planned as a load, the second keeps
// clear, and the independent checks pass both plans and the pair.
TEST(LoadPlanner, SeparatesTwoJumpersWhoWouldCollideIfPlannedAlone) {
  const auto site = loadSiteOrThrow(sourcePath("sites/paper-sample.json"));
  PlanRequest base = PlanRequest::forSite(*site);
  base.settings.iterations = 3000;
  base.settings.threads = 1;
  const LoadSpec load = twoAtTheSiteOpening(*site, 8.0);
  LoadOptions options;
  options.compare_alone = true;
  const LoadPlan plan = planLoad(base, load, options);
  ASSERT_TRUE(plan.alone_separation.has_value());
  EXPECT_FALSE(plan.alone_separation->separated) << "the alone plans were expected to collide";
  ASSERT_EQ(plan.verifiedCount(), 2u) << plan.jumpers[1].plan.outcome.reason << " " << plan.jumpers[1].advice;
  for (const LoadJumperPlan& j : plan.jumpers) {
    EXPECT_TRUE(j.plan.independent.verified) << j.jumper.name;
    ASSERT_TRUE(j.alone_cost.has_value());
    EXPECT_GE(j.plan.outcome.plan.cost, *j.alone_cost - 1e-9) << j.jumper.name;  // separation costs, never saves
  }
  EXPECT_TRUE(plan.separation.separated) << plan.separation.pairs[0].failure;
  EXPECT_TRUE(plan.verified());
  // The independent check, again, on the tracks as plan.csv gives them.
  EXPECT_TRUE(checkSeparationIndependently(loadTrackRows(plan.jumpers), site->separation, 0.05).separated);
  const auto& a = plan.jumpers[0].plan.outcome.plan.samples.back().state;
  const auto& b = plan.jumpers[1].plan.outcome.plan.samples.back().state;
  EXPECT_GE(std::hypot(a.north - b.north, a.east - b.east), site->separation.touchdown_spacing_m);
  EXPECT_EQ(plan.jumpers[0].landing_order + plan.jumpers[1].landing_order, 3u);
}

// The jumper's own touchdown spot against a canopy planned before it that
// lands later: "Late" comes straight down onto the spot the jumper picks when
// alone, 30 s after the jumper lands there. Only the search's touchdown check
// (Traffic::landingConflict) can see it, since Late is high above the jumper
// whenever the jumper flies. The plan with Late in the sky lands elsewhere,
// and the independent pairwise check passes the pair.
TEST(LoadPlanner, AJumpersTouchdownSpotIsKeptClearOfACanopyThatLandsThereLater) {
  const auto site = loadSiteOrThrow(sourcePath("sites/paper-sample.json"));
  PlanRequest alone = PlanRequest::forSite(*site);
  alone.settings.iterations = 3000;
  alone.settings.threads = 1;
  const CheckedPlan first = planAndCheck(alone, 1);
  ASSERT_TRUE(first.outcome.verified()) << first.outcome.reason;
  const FlightSample& down = first.outcome.plan.samples.back();
  // Late: flying north at 1 m/s and sinking at 2 m/s, from up to 600 m, it
  // lands on the spot at the jumper's touchdown + 30 s (on the load's clock, whose zero is
  // the jumper's opening).
  TrafficTrack late{"Late", {}};
  const double t_down = down.t + 30.0;
  for (double s = std::min(300.0, std::floor(t_down)); s >= 0; s -= 1)
    late.points.push_back({t_down - s, down.state.north - s, down.state.east, 2 * s});
  PlanRequest with_late = alone;
  with_late.traffic = std::make_shared<const Traffic>(site->separation, std::vector<TrafficTrack>{late});
  const CheckedPlan second = planAndCheck(with_late, 1);
  ASSERT_TRUE(second.outcome.verified()) << second.outcome.reason;
  const FlightState& spot = second.outcome.plan.samples.back().state;
  EXPECT_GE(std::hypot(spot.north - down.state.north, spot.east - down.state.east),
            site->separation.touchdown_spacing_m);
  // The pairwise check, which shares nothing with the search, agrees; and it
  // finds the alone plan's loss of separation.
  const LoadTrackRows late_rows = rowsOf(late, 0.0);
  EXPECT_FALSE(checkSeparationIndependently(
                   {{"Jumper", 0.0, trackRowsOf(first.outcome.plan)}, late_rows}, site->separation).separated);
  EXPECT_TRUE(checkSeparationIndependently(
                  {{"Jumper", 0.0, trackRowsOf(second.outcome.plan)}, late_rows}, site->separation).separated);
}

// 4 s behind the same opening, the second jumper opens within the first's
// separation: no plan can fix that, and the advice says what will, exit
// spacing or another order.
TEST(LoadPlanner, AJumperWhoOpensTooCloseIsToldTheExitDelayThatWorksAndWhatAnotherOrderCosts) {
  const auto site = loadSiteOrThrow(sourcePath("sites/paper-sample.json"));
  PlanRequest base = PlanRequest::forSite(*site);
  base.settings.iterations = 1500;
  base.settings.threads = 1;
  const LoadSpec load = twoAtTheSiteOpening(*site, 4.0);
  LoadOptions options;
  options.advice_delays_s = {2, 4, 8};
  options.attempts = 1;  // a search that finds nothing here is not the point
  options.retry_budget_factor = 1;
  const LoadPlan plan = planLoad(base, load, options);
  EXPECT_FALSE(plan.verified());
  EXPECT_TRUE(plan.jumpers[0].plan.outcome.verified());
  ASSERT_FALSE(plan.jumpers[1].plan.outcome.verified());
  const std::string& advice = plan.jumpers[1].advice;
  EXPECT_NE(advice.find("opens within the separation of First"), std::string::npos) << advice;
  EXPECT_NE(advice.find("s more exit spacing before Second"), std::string::npos) << advice;
  // Priority repair tried Second first; then First opens within Second's
  // separation. The other order is stated with what it costs.
  EXPECT_NE(advice.find("Planned earlier in the landing order, Second has a plan, but then First has none"),
            std::string::npos)
      << advice;
  EXPECT_EQ(plan.jumpers[1].landing_order, 0u);
}

TEST(CliLoad, WritesEveryJumpersFilesOnOneClockAndKeepsTheUsersFiles) {
  ScratchDir out;
  // The folder already holds the user's files, one of them in a folder named as a jumper's.
  out.write("notes.txt", "mine");
  std::filesystem::create_directories(out.path() + "/01-Student-1-(AFF)");
  out.write("01-Student-1-(AFF)/mine.txt", "mine too");
  const std::string args = "load --site " + sourcePath("sites/elsinore.json") + " --load " +
                           sourcePath("loads/six-way.json") + " --iterations 800 --wind-from 270 --wind-speed 10kt --out " +
                           out.path();
  CommandResult r = runDzbrief(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("6 of 6 jumpers verified"), std::string::npos) << r.err;
  EXPECT_EQ(readAll(out.file("notes.txt")), "mine");
  EXPECT_EQ(readAll(out.file("01-Student-1-(AFF)/mine.txt")), "mine too");
  EXPECT_TRUE(std::filesystem::exists(out.file("load.png")));
  const nlohmann::json s = nlohmann::json::parse(readAll(out.file("summary.json")));
  EXPECT_EQ(s["separation"]["horizontal_m"], 50.0);
  EXPECT_EQ(s["separation"]["vertical_m"], 30.0);
  EXPECT_TRUE(s["verified"].get<bool>());
  EXPECT_EQ(s["pairs"].size(), 15u);
  for (const auto& p : s["pairs"]) EXPECT_TRUE(p["separated"].get<bool>()) << p.dump();
  for (const auto& j : s["jumpers"]) {
    const std::string folder = j["folder"];
    for (const char* f : {"plan.csv", "plan.kml", "plan.gpx", "sheet.png"})
      EXPECT_TRUE(std::filesystem::exists(out.file(folder + "/" + f))) << folder << "/" << f;
    EXPECT_EQ(j["status"], "verified");
    EXPECT_TRUE(j["independent_check"]["verified"].get<bool>()) << j.dump();
    // plan.csv's t_s is the load's clock: its first row is the jumper's opening.
    const std::string csv = readAll(out.file(folder + "/plan.csv"));
    const size_t row = csv.find('\n') + 1;
    EXPECT_NEAR(std::stod(csv.substr(row, csv.find(',', row) - row)), j["opening_clock_s"].get<double>(), 5e-4) << folder;
  }

  // The same seed and iterations: the same plans.
  ScratchDir again;
  CommandResult r2 = runDzbrief(args.substr(0, args.find(" --out ")) + " --out " + again.path());
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_EQ(readAll(out.file("03-Sport-A/plan.csv")), readAll(again.file("03-Sport-A/plan.csv")));

  // A load of other jumpers into the same folder: this run's earlier files
  // go, the user's stay, and so does a folder that still holds them.
  ScratchDir loads;
  const std::string one = loads.write(
      "one.json", R"({"name": "Hop & pop <test> \"Zoë\"", "jumpers": [{"name": "Zoë & Ørjan", "canopy": "sport", "opening_height_ft": 3300}]})");
  CommandResult r3 = runDzbrief("load --site " + sourcePath("sites/elsinore.json") + " --load " + one +
                                " --iterations 1500 --out " + out.path());
  ASSERT_EQ(r3.status, 0) << r3.err;
  EXPECT_FALSE(std::filesystem::exists(out.file("03-Sport-A")));
  EXPECT_FALSE(std::filesystem::exists(out.file("01-Student-1-(AFF)/plan.csv")));
  EXPECT_EQ(readAll(out.file("01-Student-1-(AFF)/mine.txt")), "mine too");
  EXPECT_EQ(readAll(out.file("notes.txt")), "mine");
  EXPECT_TRUE(std::filesystem::exists(out.file("01-Zoë-&-Ørjan/sheet.png")));
  const nlohmann::json s3 = nlohmann::json::parse(readAll(out.file("summary.json")));
  EXPECT_EQ(s3["load"]["name"], "Hop & pop <test> \"Zoë\"");
  EXPECT_TRUE(s3["pairs"].empty());
}

TEST(CliLoad, ABadLoadIsRefusedAndNothingIsWritten) {
  ScratchDir d;
  const std::string bad = d.write("bad.json", R"({"name": "L", "jumpers": [{"name": "Ann", "canopy": "wingsuit", "opening_height_ft": 3000}]})");
  CommandResult r = runDzbrief("load --site " + sourcePath("sites/elsinore.json") + " --load " + bad +
                               " --iterations 500 --out " + d.path() + "/out");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Ann"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("wingsuit"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.path() + "/out"));
  CommandResult robust = runDzbrief("load --site " + sourcePath("sites/elsinore.json") + " --load " +
                                    sourcePath("loads/six-way.json") + " --robust 4kt --out " + d.path() + "/out");
  EXPECT_EQ(robust.status, 2) << robust.err;
  EXPECT_NE(robust.err.find("--robust"), std::string::npos) << robust.err;
  EXPECT_FALSE(std::filesystem::exists(d.path() + "/out"));
  CommandResult m = runDzbrief("load --site " + sourcePath("sites/elsinore.json") + " --out " + d.path() + "/out");
  EXPECT_EQ(m.status, 2) << m.err;
  EXPECT_NE(m.err.find("--load"), std::string::npos) << m.err;
}

}  // namespace

namespace {

TEST(CliLoad, BenchLoadWritesARowPerSizeAndCondition) {
  ScratchDir out;
  CommandResult r = runDzbrief("bench --load --site " + sourcePath("sites/elsinore.json") + " --load-file " +
                               sourcePath("loads/six-way.json") +
                               " --sizes 2,3 --directions 270 --speeds 10 --iterations 1000 --out " + out.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = readAll(out.file("load.csv"));
  EXPECT_EQ(csv.rfind("size,condition,verified,jumpers_verified,openings_refused,reordered,moved_jump_run_verified,wall_s,"
                      "total_cost,alone_total_cost,extra_cost_ratio",
                      0),
            0u)
      << csv;
  EXPECT_NE(csv.find("\n2,wind-270-10kt,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n3,wind-270-10kt,"), std::string::npos) << csv;
  EXPECT_NE(r.out.find("peak MiB"), std::string::npos) << r.out;
  CommandResult bad = runDzbrief("bench --load --site " + sourcePath("sites/elsinore.json") + " --load-file " +
                                 sourcePath("loads/six-way.json") + " --sizes 7 --out " + out.path() + "/x");
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("--sizes"), std::string::npos) << bad.err;
}

}  // namespace

