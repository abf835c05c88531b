// Wind sources: profile CSV, METAR, NOAA FB winds aloft and Open-Meteo JSON,
// on realistic sample files, plus their bad-input cases.

#include <gtest/gtest.h>

#include <cmath>

#include "core/diagnostics.h"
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

std::string errorOf(const std::string& text, const WindSourceOptions& o = {}) {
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

}  // namespace

TEST(ProfileCsv, ReadsLevelsAboveTheLandingArea) {
  auto winds = loadWinds(sourcePath(kData + "profile.csv"), {});
  ASSERT_EQ(winds.size(), 1u);
  const WindProfile& p = winds[0].wind;
  ASSERT_EQ(p.levels().size(), 3u);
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
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,west,5\n").find("\"west\" is not a finite number"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,400,5\n").find("is not 0-360"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,270,nan\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n-100,270,5\n").find("alt_ft must be"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n0,270,5\n0,280,6\n").find("same height"), std::string::npos);
  EXPECT_NE(errorOf("alt_ft,from_deg,speed_kt\n").find("no wind levels"), std::string::npos);
  EXPECT_NE(errorOf("").find("the file is empty"), std::string::npos);
  EXPECT_NE(errorOf("\xff\xfe garbage").find("not a wind file"), std::string::npos);
}

TEST(Metar, ReadsTheWindGroup) {
  auto w = loadWinds(sourcePath(kData + "metar.txt"), {});
  ASSERT_EQ(w.size(), 1u);
  expectWind(w[0].wind.surface(), 280, 12);
  EXPECT_NE(w[0].note.find("gusting 18 kt"), std::string::npos);
  WindCondition calm = parseMetar("METAR KF70 121853Z 00000KT 10SM CLR", "m");
  EXPECT_EQ(calm.wind.surface().speed(), 0.0);
  WindCondition vrb = parseMetar("KF70 121853Z VRB04KT 10SM", "m");
  EXPECT_EQ(vrb.wind.surface().speed(), 0.0);
  EXPECT_NE(vrb.note.find("variable"), std::string::npos);
  EXPECT_THROW(parseMetar("KF70 121853Z 10SM CLR", "m"), InputError);
  EXPECT_THROW(parseMetar("KF70 121853Z 40012KT", "m"), InputError);  // 400 deg
}

TEST(WindsAloft, DecodesTheStationLine) {
  WindSourceOptions o;
  o.station = "ONT";
  o.field_elevation_m = feetToMetres(1253);
  auto w = loadWinds(sourcePath(kData + "fb-winds-aloft.txt"), o);
  ASSERT_EQ(w.size(), 1u);
  const WindProfile& p = w[0].wind;
  EXPECT_NEAR(p.levels()[0].height_m, feetToMetres(3000 - 1253), 1e-6);  // MSL to above the field
  expectWind(p.levels()[0].wind, 280, 12);
  expectWind(p.levels()[1].wind, 290, 15);
  // 100 kt and more: direction + 50, e.g. 7315 = 230 deg at 115 kt (TRM, 18000 ft).
  o.station = "TRM";
  auto trm = loadWinds(sourcePath(kData + "fb-winds-aloft.txt"), o);
  bool found = false;
  for (const auto& l : trm[0].wind.levels())
    if (std::abs(l.height_m - feetToMetres(18000 - 1253)) < 1) {
      expectWind(l.wind, 230, 115);
      found = true;
    }
  EXPECT_TRUE(found);
  // Light and variable.
  WindProfile lv = parseWindsAloft("FT  3000    6000\nXYZ      9900 2712+05\n", "fb", {0, "XYZ", -1});
  EXPECT_EQ(lv.levels()[0].wind.speed(), 0.0);
}

TEST(WindsAloft, BadInput) {
  std::string fb = sourcePath(kData + "fb-winds-aloft.txt");
  EXPECT_THROW(loadWinds(fb, {}), InputError);  // no --station
  WindSourceOptions o;
  o.station = "XXX";
  try {
    loadWinds(fb, o);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("station XXX is not in the bulletin"), std::string::npos);
  }
  EXPECT_THROW(parseWindsAloft("FT  3000\nONT      ab12\n", "fb", {0, "ONT", -1}), InputError);
}

TEST(OpenMeteo, EveryHourBecomesACondition) {
  WindSourceOptions o;
  o.field_elevation_m = 382;
  auto w = loadWinds(sourcePath(kData + "open-meteo.json"), o);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[2].label, "2026-12-12T10:00");
  const WindProfile& p = w[2].wind;
  // 10 m, 80 m, 925 hPa (778 m MSL = 396 m AGL), 850 hPa; 1000 hPa is below the ground.
  ASSERT_EQ(p.levels().size(), 4u);
  EXPECT_NEAR(p.levels()[0].height_m, 10.0, 1e-9);
  EXPECT_NEAR(p.levels()[2].height_m, 778.0 - 382.0, 1e-9);
  EXPECT_NEAR(p.levels()[0].wind.speed(), 11.2 / 3.6, 1e-9);  // km/h
  expectWind(p.levels()[2].wind, 296, msToKnots(22.3 / 3.6));
  o.hour = 9;
  auto one = loadWinds(sourcePath(kData + "open-meteo.json"), o);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].label, "2026-12-12T09:00");
}

TEST(OpenMeteo, BadInput) {
  EXPECT_NE(errorOf("{\"hourly\": 3}").find("no \"hourly\" object"), std::string::npos);
  EXPECT_NE(errorOf("{\"hourly\": {\"time\": []}}").find("non-empty array"), std::string::npos);
  EXPECT_NE(errorOf("{\"hourly\": {\"time\": [\"2026-12-12T10:00\"]}}").find("no wind_speed_"), std::string::npos);
  EXPECT_NE(errorOf(R"({"hourly": {"time": ["t"], "wind_speed_10m": [1, 2], "wind_direction_10m": [3]}})")
                .find("must be an array of 1 values"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"hourly_units": {"wind_speed_10m": "furlongs"}, "hourly": {"time": ["t"],
              "wind_speed_10m": [1], "wind_direction_10m": [3]}})")
                .find("unknown speed unit"),
            std::string::npos);
  EXPECT_NE(errorOf("{\"hourly\": ").find("invalid JSON"), std::string::npos);
  EXPECT_NE(errorOf("{\"hourly\": 33e625}").find("invalid JSON"), std::string::npos);  // out_of_range, from the fuzzer
  WindSourceOptions o;
  o.hour = 23;
  EXPECT_NE(errorOf(R"({"hourly": {"time": ["2026-12-12T10:00"], "wind_speed_10m": [1], "wind_direction_10m": [3]}})", o)
                .find("no forecast hour matches --hour 23"),
            std::string::npos);
}
