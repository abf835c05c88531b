// The independent check (src/verify): it accepts the planner's verified plans
// and catches faults planted into copies of the planner's inputs and results,
// each with its rule named. Plans are deterministic (seed + iterations).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>

#include "core/units.h"
#include "output/plan_files.h"

#include <nlohmann/json.hpp>
#include <sstream>
#include "planner/landing_planner.h"
#include "planner/verifier.h"
#include "site/constraints.h"
#include "test_util.h"
#include "verify/independent_check.h"

using namespace dzbrief;
using dzbrief::testing::readAll;
using dzbrief::testing::runDzbrief;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;

namespace {

struct Planned {
  std::unique_ptr<Site> site;
  PlanRequest in;
  PlanOutcome outcome;
  std::vector<TrackRow> rows;
};

/// The site's own wind, unless `wind` is given.
Planned plan(const std::string& site_file, unsigned seed = 1, std::optional<WindVector> wind = std::nullopt) {
  Planned p;
  p.site = loadSiteOrThrow(sourcePath(site_file));
  p.in = PlanRequest::forSite(*p.site);
  if (wind) p.in.wind = WindProfile(*wind);
  p.in.settings.seed = seed;
  p.in.settings.iterations = 2000;
  p.in.settings.polish_evaluations = 800;
  p.outcome = planLandingWithRetries(p.in, 2);  // as the commands do: a second seed if the first finds nothing
  EXPECT_TRUE(p.outcome.verified()) << p.outcome.reason;
  for (const FlightSample& s : p.outcome.plan.samples)
    p.rows.push_back({s.t, s.state.north, s.state.east, s.state.h, s.state.heading, s.bank});
  return p;
}

IndependentVerdict check(const Planned& p, const std::vector<TrackRow>& rows) {
  return checkTrackIndependently(*p.site, p.in.canopy, p.in.wind, rows);
}

}  // namespace

TEST(IndependentCheck, AcceptsThePlannersVerifiedPlans) {
  for (const char* site : {"sites/paper-sample.json", "sites/elsinore.json", "sites/prairie-strip.json"}) {
    Planned p = plan(site);
    IndependentVerdict v = check(p, p.rows);
    EXPECT_TRUE(v.verified) << site << ": " << (v.failure ? v.failure->describe() : "");
    // RK4 at 0.02 s against the closed form: well inside the check's 0.5 m and the search's 1 m clearance.
    EXPECT_LT(v.max_track_deviation_m, 0.25) << site;
    EXPECT_FALSE(v.min_clearance_m.empty()) << site;
    for (const auto& [volume, metres] : v.min_clearance_m) EXPECT_GE(metres, 0.0) << volume;
  }
}

TEST(IndependentCheck, CatchesAFlippedBankSign) {
  Planned p = plan("sites/paper-sample.json");
  std::vector<TrackRow> rows = p.rows;
  for (auto& r : rows) r.bank = -r.bank;
  IndependentVerdict v = check(p, rows);
  ASSERT_FALSE(v.verified);
  EXPECT_EQ(v.failure->rule, SafetyRule::kModel) << v.failure->describe();
}

TEST(IndependentCheck, CatchesAWindDriftOfTheWrongSign) {
  Planned p = plan("sites/paper-sample.json");  // wind from 045 at 4.2 m/s
  const WindVector w = p.in.wind.surface();
  ASSERT_GT(w.speed(), 1.0);
  IndependentVerdict v = checkTrackIndependently(*p.site, p.in.canopy, WindProfile(WindVector{-w.north, -w.east}), p.rows);
  ASSERT_FALSE(v.verified);
  EXPECT_EQ(v.failure->rule, SafetyRule::kModel) << v.failure->describe();
}

