#include "planner/smoother.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>

#include "core/units.h"
#include "planner/arc_starts.h"
#include "planner/verifier.h"

namespace dzbrief {

Parametrization knotsEvery(double spacing, size_t n) {
  Parametrization p;
  p.schedule = [spacing](const std::vector<double>& k) {
    BankSchedule s;
    for (size_t i = 0; i + 1 < k.size(); ++i) s.push_back({k[i], k[i + 1], spacing});
    s.push_back({k.back(), k.back(), 600.0});  // hold until the hand-over
    return s;
  };
  p.Q = Eigen::MatrixXd::Zero(n, n);
  for (size_t i = 0; i < n; ++i) p.times.push_back(i * spacing);
  for (size_t i = 0; i + 1 < n; ++i) {
    p.Q(i, i) += spacing / 3;
    p.Q(i + 1, i + 1) += spacing / 3;
    p.Q(i, i + 1) += spacing / 6;
    p.Q(i + 1, i) += spacing / 6;
  }
  return p;
}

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
  double end = 0;
  for (size_t i = 0; i < durations.size(); ++i) {
    p.Q(i, i) = durations[i];
    p.times.push_back(end += durations[i]);
  }
  p.smooth = false;
  return p;
}

std::vector<std::vector<double>> coarsePatterns(size_t n, double bank_rad) {
  std::vector<std::vector<double>> out;
  for (double first_turn : {0.0, 1.0, -1.0}) {
    std::vector<double> x(n, 0.0);
    for (size_t i = 0; i + 1 < n; ++i) x[i] = first_turn * bank_rad * (2 * i < n ? 1.0 : -1.0);
    out.push_back(x);
  }
  for (double side : {1.0, -1.0}) {
    std::vector<double> x(n, 0.0);
    for (size_t i = 0; i + 1 < n; ++i) x[i] = side * bank_rad / 2;
    out.push_back(x);
  }
  return out;
}

Eigen::VectorXd leastEffortStep(const Eigen::LDLT<Eigen::MatrixXd>& q_inverse, const Eigen::MatrixXd& rows,
                                const Eigen::VectorXd& x, const Eigen::VectorXd& miss) {
  return leastEffortStepKeepingClear(q_inverse, rows, x, miss, Eigen::MatrixXd(0, x.size()), Eigen::VectorXd(0));
}

Eigen::VectorXd leastEffortStepKeepingClear(const Eigen::LDLT<Eigen::MatrixXd>& q_inverse, const Eigen::MatrixXd& rows,
                                            const Eigen::VectorXd& x, const Eigen::VectorXd& miss,
                                            const Eigen::MatrixXd& keep, const Eigen::VectorXd& keep_miss) {
  std::vector<Eigen::Index> active(static_cast<size_t>(keep.rows()));
  std::iota(active.begin(), active.end(), Eigen::Index{0});
  for (;;) {
    const Eigen::Index m = rows.rows(), k = static_cast<Eigen::Index>(active.size());
    Eigen::MatrixXd R(m + k, x.size());
    Eigen::VectorXd b(m + k);
    R.topRows(m) = rows;
    b.head(m) = miss;
    for (Eigen::Index j = 0; j < k; ++j) {
      R.row(m + j) = keep.row(active[j]);
      b[m + j] = keep_miss[active[j]];
    }
    const Eigen::MatrixXd QiRt = q_inverse.solve(R.transpose());
    const Eigen::MatrixXd S = R * QiRt + Eigen::MatrixXd::Identity(m + k, m + k) * 1e-9;
    const Eigen::VectorXd lambda = S.ldlt().solve(b + R * x);
    Eigen::Index let_go = -1;
    for (Eigen::Index j = 0; j < k; ++j)
      if (lambda[m + j] < 0 && (let_go < 0 || lambda[m + j] < lambda[m + let_go])) let_go = j;
    if (let_go < 0) return QiRt * lambda;
    active.erase(active.begin() + let_go);
  }
}

StepSize::StepSize(const SmoothParams& p)
    : sigma_(degToRad(p.initial_sigma_deg)),
      max_(degToRad(p.max_sigma_deg)),
      min_(degToRad(p.min_sigma_deg)),
      grow_(p.sigma_grow),
      shrink_(p.sigma_shrink) {}

void StepSize::success() { sigma_ = std::min(sigma_ * grow_, max_); }
void StepSize::failure() { sigma_ = std::max(sigma_ * shrink_, min_); }

std::vector<double> smoothedKnots(const std::vector<double>& knots) {
  std::vector<double> out = knots;
  for (size_t i = 1; i + 1 < knots.size(); ++i) out[i] = (knots[i - 1] + 2 * knots[i] + knots[i + 1]) / 4;
  return out;
}

std::vector<VolumePass> passesNear(const FlightSimulator& sim, const ConstraintSet& constraints,
                                   const FlightState& start, const BankSchedule& schedule, double step_s,
                                   double margin_m, double pad_s) {
  std::vector<VolumePass> out;
  sim.fly(start, schedule, step_s, true, [&](const FlightSample& a, const FlightSample& b) {
    for (unsigned i : constraints.volumesNear({a.state.north, a.state.east, a.state.h},
                                              {b.state.north, b.state.east, b.state.h}, margin_m)) {
      const auto last = std::find_if(out.rbegin(), out.rend(), [&](const VolumePass& p) { return p.volume == i; });
      if (last != out.rend() && a.t - pad_s <= last->to_s)
        last->to_s = b.t + pad_s;
      else
        out.push_back({i, a.t - pad_s, b.t + pad_s});
    }
    return b.t < 3600.0;
  });
  std::sort(out.begin(), out.end(), [](const VolumePass& l, const VolumePass& r) {
    return l.volume != r.volume ? l.volume < r.volume : l.from_s < r.from_s;
  });
  return out;
}

