// Wind sources: profile CSV, METAR, NOAA FB winds aloft and Open-Meteo JSON,
// on realistic sample files (a whole FB bulletin, an Open-Meteo response with
// every pressure level to 30 hPa), how sources combine, and their bad input.

#include <gtest/gtest.h>

#include <cmath>

#include "core/diagnostics.h"
#include "core/time.h"
#include "core/units.h"
#include "test_util.h"
#include "weather/wind_sources.h"

using namespace dzbrief;
using dzbrief::testing::ScratchDir;
using dzbrief::testing::sourcePath;

namespace {

const std::string kData = "tests/data/winds/";

void expectWind(const WindVector& w, double from_deg, double speed_kt, double tol_kt = 0.01) {
  EXPECT_NEAR(msToKnots(w.speed()), speed_kt, tol_kt);
  if (speed_kt > 0) EXPECT_NEAR(std::abs(wrapPi(w.fromRad() - degToRad(from_deg))), 0.0, 1e-6);
}

UtcTime utc(const std::string& local) { return *parseLocalDateTime(local, "UTC"); }

WindSourceOptions elsinore(const std::string& station = "") {
  WindSourceOptions o;
  o.field_elevation_m = feetToMetres(1253);
  o.station = station;
  o.time_zone = "America/Los_Angeles";
  o.reference_utc = utc("2026-12-12T20:00");
  return o;
}

std::string errorOf(const std::string& text, const WindSourceOptions& o = elsinore()) {
  ScratchDir dir;
  std::string path = dir.write("winds", text);
  try {
    loadWinds(path, o);
  } catch (const InputError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << "the message names the file: " << msg;
    return msg;
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

bool mentions(const std::vector<std::string>& warnings, const std::string& part) {
  for (const auto& w : warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(Time, CalendarDatesAndZones) {
  EXPECT_TRUE(parseDate("2026-12-14"));
  EXPECT_TRUE(parseDate("2028-02-29"));
  EXPECT_FALSE(parseDate("2026-02-30"));
  EXPECT_FALSE(parseDate("2026-02-29"));
  EXPECT_FALSE(parseDate("2026-13-01"));
  EXPECT_FALSE(parseDate("2026-12-1"));
  EXPECT_FALSE(parseDate("2026-12-14x"));
  // 08:00 PST is 16:00 UTC; 02:30 on the spring-forward day does not exist.
  EXPECT_EQ(*parseLocalDateTime("2026-12-14T08:00", "America/Los_Angeles"), utc("2026-12-14T16:00"));
  EXPECT_FALSE(parseLocalDateTime("2026-03-08T02:30", "America/Los_Angeles"));
  EXPECT_FALSE(parseLocalDateTime("2026-02-30T10:00", "UTC"));
  EXPECT_EQ(formatInZone(utc("2026-07-01T19:00"), "America/Los_Angeles"), "2026-07-01 12:00 PDT");
  EXPECT_THROW(checkTimeZone("time_zone", "America/Elsinore"), InputError);
  // A METAR's day 12 near 2026-12-14 is December; day 31 near 2027-01-01 is the December before.
  EXPECT_EQ(*resolveDayTime(12, 18, 53, utc("2026-12-14T12:00")), utc("2026-12-12T18:53"));
  EXPECT_EQ(*resolveDayTime(31, 23, 0, utc("2027-01-01T02:00")), utc("2026-12-31T23:00"));
  EXPECT_EQ(*resolveDayTime(1, 0, 5, utc("2026-12-31T23:00")), utc("2027-01-01T00:05"));
  EXPECT_FALSE(resolveDayTime(32, 0, 0, utc("2026-12-31T23:00")));
}

TEST(ProfileCsv, ReadsLevelsAboveTheLandingArea) {
  auto winds = loadWinds(sourcePath(kData + "profile.csv"), elsinore());
  ASSERT_EQ(winds.size(), 1u);
  const WindProfile& p = winds[0].wind;
  ASSERT_EQ(p.levels().size(), 3u);
  EXPECT_TRUE(winds[0].surface_measured);  // a level at 0 ft
  EXPECT_NEAR(p.levels()[1].height_m, 304.8, 1e-9);
  expectWind(p.at(0), 270, 5);
  expectWind(p.at(304.8), 300, 12);
  expectWind(p.at(5000), 330, 20);  // constant above the top level
  // Half way between 0 and 1000 ft: the mean of the components.
  WindVector mid = p.at(152.4), a = p.at(0), b = p.at(304.8);
  EXPECT_NEAR(mid.north, (a.north + b.north) / 2, 1e-12);
  EXPECT_NEAR(mid.east, (a.east + b.east) / 2, 1e-12);
}

TEST(ProfileCsv, BadInput) {
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,270\n").find("line 2: expected 3 values, got 2"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,west,5\n").find("\"west\" is not a decimal number"), std::string::npos);
  // strtod would read these as 270 and as special values.
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,0x10E,5\n").find("\"0x10E\" is not a decimal number"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,270,nan\n").find("not a decimal number"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,270,inf\n").find("not a decimal number"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,270,1e999\n").find("too large"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,400,5\n").find("is not 0-360"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n-100,270,5\n").find("alt_ft must be"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,270,5\n0,280,6\n").find("same height"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n").find("no wind levels"), std::string::npos);
  EXPECT_NE(errorOf("").find("the file is empty"), std::string::npos);
  EXPECT_NE(errorOf("\xff\xfe garbage").find("not a wind file"), std::string::npos);
}

TEST(Metar, ReadsTheWindGroupTimeAndGust) {
  auto w = loadWinds(sourcePath(kData + "metar.txt"), elsinore());
  ASSERT_EQ(w.size(), 1u);
  expectWind(w[0].wind.surface(), 280, 12);
  EXPECT_EQ(w[0].coverage, WindCoverage::kSurface);
  EXPECT_TRUE(w[0].surface_measured);
  EXPECT_NEAR(msToKnots(w[0].spread.gust_ms), 18, 1e-9);
  EXPECT_TRUE(mentions(w[0].warnings, "gusting 18 kt"));
  EXPECT_EQ(*w[0].valid_utc, utc("2026-12-12T18:53"));
  EXPECT_NE(w[0].source.find("METAR KF70 observed 2026-12-12 18:53Z (10:53 PST)"), std::string::npos) << w[0].source;
  EXPECT_EQ(w[0].label, "metar-KF70-2026-12-12-1053");
  WindCondition calm = parseMetar("METAR KF70 121853Z 00000KT 10SM CLR", "m", elsinore());
  EXPECT_EQ(calm.wind.surface().speed(), 0.0);
  EXPECT_TRUE(calm.warnings.empty());
  EXPECT_THROW(parseMetar("KF70 121853Z 10SM CLR", "m", elsinore()), InputError);
  EXPECT_THROW(parseMetar("KF70 121853Z 40012KT", "m", elsinore()), InputError);  // 400 deg
  EXPECT_THROW(parseMetar("KF70 121853Z 00012KT", "m", elsinore()), InputError);  // wind from 000
  EXPECT_THROW(parseMetar("KF70 121853Z 28018G12KT", "m", elsinore()), InputError);  // gust below the mean
  // An automatic station whose wind sensor failed: said so, not "no wind group".
  try {
    parseMetar("METAR KF70 121853Z AUTO /////KT 10SM CLR", "m.txt", elsinore());
    ADD_FAILURE() << "a report without its wind was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.txt: line 1: the report has no wind (\"/////KT\""), std::string::npos) << e.what();
  }
}

TEST(Metar, VariableWindIsNeverSilentlyCalm) {
  WindCondition vrb = parseMetar("KF70 121853Z VRB25KT 10SM", "m", elsinore());
  EXPECT_EQ(vrb.wind.surface().speed(), 0.0);  // no mean direction ...
  EXPECT_TRUE(vrb.spread.any_direction);       // ... but the planner knows it is 25 kt
  EXPECT_NEAR(msToKnots(vrb.spread.variable_speed_ms), 25, 1e-9);
  EXPECT_TRUE(mentions(vrb.warnings, "variable direction (VRB) at 25 kt"));
  WindCondition ranged = parseMetar("METAR KF70 121853Z 28012KT 240V320 10SM", "m", elsinore());
  ASSERT_TRUE(ranged.spread.from_range_rad);
  EXPECT_NEAR(radToDeg(ranged.spread.from_range_rad->first), 240, 1e-9);
  EXPECT_NEAR(radToDeg(ranged.spread.from_range_rad->second), 320, 1e-9);
  EXPECT_TRUE(mentions(ranged.warnings, "direction varies 240\u00b0-320\u00b0"));
}

TEST(Metar, FormatIsDetectedByStructureAndTheNewestReportWins) {
  // A note that mentions a wind group is not a METAR.
  EXPECT_NE(errorOf("Pilot notes: yesterday it was 27015KT and bumpy\n").find("not a wind file"), std::string::npos);
  EXPECT_NE(errorOf("METAR KF70 121853Z 28012KT\nand then 27015KT\n").find("line 2: not a METAR report"),
            std::string::npos);
  // NOAA's file layout: a time stamp line, then the report; two reports, oldest first.
  ScratchDir dir;
  const std::string two = dir.write("two.txt", "2026/12/12 18:53\nKF70 121753Z 09005KT 10SM\nKF70 121853Z 27010KT 10SM\n"
                                               "     RMK AO2\n");
  auto w = loadWinds(two, elsinore());
  ASSERT_EQ(w.size(), 1u);
  expectWind(w[0].wind.surface(), 270, 10);
  EXPECT_TRUE(mentions(w[0].warnings, "holds 2 reports: the newest (line 3) is used"));
  // Newest by time even when the file lists it first.
  auto first = parseMetar("KF70 121853Z 27010KT\nKF70 121753Z 09005KT\n", "m", elsinore());
  expectWind(first.wind.surface(), 270, 10);
}

// A file fetched for several airports: the newest report of any of them is
// no measure of the site's wind, so the station is named, or it is an error
// that lists them. A single station's file ignores the option, which may
// name an FB bulletin's station.
TEST(Metar, AFileOfSeveralStationsNeedsTheSitesNamed) {
  const std::string two = "KRAL 121853Z 09015KT 10SM\nKF70 121753Z 27010KT 10SM\nKF70 121653Z 27008KT 10SM\n";
  WindSourceOptions o = elsinore();
  try {
    parseMetar(two, "m.txt", o);
    ADD_FAILURE() << "the newest of two stations was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m.txt: holds reports from 2 stations (KRAL, KF70) and does not say which"),
              std::string::npos)
        << e.what();
  }
  o.station = "KF70";
  WindCondition f70 = parseMetar(two, "m.txt", o);
  expectWind(f70.wind.surface(), 270, 10);
  EXPECT_EQ(f70.label, "metar-KF70-2026-12-12-0953");
  o.station = "ONT";
  try {
    parseMetar(two, "m.txt", o);
    ADD_FAILURE() << "a station not in the file was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none of them ONT"), std::string::npos) << e.what();
  }
  expectWind(parseMetar("KF70 121753Z 27010KT 10SM\n", "m.txt", o).wind.surface(), 270, 10);
}