TEST(IndependentCheck, CatchesAHeadingOffBy11DegreesBelowTheFinalHeight) {
  Planned p = plan("sites/paper-sample.json");
  std::vector<TrackRow> rows = p.rows;
  for (auto& r : rows)
    if (r.h < p.site->final_approach.final_m) r.heading = wrapPi(r.heading + degToRad(11));
  IndependentVerdict v = check(p, rows);
  ASSERT_FALSE(v.verified);
  EXPECT_EQ(v.failure->rule, SafetyRule::kFinalHeading) << v.failure->describe();
}

// Small bank steps (slower than kStepRateDegS between rows) are steps, and
// ramps are ramps: the re-flight follows both within centimetres. Read as
// ramps, 1.5 deg steps every second drift 0.5 m from the plan in a few
// minutes (a plan withheld at Elsinore, 180 deg at 10 kt, before this).
TEST(IndependentCheck, SmallBankStepsAndSlowRampsAreBothFlownAsPlanned) {
  Planned p = plan("sites/paper-sample.json");
  CanopyModel canopy(p.in.canopy);
  FlightSimulator sim(canopy, p.in.wind, p.site->final_approach);
  BankSchedule stepped, ramped;
  for (int k = 0; k < 120; ++k) {
    const double b = degToRad(1.5 * ((k % 4 == 3) ? 1 : k % 4));  // 0, 1.5, 3, 1.5, 0, ...
    stepped.push_back({b, b, 1.0});
    ramped.push_back({degToRad(4.0 * (k % 2)), degToRad(4.0 * ((k + 1) % 2)), 2.0});  // 2 deg/s up and down
  }
  for (const BankSchedule* s : {&stepped, &ramped}) {
    std::vector<TrackRow> rows;
    for (const FlightSample& f : sim.trajectory(p.in.start, *s, kVerifyStep))
      rows.push_back({f.t, f.state.north, f.state.east, f.state.h, f.state.heading, f.bank});
    const IndependentVerdict v = check(p, rows);
    EXPECT_LT(v.max_track_deviation_m, 0.05) << (s == &stepped ? "steps" : "ramps");
  }
}

TEST(IndependentCheck, CatchesA20DegreeBankBelowTheSitesLowTurnHeight) {
  Planned p = plan("sites/paper-sample.json");
  p.site->final_approach.low_bank_height_m = feetToMetres(1000);
  p.site->final_approach.low_bank_limit_rad = degToRad(15);
  EXPECT_TRUE(check(p, p.rows).verified) << "the plan banks under 15 deg anyway";
  std::vector<TrackRow> rows = p.rows;
  size_t low = 0;
  while (rows[low].h >= feetToMetres(900)) ++low;
  rows[low].bank = degToRad(20);  // one row at 900 ft
  IndependentVerdict v = check(p, rows);
  ASSERT_FALSE(v.verified);
  EXPECT_EQ(v.failure->rule, SafetyRule::kLowBank) << v.failure->describe();
  EXPECT_NEAR(v.failure->t_s, rows[low].t, 1e-9);
  EXPECT_NE(v.failure->detail.find("limit 15 deg"), std::string::npos) << v.failure->detail;
}

TEST(IndependentCheck, CatchesAHandOverFurtherOffTheFinalHeadingThanTheSiteAllows) {
  Planned p = plan("sites/paper-sample.json");
  const FinalApproachRules& r = p.site->final_approach;
  const double final_heading = r.finalHeading(p.in.wind.surface());
  size_t at = 1;
  while (p.rows[at].h > r.handover_m + 1e-6) ++at;
  const double off = std::abs(wrapPi(p.rows[at].heading - final_heading));
  ASSERT_GT(off, degToRad(0.2)) << "the test needs a hand-over that is not exactly on the final heading";
  p.site->final_approach.handover_heading_tolerance_rad = off + degToRad(0.1);
  EXPECT_TRUE(check(p, p.rows).verified);
  p.site->final_approach.handover_heading_tolerance_rad = off - degToRad(0.1);
  IndependentVerdict v = check(p, p.rows);
  ASSERT_FALSE(v.verified);
  EXPECT_EQ(v.failure->rule, SafetyRule::kHandoverHeading) << v.failure->describe();
}