const BankSchedule* newestVerified(const std::vector<BankSchedule>& kept,
                                   const std::function<bool(const BankSchedule&)>& passes) {
  for (auto it = kept.rbegin(); it != kept.rend(); ++it)
    if (passes(*it)) return &*it;
  return nullptr;
}

namespace {

struct Score {
  bool safe = false;
  double cost = 0.0;
  double penalty = 0.0;            ///< how badly it breaks the rules (0 when safe)
  double north = 0.0, east = 0.0;  ///< touchdown
  double handover_heading = 0.0, handover_north = 0.0, handover_east = 0.0;
  /// For each waypoint of a detour, the flight's point nearest it (x = east, y = north).
  std::vector<Point2> passes;
  /// For each watched pass, the flight's least clearance from its volume
  /// in that stretch (ConstraintSet::clearanceFrom).
  std::vector<double> clearances;
};

// Flies the whole schedule to touchdown, collecting the time spent breaking
// rules, the miss distance and the hand-over's heading error beyond the rule
// (`heading_weight` per degree against a metre of miss: the chunk that
// reaches the hand-over is short, and its time says nothing of how far off
// the heading is), so that unsafe candidates are graded too. With
// depth_weight > 0, also how deep inside no-fly volumes each rule-breaking
// chunk ends, at that weight per metre. With waypoints, also how far the
// flight passes from each (a metre as a metre of miss). With watched
// passes, also the flight's least clearance in each, up to watch_limit_m.
Score score(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start,
            const BankSchedule& schedule, double step_s, double heading_weight, double depth_weight,
            const std::vector<Point2>& waypoints = {}, const std::vector<VolumePass>& watched = {},
            double watch_limit_m = 0.0) {
  // Coarser than the verifier: the search only ranks candidates; the verifier decides.
  Score out;
  double bad_time = 0.0, bad_depth = 0.0, heading_excess = 0.0;
  std::vector<double> closest(waypoints.size(), std::numeric_limits<double>::infinity());
  out.passes.assign(waypoints.size(), Point2(0, 0));
  out.clearances.assign(watched.size(), watch_limit_m);
  FlightSample last;
  FlightEnd end = sim.fly(start, schedule, step_s, true, [&](const FlightSample& a, const FlightSample& b) {
    last = b;
    for (size_t i = 0; i < waypoints.size(); ++i) {
      const double d = std::hypot(b.state.north - waypoints[i].y(), b.state.east - waypoints[i].x());
      if (d < closest[i]) {
        closest[i] = d;
        out.passes[i] = Point2(b.state.east, b.state.north);
      }
    }
    for (size_t k = 0; k < watched.size(); ++k)
      if (b.t >= watched[k].from_s && a.t <= watched[k].to_s)
        out.clearances[k] = std::min(out.clearances[k], check.constraints().clearanceFrom(
                                                            watched[k].volume, {a.state.north, a.state.east, a.state.h},
                                                            {b.state.north, b.state.east, b.state.h}, watch_limit_m));
    if (b.final_approach && !a.final_approach) {
      heading_excess = check.handoverHeadingExcess(b);
      out.handover_heading = b.state.heading;
      out.handover_north = b.state.north;
      out.handover_east = b.state.east;
    }
    if (!check.ok(a, b)) {
      bad_time += std::max(b.t - a.t, 0.01);
      if (depth_weight > 0) bad_depth += check.constraints().volumeDepth({b.state.north, b.state.east, b.state.h});
    }
    return b.t < 3600.0;
  });
  double miss = end == FlightEnd::kTouchdown
                    ? check.constraints().touchdownMiss(last.state.north, last.state.east)
                    : 1e4;
  out.cost = last.state.cost;
  out.north = last.state.north;
  out.east = last.state.east;
  double waypoint_miss = 0.0;
  for (double d : closest) waypoint_miss += d;
  out.penalty =
      bad_time + (miss + heading_weight * radToDeg(heading_excess) + depth_weight * bad_depth + waypoint_miss) / 10.0;
  out.safe = bad_time == 0.0 && miss == 0.0 && end == FlightEnd::kTouchdown;
  return out;
}

}  // namespace

/// The smoother's state between rounds: the budget, the random stream, the
/// best schedule met and the round's improvements.
class Polisher::Impl {
 public:
  using Clock = std::chrono::steady_clock;
  /// A descent stops at this many evaluations (or when the budget ends).
  struct Stop {
    unsigned evals;
  };

