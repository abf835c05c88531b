// FlySight import and the canopy-flight estimates, on the two real tracks in
// ../shared/data/flysight and on synthetic tracks whose wind and bank are known.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/diagnostics.h"
#include "core/units.h"
#include "flysight/track.h"
#include "test_util.h"

using namespace dzbrief;

namespace {

const std::string kShared = std::string(DZBRIEF_SOURCE_DIR) + "/tests/data/flysight/";

// A synthetic FlySight 1 track: `ground_s` on the ground, optionally a
// freefall, then a canopy flight at constant bank in a known wind, then the ground.
std::string synthetic(double bank_deg, WindVector wind, bool freefall, double canopy_s, bool crlf = false,
                      bool drop_heading = false) {
  std::ostringstream out;
  const char* eol = crlf ? "\r\n" : "\n";
  out << (drop_heading ? "time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,gpsFix,numSV,extra"
                       : "time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,heading,cAcc,gpsFix,numSV")
      << eol << ",(deg),(deg),(m),(m/s),(m/s),(m/s),(m),(m),(m/s),,,," << eol;
  double t = 0, n = 0, e = 0, h = 900, psi = 0;
  const double V = 15, LD = 3, dt = 0.2, phi = degToRad(bank_deg);
  double gamma = std::atan(-1.0 / (std::cos(phi) * LD));
  auto row = [&](double vn, double ve, double vd) {
    char buf[256];
    int hh = 12 + static_cast<int>(t) / 3600, mm = (static_cast<int>(t) / 60) % 60;
    double ss = std::fmod(t, 60.0);
    std::snprintf(buf, sizeof buf, "2026-12-12T%02d:%02d:%06.3fZ,%.8f,%.8f,%.3f,%.3f,%.3f,%.3f,5,5,0.5%s,3,9%s", hh, mm,
                  ss, 37.0 + n / 111000.0, -121.0 + e / (111000.0 * std::cos(degToRad(37.0))), h, vn, ve, vd,
                  drop_heading ? "" : ",90,1", drop_heading ? ",x" : "");
    out << buf << eol;
    t += dt;
  };
  if (freefall) {
    h = 3500;
    for (int i = 0; i < 200; ++i) {
      row(0, 0, 50);
      h -= 50 * dt;
    }
    h = 900;
  }
  for (double s = 0; s < canopy_s; s += dt) {
    double vn = V * std::cos(gamma) * std::cos(psi) + wind.north, ve = V * std::cos(gamma) * std::sin(psi) + wind.east;
    double vd = -V * std::sin(gamma);
    row(vn, ve, vd);
    n += vn * dt;
    e += ve * dt;
    h -= vd * dt;
    psi += 9.80665 / V * std::tan(phi) * dt;
  }
  for (int i = 0; i < 100; ++i) row(0, 0, 0);
  return out.str();
}

}  // namespace

TEST(FlySight, RealFlySight1Track) {
  Track t = loadFlySight(kShared + "bayarea-2019-05-25_20-21-18.CSV");
  EXPECT_EQ(t.format, "FlySight 1");
  EXPECT_GT(t.points.size(), 5000u);
  CanopyPhase p = findCanopyPhase(t);
  EXPECT_TRUE(p.had_freefall);
  // The data README: deployment about 20:35:55Z, landing about 20:38:09Z
  // (the track starts 20:21:18.6Z).
  EXPECT_NEAR(t.points[p.deploy].t, (20 * 3600 + 35 * 60 + 55) - (20 * 3600 + 21 * 60 + 18.6), 5.0);
  EXPECT_NEAR(t.points[p.land].t, (20 * 3600 + 38 * 60 + 9) - (20 * 3600 + 21 * 60 + 18.6), 5.0);
  CanopyFlight f = analyseCanopyFlight(t, p);
  EXPECT_NEAR(f.landing_lat, 37.83432, 0.001);
  EXPECT_NEAR(f.landing_lon, -121.63462, 0.001);
  // Golden estimates (least squares on this track; a wind of the wrong sign
  // would come from 187 deg): wind from 007 deg at 0.73 m/s, airspeed 17.8 m/s, L/D 2.76.
  EXPECT_NEAR(f.wind.speed(), 0.726, 0.02);
  EXPECT_NEAR(std::abs(wrapPi(f.wind.fromRad() - degToRad(6.64))), 0.0, degToRad(2.0));
  EXPECT_NEAR(f.airspeed_ms, 17.785, 0.02);
  EXPECT_NEAR(f.glide_ratio, 2.759, 0.01);
  EXPECT_TRUE(t.dropped_rows.empty());
  EXPECT_GT(f.cost.back(), 0.0);
}

