// A real day at the dropzone, end to end: real bulletins and forecasts (every
// level they carry), sources combined, hostile text, output folders that
// already hold files, and winds that must not be read wrongly in silence.
// Each test names the case of issue #12 or #20 it covers.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "output/plan_files.h"
#include "test_util.h"

using dzbrief::testing::CommandResult;
using dzbrief::testing::readAll;
using dzbrief::testing::runDzbrief;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kElsinore = sourcePath("sites/elsinore.json");
const std::string kSample = sourcePath("sites/paper-sample.json");
const std::string kWinds = sourcePath("tests/data/winds/");

json summaryOf(const ScratchDir& out) { return json::parse(readAll(out.file("summary.json"))); }

std::vector<std::string> listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

// #12: every real winds-aloft bulletin gave NO SAFE PLAN (the 39,000 ft level is 81 kt).
TEST(RealDay, AWindsAloftBulletinGivesVerifiedSheetsNamingItsSource) {
  ScratchDir out;
  CommandResult r = runDzbrief("brief --site " + kElsinore + " --winds " + kWinds + "fb-winds-aloft.txt --station ONT " +
                               "--iterations 1500 --out " + out.path());
  ASSERT_EQ(r.status, 0) << r.err;
  json s = summaryOf(out);
  ASSERT_EQ(s["conditions_verified"], 1);
  const json& c = s["conditions"][0];
  EXPECT_EQ(c["sheet"], "fb-ONT-2026-12-12-1000.png");
  EXPECT_NE(c["wind_source"]["source"].get<std::string>().find("FB winds aloft ONT"), std::string::npos);
  EXPECT_EQ(c["wind_source"]["valid_utc"], "2026-12-12T18:00:00Z");
  EXPECT_EQ(c["wind_source"]["valid_local"], "2026-12-12T10:00:00-0800");
  EXPECT_EQ(c["wind_source"]["surface_measured"], false);
  EXPECT_EQ(c["date"], "2026-12-12");  // the bulletin's date, not today's
  // The descent passes the 3000 and 6000 ft MSL levels' air only below the opening (3300 ft AGL).
  int in_descent = 0;
  for (const auto& l : c["wind"]["levels"]) in_descent += l["in_descent"].get<bool>();
  EXPECT_EQ(in_descent, 1);  // 1747 ft AGL; 4747 ft and up are above the opening
  EXPECT_TRUE(fs::exists(out.file("fb-ONT-2026-12-12-1000.png")));
}

// #12: the same with an Open-Meteo forecast that has every pressure level to
// 30 hPa, and with a METAR below an FB bulletin.
TEST(RealDay, AFullForecastAndAMetarPlusBulletinVerify) {
  ScratchDir om;
  CommandResult r = runDzbrief("plan --site " + kElsinore + " --winds " + kWinds + "open-meteo-full.json --hour 10 " +
                               "--iterations 1500 --out " + om.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(summaryOf(om)["wind_source"]["valid_local"], "2026-12-14T10:00:00-0800");
  ScratchDir both;
  r = runDzbrief("plan --site " + kElsinore + " --winds " + kWinds + "metar.txt --winds " + kWinds +
                 "fb-winds-aloft.txt --station ONT --iterations 1500 --out " + both.path());
  ASSERT_EQ(r.status, 0) << r.err;
  json s = summaryOf(both);
  EXPECT_EQ(s["wind_source"]["surface_measured"], true);
  EXPECT_NEAR(s["wind_source"]["gust_kt"].get<double>(), 18.0, 1e-9);
  EXPECT_EQ(s["wind"]["levels"][0]["height_m"], 0.0);
  // A profile CSV with a 9000 ft level of 60 kt: only the interpolated air below the opening counts.
  ScratchDir dir;
  const std::string csv = dir.write("profile.csv", "alt_ft,from_deg,speed_kt\n0,300,5\n3000,300,15\n9000,290,60\n");
  r = runDzbrief("plan --site " + kElsinore + " --winds " + csv + " --iterations 1500 --out " + dir.file("out"));
  EXPECT_EQ(r.status, 0) << r.err;
}

// #12: gusts count against the airspeed and the crosswind limit, and are on the sheet.
TEST(RealDay, GustsAreCheckedAsWellAsTheMean) {
  ScratchDir dir;
  // 10 kt mean from 220 is 10 kt across Elsinore's runways (limit 12 kt); gusts of 25 kt are not.
  const std::string metar = dir.write("metar.txt", "METAR KF70 121853Z 22010G25KT 10SM CLR 22/04 A3002\n");
  CommandResult r = runDzbrief("plan --site " + kElsinore + " --winds " + metar + " --date 2026-12-12 --out " + dir.file("o"));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("at 25 kt gives a"), std::string::npos) << r.err;
  const std::string mean_only = dir.write("calm-gusts.txt", "METAR KF70 121853Z 22010KT 10SM CLR\n");
  r = runDzbrief("plan --site " + kElsinore + " --winds " + mean_only + " --iterations 1500 --out " + dir.file("o2"));
  EXPECT_EQ(r.status, 0) << r.err;
}