// A day's file of hourly reports in which one lacks its wind (a sensor
// outage, a report cut short) is still read: an older one without a wind is
// skipped; when the newest has none, the newest with one is used, and the
// warning says how much older it is.
TEST(Metar, AReportWithoutItsWindDoesNotSinkTheFile) {
  WindCondition old_gap =
      parseMetar("KF70 121653Z AUTO /////KT 10SM\nKF70 121753Z 09005KT\nKF70 121853Z 27010KT\n", "m.txt", elsinore());
  expectWind(old_gap.wind.surface(), 270, 10);
  EXPECT_TRUE(mentions(old_gap.warnings, "holds 3 reports: the newest (line 3) is used"));

  WindCondition new_gap =
      parseMetar("KF70 121753Z 09005KT 10SM\nKF70 121853Z AUTO /////KT 10SM\n", "m.txt", elsinore());
  expectWind(new_gap.wind.surface(), 90, 5);
  EXPECT_EQ(*new_gap.valid_utc, utc("2026-12-12T17:53"));
  EXPECT_NE(new_gap.source.find("observed 2026-12-12 17:53Z"), std::string::npos) << new_gap.source;
  EXPECT_TRUE(mentions(new_gap.warnings, "the newest report (line 2, 18:53Z) gives no wind: the report has no wind "
                                         "(\"/////KT\""))
      << new_gap.warnings.front();
  EXPECT_TRUE(mentions(new_gap.warnings, "(line 1, 60 min older) is used"));

  // A report cut short after its time has no wind group either.
  WindCondition cut = parseMetar("KF70 121753Z 09005KT\nKF70 121853Z\n", "m.txt", elsinore());
  expectWind(cut.wind.surface(), 90, 5);
  EXPECT_TRUE(mentions(cut.warnings, "gives no wind: no wind group"));

  // Expected failure: no report gives a wind.
  try {
    parseMetar("KF70 121753Z AUTO /////KT\nKF70 121853Z AUTO /////KT\n", "m.txt", elsinore());
    ADD_FAILURE() << "a file without a wind was read";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("m.txt: line 2: the report has no wind"), std::string::npos) << m;
    EXPECT_NE(m.find("no other report in the file gives one"), std::string::npos) << m;
    EXPECT_NE(m.find("--wind-from and --wind-speed"), std::string::npos) << m;
  }
}

