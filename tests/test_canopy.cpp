// Canopy model (paper eq. 2-3), wind profiles and the flight simulator.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "canopy/canopy_model.h"
#include "canopy/flight.h"
#include "canopy/wind.h"
#include "core/units.h"

using namespace dzbrief;

namespace {

CanopyParams paperCanopy() {
  CanopyParams p;
  p.airspeed_ms = 19.2;
  p.glide_ratio = 3.0;
  return p;
}

// An RK4 of eq. 2-3 written from the paper, independent of the model's code.
FlightState referenceRk4(FlightState s, double bank, double seconds, double V, double ld, WindVector w) {
  auto f = [&](const FlightState& x) {
    double gamma = std::atan(-1.0 / (std::cos(bank) * ld));
    return FlightState{V * std::cos(gamma) * std::cos(x.heading) + w.north,
                       V * std::cos(gamma) * std::sin(x.heading) + w.east, V * std::sin(gamma),
                       9.80665 / V * std::tan(bank), bank * bank};
  };
  auto axpy = [](const FlightState& x, const FlightState& k, double h) {
    return FlightState{x.north + h * k.north, x.east + h * k.east, x.h + h * k.h, x.heading + h * k.heading,
                       x.cost + h * k.cost};
  };
  const int n = 20000;
  const double dt = seconds / n;
  for (int i = 0; i < n; ++i) {
    FlightState k1 = f(s), k2 = f(axpy(s, k1, dt / 2)), k3 = f(axpy(s, k2, dt / 2)), k4 = f(axpy(s, k3, dt));
    s.north += dt / 6 * (k1.north + 2 * k2.north + 2 * k3.north + k4.north);
    s.east += dt / 6 * (k1.east + 2 * k2.east + 2 * k3.east + k4.east);
    s.h += dt / 6 * (k1.h + 2 * k2.h + 2 * k3.h + k4.h);
    s.heading += dt / 6 * (k1.heading + 2 * k2.heading + 2 * k3.heading + k4.heading);
    s.cost += dt / 6 * (k1.cost + 2 * k2.cost + 2 * k3.cost + k4.cost);
  }
  return s;
}

}  // namespace

TEST(CanopyModel, ClosedFormMatchesIndependentRk4) {
  CanopyModel model(paperCanopy());
  WindVector w{-3.0, -3.0};
  WindProfile wind(w);
  for (double bank_deg : {-30.0, -12.5, 0.0, 7.0, 30.0}) {
    double bank = degToRad(bank_deg);
    FlightState s0{-1500, 500, 1000, 0.3, 0.0};
    FlightState exact = model.flyConstantBank(s0, bank, 20.0, wind);
    FlightState ref = referenceRk4(s0, bank, 20.0, 19.2, 3.0, w);
    EXPECT_NEAR(exact.north, ref.north, 1e-6) << bank_deg;
    EXPECT_NEAR(exact.east, ref.east, 1e-6) << bank_deg;
    EXPECT_NEAR(exact.h, ref.h, 1e-9) << bank_deg;
    EXPECT_NEAR(wrapPi(exact.heading - ref.heading), 0.0, 1e-9) << bank_deg;
    EXPECT_NEAR(exact.cost, bank * bank * 20.0, 1e-12) << bank_deg;
  }
}

TEST(CanopyModel, SinkRateIsVSinGamma) {
  CanopyModel model(paperCanopy());
  // Golden: 19.2 * sin(atan(1/3)) = 19.2 / sqrt(10).
  EXPECT_NEAR(model.sinkRate(0.0), 19.2 / std::sqrt(10.0), 1e-12);
  double gamma30 = std::atan(-1.0 / (std::cos(degToRad(30)) * 3.0));
  EXPECT_NEAR(model.sinkRate(degToRad(30)), -19.2 * std::sin(gamma30), 1e-12);
  EXPECT_GT(model.sinkRate(degToRad(30)), model.sinkRate(0.0));  // banking sinks faster
  EXPECT_DOUBLE_EQ(model.sinkRate(degToRad(20)), model.sinkRate(degToRad(-20)));
}

TEST(CanopyModel, BankForTurnRateInvertsTurnRate) {
  CanopyModel model(paperCanopy());
  for (const double deg : {-60.0, -30.0, -2.5, 0.0, 1.0, 30.0, 75.0})
    EXPECT_NEAR(model.bankForTurnRate(model.turnRate(degToRad(deg))), degToRad(deg), 1e-12) << deg;
}

