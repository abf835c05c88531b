// Unit tests of pieces that decide correctness and determinism but had none:
// the nearest-neighbour grid (against brute force), AtomicFileSet's failure
// path, JsonObject, forEachIndex, and the final-approach gates.

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/json_reader.h"
#include "core/parallel.h"
#include "core/unit_words.h"
#include "core/units.h"
#include "canopy/wind.h"
#include "planner/arc_starts.h"
#include "planner/flight_check.h"
#include "planner/gates.h"
#include "planner/grid_nearest_neighbors.h"
#include "planner/landing_planner.h"
#include "planner/plan_types.h"
#include "site/constraints.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;
namespace fs = std::filesystem;

namespace {

struct Cloud {
  std::vector<std::array<double, 3>> points;
  double dist(int a, int b) const {
    const auto &p = points[a], &q = points[b];
    return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
  }
};

}  // namespace

// Golden words, rounded as printed: feet and knots to the unit, metres to
// the metre and metres per second to 0.1.
TEST(UnitWords, PilotUnitsFirstWithMetricBeside) {
  EXPECT_EQ(heightWords(1005.84), "3300 ft (1006 m)");
  EXPECT_EQ(heightWords(0.0), "0 ft (0 m)");
  EXPECT_EQ(speedWords(knotsToMs(10.0)), "10 kt (5.1 m/s)");
  EXPECT_EQ(speedWords(15.0), "29 kt (15.0 m/s)");
  EXPECT_EQ(speedWords(knotsToMs(4.0)), "4 kt (2.1 m/s)");  // a knot value that is inexact in m/s stays whole
  EXPECT_EQ(windWords(WindVector::fromDirection(degToRad(180.0), knotsToMs(10.0))), "Wind from 180\u00b0 at 10 kt (5.1 m/s)");
  EXPECT_EQ(windWords(WindVector::fromDirection(degToRad(5.0), knotsToMs(12.0))), "Wind from 005\u00b0 at 12 kt (6.2 m/s)");
  EXPECT_EQ(windWords(WindVector{}), "Calm wind");
}

TEST(GridNearestNeighbors, AgreesWithBruteForceIncludingTiesAndCellBoundaries) {
  constexpr double kCell = 20.0;
  Cloud cloud;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-300, 300);
  for (int i = 0; i < 800; ++i) cloud.points.push_back({pos(rng), pos(rng), pos(rng) / 3});
  for (int i = -3; i <= 3; ++i)  // exactly on cell boundaries, and duplicated (ties)
    for (int k = 0; k < 2; ++k) cloud.points.push_back({i * kCell, -i * kCell, 2 * kCell});
  const int queries_from = static_cast<int>(cloud.points.size());
  for (int i = 0; i < 200; ++i) cloud.points.push_back({pos(rng), pos(rng), pos(rng) / 3});
  cloud.points.push_back({0, 0, 2 * kCell});        // equidistant from boundary points
  cloud.points.push_back({kCell / 2, 0, 2 * kCell});
  GridNearestNeighbors<int> nn([&](const int& i) { return cloud.points[i]; }, kCell);
  nn.setDistanceFunction([&](const int& a, const int& b) { return cloud.dist(a, b); });
  for (int i = 0; i < queries_from; ++i) nn.add(i);
  ASSERT_EQ(nn.size(), static_cast<size_t>(queries_from));
  for (int q = queries_from; q < static_cast<int>(cloud.points.size()); ++q) {
    std::vector<double> brute;
    for (int i = 0; i < queries_from; ++i) brute.push_back(cloud.dist(q, i));
    std::vector<double> sorted = brute;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_DOUBLE_EQ(cloud.dist(q, nn.nearest(q)), sorted[0]) << q;
    std::vector<int> k;
    nn.nearestK(q, 7, k);
    ASSERT_EQ(k.size(), 7u);
    for (size_t j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(cloud.dist(q, k[j]), sorted[j]) << q << " #" << j;
    for (double radius : {0.0, 15.0, 20.0, 45.0}) {
      std::vector<int> r;
      nn.nearestR(q, radius, r);
      EXPECT_EQ(r.size(), static_cast<size_t>(std::count_if(brute.begin(), brute.end(), [&](double d) { return d <= radius; })))
          << q << " r " << radius;
      for (size_t j = 1; j < r.size(); ++j) EXPECT_LE(cloud.dist(q, r[j - 1]), cloud.dist(q, r[j]));
    }
  }
  // Removing the boundary duplicates leaves their twins findable.
  EXPECT_TRUE(nn.remove(800));
  EXPECT_FALSE(nn.remove(800));
  EXPECT_EQ(cloud.dist(nn.nearest(queries_from + 200), 801), cloud.dist(queries_from + 200, 801));
  // The same adds give the same answers, in the same order (determinism).
  GridNearestNeighbors<int> again([&](const int& i) { return cloud.points[i]; }, kCell);
  again.setDistanceFunction([&](const int& a, const int& b) { return cloud.dist(a, b); });
  for (int i = 0; i < queries_from; ++i)
    if (i != 800) again.add(i);
  std::vector<int> a, b;
  nn.nearestK(queries_from + 201, 12, a);
  again.nearestK(queries_from + 201, 12, b);
  EXPECT_EQ(a, b);
}