  Impl(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start, const SmoothOptions& options)
      : sim_(sim),
        search_sim_(sim.canopy(), sim.wind(), sim.rules(), options.params.search_step_s),
        check_(check),
        start_(start),
        options_(options),
        p_(options.params),
        max_bank_(sim.canopy().maxBank() * 0.999),
        rng_(0x5EEDull * 1000003ull + options.seed),
        deadline_(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.time_s))),
        target_(check.constraints().landingTargetNear(0.0, 0.0)),
        long_target_(landLongTarget()) {
    horizon_ = straightGlideHorizon();
    // Knots up to the hand-over and a little beyond.
    n_ = static_cast<size_t>(std::ceil((horizon_ + 4 * p_.knot_spacing_s) / p_.knot_spacing_s)) + 1;
    knots_ = knotsEvery(p_.knot_spacing_s, n_);
    const double coarse_spacing = p_.coarse_spacing_factor * p_.knot_spacing_s;
    coarse_ = knotsEvery(coarse_spacing, static_cast<size_t>(std::ceil((horizon_ + coarse_spacing) / coarse_spacing)) + 1);
    patterns_ = coarsePatterns(static_cast<size_t>(coarse_.Q.rows()), degToRad(p_.coarse_turn_deg));
  }

  size_t structuredStarts() const { return patterns_.size(); }
  void fromStructuredStart(size_t k);
  size_t stuckStarts() const { return stuck_.size(); }
  std::optional<size_t> mostPromisingStuckStart() const;
  void fromStuckStart(size_t i);
  bool roundTheEnds();
  size_t arcStarts();
  bool fromArcStart(size_t i);
  /// A round from `knots` graded also by the hand-over's heading error and
  /// the depth in no-fly volumes, aimed to land long (see fromStuckStart).
  std::pair<std::vector<double>, Score> gradedRound(std::vector<double> knots);
  void from(const BankSchedule& initial);
  void fromSmooth(const BankSchedule& initial);
  bool restart();
  std::optional<double> bestCost() const { return best_.found ? std::optional<double>(best_.cost) : std::nullopt; }
  const std::vector<BankSchedule>& roundCandidates() const { return round_candidates_; }
  unsigned evaluations() const { return evaluations_; }
  bool outOfBudget() const {
    return evaluations_ >= options_.evaluations || (options_.time_s > 0 && Clock::now() >= deadline_);
  }

 private:
  /// Starts a round: its stop, and no improvements yet.
  void beginRound(bool keep_clear = false) {
    keeping_clear_ = keep_clear;
    watched_.clear();
    round_candidates_.clear();
    round_end_ = evaluations_ + options_.round_evaluations;
  }
  double value(const Score& s) const { return s.cost + p_.penalty_weight * s.penalty; }
  Score evaluate(const Parametrization& param, const std::vector<double>& x);
  /// The largest bank a parameter may take: the canopy's limit, or the
  /// site's low-turn limit where the flight is expected below its height
  /// (the height at a level glide's sink rate: turns sink faster, and the
  /// flight check still grades what this misses).
  double limitAt(const Parametrization& param, size_t i) const {
    const FinalApproachRules& r = sim_.rules();
    if (r.low_bank_height_m <= 0 || i >= param.times.size()) return max_bank_;
    const double h = start_.h - param.times[i] * sim_.canopy().sinkRate(0.0);
    return std::min(max_bank_, r.bankLimitAt(h) * 0.97);
  }
  void clampAll(const Parametrization& param, std::vector<double>& x) const {
    for (size_t i = 0; i < x.size(); ++i) {
      const double limit = limitAt(param, i);
      x[i] = std::clamp(x[i], -limit, limit);
    }
  }
  /// A stop after a fraction f of the round's flights, counted from now.
  Stop share(double f) const;
  /// One local descent from x, until the budget, `stop`, or too many rounds
  /// without progress. Without a gate the step aims the hand-over heading at
  /// the final heading and the touchdown at the landing target (or, once
  /// safe, anywhere in the landing area); with a gate, the hand-over at it.
  std::pair<std::vector<double>, Score> descend(const Parametrization& param, std::vector<double> x, Stop stop,
                                                const Gate* gate = nullptr);
  /// d(touchdown or hand-over north, east; hand-over heading)/d(parameter), by finite differences.
  Eigen::MatrixXd sensitivities(const Parametrization& param, const std::vector<double>& x, const Score& current,
                                const Gate* gate);
  /// The Gauss-Newton goal for the parameters (see descend).
  Eigen::VectorXd gaussNewtonGoal(const Eigen::LDLT<Eigen::MatrixXd>& q_inverse, const Eigen::MatrixXd& G,
                                  const std::vector<double>& x, const Score& current, const Gate* gate) const;
  /// Backtracks along x -> goal until a better point; whether one was found.
  bool lineSearch(const Parametrization& param, std::vector<double>& x, Score& current, const Eigen::VectorXd& goal);
  /// Random local moves, (1+1) evolution strategy.
  void randomMoves(const Parametrization& param, std::vector<double>& x, Score& current, int moves, StepSize& step);
  bool better(const Score& candidate, const Score& current) const {
    return current.safe ? (candidate.safe && candidate.cost < current.cost) : value(candidate) < value(current);
  }

  /// The fine knots' values for a schedule, each with `noise` rad of noise.
  std::vector<double> knotsOf(const BankSchedule& s, double noise);
  /// Seconds of a straight glide from the start to the hand-over.
  double straightGlideHorizon() const;
  /// The point stuck_aim_inset_m inside the landing area's far edge, along
  /// the final heading from the target.
  Point2 landLongTarget() const;
  const Gate* gateNearestHandover(const BankSchedule& s) const;

  const FlightSimulator& sim_;
  const FlightSimulator search_sim_;  ///< coarser: the search only ranks candidates; the verifier decides
  const FlightCheck& check_;
  const FlightState start_;
  const SmoothOptions& options_;
  const SmoothParams& p_;
  const double max_bank_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  const Clock::time_point deadline_;
  const Point2 target_;
  const Point2 long_target_;  ///< a stuck start's aim (SmoothParams::stuck_aim_inset_m)
  /// The cheapest safe schedule met (scored coarsely; the verifier decides).
  struct {
    bool found = false;
    BankSchedule schedule;
    double cost = 0.0;
  } best_;
  /// A stuck start's round (fromStuckStart): the score's weights of the
  /// hand-over heading error and the depth in no-fly volumes, and the aim.
  /// None in other rounds.
  struct {
    double heading = 0.0, depth = 0.0;
    bool land_long = false;  ///< an unsafe flight's touchdown aimed at long_target_
  } grading_;
  /// Where each structured start that ended unsafe stopped, on the fine
  /// knots, and its score there; updated by its later rounds.
  struct StuckStart {
    std::vector<double> knots;
    Score score;
    std::vector<double> first_knots;  ///< where its structured round ended (roundTheEnds starts there)
    double first_cost = 0.0;
  };
  std::vector<StuckStart> stuck_;
  /// A way round the no-fly volumes a stuck start crossed: from where it
  /// stood then, a flight steered past each waypoint (fromDetour).
  struct Detour {
    size_t stuck = 0;  ///< the stuck start it is for
    std::vector<double> knots;
    std::vector<Point2> waypoints;            ///< x = east, y = north
    std::vector<const SiteFeature*> around;   ///< the volume each waypoint leads round
    double reach_m = 0.0;                     ///< the newest waypoint's corner from the crossing
    bool flown = false;
    bool to_ends = false;  ///< round the ends of what it crosses (roundTheEnds), not past the nearest corner
  };
  std::vector<Detour> detours_;
  /// The waypoints of the round under way: a detour's, else none.
  std::vector<Point2> waypoints_;
  /// Where the descent's current flight passes near no-fly volumes (watchVolumesNear).
  std::vector<VolumePass> watched_;
  bool keeping_clear_ = false;  ///< whether the round under way keeps clear (beginRound)
  /// Sets watched_ from x's flight; whether it changed (then scores from
  /// before lack the new passes' clearances).
  bool watchVolumesNear(const Parametrization& param, const std::vector<double>& x);
  /// Adds, for the flight of `knots` (stuck start `stuck`'s), a detour each
  /// way round the first no-fly volume it crosses, after `earlier`'s
  /// waypoints (if any): past its corner nearest the crossing, or with
  /// `to_ends` past the one furthest across it.
  void addDetours(size_t stuck, const std::vector<double>& knots, const Detour* earlier, bool to_ends);
  /// The next detour for stuck start i: one that goes on from another first,
  /// then the nearest corner. None when it has none left.
  std::optional<size_t> nextDetour(size_t i) const;
  void fromDetour(size_t j);
  /// The arc starts (found at the first call of arcStarts) and their random stream.
  std::optional<std::vector<ArcStart>> arc_starts_;
  std::mt19937_64 arcs_rng_;
  std::normal_distribution<double> arcs_normal_{0.0, 1.0};
  /// roundTheEnds' state: whether its detours were added, its random
  /// stream, the detours that ended nearly safe, and the cheapest safe plan
  /// they found with the rounds it has had.
  bool ends_added_ = false;
  std::mt19937_64 ends_rng_;
  std::normal_distribution<double> ends_normal_{0.0, 1.0};
  std::vector<std::vector<double>> ends_to_repair_;
  struct {
    bool found = false;
    std::vector<double> knots;
    double cost = 0.0;
    int rounds = 0;
    bool stalled = false;
  } other_way_;
  void offerOtherWay(const std::vector<double>& knots, const Score& end) {
    if (end.safe && (!other_way_.found || end.cost < other_way_.cost)) other_way_ = {true, knots, end.cost, 0, false};
  }
  void roundOtherWay();
  unsigned evaluations_ = 0;
  unsigned round_end_ = 0;  ///< the round stops at this many evaluations
  unsigned restarts_ = 0;
  std::vector<BankSchedule> round_candidates_;  ///< the round's improvements on best_, oldest first
  double horizon_ = 0.0;  ///< seconds of a straight glide to the hand-over, which the knots cover
  size_t n_ = 0;          ///< fine knots
  Parametrization knots_, coarse_;
  std::vector<std::vector<double>> patterns_;  ///< the structured starts, on coarse_
};

