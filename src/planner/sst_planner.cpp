#include "planner/sst_planner.h"

#include <ompl/base/Goal.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

#include <chrono>
#include <cmath>

#include "core/units.h"
#include "planner/grid_nearest_neighbors.h"

namespace dzbrief {

namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;

// State layout: position, heading, running cost, a flag the propagator
// raises when the motion that produced the state broke a rule, and the time
// since the opening (separation from other canopies depends on it; nothing
// else does).
enum StateIndex { kNorth, kEast, kH, kHeading, kCost, kViolation, kTime, kDimensions };

double* values(ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }
const double* values(const ob::State* s) { return s->as<ob::RealVectorStateSpace::StateType>()->values; }

FlightState toFlight(const ob::State* s) {
  const double* v = values(s);
  return {v[kNorth], v[kEast], v[kH], v[kHeading], v[kCost]};
}

void fromFlight(const FlightState& f, bool violation, ob::State* s, double t = 0.0) {
  double* v = values(s);
  v[kTime] = t;
  v[kNorth] = f.north;
  v[kEast] = f.east;
  v[kH] = f.h;
  v[kHeading] = f.heading;
  v[kCost] = f.cost;
  v[kViolation] = violation ? 1.0 : 0.0;
}

// Seeds derived from the user's seed, one per random stream.
std::uint_fast32_t streamSeed(unsigned seed, unsigned stream) {
  std::uint64_t x = (static_cast<std::uint64_t>(seed) << 8) + stream + 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return static_cast<std::uint_fast32_t>((x ^ (x >> 31)) & 0x7FFFFFFF) | 1u;
}

// Samples positions uniformly in the workspace below the opening height.
class FlightStateSampler : public ob::StateSampler {
 public:
  FlightStateSampler(const ob::StateSpace* space, const Workspace& ws, double top, unsigned seed)
      : StateSampler(space), ws_(ws), top_(top) {
    rng_.setLocalSeed(streamSeed(seed, 1));
  }
  void sampleUniform(ob::State* state) override {
    FlightState f;
    f.north = rng_.uniformReal(ws_.north_min, ws_.north_max);
    f.east = rng_.uniformReal(ws_.east_min, ws_.east_max);
    f.h = rng_.uniformReal(0.0, top_);
    f.heading = rng_.uniformReal(-kPi, kPi);
    fromFlight(f, false, state);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    FlightState f = toFlight(near);
    f.north += rng_.uniformReal(-distance, distance);
    f.east += rng_.uniformReal(-distance, distance);
    f.h += rng_.uniformReal(-distance, distance);
    fromFlight(f, false, state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    FlightState f = toFlight(mean);
    f.north += rng_.gaussian(0.0, stddev);
    f.east += rng_.gaussian(0.0, stddev);
    f.h += rng_.gaussian(0.0, stddev);
    fromFlight(f, false, state);
  }

 private:
  Workspace ws_;
  double top_;
};

// Distance on (north, east, h) only: the paper's nearest-neighbour adaptation.
class FlightStateSpace : public ob::RealVectorStateSpace {
 public:
  FlightStateSpace(const Workspace& ws, double top, unsigned seed)
      : RealVectorStateSpace(kDimensions), ws_(ws), top_(top), seed_(seed) {
    ob::RealVectorBounds b(kDimensions);
    b.setLow(kNorth, ws.north_min);
    b.setHigh(kNorth, ws.north_max);
    b.setLow(kEast, ws.east_min);
    b.setHigh(kEast, ws.east_max);
    b.setLow(kH, 0.0);
    b.setHigh(kH, ws.ceiling_m);
    b.setLow(kHeading, -kPi);
    b.setHigh(kHeading, kPi);
    b.setLow(kCost, 0.0);
    b.setHigh(kCost, 1e9);
    b.setLow(kViolation, 0.0);
    b.setHigh(kViolation, 1.0);
    b.setLow(kTime, 0.0);
    b.setHigh(kTime, 1e6);
    setBounds(b);
  }
  double distance(const ob::State* a, const ob::State* b) const override {
    const double* u = values(a);
    const double* v = values(b);
    return std::sqrt((u[0] - v[0]) * (u[0] - v[0]) + (u[1] - v[1]) * (u[1] - v[1]) + (u[2] - v[2]) * (u[2] - v[2]));
  }
  ob::StateSamplerPtr allocDefaultStateSampler() const override {
    return std::make_shared<FlightStateSampler>(this, ws_, top_, seed_);
  }