TEST(GridNearestNeighbors, AQueryFarFromEveryElementScansTheStoredKeysAndStillAgrees) {
  // Two clusters at opposite corners of a wide box, queried from the empty
  // middle: the shells there hold more cells than are occupied, so the grid
  // scans its stored keys instead (as SST's samples far from the tree do).
  constexpr double kCell = 20.0;
  Cloud cloud;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> spread(-60, 60), middle(-400, 400);
  for (int i = 0; i < 300; ++i) {
    const double corner = i % 2 ? 2000 : -2000;
    cloud.points.push_back({corner + spread(rng), corner + spread(rng), corner / 10 + spread(rng) / 4});
  }
  const int queries_from = static_cast<int>(cloud.points.size());
  for (int i = 0; i < 30; ++i) cloud.points.push_back({middle(rng), middle(rng), middle(rng) / 4});
  GridNearestNeighbors<int> nn([&](const int& i) { return cloud.points[i]; }, kCell);
  nn.setDistanceFunction([&](const int& a, const int& b) { return cloud.dist(a, b); });
  for (int i = 0; i < queries_from; ++i) nn.add(i);
  ASSERT_TRUE(nn.remove(17));  // a removed element is gone from the scan too
  for (int q = queries_from; q < static_cast<int>(cloud.points.size()); ++q) {
    std::vector<double> brute;
    for (int i = 0; i < queries_from; ++i)
      if (i != 17) brute.push_back(cloud.dist(q, i));
    std::sort(brute.begin(), brute.end());
    std::vector<int> k;
    nn.nearestK(q, 5, k);
    ASSERT_EQ(k.size(), 5u);
    for (size_t j = 0; j < 5; ++j) {
      EXPECT_DOUBLE_EQ(cloud.dist(q, k[j]), brute[j]) << q << " #" << j;
      EXPECT_NE(k[j], 17);
    }
  }
}

TEST(ForEachIndex, RunsEveryIndexOnceAndRethrowsTheLowestIndexsError) {
  for (unsigned jobs : {0u, 1u, 2u, 5u}) {
    std::vector<std::atomic<int>> runs(37);
    forEachIndex(runs.size(), jobs, [&](size_t i) { ++runs[i]; });
    for (size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i], 1) << "jobs " << jobs << " index " << i;
  }
  forEachIndex(0, 2, [](size_t) { FAIL() << "no index to run"; });
  std::atomic<int> finished{0};
  try {
    forEachIndex(20, 3, [&](size_t i) {
      if (i == 13 || i == 7) throw std::runtime_error("index " + std::to_string(i));
      ++finished;
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "index 7");
  }
  EXPECT_EQ(finished, 18);  // the others still ran: nothing is left half done
}

TEST(AtomicFileSet, AFailedWriteLeavesNothingAndRemovesItsTemporaries) {
  ScratchDir dir;
  {
    AtomicFileSet files;
    files.add(dir.file("first.txt"), "written first");
    files.add(dir.file("no-such-folder/second.txt"), "cannot be written");
    EXPECT_THROW(files.commit(), EnvironmentError);
  }
  EXPECT_TRUE(fs::is_empty(dir.path())) << "the first file and every temporary are gone";
  AtomicFileSet ok;
  ok.add(dir.file("a.txt"), "a");
  ok.add(dir.file("b.txt"), "b");
  ok.commit();
  EXPECT_EQ(dzbrief::testing::readAll(dir.file("b.txt")), "b");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 2);
}

