#include "planner/smoother.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "core/units.h"
#include "planner/verifier.h"

namespace dzbrief {

namespace {

// The bank a schedule commands at time t (holding the last value).
double bankAt(const BankSchedule& s, double t) {
  for (const auto& seg : s) {
    if (t < seg.duration_s) return seg.bank_start + (seg.bank_end - seg.bank_start) * t / seg.duration_s;
    t -= seg.duration_s;
  }
  return s.empty() ? 0.0 : s.back().bank_end;
}

BankSchedule fromKnots(const std::vector<double>& knots, double spacing) {
  BankSchedule s;
  for (size_t i = 0; i + 1 < knots.size(); ++i) s.push_back({knots[i], knots[i + 1], spacing});
  s.push_back({knots.back(), knots.back(), 600.0});  // hold until the hand-over
  return s;
}

struct Score {
  bool safe = false;
  double cost = 0.0;
  double north = 0.0, east = 0.0;  ///< touchdown
  double handover_heading = 0.0;
  double penalty = 0.0;  ///< how badly it breaks the rules (0 when safe)
  double value() const { return cost + 1000.0 * penalty; }
};

// Flies the whole schedule to touchdown, collecting the time spent breaking
// rules and the miss distance, so that unsafe candidates are graded too.
Score score(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start,
            const BankSchedule& schedule) {
  Score out;
  double bad_time = 0.0;
  FlightSample last;
  FlightEnd end = sim.fly(start, schedule, kVerifyStep, true, [&](const FlightSample& a, const FlightSample& b) {
    last = b;
    if (b.final_approach && !a.final_approach) out.handover_heading = b.state.heading;
    if (!check.ok(a, b)) bad_time += std::max(b.t - a.t, 0.01);
    return b.t < 3600.0;
  });
  double miss = end == FlightEnd::kTouchdown
                    ? check.constraints().distanceToLandingArea(last.state.north, last.state.east)
                    : 1e4;
  out.cost = last.state.cost;
  out.north = last.state.north;
  out.east = last.state.east;
  out.penalty = bad_time + miss / 10.0;
  out.safe = bad_time == 0.0 && miss == 0.0 && end == FlightEnd::kTouchdown;
  return out;
}

}  // namespace

SmoothResult smoothSchedule(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start,
                            const BankSchedule& initial, const SmoothOptions& options) {
  SmoothResult result;
  const double max_bank = sim.canopy().maxBank() * 0.999;
  // Knots up to the hand-over (of the initial plan, or of a straight glide)
  // and a little beyond.
  double horizon = (start.h - sim.rules().handover_m) / sim.canopy().sinkRate(0.0);
  if (!initial.empty())
    sim.fly(start, initial, 1.0, false, [&](const FlightSample&, const FlightSample& b) {
      if (!b.final_approach) horizon = b.t;
      return !b.final_approach;
    });
  horizon = std::max(horizon, 0.0) + 4 * options.knot_spacing_s;
  const size_t n = static_cast<size_t>(std::ceil(horizon / options.knot_spacing_s)) + 1;
  std::vector<double> knots(n);
  for (size_t i = 0; i < n; ++i) knots[i] = std::clamp(bankAt(initial, i * options.knot_spacing_s), -max_bank, max_bank);

  std::mt19937_64 rng(0x5EEDull * 1000003ull + options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(options.time_s));
  auto accept = [&](const std::vector<double>& k, const Score& s) {
    if (s.safe && (!result.found || s.cost < result.cost)) {
      result.found = true;
      result.cost = s.cost;
      result.schedule = fromKnots(k, options.knot_spacing_s);
    }
  };
  unsigned& evals = result.evaluations;
  auto outOfBudget = [&] {
    return evals >= options.evaluations || (options.time_s > 0 && std::chrono::steady_clock::now() >= deadline);
  };
  auto evaluate = [&](const std::vector<double>& k) {
    ++evals;
    Score s = score(sim, check, start, fromKnots(k, options.knot_spacing_s));
    accept(k, s);
    return s;
  };
  auto clampAll = [&](std::vector<double>& k) {
    for (double& v : k) v = std::clamp(v, -max_bank, max_bank);
  };

  // The integral of a piecewise-linear bank squared is the quadratic form k' Q k.
  const double d = options.knot_spacing_s;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n, n);
  for (size_t i = 0; i + 1 < n; ++i) {
    Q(i, i) += d / 3;
    Q(i + 1, i + 1) += d / 3;
    Q(i, i + 1) += d / 6;
    Q(i + 1, i) += d / 6;
  }
  Q += Eigen::MatrixXd::Identity(n, n) * 1e-6;
  const Eigen::LDLT<Eigen::MatrixXd> Qinv(Q);
  const Point2 target = check.constraints().landingTargetNear(0.0, 0.0);