Score Polisher::Impl::evaluate(const Parametrization& param, const std::vector<double>& x) {
  ++evaluations_;
  BankSchedule s = param.schedule(x);
  Score sc = score(search_sim_, check_, start_, s, p_.search_step_s, grading_.heading, grading_.depth, waypoints_,
                   watched_, p_.watch_measure_m);
  if (sc.safe && (!best_.found || sc.cost < best_.cost)) {
    best_.found = true;
    best_.cost = sc.cost;
    if (round_candidates_.size() == p_.candidates_kept) round_candidates_.erase(round_candidates_.begin());
    round_candidates_.push_back(s);
    best_.schedule = std::move(s);
  }
  return sc;
}

Polisher::Impl::Stop Polisher::Impl::share(double f) const {
  const unsigned left = round_end_ > evaluations_ ? round_end_ - evaluations_ : 0;
  return Stop{evaluations_ + static_cast<unsigned>(f * left)};
}

Eigen::MatrixXd Polisher::Impl::sensitivities(const Parametrization& param, const std::vector<double>& x,
                                              const Score& current, const Gate* gate) {
  const size_t n = x.size();
  const size_t w0 = 3 + 2 * waypoints_.size();  // the watched volumes' rows follow the waypoints'
  Eigen::MatrixXd G(w0 + watched_.size(), n);
  const double h = degToRad(p_.gradient_step_deg);
  std::vector<double> trial;
  for (size_t i = 0; i < n && !outOfBudget(); ++i) {
    trial = x;
    trial[i] += trial[i] + h > max_bank_ ? -h : h;
    const Score s = evaluate(param, trial);
    const double dx = trial[i] - x[i];
    G(0, i) = gate ? (s.handover_north - current.handover_north) / dx : (s.north - current.north) / dx;
    G(1, i) = gate ? (s.handover_east - current.handover_east) / dx : (s.east - current.east) / dx;
    G(2, i) = wrapPi(s.handover_heading - current.handover_heading) / dx;
    for (size_t w = 0; w < waypoints_.size(); ++w) {
      G(3 + 2 * w, i) = (s.passes[w].y() - current.passes[w].y()) / dx;
      G(4 + 2 * w, i) = (s.passes[w].x() - current.passes[w].x()) / dx;
    }
    for (size_t k = 0; k < watched_.size(); ++k) G(w0 + k, i) = (s.clearances[k] - current.clearances[k]) / dx;
  }
  return G;
}