TEST(JsonObject, TypesUnitsRequiredAndUnknownKeys) {
  const nlohmann::json doc = nlohmann::json::parse(R"({"name": "x", "n": 3.5, "count": 4, "flag": true,
      "height_ft": 1000, "both_m": 1, "both_ft": 2, "speed_kt": 10, "list": [1, 2, 3], "bad_list": [1, "two"],
      "negative_count": -1, "word": 7, "inner": {"a": 1}, "extra": 0})");
  DiagnosticList diags("f.json");
  JsonObject o(doc, "", diags);
  ASSERT_TRUE(o.valid());
  EXPECT_EQ(o.string("name"), "x");
  EXPECT_EQ(o.number("n"), 3.5);
  EXPECT_EQ(o.count("count"), 4u);
  EXPECT_EQ(o.boolean("flag"), true);
  EXPECT_NEAR(*o.length("height"), 304.8, 1e-9);
  EXPECT_FALSE(o.length("both"));
  EXPECT_NEAR(*o.speed("speed"), 10 * 1852.0 / 3600.0, 1e-12);
  EXPECT_EQ(*o.numbers("list"), (std::vector<double>{1, 2, 3}));
  EXPECT_FALSE(o.numbers("bad_list"));
  EXPECT_FALSE(o.count("negative_count"));
  EXPECT_FALSE(o.string("word"));
  EXPECT_FALSE(o.number("missing", true));
  EXPECT_TRUE(o.object("inner"));
  o.rejectUnknownKeys();
  std::string all;
  for (const auto& d : diags.items()) all += d.str() + "\n";
  for (const char* expected : {"give \"both_m\" or \"both_ft\", not both", "\"bad_list\"", "\"negative_count\"", "\"word\" must be a string",
                               "\"missing\" is required", "\"extra\" is not a known key"})
    EXPECT_NE(all.find(expected), std::string::npos) << expected << " in\n" << all;
}

TEST(FindGates, EveryGateFliesTheLawIntoTheLandingArea) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  PlanRequest in = PlanRequest::forSite(*site);
  in.wind = WindProfile(WindVector::fromDirection(degToRad(270), 5.0));
  CanopyModel canopy(in.canopy);
  FlightSimulator sim(canopy, in.wind, site->final_approach);
  ConstraintSet constraints(*site);
  FlightCheck check(constraints, sim);
  const std::vector<Gate> gates = findGates(sim, check);
  ASSERT_GT(gates.size(), 10u);
  EXPECT_TRUE(hasAFinal(sim, check, 20.0, 15.0, 150));
  EXPECT_LT(gates.size(), 13u * 160u);  // at most ~150 touchdown points per heading
  for (size_t i = 0; i < gates.size(); i += std::max<size_t>(1, gates.size() / 40)) {
    const Gate& g = gates[i];
    EXPECT_LE(std::abs(wrapPi(g.heading - sim.finalHeading())), degToRad(90) + 1e-9);
    const auto flight = sim.trajectory({g.north, g.east, site->final_approach.handover_m, g.heading, 0.0}, {}, 0.1);
    const FlightState& end = flight.back().state;
    EXPECT_LE(end.h, site->final_approach.goal_height_m);
    EXPECT_EQ(constraints.touchdownMiss(end.north, end.east), 0.0) << i;
    for (size_t k = 1; k < flight.size(); ++k) EXPECT_TRUE(check.ok(flight[k - 1], flight[k])) << i << " at " << k;
  }
}

// A student canopy (10 m/s) in 10 kt from 180 deg at Elsinore must land on
// heading 128 deg, along the runways; the crosswind carries its final 33 deg
// off that, over a runway. With no gate at all the planner says so, rather
// than "not found within the budget".
// Two fields' tree line (no-fly below 600 ft, east of the main field)
// stands across every final into the main field handed over within 90 deg
// of the final heading in a 10 kt wind from 315 deg: the gates come from the
// second sweep, every one from further off, each with the law's cost.
TEST(FindGates, WhereNoFinalComesFromNearTheFinalHeadingTheSweepGoesRound) {
  auto site = loadSiteOrThrow(sourcePath("tests/data/maps/two-fields.json"));
  PlanRequest in = PlanRequest::forSite(*site);
  in.setWind(WindProfile(WindVector::fromDirection(degToRad(315), knotsToMs(10.0))));
  CanopyModel canopy(in.canopy);
  FlightSimulator sim(canopy, in.wind, site->final_approach);
  int main_field = -1;
  for (size_t i = 0; i < site->map.features.size(); ++i)
    if (site->map.features[i].name == "Main field") main_field = static_cast<int>(i);
  ASSERT_GE(main_field, 0);
  ConstraintSet constraints(*site, 0.0, {main_field});
  FlightCheck check(constraints, sim);
  const std::vector<Gate> gates = findGates(sim, check);
  ASSERT_FALSE(gates.empty());
  EXPECT_TRUE(hasAFinal(sim, check, 20.0, 15.0, 150));
  double cheapest = 1e9;
  for (const Gate& g : gates) {
    EXPECT_GT(std::abs(wrapPi(g.heading - sim.finalHeading())), degToRad(90));
    const auto flight = sim.trajectory({g.north, g.east, site->final_approach.handover_m, g.heading, 0.0}, {}, 0.1);
    EXPECT_NEAR(flight.back().state.cost, g.final_cost, 1e-9);
    EXPECT_EQ(constraints.touchdownMiss(flight.back().state.north, flight.back().state.east), 0.0);
    cheapest = std::min(cheapest, g.final_cost);
  }
  // At the first sweep's 15 deg and 20 m only U-turns were found (1.66 rad^2 s).
  EXPECT_LT(cheapest, 1.1);
}