TEST(WindsAloft, DecodesTheStationLineAndItsTimes) {
  auto w = loadWinds(sourcePath(kData + "fb-winds-aloft.txt"), elsinore("ONT"));
  ASSERT_EQ(w.size(), 1u);
  const WindProfile& p = w[0].wind;
  ASSERT_EQ(p.levels().size(), 9u);  // every level, 39,000 ft included: the planner ignores what it does not fly through
  EXPECT_NEAR(p.levels()[0].height_m, feetToMetres(3000 - 1253), 1e-6);  // MSL to above the field
  expectWind(p.levels()[0].wind, 280, 12);
  expectWind(p.levels()[1].wind, 290, 15);
  expectWind(p.levels()[8].wind, 300, 81);  // 308157 at 39,000 ft: 300 deg, 81 kt, -57 C
  EXPECT_EQ(w[0].coverage, WindCoverage::kAloft);
  EXPECT_FALSE(w[0].surface_measured);
  EXPECT_EQ(*w[0].valid_utc, utc("2026-12-12T18:00"));
  EXPECT_NE(w[0].source.find("FB winds aloft ONT"), std::string::npos);
  EXPECT_NE(w[0].source.find("for use 14:00-21:00Z"), std::string::npos) << w[0].source;
  EXPECT_EQ(w[0].label, "fb-ONT-2026-12-12-1000");
  // 100 kt and more: direction + 50, e.g. 7315 = 230 deg at 115 kt (TRM, 18000 ft, its 3000 ft level omitted).
  auto trm = loadWinds(sourcePath(kData + "fb-winds-aloft.txt"), elsinore("TRM"));
  ASSERT_EQ(trm[0].wind.levels().size(), 8u);
  EXPECT_NEAR(trm[0].wind.levels()[0].height_m, feetToMetres(6000 - 1253), 1e-6);
  bool found = false;
  for (const auto& l : trm[0].wind.levels())
    if (std::abs(l.height_m - feetToMetres(18000 - 1253)) < 1) {
      expectWind(l.wind, 230, 115);
      found = true;
    }
  EXPECT_TRUE(found);
  // Light and variable.
  WindSourceOptions o;
  o.station = "XYZ";
  WindCondition lv = parseWindsAloft("FT  3000    6000\nXYZ      9900 2712+05\n", "fb", o);
  EXPECT_EQ(lv.wind.levels()[0].wind.speed(), 0.0);
  EXPECT_TRUE(mentions(lv.warnings, "light and variable"));
}

