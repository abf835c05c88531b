// The dzbrief command line end to end: real files in, real files out.

#include <gtest/gtest.h>

#include <algorithm>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include <cairo.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include "flysight/track.h"
#include "render/site_layer.h"
#include "site/geo_frame.h"
#include "weather/wind_sources.h"
#include "test_util.h"

using dzbrief::testing::CommandResult;
using dzbrief::testing::readAll;
using dzbrief::testing::runDzbrief;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;
namespace fs = std::filesystem;

namespace {

const std::string kSample = sourcePath("sites/paper-sample.json");

std::vector<std::vector<double>> csvRows(const std::string& text, std::string& header) {
  std::istringstream in(text);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(Cli, PlansTheSampleEndToEnd) {
  ScratchDir out;
  CommandResult r = runDzbrief("plan --site " + kSample + " --out " + out.path() + " --seed 1 --iterations 3000");
  ASSERT_EQ(r.status, 0) << r.err;
  std::string header;
  auto rows = csvRows(readAll(out.file("plan.csv")), header);
  EXPECT_EQ(header.rfind("t_s,north_m,east_m,h_m,heading_deg,bank_deg,lat_deg,lon_deg,cost", 0), 0u) << header;
  ASSERT_GT(rows.size(), 100u);
  dzbrief::LocalFrame frame({32.7767, 35.0231});
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ASSERT_GE(row.size(), 9u);
    if (i > 0) EXPECT_LE(row[0] - rows[i - 1][0], 0.1 + 1e-9);
    EXPECT_LE(std::abs(row[5]), 30.0 + 1e-6);
    if (i % 50 == 0) {  // lat/lon agree with GDAL's transform of north/east
      dzbrief::LocalPoint p = frame.toLocal({row[6], row[7]});
      EXPECT_NEAR(p.north, row[1], 0.01);
      EXPECT_NEAR(p.east, row[2], 0.01);
    }
  }
  EXPECT_DOUBLE_EQ(rows.front()[1], -1500.0);
  EXPECT_DOUBLE_EQ(rows.back()[3], 0.0);
  auto summary = nlohmann::json::parse(readAll(out.file("summary.json")));
  EXPECT_TRUE(summary["solved"].get<bool>());
  EXPECT_TRUE(summary["verified"].get<bool>());
  EXPECT_EQ(summary["seed"], 1);
  EXPECT_EQ(summary["iterations"], 3000);
  EXPECT_EQ(summary["method"], "sst-smooth");
  EXPECT_NEAR(summary["cost"].get<double>(), rows.back()[8], 1e-5);
  EXPECT_NEAR(summary["wind"]["from_deg"].get<double>(), 45.0, 1e-9);
  for (const char* key : {"flight_time_s", "planning_time_s", "site", "start", "canopy"})
    EXPECT_TRUE(summary.contains(key)) << key;
  auto geo = nlohmann::json::parse(readAll(out.file("plan.geojson")));
  auto& coords = geo["features"][0]["geometry"]["coordinates"];
  EXPECT_EQ(geo["features"][0]["geometry"]["type"], "LineString");
  EXPECT_EQ(coords.size(), rows.size());
  EXPECT_NEAR(coords[0][2].get<double>(), 1000.0, 1e-6);
}

TEST(Cli, SameSeedAndIterationsGiveAByteIdenticalPlan) {
  ScratchDir a, b;
  ASSERT_EQ(runDzbrief("plan --site " + kSample + " --out " + a.path() + " --seed 7 --iterations 2000").status, 0);
  ASSERT_EQ(runDzbrief("plan --site " + kSample + " --out " + b.path() + " --seed 7 --iterations 2000").status, 0);
  EXPECT_EQ(readAll(a.file("plan.csv")), readAll(b.file("plan.csv")));
}

TEST(Cli, FlagsOverrideTheSite) {
  ScratchDir out;
  CommandResult r = runDzbrief("plan --site " + kSample + " --out " + out.path() +
                  " --iterations 3000 --wind-from 270 --wind-speed 8kt --speed 15ms --glide 3 --start -1000,0,900,90");
  ASSERT_EQ(r.status, 0) << r.err;
  auto s = nlohmann::json::parse(readAll(out.file("summary.json")));
  EXPECT_NEAR(s["wind"]["from_deg"].get<double>(), 270.0, 1e-9);
  EXPECT_NEAR(s["wind"]["speed_kt"].get<double>(), 8.0, 1e-9);
  EXPECT_NEAR(s["canopy"]["airspeed_ms"].get<double>(), 15.0, 1e-12);
  EXPECT_NEAR(s["start"]["heading_deg"].get<double>(), 90.0, 1e-9);
  EXPECT_NEAR(s["start"]["h_m"].get<double>(), 900.0, 1e-9);
}

TEST(Cli, NoSafePlanWritesOnlyTheSummaryWithTheReason) {
  ScratchDir out;
  CommandResult r = runDzbrief("plan --site " + kSample + " --out " + out.path() + " --iterations 100 --wind-from 0 --wind-speed 40kt");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_FALSE(fs::exists(out.file("plan.csv")));
  EXPECT_FALSE(fs::exists(out.file("plan.geojson")));
  auto s = nlohmann::json::parse(readAll(out.file("summary.json")));
  EXPECT_FALSE(s["verified"].get<bool>());
  EXPECT_NE(s["reason"].get<std::string>().find("airspeed"), std::string::npos);
}

TEST(Cli, BadFlagsAndValuesAreClearErrors) {
  ScratchDir out;
  const std::string base = "plan --site " + kSample + " --out " + out.path() + " ";
  struct Case {
    std::string args, message;
  } cases[] = {
      {base + "--bogus 1", "unknown option --bogus"},
      {base + "--seed", "--seed needs a value"},
      {base + "--seed -3", "--seed: \"-3\" is not a whole number"},
      {base + "--seed 4294967296", "--seed: \"4294967296\" is too large (at most 4000000000)"},
      {base + "--time 1 --iterations 10", "give --time or --iterations, not both"},
      {base + "--time nan", "--time: \"nan\" is not a finite number"},
      {base + "--time 0", "--time: must be more than 0"},
      {base + "--wind-from 90", "--wind-from and --wind-speed go together"},
      {base + "--wind-from 90 --wind-speed 10", "needs a unit"},
      {base + "--wind-from 400 --wind-speed 10kt", "compass direction"},
      {base + "--start 1,2,3", "expected 4 comma-separated numbers, got 3"},
      {base + "--start 0,0,200,0", "inside no-fly volume 1"},
      {base + "--start -1000,0,-20,0", "below the ground"},
      {base + "--method rrt", "unknown method \"rrt\""},
      {base + "--speed -1ms", "--speed: \"-1ms\" must not be negative"},
      {base + "--speed 70ms", "--speed: the airspeed must be more than 0 and at most 60 m/s"},
      {base + "--speed 15", "--speed: \"15\" needs a unit"},
      {base + "--sed 3", "unknown option --sed (did you mean --seed?)"},
      {base + "--seed 1 --seed 2", "--seed is given twice"},
      {"plna --site " + kSample, "unknown command \"plna\" (did you mean plan?)"},
      {base + "--threads 0", "--threads: must be from 1 to 64"},
      {base + "--threads many", "--threads: \"many\" is not a whole number"},
      {"plan --out " + out.path(), "--site SITE.json is required"},
      {"plan --site " + kSample, "--out DIR is required"},
      {"plan --site /nonexistent/site.json --out " + out.path(), "/nonexistent/site.json: cannot read"},
      {"fly", "unknown command \"fly\""},
      {"plan --site " + kSample + " --out /proc/version/plans", "cannot create the directory"},
  };
  for (const auto& c : cases) {
    CommandResult r = runDzbrief(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\nexpected: " << c.message << "\ngot: " << r.err;
  }
  EXPECT_TRUE(fs::is_empty(out.path()));  // nothing written for bad input
}

TEST(Cli, AMissingSiteFileIsNamedOnce) {
  ScratchDir out;
  CommandResult r = runDzbrief("plan --site /nonexistent/site.json --out " + out.path());
  EXPECT_EQ(r.status, 2) << r.err;
  const std::string path = "/nonexistent/site.json";
  const size_t first = r.err.find(path);
  ASSERT_NE(first, std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(path, first + 1), std::string::npos) << "the path is repeated: " << r.err;
}

TEST(Cli, UnwritableOutputIsABadInputAndWritesNothing) {
  if (::geteuid() == 0) GTEST_SKIP() << "root can write anywhere";
  ScratchDir dir;
  fs::create_directory(dir.file("locked"));
  fs::permissions(dir.file("locked"), fs::perms::owner_read | fs::perms::owner_exec);
  CommandResult r = runDzbrief("plan --site " + kSample + " --out " + dir.file("locked") + " --iterations 100");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("not writable"), std::string::npos) << r.err;
}

TEST(Cli, OutputPathThatIsAFileIsABadInput) {
  ScratchDir dir;
  std::string file = dir.write("taken", "x");
  CommandResult r = runDzbrief("plan --site " + kSample + " --out " + file + " --iterations 100");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("exists and is not a directory"), std::string::npos) << r.err;
}