Eigen::VectorXd Polisher::Impl::gaussNewtonGoal(const Eigen::LDLT<Eigen::MatrixXd>& q_inverse, const Eigen::MatrixXd& G,
                                                const std::vector<double>& x, const Score& current, const Gate* gate) const {
  const Eigen::VectorXd xc = Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
  // The watched volumes' rows, each kept keep_clear_m clear; not those the
  // knots cannot move, nor those the flight is beyond the limit from.
  const Eigen::Index w0 = static_cast<Eigen::Index>(3 + 2 * waypoints_.size());
  std::vector<Eigen::Index> kept;
  for (size_t k = 0; k < watched_.size(); ++k)
    if (current.clearances[k] < p_.watch_margin_m &&
        G.row(w0 + static_cast<Eigen::Index>(k)).norm() >= p_.min_keep_sensitivity)
      kept.push_back(static_cast<Eigen::Index>(k));
  Eigen::MatrixXd keep(static_cast<Eigen::Index>(kept.size()), G.cols());
  Eigen::VectorXd keep_miss(keep.rows());
  for (size_t j = 0; j < kept.size(); ++j) {
    keep.row(static_cast<Eigen::Index>(j)) = G.row(w0 + kept[j]);
    keep_miss[static_cast<Eigen::Index>(j)] = p_.keep_clear_m - current.clearances[static_cast<size_t>(kept[j])];
  }
  auto step = [&](const Eigen::MatrixXd& rows, const Eigen::VectorXd& miss) {
    return leastEffortStepKeepingClear(q_inverse, rows, xc, miss, keep, keep_miss);
  };
  if (gate)
    return step(G.topRows(3), Eigen::Vector3d(gate->north - current.handover_north, gate->east - current.handover_east,
                                              wrapPi(gate->heading - current.handover_heading)));
  const double heading_miss = wrapPi(sim_.finalHeading() - current.handover_heading);
  if (!waypoints_.empty()) {  // a detour: the touchdown on the target and the heading held, past every waypoint
    Eigen::VectorXd miss(w0);
    miss.head(3) << target_.y() - current.north, target_.x() - current.east, heading_miss;
    for (size_t w = 0; w < waypoints_.size(); ++w) {
      miss[3 + 2 * w] = waypoints_[w].y() - current.passes[w].y();
      miss[4 + 2 * w] = waypoints_[w].x() - current.passes[w].x();
    }
    return step(G.topRows(w0), miss);
  }
  Point2 aim = grading_.land_long && !current.safe ? long_target_ : target_;
  if (current.safe) {
    // A free touchdown: only the heading is held, unless the predicted
    // touchdown leaves the landing area; then aim at its nearest point inside.
    Eigen::VectorXd goal = step(G.row(2), Eigen::VectorXd::Constant(1, heading_miss));
    const Eigen::Vector2d td = Eigen::Vector2d(current.north, current.east) + G.topRows(2) * (goal - xc);
    aim = check_.constraints().nearestPointInLandingArea(td[0], td[1],
                                                         p_.aim_margin_m + check_.constraints().touchdownMargin() +
                                                             check_.constraints().clearance());
    if (aim.y() == td[0] && aim.x() == td[1]) return goal;  // returned unchanged when well inside
  }
  return step(G.topRows(3), Eigen::Vector3d(aim.y() - current.north, aim.x() - current.east, heading_miss));
}

bool Polisher::Impl::watchVolumesNear(const Parametrization& param, const std::vector<double>& x) {
  if (check_.constraints().volumeCount() == 0) return false;  // nothing to keep clear of (the paper sample)
  ++evaluations_;  // a flight like any other
  std::vector<VolumePass> near = passesNear(search_sim_, check_.constraints(), start_, param.schedule(x),
                                            p_.search_step_s, p_.watch_margin_m, p_.watch_pad_s);
  if (near == watched_) return false;
  watched_ = std::move(near);
  return true;
}

bool Polisher::Impl::lineSearch(const Parametrization& param, std::vector<double>& x, Score& current,
                                const Eigen::VectorXd& goal) {
  std::vector<double> trial(x.size());
  for (double alpha = 1.0; alpha > p_.min_backtrack && !outOfBudget(); alpha *= 0.5) {
    for (size_t i = 0; i < x.size(); ++i) trial[i] = x[i] + alpha * (goal[i] - x[i]);
    clampAll(param, trial);
    const Score s = evaluate(param, trial);
    if (better(s, current)) {
      x = trial;
      current = s;
      return true;
    }
  }
  return false;
}

void Polisher::Impl::randomMoves(const Parametrization& param, std::vector<double>& x, Score& current, int moves,
                                 StepSize& step) {
  const size_t n = x.size();
  std::vector<double> trial;
  for (int m = 0; m < moves && !outOfBudget(); ++m) {
    trial = x;
    if (rng_() % 4 == 0) {  // every knot, or a run of up to 9 neighbours
      for (double& v : trial) v += step.sigma() * normal_(rng_);
    } else {
      const size_t centre = rng_() % n, width = 1 + rng_() % 4;
      for (size_t i = centre >= width ? centre - width : 0; i < std::min(n, centre + width + 1); ++i)
        trial[i] += step.sigma() * normal_(rng_);
    }
    clampAll(param, trial);
    const Score s = evaluate(param, trial);
    if (better(s, current)) {
      x.swap(trial);
      current = s;
      step.success();
    } else {
      step.failure();
    }
  }
}