TEST(IndependentCheck, CatchesATouchdownMoved1mInsideTheMargin) {
  Planned p = plan("sites/elsinore.json");  // 10 m touchdown margin
  ConstraintSet constraints(*p.site);
  const TrackRow& td = p.rows.back();
  // Move the whole track (the model cannot tell a translation) so that the
  // touchdown lies 1 m closer to the edge than the margin allows.
  ASSERT_EQ(constraints.touchdownMiss(td.north, td.east), 0.0);
  double lo = 0, hi = 200;  // distance moved south-west, by bisection, until the miss is 1 m
  for (int k = 0; k < 60; ++k) {
    const double mid = (lo + hi) / 2;
    (constraints.touchdownMiss(td.north - mid * 0.6, td.east - mid * 0.8) < 1.0 ? lo : hi) = mid;
  }
  std::vector<TrackRow> rows = p.rows;
  for (auto& r : rows) {
    r.north -= hi * 0.6;
    r.east -= hi * 0.8;
  }
  ASSERT_NEAR(constraints.touchdownMiss(rows.back().north, rows.back().east), 1.0, 0.01);
  IndependentVerdict v = check(p, rows);
  ASSERT_FALSE(v.verified);
  EXPECT_TRUE(v.failure->rule == SafetyRule::kTouchdown || v.failure->rule == SafetyRule::kVolume) << v.failure->describe();
  // The last tenth of a second alone, away from the volumes: the touchdown rule itself.
  IndependentVerdict end = check(p, std::vector<TrackRow>(rows.end() - 2, rows.end()));
  ASSERT_FALSE(end.verified);
  EXPECT_EQ(end.failure->rule, SafetyRule::kTouchdown) << end.failure->describe();
}

// A plan that passes near a volume: at Elsinore in 10 kt from 090 it passes
// some 20 m from the Elsinore Raceway. (The paper sample's best plans no
// longer go near its band.)
Planned planNearAVolume() {
  return plan("sites/elsinore.json", 1, WindVector::fromDirection(degToRad(90), knotsToMs(10)));
}

TEST(IndependentCheck, CatchesAVolumeGrownAMetrePastItsClearance) {
  // The clearance the check reports is the horizontal distance from the
  // volume's outline to the track within its band. Grown by a metre more,
  // the volume must catch the track, on that volume; grown by a metre less,
  // not: the check is exact to well within a metre, on both sides.
  Planned p = planNearAVolume();
  const IndependentVerdict ok = check(p, p.rows);
  ASSERT_TRUE(ok.verified);
  ASSERT_FALSE(ok.min_clearance_m.empty());
  const auto nearest = std::min_element(ok.min_clearance_m.begin(), ok.min_clearance_m.end(),
                                        [](const auto& a, const auto& b) { return a.second < b.second; });
  const double clearance = nearest->second;
  ASSERT_LT(clearance, 50.0) << nearest->first;
  SiteFeature* volume = nullptr;
  for (auto& f : p.site->map.features)
    if (f.kind == FeatureKind::kNoFly && clearanceKey(f) == nearest->first) volume = &f;
  ASSERT_NE(volume, nullptr) << nearest->first;
  const Area drawn = volume->area;

  volume->area = bufferArea(drawn, clearance + 1.0);
  const IndependentVerdict caught = check(p, p.rows);
  ASSERT_FALSE(caught.verified) << nearest->first << " grown by " << clearance + 1.0 << " m";
  EXPECT_EQ(caught.failure->rule, SafetyRule::kVolume) << caught.failure->describe();
  EXPECT_NE(caught.failure->detail.find(volume->name), std::string::npos) << caught.failure->detail;

  if (clearance > 1.0) {
    volume->area = bufferArea(drawn, clearance - 1.0);
    const IndependentVerdict missed = check(p, p.rows);
    EXPECT_TRUE(missed.verified) << nearest->first << " grown by " << clearance - 1.0 << " m: "
                                 << missed.failure->describe();
  }
}

