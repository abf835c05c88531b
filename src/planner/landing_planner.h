#pragma once
// The planning pipeline for one condition: check the inputs, search, and
// verify the result densely. The one entry point the commands use.

#include <string>

#include "planner/plan_types.h"
#include "planner/verifier.h"

namespace dzbrief {

/// What became of a planning request.
enum class PlanStatus {
  kRuledOut,  ///< the conditions allow no plan (e.g. wind at or above the airspeed); no search ran
  kNotFound,  ///< the search found no solution within the budget
  kRejected,  ///< the search's solution failed dense verification
  kWithheld,  ///< verified by the planner but not by the independent check (a bug; see studies/checked_plan.h)
  kVerified,  ///< a verified plan
};

/// "ruled_out", "not_found", "rejected", "withheld" or "verified" (summary.json).
const char* planStatusName(PlanStatus status);

/// Which landing area a plan ends in, when the site has more than one rank
/// of them (see landingAreaGroups), and why the better ones were passed over.
struct LandingChoice {
  std::string name;        ///< the areas' names, joined by " or "
  int priority = 1;
  bool off_field = false;
  /// Each better rank tried first: its names, and why no safe plan reached it.
  std::vector<std::pair<std::string, std::string>> passed_over;
  bool alternate() const { return !passed_over.empty(); }
};

struct PlanOutcome {
  PlanStatus status = PlanStatus::kRuledOut;
  /// The one test of success: a plan is shown as safe only when this holds.
  bool verified() const { return status == PlanStatus::kVerified; }
  std::string reason;  ///< why there is no safe plan
  /// No final-approach gate at all: the site's final-approach law brings no
  /// final down in a landing area for this canopy in this wind. Gates do not
  /// depend on the seed, so another seed or a larger budget rarely helps.
  bool no_final_approach = false;
  SearchResult search;
  double sst_cost = 0.0;            ///< cost of the verified SST plan before polishing
  unsigned polish_evaluations = 0;  ///< flights the smoother tried
  VerifiedPlan plan;
  size_t volumes_checked = 0;
  unsigned search_seed = 0;  ///< seed of the search whose plan this is (see settings.threads)
  LandingChoice landing;
  /// Each time the incumbent improved: seconds from the start, and its cost.
  struct Improvement {
    double time_s;
    double cost;
  };
  std::vector<Improvement> improvements;
};

/// The search's clearance (see ConstraintSet), kept beyond every no-fly
/// volume and inside the touchdown margin. The independent check re-flies a
/// plan with its own integrator (agreeing within
/// 0.5 m) and grows volumes by its chord bound (centimetres at the plan's
/// rows): without this, a least-effort plan that grazes a limit exactly is
/// accepted here and refused there.
constexpr double kSearchClearanceM = 1.0;

/// The rules a search for `in` keeps: the site's, with kSearchClearanceM,
/// to in.landing_areas, separated from in.traffic. Holds references into
/// in.site and in.traffic, which must outlive it.
ConstraintSet searchConstraints(const PlanRequest& in);

/// Why no plan can start from `opening` at `site` by the site's own rules
/// (outside the workspace, inside a no-fly volume, at or below the hand-over
/// height), naming the site file; "" when a plan can.
std::string openingProblem(const Site& site, const FlightState& opening);

/// Independent searches per plan unless the user says otherwise.
constexpr unsigned kDefaultSearches = 2;

/// Seed offset between the parallel searches of one plan.
constexpr unsigned kSeedStride = 100000;

/// Throws InputError when the inputs themselves are wrong (a start outside the
/// workspace or inside a volume, an unknown method). A condition that simply
/// has no safe plan (e.g. wind at or above the airspeed) returns verified = false.
/// With settings.threads > 1, that many searches run in parallel (each with the
/// whole budget) and the cheapest verified plan wins; deterministic for a seed
/// and an iteration limit all the same.
PlanOutcome planLanding(const PlanRequest& in);

/// A schedule to polish a plan from (polishFrom).
struct WarmStart {
  BankSchedule schedule;
  /// A smooth schedule of many short pieces (a flown track, scheduleOf),
  /// polished on the smoother's knots at once (Polisher::fromSmooth); else
  /// a search's pieces, polished as they are first (Polisher::from).
  bool smooth = false;
};

/// Restarts around the best warm start's plan (polishFrom), when it costs
/// less than kWarmRestartFraction of the plan it would replace.
constexpr int kWarmRestarts = 4;
constexpr double kWarmRestartFraction = 1.1;

/// One smoother round (settings.polish_evaluations flights) from each of
/// `starts` (e.g. the plans of neighbouring wind conditions in a brief; they
/// need not be safe here), each start with a smoother of its own, so that
/// what one finds does not depend on the others; then kWarmRestarts
/// restarts (Polisher::restart) for the start whose round found the
/// cheapest safe plan. Every result is verified densely for `in`. Returns
/// `current` unless a start gives a cheaper verified plan (or `current` has
/// none). The rounds are of fixed size, so this is deterministic.
PlanOutcome polishFrom(const PlanRequest& in, PlanOutcome current, const std::vector<WarmStart>& starts);

/// planLanding with seeds seed, seed + 1, ... until a search finds a solution,
/// at most `attempts` times; `in.settings.seed` is left at the seed used.
PlanOutcome planLandingWithRetries(PlanRequest& in, unsigned attempts);

}  // namespace dzbrief