std::pair<std::vector<double>, Score> Polisher::Impl::descend(const Parametrization& param, std::vector<double> x,
                                                              Stop stop, const Gate* gate) {
  const size_t n = x.size();
  const Eigen::LDLT<Eigen::MatrixXd> q_inverse(param.Q + Eigen::MatrixXd::Identity(n, n) * 1e-6);
  clampAll(param, x);  // a start (a coarse pattern, a plan) may bank more than a low-turn limit allows
  Score current = evaluate(param, x);
  StepSize step(p_);
  for (int stalls = 0; stalls < p_.stalls_allowed && !outOfBudget() && evaluations_ < stop.evals;) {
    if (keeping_clear_ && watchVolumesNear(param, x)) current = evaluate(param, x);
    const double before = value(current);
    const Eigen::MatrixXd G = sensitivities(param, x, current, gate);
    if (outOfBudget()) break;
    const bool moved = lineSearch(param, x, current, gaussNewtonGoal(q_inverse, G, x, current, gate));
    randomMoves(param, x, current, moved ? p_.moves_after_step : p_.moves_without_step, step);
    stalls = value(current) < before - 1e-4 ? 0 : stalls + 1;
  }
  return {x, current};
}

std::vector<double> Polisher::Impl::knotsOf(const BankSchedule& s, double noise) {
  std::vector<double> k(n_);
  for (size_t i = 0; i < n_; ++i) {  // a draw for every knot, noise or not: the stream stays the same
    const double limit = limitAt(knots_, i);
    k[i] = std::clamp(bankAt(s, i * p_.knot_spacing_s) + noise * normal_(rng_), -limit, limit);
  }
  return k;
}

Point2 Polisher::Impl::landLongTarget() const {
  // Along the final heading from the target to the edge of its landing
  // area, then back by the inset. (A march in 1 m steps, once per plan:
  // simpler than cutting the ray with every edge of the outline and its
  // holes, and finer than the aim needs.)
  const ConstraintSet& c = check_.constraints();
  const SiteFeature* area = nullptr;
  for (const SiteFeature* f : c.landingAreas())
    if (f->drawn.contains(target_.y(), target_.x())) area = f;
  if (!area) return target_;  // a centroid outside its own (concave) area
  const double dn = std::cos(sim_.finalHeading()), de = std::sin(sim_.finalHeading());
  double inside_m = 0.0;
  for (double d = 1.0; d < 1e4 && area->drawn.contains(target_.y() + d * dn, target_.x() + d * de); d += 1.0)
    inside_m = d;
  const double along =
      std::max(0.0, inside_m - (p_.aim_margin_m + p_.stuck_aim_inset_m + c.touchdownMargin() + c.clearance()));
  return Point2(target_.x() + along * de, target_.y() + along * dn);
}

double Polisher::Impl::straightGlideHorizon() const {
  // A straight glide is the slowest descent: banked flight sinks faster.
  return std::max((start_.h - sim_.rules().handover_m) / sim_.canopy().sinkRate(0.0), 0.0);
}

void Polisher::Impl::fromStructuredStart(size_t k) {
  beginRound();
  auto [x, sc] = descend(coarse_, patterns_.at(k), share(0.4));
  auto [fine, fine_score] = descend(knots_, knotsOf(coarse_.schedule(x), 0.0), share(1.0));
  if (!fine_score.safe) {
    addDetours(stuck_.size(), fine, nullptr, false);
    stuck_.push_back({fine, fine_score, fine, fine_score.cost});
  }
}

void Polisher::Impl::fromStuckStart(size_t i) {
  // The flat grading's plateaus: inside a no-fly volume the time spent there
  // is flat under small moves (a track across a strip spends as long in it
  // wherever it crosses), and the chunk that reaches the hand-over is short
  // whatever the heading error. This round grades how deep and how far off
  // too. Only a stuck start gets it, after every start has had its first
  // round, so that the first rounds are what they would be without it.
  // Grading depth does not help across a long strip (a runway): its depth
  // is as flat along it as the time inside. There a detour past the strip's
  // nearest corner does, and it comes first.
  if (const std::optional<size_t> j = nextDetour(i)) {
    fromDetour(*j);
    return;
  }
  auto [knots, end] = gradedRound(stuck_.at(i).knots);
  stuck_[i].knots = std::move(knots);
  stuck_[i].score = end;
}

std::pair<std::vector<double>, Score> Polisher::Impl::gradedRound(std::vector<double> knots) {
  beginRound();
  grading_ = {p_.handover_heading_weight, p_.depth_weight, true};
  auto out = descend(knots_, std::move(knots), share(1.0));
  grading_ = {};
  return out;
}

void Polisher::Impl::addDetours(size_t stuck, const std::vector<double>& knots, const Detour* earlier,
                                bool to_ends) {
  if (earlier && earlier->waypoints.size() >= p_.detour_max_waypoints) return;
  // The first no-fly volume the flight crosses, where it enters and leaves.
  const SiteFeature* crossed = nullptr;
  Point2 entry, exit;
  double entry_t = 0.0;
  bool left = false;
  auto visit = [&](const FlightSample& a, const FlightSample& b) {
    const SiteFeature* f = check_.constraints().volumeHit({a.state.north, a.state.east, a.state.h},
                                                          {b.state.north, b.state.east, b.state.h});
    if (!crossed && f) {
      crossed = f;
      entry = Point2(a.state.east, a.state.north);
      entry_t = a.t;
    } else if (crossed && f != crossed) {
      exit = Point2(b.state.east, b.state.north);
      left = true;
      return false;
    }
    return true;
  };
  search_sim_.fly(start_, knots_.schedule(knots), p_.search_step_s, true, visit);
  if (!crossed || !left || entry_t < p_.detour_min_lead_s) return;
  if (earlier && std::find(earlier->around.begin(), earlier->around.end(), crossed) != earlier->around.end()) return;
  const Point2 mid((entry.x() + exit.x()) / 2, (entry.y() + exit.y()) / 2);
  const double dx = exit.x() - entry.x(), dy = exit.y() - entry.y();
  const Point2 centre = crossed->area.centroid();
  // Each side of the crossing: the volume's corner nearest the crossing on
  // that side (within detour_reach_m), or the one furthest across it,
  // pushed out from the volume's centroid.
  for (const double side : {1.0, -1.0}) {
    double nearest = to_ends ? 0.0 : p_.detour_reach_m;  // to_ends: less is further across
    std::optional<Point2> waypoint;
    for (const PolygonWithHoles2& part : crossed->area.parts())
      for (auto v = part.outer_boundary().vertices_begin(); v != part.outer_boundary().vertices_end(); ++v) {
        const double vx = CGAL::to_double(v->x()), vy = CGAL::to_double(v->y());
        const double across = side * (dx * (vy - mid.y()) - dy * (vx - mid.x()));
        if (across <= 0) continue;
        const double d = to_ends ? -across : std::hypot(vx - mid.x(), vy - mid.y());
        if (d >= nearest) continue;
        nearest = d;
        const double ox = vx - CGAL::to_double(centre.x()), oy = vy - CGAL::to_double(centre.y());
        const double out = std::max(std::hypot(ox, oy), 1e-9);
        waypoint = Point2(vx + p_.detour_push_m * ox / out, vy + p_.detour_push_m * oy / out);
      }
    if (!waypoint) continue;
    Detour d{stuck, knots, earlier ? earlier->waypoints : std::vector<Point2>{},
             earlier ? earlier->around : std::vector<const SiteFeature*>{}, nearest, false, to_ends};
    d.waypoints.push_back(*waypoint);
    d.around.push_back(crossed);
    detours_.push_back(std::move(d));
  }
}