 private:
  Workspace ws_;
  double top_;
  unsigned seed_;
};

// Samples a bank uniformly within what the rules allow where a motion from
// the state can end: the canopy's limit, or the site's low-turn limit for a
// motion that may descend below its height (OMPL's default sampler would
// ignore the state; SST's directed sampler passes it to these overloads).
class BankSampler : public oc::ControlSampler {
 public:
  BankSampler(const oc::ControlSpace* space, double max_bank, const FinalApproachRules& rules, double lookahead_m,
              unsigned seed)
      : ControlSampler(space), max_bank_(max_bank), rules_(rules), lookahead_m_(lookahead_m) {
    rng_.setLocalSeed(streamSeed(seed, 2));
  }
  void sample(oc::Control* control) override { set(control, max_bank_); }
  void sample(oc::Control* control, const ob::State* state) override {
    set(control, std::min(max_bank_, rules_.bankLimitAt(values(state)[kH] - lookahead_m_)));
  }
  void sampleNext(oc::Control* control, const oc::Control* /*previous*/, const ob::State* state) override {
    sample(control, state);
  }

 private:
  void set(oc::Control* control, double limit) {
    control->as<oc::RealVectorControlSpace::ControlType>()->values[0] = rng_.uniformReal(-limit, limit);
  }
  double max_bank_;
  FinalApproachRules rules_;
  double lookahead_m_;
};

// Flies one propagation step with the simulator and raises the violation flag
// if any chunk of the swept motion breaks a rule. A touchdown inside the
// landing area is absorbing: further steps leave it unchanged.
class FlightPropagator : public oc::StatePropagator {
 public:
  FlightPropagator(const oc::SpaceInformationPtr& si, const FlightSimulator& sim, const FlightCheck& check,
                   const SstOptions& options)
      : StatePropagator(si), sim_(sim), check_(check), options_(options) {}

  void propagate(const ob::State* from, const oc::Control* control, double duration,
                 ob::State* result) const override {
    const double* v = values(from);
    FlightState start = toFlight(from);
    if (v[kViolation] != 0.0 || start.h <= 0.0) {
      si_->copyState(result, from);
      return;
    }
    double bank = control->as<oc::RealVectorControlSpace::ControlType>()->values[0];
    FlightState end = start;
    bool violated = false;
    // The simulator's samples count from this step's start; the check's, from the opening.
    const double t0 = v[kTime];
    double t_end = 0.0;
    sim_.fly(start, {{bank, bank, duration}}, options_.check_chunk_s, options_.gate,
             [&](const FlightSample& a, const FlightSample& b) {
               end = b.state;
               t_end = b.t;
               FlightSample a_load = a, b_load = b;
               a_load.t += t0;
               b_load.t += t0;
               if (check_.ok(a_load, b_load)) return true;
               violated = true;
               return false;
             });
    fromFlight(end, violated, result, t0 + t_end);
  }
  bool canPropagateBackward() const override { return false; }