TEST(CanopyModel, FullTurnClosesACircleOfTheTurnRadius) {
  CanopyModel model(paperCanopy());
  WindProfile still;
  double bank = degToRad(25);
  double period = 2 * kPi / model.turnRate(bank);
  FlightState s0{0, 0, 1000, 0, 0};
  FlightState full = model.flyConstantBank(s0, bank, period, still);
  EXPECT_NEAR(full.north, 0.0, 1e-9);
  EXPECT_NEAR(full.east, 0.0, 1e-9);
  FlightState half = model.flyConstantBank(s0, bank, period / 2, still);
  // Heading north, turning right: half a turn later we are one diameter east.
  EXPECT_NEAR(half.east, 2 * model.turnRadius(bank), 1e-9);
  EXPECT_NEAR(half.north, 0.0, 1e-9);
  // r = V cos(gamma) / ((g / V) tan(phi)), golden for V = 19.2, L/D = 3, 25 deg.
  double gamma = std::atan(-1.0 / (std::cos(bank) * 3.0));
  EXPECT_NEAR(model.turnRadius(bank), 19.2 * std::cos(gamma) / (9.80665 / 19.2 * std::tan(bank)), 1e-9);
  EXPECT_TRUE(std::isinf(model.turnRadius(0.0)));
}

TEST(CanopyModel, StraightGlideCoversLdTimesHeightInStillAir) {
  CanopyModel model(paperCanopy());
  WindProfile still;
  FlightState s0{0, 0, 900, degToRad(90), 0};
  double t = 900 / model.sinkRate(0.0);
  FlightState end = model.flyConstantBank(s0, 0.0, t, still);
  EXPECT_NEAR(end.h, 0.0, 1e-9);
  EXPECT_NEAR(end.east, 3.0 * 900, 1e-6);
  EXPECT_NEAR(end.north, 0.0, 1e-9);
}

TEST(CanopyModel, RejectsNonFiniteAndOutOfRangeParameters) {
  CanopyParams p = paperCanopy();
  p.airspeed_ms = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CanopyModel{p}, std::invalid_argument);
  p = paperCanopy();
  p.glide_ratio = std::numeric_limits<double>::infinity();
  EXPECT_THROW(CanopyModel{p}, std::invalid_argument);
  p = paperCanopy();
  p.glide_ratio = 0.0;
  EXPECT_THROW(CanopyModel{p}, std::invalid_argument);
  p = paperCanopy();
  p.max_bank_rad = degToRad(95);
  EXPECT_THROW(CanopyModel{p}, std::invalid_argument);
}

TEST(Wind, DirectionConventions) {
  WindVector w = WindVector::fromDirection(degToRad(45), std::sqrt(18.0));
  EXPECT_NEAR(w.north, -3.0, 1e-12);  // from the north-east: blows to the south-west
  EXPECT_NEAR(w.east, -3.0, 1e-12);
  EXPECT_NEAR(radToDeg(WindVector{-3, -3}.fromRad()), 45.0, 1e-12);
  EXPECT_NEAR(radToDeg(WindVector{0, 5}.fromRad()), 270.0, 1e-12);  // blowing east: from the west
}

TEST(Wind, ProfileInterpolatesComponentsAndHoldsOutsideLevels) {
  WindProfile p({{300.0, {0.0, 10.0}}, {0.0, {2.0, 0.0}}});
  EXPECT_NEAR(p.at(150).north, 1.0, 1e-12);
  EXPECT_NEAR(p.at(150).east, 5.0, 1e-12);
  EXPECT_NEAR(p.at(-10).north, 2.0, 1e-12);
  EXPECT_NEAR(p.at(1000).east, 10.0, 1e-12);
  EXPECT_NEAR(p.maxSpeed(), 10.0, 1e-12);
  EXPECT_THROW(WindProfile(std::vector<WindLevel>{}), std::invalid_argument);
  EXPECT_THROW(WindProfile(std::vector<WindLevel>{{0.0, {std::nan(""), 0.0}}}), std::invalid_argument);
  EXPECT_THROW(WindProfile(WindVector{0.0, std::numeric_limits<double>::infinity()}), std::invalid_argument);
  EXPECT_THROW(WindProfile({{10.0, {1, 0}}, {10.0, {2, 0}}}), std::invalid_argument);
}

TEST(Wind, DriftOverLinearDescentIsTheExactIntegral) {
  WindProfile p({{0.0, {1.0, -2.0}}, {200.0, {5.0, 3.0}}, {600.0, {-4.0, 8.0}}});
  double h0 = 800, h1 = 50, T = 120;
  double n = 0, e = 0;
  const int steps = 200000;
  for (int i = 0; i < steps; ++i) {  // midpoint rule
    double h = h0 + (h1 - h0) * (i + 0.5) / steps;
    n += p.at(h).north * T / steps;
    e += p.at(h).east * T / steps;
  }
  WindVector d = p.driftOverLinearDescent(h0, h1, T);
  EXPECT_NEAR(d.north, n, 1e-6);
  EXPECT_NEAR(d.east, e, 1e-6);
}