TEST(Cli, HelpDocumentsTheExitCodes) {
  CommandResult r = runDzbrief("plan --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.err.find("exit status"), std::string::npos);
  EXPECT_NE(r.err.find("--wind-speed"), std::string::npos);
}

// Issue #16: bench --quality compares each grid condition's plan with the
// best known, here a file whose one entry no plan can beat.
TEST(CliBench, QualityComparesEveryConditionWithTheBestKnown) {
  ScratchDir out;
  const std::string known = out.write("known.csv", "condition,best_cost\nwind-270-10kt,0.01\n");
  CommandResult r = runDzbrief("bench --quality --site " + sourcePath("sites/prairie-strip.json") + " --out " +
                               out.file("q") + " --budgets 0.1,0.4 --best-runs 0 --skip-brief --best-known " + known + " -q");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("median ratio"), std::string::npos) << r.out;
  std::istringstream csv(readAll(out.file("q/quality.csv")));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "condition,run,budget_s,cost,best_cost,ratio,seconds_to_5pct,landing_rank,best_landing_rank");
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    if (line.rfind("wind-270-10kt,single,", 0) == 0 && line.find(",,") == std::string::npos) {
      // cost, best 0.01 (kept: no plan is that cheap), ratio = cost / 0.01, never within 5%
      EXPECT_NE(line.find(",0.010000,"), std::string::npos) << line;
      EXPECT_NE(line.find(",,0,0"), std::string::npos) << "no time to within 5%: " << line;
    }
  }
  EXPECT_EQ(rows, 32);  // 16 conditions x 2 budgets
  const std::string best = readAll(out.file("q/best-known.csv"));
  EXPECT_NE(best.find("wind-270-10kt,0.010000,0\n"), std::string::npos) << best;
  EXPECT_TRUE(fs::exists(out.file("q/quality.png")));

  const std::string bad = out.write("bad.csv", "condition,best_cost\nwind-270-10kt;0.4\n");
  r = runDzbrief("bench --quality --site " + sourcePath("sites/prairie-strip.json") + " --out " + out.file("q2") +
                 " --budgets 0.1 --best-runs 0 --best-known " + bad);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.csv: line 2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out.file("q2")));
}