// #20: VRB25KT was planned as calm and VERIFIED; a note in a text file was a METAR.
TEST(RealDay, AVariableWindIsNeverPlannedAsCalmAndNotesAreNotMetars) {
  ScratchDir dir;
  const std::string vrb = dir.write("vrb.txt", "METAR KF70 121853Z VRB25KT 10SM CLR\n");
  CommandResult r = runDzbrief("brief --site " + kSample + " --winds " + vrb + " --out " + dir.file("o"));
  EXPECT_EQ(r.status, 1) << r.err;
  json s = json::parse(readAll(dir.file("o/summary.json")));
  EXPECT_EQ(s["conditions"][0]["verified"], false);
  EXPECT_NE(s["conditions"][0]["reason"].get<std::string>().find("variable in direction at 25 kt"), std::string::npos);
  EXPECT_EQ(s["conditions"][0]["wind_source"]["variable_direction"], true);
  // A light variable wind is planned as calm, and says so in the summary and on the sheet.
  const std::string light = dir.write("light.txt", "METAR KF70 121853Z VRB03KT 10SM CLR\n");
  r = runDzbrief("plan --site " + kSample + " --winds " + light + " --iterations 1500 --out " + dir.file("p"));
  EXPECT_EQ(r.status, 0) << r.err;
  json p = json::parse(readAll(dir.file("p/summary.json")));
  ASSERT_EQ(p["wind_source"]["warnings"].size(), 1u);
  EXPECT_NE(p["wind_source"]["warnings"][0].get<std::string>().find("VRB"), std::string::npos);
  const std::string notes = dir.write("notes.txt", "Pilot notes: yesterday it was 27015KT and bumpy\n");
  r = runDzbrief("plan --site " + kSample + " --winds " + notes + " --out " + dir.file("q"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("not a wind file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("q")));
}

// #12 and #20: brief into a folder that already holds files removes only an
// earlier brief's files (also a verified KML of a condition now unsafe), never the user's.
TEST(RealDay, AnOutputFolderKeepsTheUsersFilesAndNoStaleResult) {
  ScratchDir out;
  std::ofstream(out.file("notes.txt")) << "the user's";
  std::ofstream(out.file("wind-999-99kt.png")) << "the user's, with a name like ours";
  CommandResult r = runDzbrief("brief --site " + kSample + " --wind-grid 0:90:90@5kt --iterations 800 --out " + out.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out.file("wind-090-05kt.kml")));
  // Today the 090 condition is too windy; 000 is new.
  r = runDzbrief("brief --site " + kSample + " --wind-grid 90:180:90@40kt --iterations 800 --out " + out.path());
  ASSERT_EQ(r.status, 1) << r.err;
  const std::vector<std::string> expected = {".dzbrief-manifest.json", "briefing.pdf",      "index.png",
                                             "notes.txt",              "summary.json",      "wind-090-40kt.png",
                                             "wind-180-40kt.png",      "wind-999-99kt.png"};
  EXPECT_EQ(listing(out.path()), expected);
  EXPECT_EQ(readAll(out.file("notes.txt")), "the user's");
  // A failed brief (bad input) removes what the last one wrote, and nothing else.
  r = runDzbrief("brief --site " + kSample + " --wind-grid 90:90:90@5furlongs --out " + out.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(listing(out.path()), (std::vector<std::string>{"notes.txt", "wind-999-99kt.png"}));
}

// #20: plan failing with exit 2 left the previous plan.csv and a "verified": true summary.
TEST(RealDay, AFailedPlanLeavesNoVerifiedResultBehind) {
  ScratchDir out;
  CommandResult r = runDzbrief("plan --site " + kSample + " --iterations 800 --out " + out.path());
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(out.file("plan.csv")));
  r = runDzbrief("plan --site " + kSample + " --iterations 800 --wind-from 90 --wind-speed 10 --out " + out.path());
  EXPECT_EQ(r.status, 2) << r.err;  // a speed without a unit
  EXPECT_TRUE(fs::is_empty(out.path())) << listing(out.path()).size();
  // A run that dies leaves temporaries; the next run clears them (the PID is not alive).
  std::ofstream(out.file(".plan.csv.tmp.999999999")) << "half";
  std::ofstream(out.file(".notes.tmp.txt")) << "the user's";
  r = runDzbrief("plan --site " + kSample + " --iterations 800 --out " + out.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(out.file(".plan.csv.tmp.999999999")));
  EXPECT_TRUE(fs::exists(out.file(".notes.tmp.txt")));
}

// #20: two runs into one folder at once: the second fails clearly (exit 4).
TEST(RealDay, ALockedFolderIsRefused) {
  ScratchDir out;
  const std::string cmd = std::string(DZBRIEF_EXE) + " brief --site " + kSample + " --wind-grid 0:315:45@5kt --iterations 1000 --jobs 1 --out " +
                          out.path() + " >/dev/null 2>&1 &";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  for (int i = 0; i < 3000 && !fs::exists(out.file(".dzbrief.lock")); ++i) usleep(20000);
  CommandResult r = runDzbrief("plan --site " + kSample + " --iterations 800 --out " + out.path());
  EXPECT_EQ(r.status, 4) << r.err;
  EXPECT_NE(r.err.find("another dzbrief run is writing to this folder"), std::string::npos) << r.err;
  for (int i = 0; i < 30000 && fs::exists(out.file(".dzbrief.lock")); ++i) usleep(20000);  // up to 10 min (sanitizer builds are slow)
  EXPECT_TRUE(fs::exists(out.file("summary.json")));
}

// #12: site check said nothing of upwind openings that fall inside a volume.
TEST(RealDay, SiteCheckSweepsTheWindForTheUpwindOpening) {
  ScratchDir dir;
  const std::string map = dir.write("map.geojson", R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"name": "Field", "kind": "landing_area"},
     "geometry": {"type": "Polygon", "coordinates": [[[35.0221, 32.7758], [35.0241, 32.7758], [35.0241, 32.7776], [35.0221, 32.7776], [35.0221, 32.7758]]]}},
    {"type": "Feature", "properties": {"name": "Tower", "kind": "no_fly"},
     "geometry": {"type": "Polygon", "coordinates": [[[35.0280, 32.7720], [35.0330, 32.7720], [35.0330, 32.7800], [35.0280, 32.7800], [35.0280, 32.7720]]]}}]})");
  const std::string site = dir.write("site.json", R"({"name": "Sweep", "map": "map.geojson", "time_zone": "UTC",
    "origin": {"lat_deg": 32.7767, "lon_deg": 35.0231}, "opening": {"rule": "upwind", "distance_m": 600, "height_m": 1000}})");
  CommandResult r = runDzbrief("site check " + site);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("a wind from 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("puts the opening inside no-fly volume 1 'Tower'"), std::string::npos) << r.err;
}