std::optional<size_t> Polisher::Impl::nextDetour(size_t i) const {
  std::optional<size_t> pick;
  for (size_t j = 0; j < detours_.size(); ++j) {
    const Detour& d = detours_[j];
    if (d.flown || d.stuck != i || d.to_ends) continue;
    if (!pick) {
      pick = j;
      continue;
    }
    const Detour& p = detours_[*pick];
    if (d.waypoints.size() > p.waypoints.size() || (d.waypoints.size() == p.waypoints.size() && d.reach_m < p.reach_m))
      pick = j;
  }
  return pick;
}

void Polisher::Impl::fromDetour(size_t j) {
  // Half the round steered past the waypoints, then a free descent from
  // there. Where it still crosses a volume (the next runway of a pair),
  // a detour round that one too goes on from it.
  beginRound();
  detours_.at(j).flown = true;
  waypoints_ = detours_[j].waypoints;
  std::vector<double> steered = descend(knots_, detours_[j].knots, share(0.5)).first;
  waypoints_.clear();
  auto [knots, end] = descend(knots_, std::move(steered), share(1.0));
  const Detour earlier = detours_[j];  // a copy: addDetours grows detours_
  if (earlier.to_ends) {
    offerOtherWay(knots, end);
    if (!end.safe && end.penalty < p_.repair_penalty) ends_to_repair_.push_back(knots);
  }
  if (end.safe) return;  // the stuck start keeps its place, for its other ways round
  addDetours(earlier.stuck, knots, &earlier, earlier.to_ends);
  if (earlier.to_ends) return;  // the stuck start stays where its own rounds left it
  stuck_[earlier.stuck].knots = std::move(knots);
  stuck_[earlier.stuck].score = end;
}

size_t Polisher::Impl::arcStarts() {
  if (!arc_starts_) {
    // Only where every gate is more than 90 deg off the final heading (found
    // by findGates' second sweep): there the other rounds' descents aim the
    // hand-over at the final heading, from which no final leaves. Elsewhere
    // they never paid (Elsinore's 16 brief conditions: the same plans, and
    // the brief 15% slower).
    const bool every_gate_far_off =
        options_.gates && std::all_of(options_.gates->begin(), options_.gates->end(), [&](const Gate& g) {
          return std::abs(wrapPi(g.heading - sim_.finalHeading())) > kPi / 2 + 1e-9;
        });
    arc_starts_ = every_gate_far_off ? arcStartsToGates(sim_, start_, *options_.gates, p_.arc_starts)
                                     : std::vector<ArcStart>{};
    arcs_rng_.seed(0xA2C5ull * 1000003ull + options_.seed);
  }
  return arc_starts_->size();
}

bool Polisher::Impl::fromArcStart(size_t i) {
  const ArcStart& a = arc_starts_->at(i);
  if (best_.found && a.expected_cost >= best_.cost) return false;  // about the least it could give
  std::swap(rng_, arcs_rng_);
  std::swap(normal_, arcs_normal_);
  beginRound();
  auto [knots, end] = descend(knots_, knotsOf(a.schedule, 0.0), share(1.0), &a.gate);
  if (!end.safe) gradedRound(std::move(knots));
  std::swap(rng_, arcs_rng_);
  std::swap(normal_, arcs_normal_);
  return true;
}

bool Polisher::Impl::roundTheEnds() {
  if (!ends_added_) {
    ends_added_ = true;
    ends_rng_.seed(0xE4D5ull * 1000003ull + options_.seed);
    for (size_t i = 0; i < stuck_.size(); ++i)
      if (!best_.found || stuck_[i].first_cost < p_.promising_cost_fraction * best_.cost)
        addDetours(i, stuck_[i].first_knots, nullptr, true);
  }
  // A detour that goes on from another first, so that it meets the next volume where the last left it.
  std::optional<size_t> detour;
  for (size_t j = 0; j < detours_.size(); ++j)
    if (detours_[j].to_ends && !detours_[j].flown &&
        (!detour || detours_[j].waypoints.size() > detours_[*detour].waypoints.size()))
      detour = j;
  const bool other_way_rounds = other_way_.found && !other_way_.stalled &&
                                other_way_.rounds < p_.other_way_rounds &&
                                other_way_.cost < p_.other_way_cost_fraction * best_.cost;
  if (!detour && ends_to_repair_.empty() && !other_way_rounds) return false;
  std::swap(rng_, ends_rng_);
  std::swap(normal_, ends_normal_);
  if (detour) {
    fromDetour(*detour);
  } else if (!ends_to_repair_.empty()) {
    auto [knots, end] = gradedRound(std::move(ends_to_repair_.back()));
    ends_to_repair_.pop_back();
    offerOtherWay(knots, end);
  } else {
    roundOtherWay();
  }
  std::swap(rng_, ends_rng_);
  std::swap(normal_, ends_normal_);
  return true;
}