// On a site with an alternate landing area a plan is measured against the
// best known plan into the same rank of areas, and one into a lower rank is
// a miss whatever it costs: at Two fields in 5 kt from 225 no final comes
// down in the main field, so every plan lands in the student field (rank
// 1), cheaper than the made-up main-field best of 5.0 in the file.
TEST(CliBench, QualityCountsAPlanIntoTheAlternateAreaAsAMiss) {
  ScratchDir out;
  const std::string known = out.write("known.csv", "condition,best_cost,landing_rank\r\nwind-225-05kt,5.0,0\r\n"
                                                   "wind-000-05kt,0.01,1\r\n");
  CommandResult r = runDzbrief("bench --quality --site " + sourcePath("tests/data/maps/two-fields.json") + " --out " +
                               out.file("q") + " --budgets 1 --best-runs 0 --skip-brief --threads 2 --best-known " + known +
                               " -q");  // idle, the student field's plan comes in 0.2 s; 1 s leaves room for a busy machine
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream csv(readAll(out.file("q/quality.csv")));
  std::string line, south_west, north;
  while (std::getline(csv, line)) {
    if (line.rfind("wind-225-05kt,single,", 0) == 0) south_west = line;
    if (line.rfind("wind-000-05kt,single,", 0) == 0) north = line;
  }
  // cost into rank 1, the best known 5.0 into rank 0, no ratio, never within 5%
  EXPECT_NE(south_west.find(",5.000000,,,1,0"), std::string::npos) << south_west;
  // A main-field plan beats a best known into the student field at any cost.
  EXPECT_NE(north.find(",0,0"), std::string::npos) << north;
  EXPECT_EQ(north.find(",0.010000,"), std::string::npos) << north;
  const std::string best = readAll(out.file("q/best-known.csv"));
  EXPECT_NE(best.find("wind-225-05kt,5.000000,0\n"), std::string::npos) << best;
  EXPECT_NE(r.out.find("alt: the plan lands in a lower-priority landing area"), std::string::npos) << r.out;

  const std::string bad = out.write("bad.csv", "condition,best_cost,landing_rank\nwind-225-05kt,0.4,first\n");
  r = runDzbrief("bench --quality --site " + sourcePath("tests/data/maps/two-fields.json") + " --out " +
                 out.file("q2") + " --budgets 0.1 --best-runs 0 --best-known " + bad);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.csv: line 2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out.file("q2")));
}

// The long runs go --threads at a time; each condition's best known is the
// cheapest of its runs, so it is never above the measured run's cost.
TEST(CliBench, QualityRunsSeveralPlansAtATime) {
  ScratchDir out;
  CommandResult r = runDzbrief("bench --quality --site " + sourcePath("sites/prairie-strip.json") + " --out " +
                               out.file("q") + " --budgets 0.1 --best-runs 1 --best-time 0.1 --skip-brief --threads 2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("2 plans at a time"), std::string::npos) << r.err;
  std::istringstream csv(readAll(out.file("q/quality.csv")));
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    std::vector<std::string> cells;
    std::istringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    ASSERT_GE(cells.size(), 5u) << line;
    if (!cells[3].empty()) EXPECT_LE(std::stod(cells[4]), std::stod(cells[3])) << line;
  }
  EXPECT_EQ(rows, 16);

  r = runDzbrief("bench --quality --site " + sourcePath("sites/prairie-strip.json") + " --out " + out.file("q2") +
                 " --best-runs 1 --threads 0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--threads: must be from 1 to 64"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out.file("q2")));
}