TEST(IndependentCheck, CatchesACrosswindAboveTheSitesLimit) {
  Planned p = plan("sites/elsinore.json");  // landing along the runways, 12 kt crosswind limit
  // A 15 kt wind straight across the runways: the plan as flown in it is refused before any geometry.
  IndependentVerdict v = checkTrackIndependently(*p.site, p.in.canopy,
                                                 WindProfile(WindVector::fromDirection(degToRad(38), knotsToMs(15))), p.rows);
  ASSERT_FALSE(v.verified);
  EXPECT_EQ(v.failure->rule, SafetyRule::kCrosswind) << v.failure->describe();
  EXPECT_EQ(v.failure->t_s, p.rows.front().t);
}

TEST(IndependentCheck, BadTracksAreMalformed) {
  Planned p = plan("sites/paper-sample.json");
  EXPECT_EQ(check(p, {}).failure->rule, SafetyRule::kMalformed);
  std::vector<TrackRow> rows = p.rows;
  rows[5].t = rows[4].t;
  EXPECT_EQ(check(p, rows).failure->rule, SafetyRule::kMalformed);
  rows = p.rows;
  rows[9].h = std::nan("");
  EXPECT_EQ(check(p, rows).failure->rule, SafetyRule::kMalformed);
}

// dzbrief verify on files: the tool's own plan passes; each planted fault, written to a file, fails with its rule.
TEST(VerifyCommand, AcceptsOwnPlansAndRejectsPlantedFaultsFromFiles) {
  ScratchDir dir;
  const std::string site = sourcePath("sites/paper-sample.json");
  ASSERT_EQ(runDzbrief("plan --site " + site + " --iterations 2000 --out " + dir.file("p")).status, 0);
  const std::string csv = dir.file("p/plan.csv");
  auto r = runDzbrief("verify --site " + site + " --track " + csv);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(": safe: every rule"), std::string::npos) << r.err;
  // Plant faults by editing columns of the file.
  auto edit = [&](const std::string& name, auto change) {
    std::istringstream in(readAll(csv));
    std::string header, line, out;
    std::getline(in, header);
    out = "t_s,north_m,east_m,h_m,heading_deg,bank_deg\n";  // the six columns a track needs
    while (std::getline(in, line)) {
      std::vector<double> v;
      std::stringstream cells(line);
      for (std::string c; std::getline(cells, c, ',');) v.push_back(std::stod(c));
      change(v);
      v.resize(6);
      for (size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + std::to_string(v[i]);
      out += "\n";
    }
    return dir.write(name, out);
  };
  // Columns: t_s,north_m,east_m,h_m,heading_deg,bank_deg,lat_deg,lon_deg,...
  const std::string flipped = edit("flipped.csv", [](std::vector<double>& v) { v[5] = -v[5]; });
  r = runDzbrief("verify --site " + site + " --track " + flipped);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("NOT SAFE: the track does not follow the canopy model (model) at"), std::string::npos) << r.err;
  const std::string turned = edit("turned.csv", [](std::vector<double>& v) { if (v[3] < 100) v[4] += 11; });
  r = runDzbrief("verify --site " + site + " --track " + turned);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("(final_heading)"), std::string::npos) << r.err;
  // A wrong wind given on the command line.
  r = runDzbrief("verify --site " + site + " --track " + csv + " --wind-from 225 --wind-speed 8kt");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("(model)"), std::string::npos) << r.err;
  // The whole track moved 400 m east: the model cannot tell, the touchdown can
  // (it leaves the 400 m square wherever in it the plan landed).
  const std::string moved = edit("moved.csv", [](std::vector<double>& v) { v[2] += 400; });
  r = runDzbrief("verify --site " + site + " --track " + moved);
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(r.err.find("(touchdown)") != std::string::npos || r.err.find("(volume)") != std::string::npos) << r.err;
  // The same plan against a site file whose no-fly band is 1 m deeper and
  // 1 m wider than the plan's clearance to it (from its summary.json).
  const nlohmann::json summary = nlohmann::json::parse(readAll(dir.file("p/summary.json")));
  const double clearance = summary["independent_check"]["min_clearance_m"].begin().value().get<double>();
  std::string map = readAll(sourcePath("geojson/paper-sample.geojson"));
  const size_t floor_at = map.find("\"floor_m\"");
  ASSERT_NE(floor_at, std::string::npos);
  map.insert(floor_at, "\"buffer_m\": " + std::to_string(clearance + 1.0) + ", ");
  auto swap = [&](const std::string& from, const std::string& to) { map.replace(map.find(from), from.size(), to); };
  swap("\"floor_m\": 150", "\"floor_m\": 149");
  swap("\"ceiling_m\": 300", "\"ceiling_m\": 301");
  dir.write("bigger.geojson", map);
  std::string site_text = readAll(site);
  site_text.replace(site_text.find("../geojson/paper-sample.geojson"), 31, "bigger.geojson");
  r = runDzbrief("verify --site " + dir.write("bigger-site.json", site_text) + " --track " + csv);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("(volume)"), std::string::npos) << r.err;
  // The same track saved by a spreadsheet: a byte-order mark and CRLF line ends.
  std::string excel = "\xEF\xBB\xBF";
  for (char c : readAll(csv)) excel += c == '\n' ? std::string("\r\n") : std::string(1, c);
  r = runDzbrief("verify --site " + site + " --track " + dir.write("excel.csv", excel));
  EXPECT_EQ(r.status, 0) << r.err;
  // Bad input: a missing column.
  const std::string bare = dir.write("bare.csv", "t_s,north_m\n0,0\n1,1\n");
  r = runDzbrief("verify --site " + site + " --track " + bare);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the header has no \"east_m\" column"), std::string::npos) << r.err;
}

