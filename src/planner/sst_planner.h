#pragma once
// OMPL 1.5.2 control::SST with the paper's adaptations (Fainkich et al., Sec. IV):
// cost = integral of bank^2 carried in the state, nearest neighbour on
// (north, east, h) only, sampled bank held for min..max steps, the final-approach
// law replacing the sampled bank below the hand-over height, and every motion
// checked along its sweep.

#include <functional>
#include <memory>

#include "planner/flight_check.h"
#include "planner/gates.h"
#include "planner/plan_types.h"

namespace dzbrief {

struct SstOptions {
  /// Fly the final-approach law from the hand-over crossing to touchdown within
  /// the propagation step that crosses it ("sst-gate"); otherwise the tree
  /// grows through the final approach one step at a time as in the paper ("sst").
  bool gate = true;
  double check_chunk_s = 0.25;  ///< sweep-check granularity inside the tree
  /// Share of SST's samples drawn from the final-approach gates (0: uniform
  /// samples only, as in the paper).
  double goal_bias = 0.0;
  /// Free dominated nodes (our own solve loop); false: OMPL 1.5.2's SST::solve as shipped.
  bool prune = false;
  /// With prune: cap on the witness set (0: none).
  size_t max_witnesses = 0;
  /// With goal_bias: safe final-approach gates to draw the samples from (else
  /// straight finals into the landing areas).
  const std::vector<Gate>* gates = nullptr;
};

/// One SST search that can be continued: its tree lives between calls to
/// run(), so that running it for N iterations and then M more gives the
/// search of N + M iterations. Holds references to `sim`, `check` and
/// `options.gates`, which must outlive it.
class SstSearch {
 public:
  SstSearch(const PlanRequest& in, const FlightSimulator& sim, const FlightCheck& check, const SstOptions& options);
  ~SstSearch();
  SstSearch(const SstSearch&) = delete;
  SstSearch& operator=(const SstSearch&) = delete;
  /// Grows the tree for `iterations` more iterations (0: no limit) or
  /// `time_s` seconds (0: no limit, unless `iterations` is 0 too), whichever
  /// comes first, and returns the best solution
  /// so far with the totals so far. With pruning (SstOptions::prune),
  /// `on_solution` (if set) is called with each better solution, its
  /// schedule and cost, the moment the tree finds it.
  const SearchResult& run(unsigned iterations, double time_s,
                          const std::function<void(const BankSchedule&, double)>& on_solution = {});

 private:
  struct Impl;  // OMPL's types stay out of this header
  std::unique_ptr<Impl> impl_;
};

/// Runs SST on the inputs for their budget. Deterministic for a seed and an iteration limit.
SearchResult runSst(const PlanRequest& in, const FlightSimulator& sim, const FlightCheck& check,
                    const SstOptions& options);

}  // namespace dzbrief