void Polisher::Impl::roundOtherWay() {
  // From where its last round ended, without noise: noise knocks a plan
  // that threads between a strip's end and the next volume off its way
  // round (Elsinore 180 deg/10 kt: every restart around 0.650 ended unsafe).
  beginRound(true);
  ++other_way_.rounds;
  auto [knots, end] = descend(knots_, other_way_.knots, share(1.0));
  other_way_.stalled = !(end.safe && end.cost < (1.0 - p_.other_way_min_gain) * other_way_.cost);
  if (end.safe && end.cost < other_way_.cost) {
    other_way_.knots = std::move(knots);
    other_way_.cost = end.cost;
  }
}

std::optional<size_t> Polisher::Impl::mostPromisingStuckStart() const {
  // A stuck round is cut off by its share of flights more often than by a
  // stall: one that ends cheap and nearly safe is worth going on with.
  std::optional<size_t> pick;
  for (size_t i = 0; i < stuck_.size(); ++i) {
    const Score& s = stuck_[i].score;
    if (s.safe || (best_.found && s.cost >= p_.promising_cost_fraction * best_.cost)) continue;
    if (!pick || s.penalty < stuck_[*pick].score.penalty) pick = i;
  }
  return pick;
}

void Polisher::Impl::from(const BankSchedule& initial) {
  // The given plan's own pieces: it starts safe, and shrinking its turns keeps
  // it safe while the cost falls; then that result on knots.
  beginRound(true);
  std::vector<double> banks;
  for (const auto& seg : initial) banks.push_back(seg.bank_start);
  const Parametrization pieces = piecesOf(initial);
  auto [x, sc] = descend(pieces, banks, share(0.4));
  descend(knots_, knotsOf(pieces.schedule(x), 0.0), share(1.0));
}

void Polisher::Impl::fromSmooth(const BankSchedule& initial) {
  beginRound(true);
  auto [knots, end] = descend(knots_, knotsOf(initial, 0.0), share(1.0));
  if (!end.safe) gradedRound(std::move(knots));
}

const Gate* Polisher::Impl::gateNearestHandover(const BankSchedule& s) const {
  const Score sc = score(search_sim_, check_, start_, s, p_.search_step_s, 0.0, 0.0);
  const Gate* aim = nullptr;
  double best_d = 1e300;
  for (const Gate& g : *options_.gates) {
    const double d = std::hypot(g.north - sc.handover_north, g.east - sc.handover_east) +
                     50.0 * std::abs(wrapPi(g.heading - sc.handover_heading));
    if (d < best_d) {
      best_d = d;
      aim = &g;
    }
  }
  return aim;
}

bool Polisher::Impl::restart() {
  // A random gate while nothing is safe; then around the best schedule so
  // far, in turn with noise and smoothed (smoothedKnots), the smoothed
  // rounds aimed at the gate nearest its hand-over.
  const std::vector<Gate> none;
  const std::vector<Gate>& gates = options_.gates ? *options_.gates : none;
  const unsigned round = restarts_++;
  if (!best_.found) {
    beginRound();
    if (gates.empty()) return false;
    const Gate& g = gates[rng_() % gates.size()];
    return descend(knots_, std::vector<double>(n_, 0.0), share(1.0), &g).second.safe;
  }
  beginRound(true);
  const bool smoothed = round % 2;
  const Gate* aim = smoothed && !gates.empty() ? gateNearestHandover(best_.schedule) : nullptr;
  std::vector<double> knots = knotsOf(best_.schedule, smoothed ? 0.0 : degToRad(p_.restart_noise_deg));
  if (smoothed) knots = smoothedKnots(knots);
  return descend(knots_, std::move(knots), share(1.0), aim).second.safe;
}
Polisher::Polisher(const FlightSimulator& sim, const FlightCheck& check, const FlightState& start,
                   const SmoothOptions& options)
    : impl_(std::make_unique<Impl>(sim, check, start, options)) {}
Polisher::~Polisher() = default;
size_t Polisher::structuredStarts() const { return impl_->structuredStarts(); }
void Polisher::fromStructuredStart(size_t k) { impl_->fromStructuredStart(k); }
size_t Polisher::stuckStarts() const { return impl_->stuckStarts(); }
std::optional<size_t> Polisher::mostPromisingStuckStart() const { return impl_->mostPromisingStuckStart(); }
void Polisher::fromStuckStart(size_t i) { impl_->fromStuckStart(i); }
bool Polisher::roundTheEnds() { return impl_->roundTheEnds(); }
size_t Polisher::arcStarts() { return impl_->arcStarts(); }
bool Polisher::fromArcStart(size_t i) { return impl_->fromArcStart(i); }
void Polisher::from(const BankSchedule& schedule) { impl_->from(schedule); }
void Polisher::fromSmooth(const BankSchedule& schedule) { impl_->fromSmooth(schedule); }
std::optional<double> Polisher::bestCost() const { return impl_->bestCost(); }
bool Polisher::restart() { return impl_->restart(); }
const std::vector<BankSchedule>& Polisher::roundCandidates() const { return impl_->roundCandidates(); }
bool Polisher::outOfBudget() const { return impl_->outOfBudget(); }
unsigned Polisher::evaluations() const { return impl_->evaluations(); }

}  // namespace dzbrief