TEST(CliBrief, WritesSheetsPdfIndexAndSummary) {
  ScratchDir out;
  CommandResult r = runDzbrief("brief --site " + kSample + " --out " + out.path() +
                               " --wind-grid 0:90:90@5kt --iterations 1500 --jobs 2 --date 2026-12-12");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"wind-000-05kt.png", "wind-090-05kt.png", "index.png", "briefing.pdf", "summary.json"})
    EXPECT_TRUE(fs::exists(out.file(f))) << f;
  EXPECT_EQ(readAll(out.file("briefing.pdf")).rfind("%PDF", 0), 0u);
  EXPECT_EQ(readAll(out.file("index.png")).substr(1, 3), "PNG");
  // Every thumbnail of the contact sheet is drawn (the map of the first is not blank white).
  cairo_surface_t* index = cairo_image_surface_create_from_png(out.file("index.png").c_str());
  ASSERT_EQ(cairo_surface_status(index), CAIRO_STATUS_SUCCESS);
  const unsigned char* px = cairo_image_surface_get_data(index) + 215 * cairo_image_surface_get_stride(index) + 151 * 4;
  EXPECT_FALSE(px[0] == 255 && px[1] == 255 && px[2] == 255);
  cairo_surface_destroy(index);
  auto s = nlohmann::json::parse(readAll(out.file("summary.json")));
  EXPECT_EQ(s["conditions_total"], 2);
  EXPECT_EQ(s["conditions_verified"], 2);
  EXPECT_EQ(s["date"], "2026-12-12");
  EXPECT_NE(r.err.find("[2/2]"), std::string::npos);  // progress on stderr
}

// 0:360:180 reads as "all round", and 360 is 000 again: planned once.
TEST(CliBrief, AWindGridToThreeSixtyPlansNorthOnce) {
  ScratchDir out;
  CommandResult r = runDzbrief("brief -q --site " + kSample + " --out " + out.path() +
                               " --wind-grid 0:360:180@5kt --iterations 200");
  ASSERT_LE(r.status, 1) << r.err;
  EXPECT_EQ(nlohmann::json::parse(readAll(out.file("summary.json")))["conditions_total"], 2);
  EXPECT_TRUE(fs::exists(out.file("wind-000-05kt.png")));
  EXPECT_FALSE(fs::exists(out.file("wind-360-05kt.png")));
}