// #12: t_s repeated when an event fell within 5 ms of a regular sample.
TEST(RealDay, PlanCsvTimesStrictlyIncrease) {
  auto site = dzbrief::loadSiteOrThrow(kSample);
  dzbrief::VerifiedPlan plan;
  for (double t : {0.0, 0.1, 0.2, 0.2004, 0.3, 0.3006}) {
    dzbrief::FlightSample s;
    s.t = t;
    s.state.h = 100 - t;
    plan.samples.push_back(s);
  }
  std::istringstream csv(dzbrief::planCsv(plan, *site->frame, site->wind));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> times;
  while (std::getline(csv, line)) times.push_back(line.substr(0, line.find(',')));
  EXPECT_EQ(times, (std::vector<std::string>{"0.000", "0.100", "0.200", "0.300", "0.301"}));
}

// #20: /dev/zero grew memory without limit and a FIFO blocked forever.
TEST(RealDay, DevicesAndFifosAreRefusedAtOnce) {
  ScratchDir dir;
  const std::string fifo = dir.file("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string map_site = dir.write("site.json", R"({"name": "Zero", "map": "/dev/zero", "time_zone": "UTC",
    "origin": {"lat_deg": 32.7767, "lon_deg": 35.0231},
    "opening": {"north_m": 0, "east_m": -600, "height_m": 1000, "heading_deg": 90}})");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"site check /dev/zero", "/dev/zero: is not a regular file"},
      {"site check " + fifo, "fifo: is not a regular file"},
      {"site check " + map_site, "/dev/zero: is not a regular file"},
      {"plan --site " + kSample + " --winds /dev/zero --out " + dir.file("o"), "/dev/zero: is not a regular file"},
      {"plan --site " + kSample + " --winds " + fifo + " --out " + dir.file("o"), "fifo: is not a regular file"},
      {"compare --track /dev/zero --out " + dir.file("o"), "/dev/zero: is not a regular file"},
  };
  for (const auto& [args, message] : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    CommandResult r = runDzbrief(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0) << args;
  }
  EXPECT_FALSE(fs::exists(dir.file("o")));
}

