// The studies as a library, without a subprocess: what brief, bench and
// compare compute, checked on the project's real sites and tracks.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/units.h"
#include "studies/briefing.h"
#include "studies/checked_plan.h"
#include "studies/flight_comparison.h"
#include "studies/runtime_study.h"
#include "test_util.h"

using namespace dzbrief;
using dzbrief::testing::sourcePath;

namespace {

TEST(Studies, ABriefingPlansEveryConditionAndNamesEveryFile) {
  auto site = loadSiteOrThrow(sourcePath("sites/paper-sample.json"));
  PlanRequest base = PlanRequest::forSite(*site);
  base.settings.iterations = 1500;
  base.settings.polish_evaluations = 400;
  std::vector<BriefingCondition> conditions = windGridConditions({0, 180}, {knotsToMs(5)});
  ASSERT_EQ(conditions.size(), 2u);
  EXPECT_EQ(conditions[0].name, "wind-000-05kt");
  EXPECT_EQ(conditions[1].name, "wind-180-05kt");
  size_t calls = 0;
  const Briefing b = planBriefing(base, conditions, 2, [&](size_t, size_t total, const BriefingCondition&, const CheckedPlan&) {
    ++calls;
    EXPECT_EQ(total, 2u);
  });
  EXPECT_EQ(calls, 2u);
  EXPECT_EQ(b.verifiedCount(), 2u);
  EXPECT_FALSE(b.checksDisagree());
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(b.plans[i].independent.verified) << i;
    // Each condition flew its own wind.
    EXPECT_NEAR(headingDeg(b.requests[i].wind.surface().fromRad()), i == 0 ? 0.0 : 180.0, 1e-9);
  }
  std::set<std::string> names;
  for (const auto& [name, bytes] : briefingFiles(b, "2026-12-14", 2)) {
    EXPECT_FALSE(bytes.empty()) << name;
    names.insert(name);
  }
  for (const char* expected : {"wind-000-05kt.png", "wind-180-05kt.png", "wind-000-05kt.kml", "wind-180-05kt.gpx",
                               "index.png", "briefing.pdf", "summary.json"})
    EXPECT_TRUE(names.count(expected)) << expected;
}

TEST(Studies, TheIndexIsDirectionsBySpeedsAndEachSheetNamesItsNeighbours) {
  const std::vector<BriefingCondition> grid = windGridConditions({0, 90, 180, 270}, {knotsToMs(5), knotsToMs(10)});
  std::vector<CheckedPlan> plans(grid.size());
  plans[5].outcome.status = PlanStatus::kVerified;  // from 090 at 10 kt
  const std::vector<IndexCell> cells = indexCells(grid, plans);
  ASSERT_EQ(cells.size(), 8u);
  for (size_t i = 0; i < cells.size(); ++i) {
    EXPECT_EQ(cells[i].col, static_cast<int>(i % 4)) << grid[i].name;  // directions across
    EXPECT_EQ(cells[i].row, static_cast<int>(i / 4)) << grid[i].name;  // speeds down
    EXPECT_EQ(cells[i].verified, i == 5);
  }
  EXPECT_EQ(cells[5].caption, "from 090\u00b0 at 10 kt");
  // 090 at 10 kt: halfway to 000 and 180, and from 10 kt halfway down to 5 kt.
  EXPECT_EQ(bracketText(grid, 5),
            "nearest sheet for winds from 045\u2013135\u00b0 at 8\u201310 kt, verified only for 090\u00b0 10 kt. "
            "Neighbours: wind-000-10kt, wind-180-10kt, wind-090-05kt.");
  // The wrap past north: 000's neighbours are 270 and 090.
  EXPECT_NE(bracketText(grid, 0).find("from 315\u2013045\u00b0"), std::string::npos) << bracketText(grid, 0);
  // A forecast's conditions lie on no grid: in order, four to a row, and no neighbours named.
  WindCondition hour;
  hour.label = "open-meteo-2026-12-14-1000";
  hour.valid_utc = UtcTime{};
  const std::vector<BriefingCondition> hours = forecastConditions({hour, hour, hour, hour, hour});
  const std::vector<IndexCell> by_hour = indexCells(hours, std::vector<CheckedPlan>(5));
  EXPECT_EQ(by_hour[4].row, 1);
  EXPECT_EQ(by_hour[4].col, 0);
  EXPECT_EQ(bracketText(hours, 0), "");
}

TEST(Studies, ForecastConditionsGetUniqueNames) {
  WindCondition w;
  w.label = "open-meteo-2026-12-14-1000";
  const std::vector<BriefingCondition> c = forecastConditions({w, w, w});
  EXPECT_EQ(c[0].name, "open-meteo-2026-12-14-1000");
  EXPECT_EQ(c[1].name, "open-meteo-2026-12-14-1000-2");
  EXPECT_EQ(c[2].name, "open-meteo-2026-12-14-1000-3");
}

TEST(Studies, AnOpeningGivenByHandStaysWhenTheWindChanges) {
  auto site = loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  PlanRequest r = PlanRequest::forSite(*site);
  const FlightState by_rule = r.start;
  r.setWind(WindProfile(WindVector::fromDirection(degToRad(90), knotsToMs(10))));
  EXPECT_NE(r.start.north, by_rule.north);  // Elsinore's upwind rule moves the opening with the wind
  r.setOpening({100, 200, 900, 0, 0});
  r.setWind(WindProfile(WindVector::fromDirection(degToRad(270), knotsToMs(10))));
  EXPECT_EQ(r.start.north, 100.0);
  EXPECT_EQ(r.start.east, 200.0);
  EXPECT_TRUE(r.openingGiven());
}

TEST(Studies, TheRuntimeStudyReportsEveryMethodAndBudget) {
  auto site = loadSiteOrThrow(sourcePath("sites/paper-sample.json"));
  PlanRequest base = PlanRequest::forSite(*site);
  RuntimeStudy study;
  study.methods = {Method::kSstGate, Method::kSstSmooth};
  study.budgets_s = {0.3};
  study.runs = 2;
  const RuntimeResult r = runRuntimeStudy(base, study);
  ASSERT_EQ(r.boxes.size(), 2u);
  EXPECT_EQ(r.boxes[0].method, "sst-gate");
  EXPECT_EQ(r.boxes[1].method, "sst-smooth");
  EXPECT_EQ(std::count(r.csv.begin(), r.csv.end(), '\n'), 1 + 4);  // header + 2 methods x 2 seeds
}

TEST(Studies, AFlightComparisonPlansFromTheTracksOpening) {
  ComparisonSetup setup;
  setup.runs = 2;
  setup.budget_s = 0.5;
  unsigned runs = 0;
  const FlightComparison c = compareFlight(sourcePath("tests/data/flysight/bayarea-2019-05-25_20-21-18.CSV"), nullptr, setup,
                                           [&](unsigned, unsigned, const PlanOutcome&) { ++runs; });
  EXPECT_EQ(runs, 2u);
  EXPECT_GT(c.human_cost, 0.0);
  EXPECT_EQ(c.tau.size(), 101u);
  EXPECT_NEAR(c.request.start.h, c.human.h.front(), 1e-9);
  if (c.best.outcome.verified()) EXPECT_TRUE(std::isfinite(c.finalRog()));
}

}  // namespace