// #18: a site's volume_clearance_m. With a 30 m clearance the independent
// check refuses the track of a plan that passes nearer, naming the
// clearance, and the planner keeps 30 m from every volume it passes within
// the volume's band.
TEST(IndependentCheck, ASitesVolumeClearanceIsKeptByThePlannerAndCheckedIndependently) {
  Planned p = planNearAVolume();
  IndependentVerdict ok = check(p, p.rows);
  ASSERT_TRUE(ok.verified);
  double closest = 1e9;
  for (const auto& [volume, metres] : ok.min_clearance_m) closest = std::min(closest, metres);
  ASSERT_LT(closest, 30.0);
  p.site->landing_rules.volume_clearance_m = 30.0;
  IndependentVerdict v = check(p, p.rows);
  ASSERT_FALSE(v.verified);
  EXPECT_EQ(v.failure->rule, SafetyRule::kVolume) << v.failure->describe();
  EXPECT_NE(v.failure->detail.find("30 m clearance"), std::string::npos) << v.failure->detail;

  const PlanOutcome clear = planLandingWithRetries(p.in, 2);
  ASSERT_TRUE(clear.verified()) << clear.reason;
  std::vector<TrackRow> rows;
  for (const FlightSample& s : clear.plan.samples)
    rows.push_back({s.t, s.state.north, s.state.east, s.state.h, s.state.heading, s.bank});
  IndependentVerdict kept = check(p, rows);
  ASSERT_TRUE(kept.verified) << kept.failure->describe();
  for (const auto& [volume, metres] : kept.min_clearance_m) EXPECT_GE(metres, 30.0) << volume;
  ASSERT_TRUE(kept.touchdown_inside_edge_m.has_value());
  EXPECT_GE(*kept.touchdown_inside_edge_m, 0.0);
}
