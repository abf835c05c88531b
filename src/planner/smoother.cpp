#include "planner/smoother.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include <Eigen/Dense>

#include "core/units.h"
#include "planner/verifier.h"

namespace dzbrief {

namespace {

// How far inside the landing area's edge a free touchdown is aimed.
constexpr double kAimMargin_m = 1.0;
// Chunk and integration step of the search's flights, s.
constexpr double kSearchStep = 0.5;
// Safe candidates kept for the final dense verification.
constexpr size_t kCandidatesKept = 24;

// The bank a schedule commands at time t (holding the last value).
double bankAt(const BankSchedule& s, double t) {
  for (const auto& seg : s) {
    if (t < seg.duration_s) return seg.bank_start + (seg.bank_end - seg.bank_start) * t / seg.duration_s;
    t -= seg.duration_s;
  }
  return s.empty() ? 0.0 : s.back().bank_end;
}

struct Score {
  bool safe = false;
  double cost = 0.0;
  double penalty = 0.0;            ///< how badly it breaks the rules (0 when safe)
  double north = 0.0, east = 0.0;  ///< touchdown
  double handover_heading = 0.0, handover_north = 0.0, handover_east = 0.0;
  double value() const { return cost + 1000.0 * penalty; }
};

// Flies the whole schedule to touchdown, collecting the time spent breaking
// rules and the miss distance, so that unsafe candidates are graded too.
Score score(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start,
            const BankSchedule& schedule) {
  // Coarser than the verifier: the search only ranks candidates; the verifier decides.
  Score out;
  double bad_time = 0.0;
  FlightSample last;
  FlightEnd end = sim.fly(start, schedule, kSearchStep, true, [&](const FlightSample& a, const FlightSample& b) {
    last = b;
    if (b.final_approach && !a.final_approach) {
      out.handover_heading = b.state.heading;
      out.handover_north = b.state.north;
      out.handover_east = b.state.east;
    }
    if (!check.ok(a, b)) bad_time += std::max(b.t - a.t, 0.01);
    return b.t < 3600.0;
  });
  double miss = end == FlightEnd::kTouchdown
                    ? check.constraints().touchdownMiss(last.state.north, last.state.east)
                    : 1e4;
  out.cost = last.state.cost;
  out.north = last.state.north;
  out.east = last.state.east;
  out.penalty = bad_time + miss / 10.0;
  out.safe = bad_time == 0.0 && miss == 0.0 && end == FlightEnd::kTouchdown;
  return out;
}

// A family of schedules described by a parameter vector, with the quadratic
// form Q such that p' Q p is the schedule's integral of bank^2 dt.
struct Parametrization {
  std::function<BankSchedule(const std::vector<double>&)> schedule;
  Eigen::MatrixXd Q;
  bool smooth = true;  ///< bank continuous in time
};

// Bank piecewise linear between knots `spacing` seconds apart.
Parametrization knotsEvery(double spacing, size_t n) {
  Parametrization p;
  p.schedule = [spacing](const std::vector<double>& k) {
    BankSchedule s;
    for (size_t i = 0; i + 1 < k.size(); ++i) s.push_back({k[i], k[i + 1], spacing});
    s.push_back({k.back(), k.back(), 600.0});  // hold until the hand-over
    return s;
  };
  p.Q = Eigen::MatrixXd::Zero(n, n);
  for (size_t i = 0; i + 1 < n; ++i) {
    p.Q(i, i) += spacing / 3;
    p.Q(i + 1, i + 1) += spacing / 3;
    p.Q(i, i + 1) += spacing / 6;
    p.Q(i + 1, i) += spacing / 6;
  }
  return p;
}

// The given schedule's constant pieces, each with its own bank.
Parametrization piecesOf(const BankSchedule& initial) {
  Parametrization p;
  std::vector<double> durations;
  for (const auto& seg : initial) durations.push_back(seg.duration_s);
  p.schedule = [durations](const std::vector<double>& b) {
    BankSchedule s;
    for (size_t i = 0; i < b.size(); ++i) s.push_back({b[i], b[i], durations[i]});
    return s;
  };
  p.Q = Eigen::MatrixXd::Zero(durations.size(), durations.size());
  for (size_t i = 0; i < durations.size(); ++i) p.Q(i, i) = durations[i];
  p.smooth = false;
  return p;
}

}  // namespace

SmoothResult smoothSchedule(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start,
                            const BankSchedule& initial, const SmoothOptions& options) {
  const FlightSimulator search_sim(sim.canopy(), sim.wind(), sim.rules(), kSearchStep);
  SmoothResult result;  // the best smooth schedule
  SmoothResult stepped;  // the best piecewise-constant one, used only if no smooth one is safe
  // Each one's successive improvements, for the final dense verification.
  std::vector<BankSchedule> smooth_candidates, stepped_candidates;
  const double max_bank = sim.canopy().maxBank() * 0.999;
  std::mt19937_64 rng(0x5EEDull * 1000003ull + options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(options.time_s));
  unsigned& evals = result.evaluations;
  auto outOfBudget = [&] {
    return evals >= options.evaluations || (options.time_s > 0 && std::chrono::steady_clock::now() >= deadline);
  };
  const Point2 target = check.constraints().landingTargetNear(0.0, 0.0);

  // One local descent in a parametrization from x, until the budget, `stop_at`
  // evaluations, or four rounds without progress. Every safe candidate met
  // competes for the result.
  using Clock = std::chrono::steady_clock;
  struct Stop {
    unsigned evals;
    Clock::time_point time;
  };
  // Without a gate the step aims the hand-over heading at the final heading and
  // the touchdown at the landing target, or, once safe, anywhere in the landing
  // area; with a gate, the hand-over at the gate.
  auto descend = [&](const Parametrization& param, std::vector<double> x, Stop stop,
                     const Gate* gate = nullptr) -> std::pair<std::vector<double>, Score> {
    const size_t n = x.size();
    auto evaluate = [&](const std::vector<double>& p) {
      ++evals;
      BankSchedule s = param.schedule(p);
      Score sc = score(search_sim, check, start, s);
      SmoothResult& best = param.smooth ? result : stepped;
      if (sc.safe && (!best.found || sc.cost < best.cost)) {
        best.found = true;
        best.cost = sc.cost;
        auto& kept = param.smooth ? smooth_candidates : stepped_candidates;
        if (kept.size() == kCandidatesKept) kept.erase(kept.begin());
        kept.push_back(s);
        best.schedule = std::move(s);
      }
      return sc;
    };
    auto clampAll = [&](std::vector<double>& p) {
      for (double& v : p) v = std::clamp(v, -max_bank, max_bank);
    };
    const Eigen::LDLT<Eigen::MatrixXd> Qinv(param.Q + Eigen::MatrixXd::Identity(n, n) * 1e-6);
    Score current = evaluate(x);
    auto better = [&](const Score& s) {
      return current.safe ? (s.safe && s.cost < current.cost) : s.value() < current.value();
    };
    double sigma = degToRad(4.0);
    std::vector<double> trial(n);
    for (int stalls = 0; stalls < 4 && !outOfBudget() && evals < stop.evals &&
                         (options.time_s <= 0 || Clock::now() < stop.time);) {
      const double before = current.value();
      // A Gauss-Newton step: the least-effort parameters that, to first order,
      // meet the aim; then backtrack until it is better (and safe, once safe).
      Eigen::MatrixXd G(3, n);
      const double h = degToRad(0.5);
      for (size_t i = 0; i < n && !outOfBudget(); ++i) {
        trial = x;
        trial[i] += trial[i] + h > max_bank ? -h : h;
        Score s = evaluate(trial);
        double dx = trial[i] - x[i];
        G(0, i) = gate ? (s.handover_north - current.handover_north) / dx : (s.north - current.north) / dx;
        G(1, i) = gate ? (s.handover_east - current.handover_east) / dx : (s.east - current.east) / dx;
        G(2, i) = wrapPi(s.handover_heading - current.handover_heading) / dx;
      }
      if (outOfBudget()) break;
      const Eigen::VectorXd xc = Eigen::Map<Eigen::VectorXd>(x.data(), n);
      // The least-effort parameters meeting G p = G x + miss.
      auto leastEffort = [&](const Eigen::MatrixXd& rows, const Eigen::VectorXd& miss) -> Eigen::VectorXd {
        const Eigen::MatrixXd QiGt = Qinv.solve(rows.transpose());
        const Eigen::MatrixXd S =
            rows * QiGt + Eigen::MatrixXd::Identity(rows.rows(), rows.rows()) * 1e-9;
        return QiGt * S.ldlt().solve(miss + rows * xc);
      };
      Eigen::VectorXd goal;
      if (gate) {
        goal = leastEffort(G, Eigen::Vector3d(gate->north - current.handover_north,
                                              gate->east - current.handover_east,
                                              wrapPi(gate->heading - current.handover_heading)));
      } else {
        const double heading_miss = wrapPi(sim.finalHeading() - current.handover_heading);
        Point2 aim = target;
        bool free_touchdown = false;
        if (current.safe) {
          // A free touchdown: only the heading is held, unless the predicted
          // touchdown leaves the landing area; then aim at its nearest point inside.
          goal = leastEffort(G.row(2), Eigen::VectorXd::Constant(1, heading_miss));
          const Eigen::Vector2d td = Eigen::Vector2d(current.north, current.east) + G.topRows(2) * (goal - xc);
          aim = check.constraints().nearestPointInLandingArea(td[0], td[1],
                                                              kAimMargin_m + check.constraints().touchdownMargin());
          free_touchdown = aim.y() == td[0] && aim.x() == td[1];  // returned unchanged when well inside
        }
        if (!free_touchdown)
          goal = leastEffort(G, Eigen::Vector3d(aim.y() - current.north, aim.x() - current.east, heading_miss));
      }
      bool moved = false;
      for (double alpha = 1.0; alpha > 0.01 && !outOfBudget(); alpha *= 0.5) {
        for (size_t i = 0; i < n; ++i) trial[i] = x[i] + alpha * (goal[i] - x[i]);
        clampAll(trial);
        Score s = evaluate(trial);
        if (better(s)) {
          x = trial;
          current = s;
          moved = true;
          break;
        }
      }
      // Random local moves ((1+1) evolution strategy with the 1/5 rule), which
      // also get past what the linear model misses.
      for (int m = 0; m < (moved ? 5 : 40) && !outOfBudget(); ++m) {
        trial = x;
        if (rng() % 4 == 0) {
          for (double& v : trial) v += sigma * normal(rng);
        } else {
          size_t centre = rng() % n, width = 1 + rng() % 4;
          for (size_t i = centre >= width ? centre - width : 0; i < std::min(n, centre + width + 1); ++i)
            trial[i] += sigma * normal(rng);
        }
        clampAll(trial);
        Score s = evaluate(trial);
        if (better(s)) {
          x.swap(trial);
          current = s;
          sigma = std::min(sigma * 1.5, degToRad(10.0));
        } else {
          sigma = std::max(sigma * 0.92, degToRad(0.2));
        }
      }
      stalls = current.value() < before - 1e-4 ? 0 : stalls + 1;
    }
    return {x, current};
  };
  // A stop after a fraction of what remains of the budget.
  auto share = [&](double f) {
    Clock::time_point now = Clock::now();
    return Stop{evals + static_cast<unsigned>(f * (options.evaluations > evals ? options.evaluations - evals : 0)),
                now + std::chrono::duration_cast<Clock::duration>(f * (deadline > now ? deadline - now : Clock::duration(0)))};
  };

  // Knots up to the hand-over (of the initial plan, or of a straight glide)
  // and a little beyond.
  double horizon = (start.h - sim.rules().handover_m) / sim.canopy().sinkRate(0.0);
  if (!initial.empty())
    sim.fly(start, initial, 1.0, false, [&](const FlightSample&, const FlightSample& b) {
      if (!b.final_approach) horizon = b.t;
      return !b.final_approach;
    });
  const double spacing = options.knot_spacing_s;
  const size_t n = static_cast<size_t>(std::ceil((std::max(horizon, 0.0) + 4 * spacing) / spacing)) + 1;
  const Parametrization knots = knotsEvery(spacing, n);
  auto knotsOf = [&](const BankSchedule& s, double noise) {
    std::vector<double> k(n);
    for (size_t i = 0; i < n; ++i)
      k[i] = std::clamp(bankAt(s, i * spacing) + noise * normal(rng), -max_bank, max_bank);
    return k;
  };

  // 1. Three coarse patterns (a straight glide, left then right, right then
  //    left), each bent by the descent; the best refined on the fine knots.
  {
    const double coarse_spacing = 4 * spacing;
    const size_t nc = static_cast<size_t>(std::ceil((std::max(horizon, 0.0) + coarse_spacing) / coarse_spacing)) + 1;
    const Parametrization coarse = knotsEvery(coarse_spacing, nc);
    std::vector<double> best_x;
    double best_value = std::numeric_limits<double>::infinity();
    for (double first_turn : {0.0, 1.0, -1.0}) {
      std::vector<double> x(nc, 0.0);
      for (size_t i = 0; i + 1 < nc; ++i) x[i] = first_turn * degToRad(6.0) * (2 * i < nc ? 1.0 : -1.0);
      auto [xe, sc] = descend(coarse, x, share(initial.empty() ? 0.15 : 0.08));
      if (sc.value() < best_value) {
        best_value = sc.value();
        best_x = xe;
      }
    }
    descend(knots, knotsOf(coarse.schedule(best_x), 0.0), share(initial.empty() ? 0.4 : 0.25));
  }
  if (!initial.empty()) {
    // 2. The given plan's own pieces: it starts safe, and shrinking its turns
    //    keeps it safe while the cost falls.
    std::vector<double> banks;
    for (const auto& seg : initial) banks.push_back(seg.bank_start);
    descend(piecesOf(initial), banks, share(0.4));
    // 3. That result (or the plan) resampled onto knots.
    descend(knots, knotsOf(stepped.found ? stepped.schedule : initial, 0.0), share(0.5));
  }
  // 4. Aim at safe final-approach gates: random ones while nothing is safe,
  //    then restarts around the best schedule so far, alternately aimed at
  //    the gate nearest its hand-over.
  const std::vector<Gate> none;
  const std::vector<Gate>& gates = options.gates ? *options.gates : none;
  for (int round = 0; !outOfBudget() && (result.found || !gates.empty()); ++round) {
    if (!result.found) {
      const Gate& g = gates[rng() % gates.size()];
      descend(knots, std::vector<double>(n, 0.0), share(0.25), &g);
      continue;
    }
    const Gate* aim = nullptr;
    if (round % 2 && !gates.empty()) {
      Score s = score(search_sim, check, start, result.schedule);
      double best_d = 1e300;
      for (const Gate& g : gates) {
        double d = std::hypot(g.north - s.handover_north, g.east - s.handover_east) +
                   50.0 * std::abs(wrapPi(g.heading - s.handover_heading));
        if (d < best_d) {
          best_d = d;
          aim = &g;
        }
      }
    }
    descend(knots, knotsOf(result.schedule, degToRad(3.0)), share(0.5), aim);
  }
  // The cheapest candidate that passes the dense check, smooth ones first.
  auto verified = [&](SmoothResult& r, const std::vector<BankSchedule>& kept) {
    r.found = false;
    for (auto it = kept.rbegin(); it != kept.rend(); ++it) {
      VerifiedPlan p = verifyPlan(sim, check, start, *it);
      if (p.verified) {
        r.found = true;
        r.cost = p.cost;
        r.schedule = *it;
        return true;
      }
    }
    return false;
  };
  if (verified(result, smooth_candidates)) return result;
  stepped.evaluations = result.evaluations;
  stepped.smooth = false;
  verified(stepped, stepped_candidates);
  return stepped;
}

}  // namespace dzbrief