// #20: Latin-1 names in a map were drawn as replacement characters, a newline
// in the site name drew over the wind line, and a non-UTF-8 folder ended in
// "internal error" after planning.
TEST(RealDay, TextIsUtf8WithoutControlCharacters) {
  ScratchDir dir;
  std::string map = readAll(sourcePath("geojson/paper-sample.geojson"));
  const size_t name_at = map.find("\"name\": \"", map.find("\"features\"")) + 9;  // the first feature's name
  std::string latin1 = map;
  latin1.insert(name_at, "Caf\xE9 ");
  dir.write("latin1.geojson", latin1);
  std::string site = readAll(kSample);
  std::string latin1_site = site;
  latin1_site.replace(latin1_site.find("../geojson/paper-sample.geojson"), 31, "latin1.geojson");
  CommandResult r = runDzbrief("site check " + dir.write("latin1-site.json", latin1_site));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("property \"name\" is not UTF-8"), std::string::npos) << r.err;
  std::string newline_site = site;
  newline_site.replace(newline_site.find("../geojson/"), 11, sourcePath("geojson/"));
  newline_site.insert(newline_site.find("\"name\": \"") + 9, "Line one\\n");
  r = runDzbrief("site check " + dir.write("newline-site.json", newline_site));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("\"name\" holds a control character (U+000A at 8): keep it on one line"), std::string::npos)
      << r.err;
  // A folder whose name is not UTF-8.
  const std::string odd = dir.file("caf\xE9");
  fs::create_directory(odd);
  std::string moved = site;
  moved.replace(moved.find("../geojson/"), 11, sourcePath("geojson/"));
  std::ofstream(odd + "/site.json") << moved;
  r = runDzbrief("plan --site '" + odd + "/site.json' --iterations 800 --out '" + odd + "/out'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(json::parse(readAll(odd + "/out/summary.json"))["verified"].get<bool>());
}

// #20: the same brief gave different plans on machines with other core
// counts (or --jobs), and briefing.pdf differed between identical runs.
TEST(RealDay, TheSameBriefOnEveryMachine) {
  ScratchDir a, b;
  const std::string args = "brief --site " + kSample + " --wind-grid 0:90:90@5kt --iterations 1500 --date 2026-12-14 ";
  CommandResult ra = runDzbrief(args + "--jobs 1 --out " + a.path());
  CommandResult rb = runDzbrief(args + "--jobs 2 --out " + b.path());
  ASSERT_EQ(ra.status, 0) << ra.err;
  ASSERT_EQ(rb.status, 0) << rb.err;
  for (const char* f : {"briefing.pdf", "wind-000-05kt.png", "wind-090-05kt.kml", "index.png"})
    EXPECT_TRUE(readAll(a.file(f)) == readAll(b.file(f))) << f << " differs";
  json sa = summaryOf(a), sb = summaryOf(b);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(sa["conditions"][i]["cost"], sb["conditions"][i]["cost"]);
    EXPECT_EQ(sa["conditions"][i]["touchdown"], sb["conditions"][i]["touchdown"]);
  }
}