// Each arc start holds one bank from the opening and hands over on its
// gate's heading, having turned the way round it says; its expected cost is
// its own cost and its gate's final. Cheapest first, at most as many as asked.
TEST(ArcStarts, EachTurnsOntoItsGatesHeadingTheWayRoundItSays) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  PlanRequest in = PlanRequest::forSite(*site);
  in.setWind(WindProfile(WindVector::fromDirection(degToRad(270), 5.0)));
  CanopyModel canopy(in.canopy);
  FlightSimulator sim(canopy, in.wind, site->final_approach);
  ConstraintSet constraints(*site);
  FlightCheck check(constraints, sim);
  const std::vector<Gate> gates = findGates(sim, check);
  const std::vector<ArcStart> starts = arcStartsToGates(sim, in.start, gates, 10);
  ASSERT_GE(starts.size(), 2u);
  EXPECT_LE(starts.size(), 4u);  // a way round and a number of turns each: right, left, and once more round each
  EXPECT_EQ(arcStartsToGates(sim, in.start, gates, 1).size(), 1u);
  bool right = false, left = false;
  for (size_t i = 0; i < starts.size(); ++i) {
    const ArcStart& a = starts[i];
    if (i > 0) EXPECT_GE(a.expected_cost, starts[i - 1].expected_cost);
    ASSERT_EQ(a.schedule.size(), 1u);
    const double bank = a.schedule[0].bank_start;
    EXPECT_EQ(a.schedule[0].bank_end, bank);
    EXPECT_LE(std::abs(bank), canopy.maxBank());
    (bank > 0 ? right : left) = true;
    const auto flight = sim.trajectory(in.start, a.schedule, 0.5, false);
    const FlightSample* handover = nullptr;
    for (const FlightSample& f : flight)
      if (f.final_approach) {
        handover = &f;
        break;
      }
    ASSERT_NE(handover, nullptr) << i;
    EXPECT_NEAR(handover->state.h, site->final_approach.handover_m, 1e-6);
    EXPECT_LT(std::abs(wrapPi(handover->state.heading - a.gate.heading)), degToRad(1.0)) << i;
    EXPECT_NEAR(a.expected_cost, handover->state.cost + a.gate.final_cost, 1e-6) << i;
  }
  EXPECT_TRUE(right && left);
  // None from at or below the hand-over, and none without gates.
  FlightState low = in.start;
  low.h = site->final_approach.handover_m;
  EXPECT_TRUE(arcStartsToGates(sim, low, gates, 10).empty());
  EXPECT_TRUE(arcStartsToGates(sim, in.start, {}, 10).empty());
}

TEST(FindGates, WhenNoFinalCanLandTheReasonNamesTheTrackAndTheRule) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  PlanRequest in = PlanRequest::forSite(*site);
  in.canopy.airspeed_ms = 10.0;
  in.canopy.glide_ratio = 2.7;
  in.setWind(WindProfile(WindVector::fromDirection(degToRad(180), knotsToMs(10.0))));
  CanopyModel canopy(in.canopy);
  FlightSimulator sim(canopy, in.wind, site->final_approach);
  ConstraintSet constraints(*site);
  FlightCheck check(constraints, sim);
  std::string why;
  EXPECT_TRUE(findGates(sim, check, 20.0, 15.0, 150, &why).empty());
  std::string why_too;
  EXPECT_FALSE(hasAFinal(sim, check, 20.0, 15.0, 150, &why_too));
  EXPECT_EQ(why_too, why);
  EXPECT_NE(why.find("final heading 128 deg"), std::string::npos) << why;
  EXPECT_NE(why.find("tracks 95 deg over the ground"), std::string::npos) << why;
  EXPECT_NE(why.find("'Runway 11L/29R'"), std::string::npos) << why;
  // The sport canopy of the same site has gates in that wind, and no reason.
  PlanRequest sport = PlanRequest::forSite(*site);
  CanopyModel sport_canopy(sport.canopy);
  FlightSimulator sport_sim(sport_canopy, in.wind, site->final_approach);
  FlightCheck sport_check(constraints, sport_sim);
  std::string none;
  EXPECT_FALSE(findGates(sport_sim, sport_check, 20.0, 15.0, 150, &none).empty());
  EXPECT_TRUE(none.empty());
  EXPECT_TRUE(hasAFinal(sport_sim, sport_check, 20.0, 15.0, 150, &none));
  EXPECT_TRUE(none.empty());

  in.setOpening({0.0, 0.0, 1372.0, degToRad(180), 0.0});
  in.settings.iterations = 300;
  const PlanOutcome out = planLanding(in);
  EXPECT_FALSE(out.verified());
  EXPECT_NE(out.reason.find("no final into a landing area"), std::string::npos) << out.reason;
  EXPECT_TRUE(out.no_final_approach);  // so no other seed or budget is tried
}