// #16: a condition whose plan a round from a neighbour's made cheaper says
// so after the progress lines (which gave the first pass's cost), and in
// summary.json. At Elsinore in 5 kt from 180 the first pass ends a little
// costlier (0.755 at seed 4, 2000 iterations) than a round from the plan
// for 135 or 225.
TEST(CliBrief, AConditionPolishedFromANeighboursPlanSaysSo) {
  ScratchDir out;
  const CommandResult r = runDzbrief("brief --site " + sourcePath("sites/elsinore.json") + " --out " + out.path() +
                                     " --wind-grid 045:135:45@5kt --iterations 2000 --seed 13 --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto s = nlohmann::json::parse(readAll(out.file("summary.json")));
  bool any = false;
  for (const auto& c : s["conditions"]) {
    if (!c.contains("warm_started_from_cost")) continue;
    any = true;
    const std::string name = c["condition"].get<std::string>();
    const double now = c["cost"].get<double>(), first = c["warm_started_from_cost"].get<double>();
    EXPECT_LT(now, first) << name;
    // The line gives both costs with as many decimals as it takes to tell them apart.
    const std::string head = "dzbrief: " + name + ": cost ";
    const size_t at = r.err.find(head);
    ASSERT_NE(at, std::string::npos) << r.err;
    const std::string line = r.err.substr(at, r.err.find('\n', at) - at);
    double printed_now = 0, printed_first = 0;
    ASSERT_EQ(std::sscanf(line.c_str() + head.size(), "%lf (was %lf)", &printed_now, &printed_first), 2) << line;
    EXPECT_LT(printed_now, printed_first) << line;
    EXPECT_NEAR(printed_now, now, 5e-4) << line;
    EXPECT_NEAR(printed_first, first, 5e-4) << line;
    EXPECT_NE(line.find("), polished from a neighbouring condition's plan"), std::string::npos) << line;
  }
  EXPECT_TRUE(any) << "no condition was warm-started: pick another grid\n" << r.err;
}

// #16: a plan the warm start made cheaper is a start for its own
// neighbours in a second pass. At Prairie Strip, seed 7, 045 deg/5 kt's
// first plan (0.485) is no start for 090 deg/5 kt (0.473); its warm-started
// one (0.396) is, and takes 090 deg/5 kt to 0.463 (the best known 0.450;
// 0.473 without the second pass).
TEST(CliBrief, AWarmStartedPlanWarmStartsItsNeighboursInTurn) {
  ScratchDir out;
  const CommandResult r = runDzbrief("brief -q --site " + sourcePath("sites/prairie-strip.json") + " --out " +
                                     out.path() + " --wind-grid 000:090:45@5,10kt --seed 7 --jobs 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto summary = nlohmann::json::parse(readAll(out.file("summary.json")));
  std::map<std::string, nlohmann::json> by_name;
  for (const auto& c : summary["conditions"])
    by_name[c["condition"].get<std::string>()] = c;
  const nlohmann::json& first = by_name["wind-045-05kt"];
  const nlohmann::json& second = by_name["wind-090-05kt"];
  ASSERT_TRUE(first.contains("warm_started_from_cost")) << "045 deg/5 kt was not warm-started: pick another seed";
  const double second_first_pass = second.value("warm_started_from_cost", second["cost"].get<double>());
  ASSERT_GT(first["warm_started_from_cost"].get<double>(), second_first_pass)
      << "045 deg/5 kt's first plan is the cheaper now: the first pass alone would try its track";
  constexpr double kBestKnown = 0.449845;  // bench/best-known/prairie-strip.csv
  EXPECT_LT(second["cost"].get<double>(), 1.05 * kBestKnown);
}

TEST(CliBrief, FailingConditionsGetASheetAndExitOne) {
  ScratchDir out;
  CommandResult r = runDzbrief("brief --site " + kSample + " --out " + out.path() +
                               " --wind-grid 0:0:10@45kt --iterations 200");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(fs::exists(out.file("wind-000-45kt.png")));
  auto s = nlohmann::json::parse(readAll(out.file("summary.json")));
  EXPECT_FALSE(s["conditions"][0]["verified"].get<bool>());
  EXPECT_NE(s["conditions"][0]["reason"].get<std::string>().find("airspeed"), std::string::npos);
}

TEST(CliBrief, BadFlagsAreClearErrorsAndWriteNothing) {
  ScratchDir out;
  const std::string base = "brief --site " + kSample + " --out " + out.path() + " ";
  struct Case {
    std::string args, message;
  } cases[] = {
      {base + "--wind-grid north", "--wind-grid: \"north\" must look like"},
      {base + "--wind-grid 0:90:0@5kt", "STEP > 0"},
      {base + "--wind-grid 0:90:45@5", "speeds need a unit"},
      {base + "--wind-grid 0:90:45@-5kt", "\"-5kt\": speeds must be numbers of 0 or more, then one unit"},
      {base + "--wind-grid 0:90:45@5kt,10ms", "\"5kt,10ms\": speeds must be numbers of 0 or more, then one unit"},
      {base + "--wind-grid 0:nan:45@5kt", "--wind-grid: \"nan\" is not a finite number"},
      {base + "--wind-grid 90:0:45@5kt", "--wind-grid: \"90:0:45\": need 0 <= FROM <= TO <= 360"},
      {base + "--date 2026-13-01", "--date: \"2026-13-01\" is not a calendar date YYYY-MM-DD"},
      {base + "--date 2026-02-30", "--date: \"2026-02-30\" is not a calendar date YYYY-MM-DD"},
      {base + "--jobs 0", "--jobs: must be from 1 to 256"},
      {base + "--threads 65", "--threads: must be from 1 to 64"},
      {base + "--wind-from 90", "unknown option --wind-from"},
  };
  for (const auto& c : cases) {
    CommandResult r = runDzbrief(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\nexpected: " << c.message << "\ngot: " << r.err;
  }
  EXPECT_TRUE(fs::is_empty(out.path()));
}

TEST(CliSite, CheckPassesTheShippedSitesAndRejectsABadOne) {
  for (const char* site : {"sites/elsinore.json", "sites/paper-sample.json", "sites/prairie-strip.json"}) {
    CommandResult r = runDzbrief("site check " + sourcePath(site));
    EXPECT_EQ(r.status, 0) << site << "\n" << r.err;
    EXPECT_NE(r.err.find(": OK: "), std::string::npos) << r.err;
  }
  ScratchDir dir;
  dir.write("map.geojson", R"({"type": "FeatureCollection", "features": [{"type": "Feature",
    "properties": {"name": "Pond", "kind": "lake"},
    "geometry": {"type": "Polygon", "coordinates": [[[35.02, 32.77], [35.03, 32.77], [35.03, 32.78], [35.02, 32.77]]]}}]})");
  std::string site = dir.write("site.json", R"({"name": "Bad", "map": "map.geojson",
    "origin": {"lat_deg": 32.7767, "lon_deg": 35.0231},
    "opening": {"north_m": 0, "east_m": 0, "height_m": 1000, "heading_deg": 0}})");
  CommandResult r = runDzbrief("site check " + site);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("map.geojson: feature 0 'Pond': unknown kind \"lake\""), std::string::npos) << r.err;
}