  std::vector<double> trial(n);
  // One local descent from `knots`, until the budget or `stop_at` evaluations.
  auto descend = [&](std::vector<double> knots, unsigned stop_at) {
  Score current = evaluate(knots);
  double sigma = degToRad(4.0);
  auto better = [&](const Score& s) {
    return current.safe ? (s.safe && s.cost < current.cost) : s.value() < current.value();
  };
  int stalls = 0;
  while (!outOfBudget() && evals < stop_at && stalls < 4) {
    // A Gauss-Newton step: the least-effort knots that, to first order, put
    // the touchdown on the landing target and reach the hand-over already on
    // the final heading; then backtrack until it is safe.
    Eigen::MatrixXd G(3, n);
    const double h = degToRad(0.5);
    for (size_t i = 0; i < n && !outOfBudget(); ++i) {
      trial = knots;
      trial[i] += trial[i] + h > max_bank ? -h : h;
      Score s = evaluate(trial);
      G(0, i) = (s.north - current.north) / (trial[i] - knots[i]);
      G(1, i) = (s.east - current.east) / (trial[i] - knots[i]);
      G(2, i) = wrapPi(s.handover_heading - current.handover_heading) / (trial[i] - knots[i]);
    }
    if (outOfBudget()) break;
    Eigen::VectorXd kc = Eigen::Map<Eigen::VectorXd>(knots.data(), n);
    Eigen::Vector3d miss(target.y() - current.north, target.x() - current.east,
                         wrapPi(sim.finalHeading() - current.handover_heading));
    Eigen::MatrixXd QiGt = Qinv.solve(G.transpose());
    Eigen::Matrix3d S = G * QiGt + Eigen::Matrix3d::Identity() * 1e-9;
    Eigen::VectorXd goal = QiGt * S.ldlt().solve(miss + G * kc);
    bool moved = false;
    const double before = current.value();
    for (double alpha = 1.0; alpha > 0.01 && !outOfBudget(); alpha *= 0.5) {
      for (size_t i = 0; i < n; ++i) trial[i] = knots[i] + alpha * (goal[i] - knots[i]);
      clampAll(trial);
      Score s = evaluate(trial);
      if (better(s)) {
        knots = trial;
        current = s;
        moved = true;
        break;
      }
    }
    // Random local moves, which also get past what the linear model misses.
    for (int m = 0; m < (moved ? 5 : 40) && !outOfBudget(); ++m) {
      trial = knots;
      if (rng() % 4 == 0) {
        for (double& k : trial) k += sigma * normal(rng);
      } else {
        size_t centre = rng() % n, width = 1 + rng() % 4;
        for (size_t i = centre >= width ? centre - width : 0; i < std::min(n, centre + width + 1); ++i)
          trial[i] += sigma * normal(rng);
      }
      clampAll(trial);
      Score s = evaluate(trial);
      if (better(s)) {
        knots.swap(trial);
        current = s;
        sigma = std::min(sigma * 1.5, degToRad(10.0));
      } else {
        sigma = std::max(sigma * 0.92, degToRad(0.2));
      }
    }
    stalls = current.value() < before - 1e-4 ? 0 : stalls + 1;
  }
  };

  // Starts: a straight glide, the given plan, then the best so far shaken.
  std::vector<double> zeros(n, 0.0);
  auto share = [&](double f) {
    return evals + static_cast<unsigned>(std::min<double>(options.evaluations - evals, f * (options.evaluations - evals)));
  };
  descend(zeros, share(initial.empty() ? 0.5 : 0.4));
  if (!initial.empty()) descend(knots, share(0.5));
  while (!outOfBudget() && result.found) {
    std::vector<double> shaken(n);
    for (size_t i = 0; i < n; ++i)
      shaken[i] = std::clamp(bankAt(result.schedule, i * options.knot_spacing_s) + degToRad(3.0) * normal(rng),
                             -max_bank, max_bank);
    descend(shaken, share(0.5));
  }
  return result;
}

}  // namespace dzbrief