 private:
  const FlightSimulator& sim_;
  const FlightCheck& check_;
  SstOptions options_;
};

class NoViolation : public ob::StateValidityChecker {
 public:
  using StateValidityChecker::StateValidityChecker;
  bool isValid(const ob::State* s) const override { return values(s)[kViolation] == 0.0; }
};

// The landing area at or below the goal height. Distance is zero inside, so
// OMPL's strict "distance < threshold" test holds with a tiny threshold.
//
// With gate sampling on, SST's goal-biased samples are drawn from the straight
// final approach lines that end in the landing area, between the hand-over
// height and a little above it: the tree is pulled towards places from which
// the final-approach law lands. Those samples only guide the search.
class LandingGoal : public ob::GoalSampleableRegion {
 public:
  LandingGoal(const ob::SpaceInformationPtr& si, const ConstraintSet& constraints, const FlightSimulator& sim,
              bool sample_gates, const std::vector<Gate>* gates, unsigned seed)
      : GoalSampleableRegion(si), constraints_(constraints), goal_h_(sim.rules().goal_height_m),
        handover_(sim.rules().handover_m), sample_gates_(sample_gates), gates_(gates), sim_(sim) {
    setThreshold(1e-9);
    rng_.setLocalSeed(streamSeed(seed, 4));
    final_heading_ = sim.finalHeading();
    const CanopyModel& c = sim.canopy();
    WindVector w = sim.wind().surface();
    double vh = c.horizontalAirspeed(0.0), sink = c.sinkRate(0.0);
    back_north_ = (vh * std::cos(final_heading_) + w.north) / sink;  // metres per metre of height
    back_east_ = (vh * std::sin(final_heading_) + w.east) / sink;
  }
  double distanceGoal(const ob::State* s) const override {
    const double* v = values(s);
    return constraints_.touchdownMiss(v[kNorth], v[kEast]) + std::max(0.0, v[kH] - goal_h_);
  }
  unsigned int maxSampleCount() const override { return sample_gates_ ? 1000000000u : 0u; }
  void sampleGoal(ob::State* s) const override {
    const auto& areas = constraints_.landingAreas();
    FlightState f;
    if (gates_ && !gates_->empty()) {
      // A safe gate, moved back along its heading to a height above it.
      const Gate& g = (*gates_)[rng_.uniformInt(0, static_cast<int>(gates_->size()) - 1)];
      const CanopyModel& c = sim_.canopy();
      WindVector w = sim_.wind().at(handover_);
      double climb = rng_.uniformReal(0.0, 150.0), t = climb / c.sinkRate(0.0);
      f.north = g.north - t * (c.horizontalAirspeed(0.0) * std::cos(g.heading) + w.north);
      f.east = g.east - t * (c.horizontalAirspeed(0.0) * std::sin(g.heading) + w.east);
      f.h = handover_ + climb;
      f.heading = g.heading;
      fromFlight(f, false, s);
      return;
    }
    // Prefer gates whose straight final to the touchdown point is clear.
    for (int tries = 0; tries < 50; ++tries) {
      const SiteFeature* lz = areas[rng_.uniformInt(0, static_cast<int>(areas.size()) - 1)];
      const auto& b = lz->drawn.bbox();
      Point3 touchdown;
      for (int inside = 0; inside < 100; ++inside) {
        touchdown = {rng_.uniformReal(b.ymin(), b.ymax()), rng_.uniformReal(b.xmin(), b.xmax()), 0.0};
        if (lz->drawn.contains(touchdown.north, touchdown.east)) break;
      }
      f.h = rng_.uniformReal(handover_, handover_ + 200.0);
      f.north = touchdown.north - back_north_ * f.h;
      f.east = touchdown.east - back_east_ * f.h;
      Point3 gate{f.north, f.east, f.h};
      if (constraints_.insideWorkspace(gate) && !constraints_.volumeHit(gate, touchdown)) break;
    }
    f.heading = final_heading_;
    fromFlight(f, false, s);
  }