TEST(CliSite, RenderWritesAPng) {
  ScratchDir out;
  CommandResult r = runDzbrief("site render " + sourcePath("sites/elsinore.json") + " --out " + out.file("map.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  // A real picture of the site: 1600 x 1200, the background in the map's corner, green inside the landing area.
  cairo_surface_t* png = cairo_image_surface_create_from_png(out.file("map.png").c_str());
  ASSERT_EQ(cairo_surface_status(png), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(png), 1600);
  EXPECT_EQ(cairo_image_surface_get_height(png), 1200);
  auto site = dzbrief::loadSiteOrThrow(sourcePath("sites/elsinore.json"));
  const dzbrief::MapFrame f = dzbrief::siteRenderFrame(*site, 1600, 1200);
  const dzbrief::SiteFeature& lz = site->map.features[0];
  const auto c = lz.drawn.centroid(), v = *lz.drawn.parts()[0].outer_boundary().vertices_begin();
  const int x = static_cast<int>(f.px(c.x() + 0.7 * (v.x() - c.x()))), y = static_cast<int>(f.py(c.y() + 0.7 * (v.y() - c.y())));
  const uint32_t px = reinterpret_cast<const uint32_t*>(cairo_image_surface_get_data(png) + y * cairo_image_surface_get_stride(png))[x];
  EXPECT_GT((px >> 8) & 255, (px >> 16) & 255) << "green over red inside " << lz.name;
  cairo_surface_destroy(png);
}

// A site drawn in Google Earth (a KML with a LineString power line) goes
// through every site command, and its sheet shows the line's corridor.
TEST(CliSite, AKmlSiteChecksRendersAndBriefs) {
  const std::string site = sourcePath("tests/data/maps/meadow-kml.json");
  CommandResult r = runDzbrief("site check " + site);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find(": OK: Meadow strip"), std::string::npos) << r.err;
  ScratchDir out;
  r = runDzbrief("site render " + site + " --out " + out.file("map.png"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(out.file("map.png")));
  r = runDzbrief("brief -q --site " + site + " --out " + out.file("brief") + " --wind-grid 270:270:10@10kt");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("1 of 1 conditions verified"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(out.file("brief/wind-270-10kt.png")));
}

// Two fields at 315 deg/10 kt: every final into the main field starts more
// than 90 deg off the final heading, past the tree line. The cheap plan is
// a wide loop, which only an arc start aimed at such a gate found: without
// them the plan cost 2.49 rad^2 s, against 1.162 for the best known (a 30 s
// run). Within 5% of that, into the main field.
TEST(CliPlan, AWideLoopToAFinalFarOffTheFinalHeadingIsFound) {
  ScratchDir out;
  const CommandResult r = runDzbrief("plan -q --site " + sourcePath("tests/data/maps/two-fields.json") +
                                     " --wind-from 315 --wind-speed 10kt --iterations 2000 --threads 1 --out " +
                                     out.file("p"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(readAll(out.file("p/summary.json")));
  EXPECT_EQ(summary["landing_area"]["name"], "Main field");
  EXPECT_LT(summary["cost"].get<double>(), 1.05 * 1.162);
}

// Landing areas in order: a tree line east of the main field leaves no final
// into a west wind, so that wind's plan goes to the student field (priority
// 2), with the red note; an east wind's plan goes to the main field. Without
// the student field, the west wind's plan goes to the off-field area.
TEST(CliSite, AnUnreachableMainAreaGivesAPlanToTheAlternateWithItsReason) {
  const std::string site = sourcePath("tests/data/maps/two-fields.json");
  ScratchDir out;
  CommandResult r = runDzbrief("brief --site " + site + " --out " + out.file("b") + " --wind-grid 90:270:180@10kt");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("wind-270-10kt: ALTERNATE AREA: this plan lands in 'Student field' (priority 2). 'Main "
                       "field' was out of reach: "),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("wind-090-10kt: ALTERNATE"), std::string::npos) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(readAll(out.file("b/summary.json")));
  for (const auto& c : summary["conditions"]) {
    const bool west = c["condition"] == "wind-270-10kt";
    EXPECT_EQ(c["status"], "verified") << c["condition"];
    EXPECT_EQ(c["landing_area"]["name"], west ? "Student field" : "Main field") << c["condition"];
    EXPECT_EQ(c["landing_area"]["alternate"], west);
    EXPECT_EQ(c["landing_area"]["passed_over"].size(), west ? 1u : 0u);
  }
  // The same site without its student field: the farmer's field, said to be off-field.
  nlohmann::json map = nlohmann::json::parse(readAll(sourcePath("tests/data/maps/two-fields.geojson")));
  auto& features = map["features"];
  features.erase(std::remove_if(features.begin(), features.end(),
                                [](const nlohmann::json& f) { return f["properties"]["name"] == "Student field"; }),
                 features.end());
  out.write("two-fields.geojson", map.dump());
  std::string site_text = readAll(site);
  out.write("two-fields.json", site_text);
  r = runDzbrief("plan --site " + out.file("two-fields.json") + " --out " + out.file("p") +
                 " --wind-from 270 --wind-speed 10kt");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("OFF-FIELD LANDING: this plan lands in 'Farmer's field', outside the dropzone."),
            std::string::npos)
      << r.err;
  const nlohmann::json plan = nlohmann::json::parse(readAll(out.file("p/summary.json")));
  EXPECT_EQ(plan["landing_area"]["off_field"], true);
  EXPECT_EQ(plan["landing_area"]["passed_over"][0]["name"], "Main field");
}

TEST(CliSite, FixOrientationWritesANewFileAndNeverOverwrites) {
  ScratchDir dir;
  const std::string fixed = dir.file("fixed.geojson");
  CommandResult r = runDzbrief("site check " + sourcePath("sites/paper-sample.json") + " --fix-orientation " + fixed);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("in RFC 7946 orientation"), std::string::npos) << r.err;
  const std::string written = readAll(fixed);
  EXPECT_NE(written.find("\"FeatureCollection\""), std::string::npos);
  // A second run must not replace the file, nor may a KML map be "fixed".
  dir.write("fixed.geojson", "mine");
  r = runDzbrief("site check " + sourcePath("sites/paper-sample.json") + " --fix-orientation " + fixed);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("already exists"), std::string::npos) << r.err;
  EXPECT_EQ(readAll(fixed), "mine");
  r = runDzbrief("site check " + sourcePath("tests/data/maps/meadow-kml.json") + " --fix-orientation " +
                 dir.file("kml.geojson"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("rewrites GeoJSON maps only"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("kml.geojson")));
}

// Issue #8: a plan under a wind profile verifies, its wind columns match the
// profile, and the KML and GPX exports hold the whole track (read with GDAL).
TEST(CliWinds, PlanUnderAProfileWithKmlAndGpx) {
  ScratchDir out;
  const std::string profile = sourcePath("tests/data/winds/profile.csv");
  CommandResult r =
      runDzbrief("plan --site " + kSample + " --out " + out.path() + " --iterations 3000 --winds " + profile);
  ASSERT_EQ(r.status, 0) << r.err;
  std::string header;
  auto rows = csvRows(readAll(out.file("plan.csv")), header);
  EXPECT_NE(header.find(",wind_north_ms,wind_east_ms"), std::string::npos);
  dzbrief::WindProfile p = dzbrief::parseProfileCsv(readAll(profile), profile).wind;
  for (size_t i = 0; i < rows.size(); i += 100) {
    dzbrief::WindVector w = p.at(rows[i][3]);
    EXPECT_NEAR(rows[i][9], w.north, 1e-3);
    EXPECT_NEAR(rows[i][10], w.east, 1e-3);
  }
  GDALAllRegister();
  // KML (GDAL's LIBKML reader): the time-stamped track and a placemark per
  // key point in "Plan", and every site feature in "Site volumes".
  GDALDatasetUniquePtr kml(GDALDataset::Open(out.file("plan.kml").c_str(), GDAL_OF_VECTOR));
  ASSERT_TRUE(kml);
  OGRLayer* plan_layer = kml->GetLayerByName("Plan");
  ASSERT_TRUE(plan_layer);
  std::vector<std::string> names;
  for (auto& feat : *plan_layer) {
    const OGRGeometry* g = feat->GetGeometryRef();
    ASSERT_TRUE(g);
    names.push_back(feat->GetFieldAsString("Name"));
    if (wkbFlatten(g->getGeometryType()) == wkbLineString) {
      const OGRLineString* line = g->toLineString();
      EXPECT_EQ(line->getNumPoints(), static_cast<int>(rows.size()));
      EXPECT_NEAR(line->getZ(0), 1000.0, 0.01);  // MSL: field elevation 0 at the sample
      EXPECT_NEAR(line->getZ(line->getNumPoints() - 1), 0.0, 0.01);
    } else {
      EXPECT_EQ(wkbFlatten(g->getGeometryType()), wkbPoint) << names.back();
    }
  }
  ASSERT_GE(names.size(), 6u);
  EXPECT_EQ(names[1], "Opening");
  EXPECT_EQ(names.back(), "Touchdown");
  for (const char* key : {"Decision height", "Hand-over", "Final", "Turn 1"})
    EXPECT_NE(std::find(names.begin(), names.end(), key), names.end()) << key;
  OGRLayer* volumes = kml->GetLayerByName("Site volumes");
  ASSERT_TRUE(volumes);
  EXPECT_EQ(volumes->GetFeatureCount(), 2);  // the sample's landing area and its no-fly band
  EXPECT_NE(readAll(out.file("plan.kml")).find("<gx:Track>"), std::string::npos);
  // GPX: the same key points as waypoints, and every track point with its time.
  GDALDatasetUniquePtr gpx(GDALDataset::Open(out.file("plan.gpx").c_str(), GDAL_OF_VECTOR));
  ASSERT_TRUE(gpx);
  EXPECT_EQ(gpx->GetLayerByName("waypoints")->GetFeatureCount(), static_cast<GIntBig>(names.size() - 1));
  OGRLayer* points = gpx->GetLayerByName("track_points");
  EXPECT_EQ(points->GetFeatureCount(), static_cast<GIntBig>(rows.size()));
  OGRFeatureUniquePtr first(points->GetNextFeature());
  EXPECT_TRUE(first->IsFieldSetAndNotNull(first->GetFieldIndex("time")));
  // The FlySight export reads back as a FlySight track: same start and touchdown.
  const dzbrief::Track track = dzbrief::loadFlySight(out.file("plan-flysight.csv"));
  ASSERT_GE(track.points.size(), rows.size() / 2 - 2);
  EXPECT_NEAR(track.points.back().h_msl, 0.0, 0.5);
}

TEST(CliWinds, ForecastHoursBecomeSheetsAndBadFilesAreErrors) {
  ScratchDir out;
  CommandResult r = runDzbrief("brief --site " + kSample + " --out " + out.path() + " --iterations 800 --winds " +
                               sourcePath("tests/data/winds/open-meteo.json"));
  EXPECT_EQ(r.status, 0) << r.err;
  auto s = nlohmann::json::parse(readAll(out.file("summary.json")));
  EXPECT_EQ(s["conditions_total"], 4);
  EXPECT_EQ(s["conditions_verified"], 4);
  // Named by source and valid time in the site's zone (the sample is in Israel: 18:00Z is 20:00 there).
  EXPECT_TRUE(fs::exists(out.file("open-meteo-2026-12-12-2000.png")));
  // A brief of forecasts plans for their own spread (here the hours either
  // side) by default, and says so on every sheet; --robust none opts out.
  for (const auto& c : s["conditions"]) {
    ASSERT_TRUE(c.contains("robust")) << c["condition"];
    EXPECT_TRUE(c["robust"]["from_forecast"].get<bool>()) << c["condition"];
    EXPECT_GT(c["robust"]["speed_kt"].get<double>() + c["robust"]["direction_deg"].get<double>(), 0) << c["condition"];
  }
  ScratchDir alone;
  r = runDzbrief("brief --site " + kSample + " --out " + alone.path() + " --iterations 800 --robust none --winds " +
                 sourcePath("tests/data/winds/open-meteo.json"));
  EXPECT_EQ(r.status, 0) << r.err;
  const nlohmann::json forecast_alone = nlohmann::json::parse(readAll(alone.file("summary.json")));
  for (const auto& c : forecast_alone["conditions"]) EXPECT_FALSE(c.contains("robust")) << c["condition"];
  ScratchDir out2;
  CommandResult bad = runDzbrief("plan --site " + kSample + " --out " + out2.path() + " --winds " +
                                 sourcePath("tests/data/winds/open-meteo.json"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("pick one with --hour"), std::string::npos) << bad.err;
  bad = runDzbrief("plan --site " + kSample + " --out " + out2.path() + " --winds " +
                   sourcePath("tests/data/winds/fb-winds-aloft.txt"));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--station"), std::string::npos) << bad.err;
  EXPECT_TRUE(fs::is_empty(out2.path()));
}

TEST(CliCompare, RunsOnARealTrackAndWritesItsFiles) {
  ScratchDir out;
  CommandResult r = runDzbrief("compare --track " + sourcePath("tests/data/flysight/chicago-2024-09-17_fs2_TRACK.CSV") +
                               " --out " + out.path() + " --time 0.3");
  ASSERT_EQ(r.status, 0) << r.err;
  auto s = nlohmann::json::parse(readAll(out.file("summary.json")));
  for (const char* k : {"wind_from_deg", "wind_speed_ms", "human_cost", "algorithm_cost", "rog_final",
                        "estimated_airspeed_ms", "estimated_glide_ratio", "canopy_phase"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_GT(s["human_cost"].get<double>(), s["algorithm_cost"].get<double>());
  EXPECT_EQ(readAll(out.file("compare.png")).substr(1, 3), "PNG");
  std::string header;
  auto rows = csvRows(readAll(out.file("rog.csv")), header);
  EXPECT_EQ(header, "tau,human_cost,algorithm_cost,rog");
  EXPECT_EQ(rows.size(), 101u);
  ScratchDir bad;
  CommandResult e = runDzbrief("compare --track " + sourcePath("tests/data/winds/profile.csv") + " --out " + bad.path());
  EXPECT_EQ(e.status, 2);
  EXPECT_NE(e.err.find("not a FlySight track"), std::string::npos) << e.err;
  EXPECT_TRUE(fs::is_empty(bad.path()));
}