TEST(WindsAloft, GroupsBelongToTheirColumns) {
  const std::string header = "VALID 121800Z   FOR USE 1400-2100Z\n\nFT  3000    6000    9000   12000   18000\n";
  WindSourceOptions o = elsinore("ONT");
  // A line cut after its first group: that group is the 3000 ft level, not the 18,000 ft one.
  WindCondition cut = parseWindsAloft(header + "ONT      2812\n", "fb", o);
  ASSERT_EQ(cut.wind.levels().size(), 1u);
  EXPECT_NEAR(cut.wind.levels()[0].height_m, feetToMetres(3000 - 1253), 1e-6);
  // Spacing lost in a copy: the levels cannot be told, so it is refused.
  try {
    parseWindsAloft(header + "ONT 2812 2915+08\n", "fb", o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("do not line up under the FT header"), std::string::npos) << e.what();
  }
  // Reflowed but complete: read in order.
  WindCondition full = parseWindsAloft(header + "ONT 2812 2915+08 3022+03 3030-03 3146-16\n", "fb", o);
  EXPECT_EQ(full.wind.levels().size(), 5u);
}

TEST(WindsAloft, BadInput) {
  std::string fb = sourcePath(kData + "fb-winds-aloft.txt");
  EXPECT_THROW(loadWinds(fb, elsinore()), InputError);  // no station
  try {
    loadWinds(fb, elsinore("XXX"));
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("station XXX is not in the bulletin"), std::string::npos);
  }
  WindSourceOptions o;
  o.station = "ONT";
  EXPECT_THROW(parseWindsAloft("FT  3000\nONT      ab12\n", "fb", o), InputError);
  EXPECT_THROW(parseWindsAloft("FT  3000\nONT      2812345\n", "fb", o), InputError);
  EXPECT_THROW(parseWindsAloft("FT  3000\nONT      4012\n", "fb", o), InputError);  // direction 400
}