 private:
  const ConstraintSet& constraints_;
  double goal_h_, handover_;
  bool sample_gates_;
  const std::vector<Gate>* gates_;
  const FlightSimulator& sim_;
  double final_heading_ = 0.0, back_north_ = 0.0, back_east_ = 0.0;
  mutable ompl::RNG rng_;
};

// Cost = integral of bank^2 dt, read off the running total in the states.
class BankEffortObjective : public ob::OptimizationObjective {
 public:
  explicit BankEffortObjective(const ob::SpaceInformationPtr& si) : OptimizationObjective(si) {
    description_ = "integral of bank^2 dt";
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* a, const ob::State* b) const override {
    return ob::Cost(values(b)[kCost] - values(a)[kCost]);
  }
  bool isSatisfied(ob::Cost) const override { return false; }  // keep improving until the budget ends
};

// SST with every random stream seeded from the plan's seed and a
// deterministic nearest-neighbour structure. With `prune`, solve() is our own
// loop of the same algorithm in which a node that loses its witness is really
// made inactive and freed once it has no children: OMPL 1.5.2 never sets the
// flag it tests, so its tree (and memory) only grows.
//
// Which OMPL it mirrors: solve() follows oc::SST::solve of OMPL 1.5.2 (the
// Debian 12 package, src/ompl/control/planners/sst/src/SST.cpp) step for step:
// sample, select the best node near the sample, propagate a random control
// for a random duration, test the witness of the new state. It reads SST's
// protected members (nn_, witnesses_, prevSolution_, prevSolutionControls_,
// prevSolutionSteps_, prevSolutionCost_, goalBias_, opt_, rng_, sampler_,
// controlSampler_, and Motion's accCost_, inactive_, numChildren_, rep_) as
// that release lays them out, because 1.5.2 offers no
// hook for pruning. Moving to another OMPL release means re-reading its
// SST.cpp against this loop; the planner tests (golden plans, pruning, the
// witness cap) fail if the two drift apart.
class SeededSst : public oc::SST {
 public:
  SeededSst(const oc::SpaceInformationPtr& si, unsigned seed, double cell_m, bool prune, size_t max_witnesses)
      : SST(si), prune_(prune), max_witnesses_(max_witnesses) {
    rng_.setLocalSeed(streamSeed(seed, 3));
    auto key = [](Motion* const& m) {
      const double* v = values(m->state_);
      return std::array<double, 3>{v[kNorth], v[kEast], v[kH]};
    };
    nn_ = std::make_shared<GridNearestNeighbors<Motion*>>(key, cell_m);
    witnesses_ = std::make_shared<GridNearestNeighbors<Motion*>>(key, cell_m);
  }
  // OMPL 1.5.2's freeMemory deletes witnesses without freeing the state and
  // control each one allocated; free them first.
  ~SeededSst() override {
    std::vector<Motion*> witnesses;
    if (witnesses_) witnesses_->list(witnesses);
    for (Motion* w : witnesses) {
      if (w->state_) si_->freeState(w->state_);
      if (w->control_) siC_->freeControl(w->control_);
      w->state_ = nullptr;
      w->control_ = nullptr;
    }
  }
  size_t treeSize() const { return nn_->size(); }
  size_t pruned() const { return pruned_; }
  size_t witnessCount() const { return witnesses_->size(); }
  /// Called with each better solution as it is found (the pruning loop only).
  void onSolution(std::function<void(const BankSchedule&, double)> f) { on_solution_ = std::move(f); }
  /// The kept solution's bank schedule, first motion first.
  BankSchedule solutionSchedule() const {
    BankSchedule out;
    for (size_t i = prevSolutionControls_.size(); i-- > 0;) {
      const double bank = prevSolutionControls_[i]->as<oc::RealVectorControlSpace::ControlType>()->values[0];
      out.push_back({bank, bank, prevSolutionSteps_[i] * siC_->getPropagationStepSize()});
    }
    return out;
  }

  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    if (!prune_) return SST::solve(ptc);
    checkValidity();
    ob::Goal* goal = pdef_->getGoal().get();
    auto* sampleable = dynamic_cast<ob::GoalSampleableRegion*>(goal);
    while (const ob::State* st = pis_.nextStart()) {
      auto* m = new Motion(siC_);
      si_->copyState(m->state_, st);
      siC_->nullControl(m->control_);
      m->accCost_ = opt_->identityCost();
      nn_->add(m);
      findClosestWitness(m);
    }
    if (nn_->size() == 0) return ob::PlannerStatus::INVALID_START;
    if (!sampler_) sampler_ = si_->allocStateSampler();
    if (!controlSampler_) controlSampler_ = siC_->allocControlSampler();