TEST(FlightSimulator, LawSettlesIntoTheWindAndLandsExactlyOnTheGround) {
  CanopyModel model(paperCanopy());
  WindProfile wind(WindVector{-3, -3});  // from 045
  FlightSimulator sim(model, wind, FinalApproachRules{});
  EXPECT_NEAR(radToDeg(sim.finalHeading()), 45.0, 1e-9);
  // Start just above the hand-over heading 60 deg off the wind.
  FlightState s{0, 0, 170, degToRad(105), 0};
  auto samples = sim.trajectory(s, {{0.0, 0.0, 100.0}}, 0.1);
  ASSERT_GT(samples.size(), 10u);
  EXPECT_DOUBLE_EQ(samples.back().state.h, 0.0);
  bool reached_handover = false;
  for (size_t i = 1; i < samples.size(); ++i) {
    EXPECT_LE(samples[i].t - samples[i - 1].t, 0.1 + 1e-12);
    if (samples[i].state.h <= 160.0) {
      reached_handover = true;
      EXPECT_TRUE(samples[i].final_approach);
      EXPECT_LE(std::abs(samples[i].bank), degToRad(30) + 1e-12);
    }
    if (samples[i].state.h < 100.0)
      EXPECT_LT(std::abs(wrapPi(sim.finalHeading() - samples[i].state.heading)), degToRad(10));
  }
  EXPECT_TRUE(reached_handover);
  // The schedule's 100 s are not needed: the law flies to the ground.
  EXPECT_LT(samples.back().t, 40.0);
}

TEST(FlightSimulator, StopsExactlyAtTheHandoverHeight) {
  CanopyModel model(paperCanopy());
  WindProfile wind;
  FlightSimulator sim(model, wind, FinalApproachRules{});
  FlightState s{0, 0, 200, 0, 0};
  std::vector<double> heights;
  sim.fly(s, {{degToRad(10), degToRad(10), 30.0}}, 1.0, false, [&](const FlightSample&, const FlightSample& b) {
    heights.push_back(b.state.h);
    return true;
  });
  bool exact = false;
  for (double h : heights) exact = exact || h == 160.0;
  EXPECT_TRUE(exact);
}

TEST(FlightSimulator, BankRampsMatchAnIndependentRk4) {
  CanopyModel model(paperCanopy());
  WindProfile wind(WindVector{-3, -3});
  FlightSimulator sim(model, wind, FinalApproachRules{});
  BankSchedule ramps{{0.1, 0.4, 6.0}, {0.4, -0.2, 6.0}, {-0.2, -0.2, 8.0}};
  FlightState s0{0, 0, 1000, 0.2, 0};
  auto samples = sim.trajectory(s0, ramps, 0.1, false);
  // Reference: RK4 at 1 ms of eq. 2-3 with the same bank(t).
  auto bank = [&](double t) {
    for (const auto& seg : ramps) {
      if (t < seg.duration_s) return seg.bank_start + (seg.bank_end - seg.bank_start) * t / seg.duration_s;
      t -= seg.duration_s;
    }
    return ramps.back().bank_end;
  };
  double n = 0, e = 0, h = 1000, psi = 0.2, t = 0;
  const double V = 19.2, LD = 3.0, dt = 0.001;
  auto rates = [&](double psi_, double tt, double out[4]) {
    double phi = bank(tt), gamma = std::atan(-1.0 / (std::cos(phi) * LD));
    out[0] = V * std::cos(gamma) * std::cos(psi_) - 3;
    out[1] = V * std::cos(gamma) * std::sin(psi_) - 3;
    out[2] = V * std::sin(gamma);
    out[3] = 9.80665 / V * std::tan(phi);
  };
  for (int i = 0; i < 20000; ++i, t += dt) {
    double k1[4], k2[4], k3[4], k4[4];
    rates(psi, t, k1);
    rates(psi + dt / 2 * k1[3], t + dt / 2, k2);
    rates(psi + dt / 2 * k2[3], t + dt / 2, k3);
    rates(psi + dt * k3[3], t + dt, k4);
    n += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
    e += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    h += dt / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]);
    psi += dt / 6 * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3]);
  }
  const FlightSample& end = samples.back();
  EXPECT_NEAR(end.t, 20.0, 1e-9);
  EXPECT_NEAR(end.state.north, n, 1e-4);
  EXPECT_NEAR(end.state.east, e, 1e-4);
  EXPECT_NEAR(end.state.h, h, 1e-6);
}