TEST(OpenMeteo, EveryHourBecomesAConditionWithItsTime) {
  auto w = loadWinds(sourcePath(kData + "open-meteo.json"), elsinore());
  ASSERT_EQ(w.size(), 4u);
  // "2026-12-12T10:00" with utc_offset_seconds -28800 is 18:00 UTC.
  EXPECT_EQ(*w[2].valid_utc, utc("2026-12-12T18:00"));
  EXPECT_EQ(w[2].label, "open-meteo-2026-12-12-1000");
  EXPECT_TRUE(w[2].surface_measured);  // the 10 m level
  const WindProfile& p = w[2].wind;
  // 10 m, 80 m, 925 hPa (778 m MSL = 396 m AGL), 850 hPa; 1000 hPa is below the ground.
  ASSERT_EQ(p.levels().size(), 4u);
  EXPECT_NEAR(p.levels()[0].height_m, 10.0, 1e-9);
  EXPECT_NEAR(p.levels()[2].height_m, 778.0 - feetToMetres(1253), 1e-9);
  EXPECT_NEAR(p.levels()[0].wind.speed(), 11.2 / 3.6, 1e-9);  // km/h
  expectWind(p.levels()[2].wind, 296, msToKnots(22.3 / 3.6));
  EXPECT_TRUE(w[2].warnings.empty());
}

TEST(OpenMeteo, AWholeResponseWithEveryLevelAndGusts) {
  auto w = loadWinds(sourcePath(kData + "open-meteo-full.json"), elsinore());
  ASSERT_EQ(w.size(), 48u);
  // 10/80/120/180 m and 17 pressure levels above the field (1000 and 975 hPa are below it).
  EXPECT_EQ(w[10].wind.levels().size(), 21u);
  EXPECT_GT(w[10].wind.levels().back().height_m, 20000.0);  // 30 hPa
  EXPECT_GT(msToKnots(w[10].wind.maxSpeed()), 60.0);        // the jet stream, far above any canopy
  EXPECT_GT(w[10].spread.gust_ms, w[10].wind.surface().speed());
  // From 08:00 to 16:00 local on the first day: nine hours.
  auto day = selectValidTimes(w, parseLocalDateTime("2026-12-14T08:00", "America/Los_Angeles"),
                              parseLocalDateTime("2026-12-14T16:00", "America/Los_Angeles"), "America/Los_Angeles");
  ASSERT_EQ(day.size(), 9u);
  EXPECT_EQ(day.front().label, "open-meteo-2026-12-14-0800");
  try {
    selectValidTimes(w, parseLocalDateTime("2027-01-01T08:00", "UTC"), std::nullopt, "America/Los_Angeles");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the winds cover 2026-12-14 00:00 PST to 2026-12-15 23:00 PST"),
              std::string::npos)
        << e.what();
  }
}

TEST(OpenMeteo, NullsAndMissingUnitsAreWarnings) {
  ScratchDir dir;
  auto one = [&](const std::string& json) { return loadWinds(dir.write("om.json", json), elsinore()); };
  auto nulls = one(R"({"utc_offset_seconds": 0, "hourly_units": {"wind_speed_10m": "km/h", "wind_speed_80m": "km/h"},
    "hourly": {"time": ["2026-12-12T10:00"], "wind_speed_10m": [10], "wind_direction_10m": [270],
               "wind_speed_80m": [null], "wind_direction_80m": [null]}})");
  ASSERT_EQ(nulls.size(), 1u);
  EXPECT_EQ(nulls[0].wind.levels().size(), 1u);
  EXPECT_TRUE(mentions(nulls[0].warnings, "the 80m level has no data (null) at this hour and was dropped"));
  auto unitless = one(R"({"utc_offset_seconds": 0, "hourly": {"time": ["2026-12-12T10:00"], "wind_speed_10m": [36],
    "wind_direction_10m": [270]}})");
  EXPECT_NEAR(unitless[0].wind.surface().speed(), 10.0, 1e-9);
  EXPECT_TRUE(mentions(unitless[0].warnings, "no \"hourly_units\": speeds taken as km/h"));
}