    Motion* best = nullptr;  // the cheapest goal motion, while it is in the tree
    auto* sample = new Motion(siC_);
    while (!ptc) {
      if (sampleable && rng_.uniform01() < goalBias_ && sampleable->canSample())
        sampleable->sampleGoal(sample->state_);
      else
        sampler_->sampleUniform(sample->state_);
      Motion* parent = selectNode(sample);
      controlSampler_->sample(sample->control_);
      unsigned steps = rng_.uniformInt(siC_->getMinControlDuration(), siC_->getMaxControlDuration());
      if (siC_->propagateWhileValid(parent->state_, sample->control_, steps, sample->state_) != steps) continue;
      ob::Cost cost = opt_->combineCosts(parent->accCost_,
                                         opt_->motionCost(parent->state_, sample->state_));
      Witness* witness = closestWitness(sample);
      if (witness->rep_ != sample && !opt_->isCostBetterThan(cost, witness->rep_->accCost_)) continue;
      Motion* dominated = witness->rep_ == sample ? nullptr : witness->rep_;
      auto* m = new Motion(siC_);
      si_->copyState(m->state_, sample->state_);
      siC_->copyControl(m->control_, sample->control_);
      m->steps_ = steps;
      m->accCost_ = cost;
      m->parent_ = parent;
      parent->numChildren_++;
      witness->linkRep(m);
      nn_->add(m);
      double distance = 0.0;
      if (goal->isSatisfied(m->state_, &distance) && opt_->isCostBetterThan(cost, prevSolutionCost_)) {
        keepSolution(m);
        best = m;
        if (on_solution_) on_solution_(solutionSchedule(), cost.value());
      }
      // The dominated node leaves the search; it and its ancestors are freed
      // as soon as nothing hangs from them (the best goal motion is kept).
      if (dominated) {
        dominated->inactive_ = true;
        while (dominated && dominated->inactive_ && dominated->numChildren_ == 0 && dominated != best &&
               dominated->parent_) {
          Motion* up = dominated->parent_;
          nn_->remove(dominated);
          si_->freeState(dominated->state_);
          siC_->freeControl(dominated->control_);
          delete dominated;
          ++pruned_;
          up->numChildren_--;
          dominated = up;
        }
      }
    }
    si_->freeState(sample->state_);
    siC_->freeControl(sample->control_);
    delete sample;
    if (prevSolution_.empty()) return ob::PlannerStatus::TIMEOUT;
    auto path = std::make_shared<oc::PathControl>(si_);
    for (size_t i = prevSolution_.size() - 1; i >= 1; --i)
      path->append(prevSolution_[i], prevSolutionControls_[i - 1],
                   prevSolutionSteps_[i - 1] * siC_->getPropagationStepSize());
    path->append(prevSolution_[0]);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }

 private:
  // OMPL's witness lookup, except that a full witness set gets no new member.
  Witness* closestWitness(Motion* node) {
    if (max_witnesses_ == 0 || witnesses_->size() < max_witnesses_) return findClosestWitness(node);
    return static_cast<Witness*>(witnesses_->nearest(node));
  }

  // Copies the path to `goal_motion` (goal first), so that pruning cannot free it.
  void keepSolution(Motion* goal_motion) {
    for (auto* s : prevSolution_) si_->freeState(s);
    for (auto* c : prevSolutionControls_) siC_->freeControl(c);
    prevSolution_.clear();
    prevSolutionControls_.clear();
    prevSolutionSteps_.clear();
    for (Motion* m = goal_motion; m; m = m->parent_) {
      prevSolution_.push_back(si_->cloneState(m->state_));
      if (m->parent_) {
        prevSolutionControls_.push_back(siC_->cloneControl(m->control_));
        prevSolutionSteps_.push_back(m->steps_);
      }
    }
    prevSolutionCost_ = goal_motion->accCost_;
  }

  bool prune_;
  size_t max_witnesses_;
  size_t pruned_ = 0;
  std::function<void(const BankSchedule&, double)> on_solution_;
};

}  // namespace

struct SstSearch::Impl {
  std::shared_ptr<oc::SpaceInformation> si;
  std::shared_ptr<FlightStateSpace> space;
  std::shared_ptr<ob::ProblemDefinition> pdef;
  std::shared_ptr<SeededSst> planner;
  SearchResult best;  ///< the best solution so far, with the totals so far
  double seconds = 0.0;
};