TEST(FlySight, RealFlySight2Track) {
  Track t = loadFlySight(kShared + "chicago-2024-09-17_fs2_TRACK.CSV");
  EXPECT_EQ(t.format, "FlySight 2");
  CanopyPhase p = findCanopyPhase(t);
  double duration = t.points[p.land].t - t.points[p.deploy].t;
  EXPECT_NEAR(duration, 104.0, 8.0);  // the data README: about 104 s under canopy
  CanopyFlight f = analyseCanopyFlight(t, p);
  EXPECT_NEAR(f.h.front(), 948.0 - 184.0, 60.0);  // deployment about 948 m, ground about 184 m MSL
}

TEST(FlySight, SyntheticTrackGivesBackItsWindAirspeedAndBank) {
  WindVector wind{3.0, -2.0};
  Track t = parseFlySight(synthetic(15.0, wind, false, 150.0, true, true), "synthetic.csv");
  CanopyPhase p = findCanopyPhase(t);
  EXPECT_FALSE(p.had_freefall);  // starts under canopy
  CanopyFlight f = analyseCanopyFlight(t, p);
  EXPECT_NEAR(f.wind.north, 3.0, 0.15);
  EXPECT_NEAR(f.wind.east, -2.0, 0.15);
  EXPECT_NEAR(f.airspeed_ms, 15.0, 0.3);
  EXPECT_NEAR(f.glide_ratio, 3.0 * std::cos(degToRad(15)), 0.15);  // L/D cos(phi) while banked
  // Away from the ends, the bank from the turn rate is the flown 15 degrees.
  EXPECT_NEAR(radToDeg(f.bank[f.bank.size() / 2]), 15.0, 1.0);
  double T = f.t.back();
  EXPECT_NEAR(f.cost.back(), degToRad(15) * degToRad(15) * T, 0.1 * degToRad(15) * degToRad(15) * T);
}

TEST(FlySight, WithFreefallTheCanopyPhaseStartsAtDeployment) {
  Track t = parseFlySight(synthetic(0.0, {1, 1}, true, 100.0), "ff.csv");
  CanopyPhase p = findCanopyPhase(t);
  EXPECT_TRUE(p.had_freefall);
  EXPECT_NEAR(t.points[p.deploy].t, 40.0, 1.0);  // 200 rows of freefall at 5 Hz
}

TEST(FlySight, BadInput) {
  auto message = [](const std::string& text) {
    try {
      parseFlySight(text, "bad.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("alt_ft,from_deg,speed_kt\n0,270,5\n").find("bad.csv: not a FlySight track: the header has no \"time\""),
            std::string::npos);
  EXPECT_NE(message("$FLYS,1\n$VAR,X,Y\n").find("no $COL,GNSS line"), std::string::npos);
  EXPECT_NE(message(synthetic(0, {}, false, 100.0).substr(0, 400)).find("too short"), std::string::npos);
  // Only ground rows: no canopy flight.
  std::string ground = synthetic(0, {}, false, 0.0);
  Track t = parseFlySight(ground, "ground.csv");
  EXPECT_THROW(findCanopyPhase(t), InputError);
  // Under canopy for 10 s only.
  Track shortt = parseFlySight(synthetic(0, {}, false, 10.0), "short.csv");
  try {
    findCanopyPhase(shortt);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("too short"), std::string::npos);
  }
}

// #20: a latitude of 137.8, NaN rows and time that goes backwards were
// accepted in silence; reversed time said "too short: 1 valid rows".
TEST(FlySight, ImpossibleRowsAreCountedAndReversedTimeIsNamed) {
  std::string text = synthetic(10.0, {1, 2}, false, 100.0);
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  auto replaceCell = [](std::string line, int cell, const std::string& value) {
    size_t start = 0;
    for (int i = 0; i < cell; ++i) start = line.find(',', start) + 1;
    return line.substr(0, start) + value + line.substr(line.find(',', start));
  };
  lines[10] = replaceCell(lines[10], 1, "137.8");  // line 11
  lines[20] = replaceCell(lines[20], 4, "NaN");    // line 21
  lines[30] = lines[29];                            // line 31 repeats line 30's time
  std::string edited;
  for (const auto& l : lines) edited += l + "\n";
  Track t = parseFlySight(edited, "edited.csv");
  EXPECT_EQ(t.points.size(), lines.size() - 2 - 3);  // header, units line, three bad rows
  const std::vector<std::string> notes = t.droppedRowNotes();
  ASSERT_EQ(notes.size(), 3u);
  EXPECT_EQ(notes[0], "1 row left out for a value that is not a number (first: line 21)");
  EXPECT_EQ(notes[1], "1 row left out for impossible coordinates or speeds (first: line 11)");
  EXPECT_EQ(notes[2], "1 row left out for time not after the row before (first: line 31)");
  // Every row in reverse order.
  std::string reversed = lines[0] + "\n" + lines[1] + "\n";
  for (size_t i = lines.size() - 1; i >= 2; --i) reversed += lines[i] + "\n";
  try {
    parseFlySight(reversed, "reversed.csv");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the rows are out of time order; sort the file by its time column"),
              std::string::npos)
        << e.what();
  }
}