TEST(OpenMeteo, BadInput) {
  EXPECT_NE(errorOf("{\"hourly\": 3}").find("no \"hourly\" object"), std::string::npos);
  EXPECT_NE(errorOf("{\"hourly\": {\"time\": []}}").find("non-empty array"), std::string::npos);
  EXPECT_NE(errorOf("{\"hourly\": {\"time\": [\"2026-12-12T10:00\"]}}").find("no wind_speed_"), std::string::npos);
  EXPECT_NE(errorOf(R"({"hourly": {"time": ["2026-12-12T10:00"], "wind_speed_10m": [1, 2], "wind_direction_10m": [3]}})")
                .find("must be an array of 1 values"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"hourly": {"time": ["noon"], "wind_speed_10m": [1], "wind_direction_10m": [3]}})")
                .find("is not a date and time"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"hourly": {"time": ["2026-02-30T10:00"], "wind_speed_10m": [1], "wind_direction_10m": [3]}})")
                .find("is not a date and time"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"hourly_units": {"wind_speed_10m": "furlongs"}, "hourly": {"time": ["2026-12-12T10:00"],
              "wind_speed_10m": [1], "wind_direction_10m": [3]}})")
                .find("unknown speed unit"),
            std::string::npos);
  EXPECT_NE(errorOf("{\"hourly\": ").find("invalid JSON"), std::string::npos);
  EXPECT_NE(errorOf("{\"hourly\": 33e625}").find("invalid JSON"), std::string::npos);  // out_of_range, from the fuzzer
}

TEST(CombinedWinds, AMetarBelowAnFbBulletin) {
  auto metar = loadWinds(sourcePath(kData + "metar.txt"), elsinore());
  auto fb = loadWinds(sourcePath(kData + "fb-winds-aloft.txt"), elsinore("ONT"));
  auto both = combineWinds({metar, fb}, {"metar.txt", "fb.txt"});
  ASSERT_EQ(both.size(), 1u);
  const WindProfile& p = both[0].wind;
  ASSERT_EQ(p.levels().size(), 10u);  // the surface, then FB's nine levels
  EXPECT_EQ(p.levels()[0].height_m, 0.0);
  expectWind(p.surface(), 280, 12);
  EXPECT_TRUE(both[0].surface_measured);
  EXPECT_NEAR(msToKnots(both[0].spread.gust_ms), 18, 1e-9);  // the METAR's gust
  EXPECT_EQ(*both[0].valid_utc, utc("2026-12-12T18:00"));     // the forecast's valid time
  EXPECT_NE(both[0].source.find("METAR KF70"), std::string::npos);
  EXPECT_NE(both[0].source.find("FB winds aloft ONT"), std::string::npos);
  EXPECT_FALSE(mentions(both[0].warnings, "no surface wind"));
  // Alone, the bulletin says it has no surface wind.
  auto alone = combineWinds({fb}, {"fb.txt"});
  EXPECT_TRUE(mentions(alone[0].warnings, "no surface wind in this source: the lowest level (1747 ft AGL)"));
  // A METAR below a forecast replaces its 10 m level; hours ago, it says so.
  auto om = loadWinds(sourcePath(kData + "open-meteo-full.json"), elsinore());
  auto mixed = combineWinds({metar, om}, {"metar.txt", "om.json"});
  ASSERT_EQ(mixed.size(), 48u);
  EXPECT_EQ(mixed[0].wind.levels()[0].height_m, 0.0);
  EXPECT_GT(mixed[0].wind.levels()[1].height_m, 30.0);
  EXPECT_TRUE(mentions(mixed[0].warnings, "the METAR was observed"));
  EXPECT_THROW(combineWinds({metar, metar}, {"a", "b"}), InputError);
  EXPECT_THROW(combineWinds({fb, om}, {"a", "b"}), InputError);
}