SstSearch::SstSearch(const PlanRequest& in, const FlightSimulator& sim, const FlightCheck& check,
                     const SstOptions& options)
    : impl_(std::make_unique<Impl>()) {
  const PlannerSettings& cfg = in.settings;
  const Workspace& ws = check.constraints().workspace();
  impl_->space = std::make_shared<FlightStateSpace>(ws, in.start.h, cfg.seed);
  auto controls = std::make_shared<oc::RealVectorControlSpace>(impl_->space, 1);
  ob::RealVectorBounds cb(1);
  cb.setLow(-in.canopy.max_bank_rad);
  cb.setHigh(in.canopy.max_bank_rad);
  controls->setBounds(cb);
  const double max_bank = in.canopy.max_bank_rad;
  const unsigned seed = cfg.seed;
  const FinalApproachRules rules = sim.rules();
  const double lookahead_m = cfg.max_steps * cfg.step_s * sim.canopy().sinkRate(max_bank);
  controls->setControlSamplerAllocator([max_bank, rules, lookahead_m, seed](const oc::ControlSpace* cs) {
    return std::make_shared<BankSampler>(cs, max_bank, rules, lookahead_m, seed);
  });

  auto& si = impl_->si = std::make_shared<oc::SpaceInformation>(impl_->space, controls);
  si->setStateValidityChecker(std::make_shared<NoViolation>(si));
  si->setStatePropagator(std::make_shared<FlightPropagator>(si, sim, check, options));
  si->setPropagationStepSize(cfg.step_s);
  si->setMinMaxControlDuration(cfg.min_steps, cfg.max_steps);
  si->setup();

  auto& pdef = impl_->pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(impl_->space);
  FlightState s0 = in.start;
  s0.heading = wrapPi(s0.heading);  // the state space's heading bounds are (-pi, pi]
  fromFlight(s0, false, start.get());
  pdef->addStartState(start);
  pdef->setGoal(
      std::make_shared<LandingGoal>(si, check.constraints(), sim, options.goal_bias > 0, options.gates, cfg.seed));
  pdef->setOptimizationObjective(std::make_shared<BankEffortObjective>(si));

  auto& planner = impl_->planner = std::make_shared<SeededSst>(
      si, cfg.seed, std::max(10.0, cfg.selection_radius_m), options.prune, options.max_witnesses);
  planner->setSelectionRadius(cfg.selection_radius_m);
  planner->setPruningRadius(cfg.pruning_radius_m);
  planner->setGoalBias(options.goal_bias);
  planner->setProblemDefinition(pdef);
  planner->setup();
}

SstSearch::~SstSearch() = default;

const SearchResult& SstSearch::run(unsigned iterations, double time_s,
                                   const std::function<void(const BankSchedule&, double)>& on_solution) {
  SearchResult& out = impl_->best;
  impl_->planner->onSolution(on_solution);
  // SST polls the condition once per iteration, so counting polls counts iterations.
  unsigned polls = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(time_s));
  const bool timed = iterations == 0 || time_s > 0;
  ob::PlannerTerminationCondition ptc([&polls, iterations, timed, deadline] {
    ++polls;
    return (iterations > 0 && polls > iterations) || (timed && std::chrono::steady_clock::now() >= deadline);
  });
  impl_->pdef->clearSolutionPaths();  // each solve adds the best path again
  ob::PlannerStatus status = impl_->planner->solve(ptc);
  impl_->seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.planning_time_s = impl_->seconds;
  out.iterations += polls > 0 ? polls - 1 : 0;
  out.tree_states = impl_->planner->treeSize();
  out.pruned_states = impl_->planner->pruned();
  out.witnesses = impl_->planner->witnessCount();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) return out;

  auto& path = static_cast<oc::PathControl&>(*impl_->pdef->getSolutionPath());
  const double cost = values(path.getState(path.getStateCount() - 1))[kCost];
  if (out.found && cost >= out.cost) return out;
  out.schedule.clear();
  for (size_t i = 0; i < path.getControlCount(); ++i) {
    double bank = path.getControl(i)->as<oc::RealVectorControlSpace::ControlType>()->values[0];
    out.schedule.push_back({bank, bank, path.getControlDuration(i)});
  }
  out.cost = cost;
  out.found = true;
  return out;
}

SearchResult runSst(const PlanRequest& in, const FlightSimulator& sim, const FlightCheck& check,
                    const SstOptions& options) {
  SstSearch search(in, sim, check, options);
  // An iteration budget alone, so that it gives the same plan on every machine.
  return search.run(in.settings.iterations, in.settings.iterations > 0 ? 0.0 : in.settings.time_s);
}

}  // namespace dzbrief
