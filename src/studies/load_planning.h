#pragma once
// A whole load planned together (`dzbrief load`): every canopy from its
// opening to a touchdown, kept apart from the others by the site's
// separation rule, each plan checked by both verifiers and every pair by the
// independent separation check.
//
// The method is prioritised planning in space and time: the jumpers are
// planned one at a time in their expected landing order (opening time plus
// the time to descend wings level), and each one's search keeps clear of the
// tracks of those planned before it, as moving volumes (site/traffic.h).
// Why: each search stays the single-canopy planner with one more rule, so a
// jumper's plan keeps every site rule and both verifiers unchanged; the cost
// grows linearly with the load; and the canopy that lands first, which
// everyone after must flow around, gets the least-effort pattern. It is not
// complete: an order that blocks a later jumper is reported with what to
// change (computed: the exit delay that gives that jumper a plan). Before
// that, priority repair: a jumper left without a plan by the traffic is
// planned first in a new order, which stands if more jumpers then have plans.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "load/load_file.h"
#include "planner/plan_request.h"
#include "studies/checked_plan.h"
#include "verify/separation_check.h"

namespace dzbrief {

struct LoadJumperPlan {
  LoadJumper jumper;
  PlanRequest request;  ///< as planned: its canopy, opening and the traffic it kept clear of
  CheckedPlan plan;
  size_t planned_as = 0;     ///< place in the planning order (0: first)
  size_t landing_order = 0;  ///< 1 for the first to touch down; 0 without a plan
  double touchdown_clock_s = 0.0;
  /// With LoadOptions::compare_alone: the cost of its plan with no other canopy in the sky.
  std::optional<double> alone_cost;
  /// Without a separated plan: what to change, computed ("" otherwise).
  std::string advice;
};

struct LoadOptions {
  unsigned attempts = 4;  ///< seeds per jumper (see planAndCheck)
  /// A jumper whose searches all found nothing is tried once more with this
  /// many times the budget (time or iterations) and the next seed.
  double retry_budget_factor = 4.0;
  /// Also plan each jumper alone: the cost of separation, and whether the
  /// alone plans would have kept apart.
  bool compare_alone = false;
  /// Rounds of priority repair: the jumpers the traffic left without a plan
  /// are planned first in a new order (the others keep their plans where
  /// these stay clear of them); the new order stands if more have plans.
  unsigned repair_rounds = 2;
  /// Exit delays tried for a jumper who has no separated plan, seconds.
  std::vector<double> advice_delays_s = {4, 8, 16, 30};
};

struct LoadPlan {
  std::string name;
  SeparationRule rule;
  std::vector<LoadJumperPlan> jumpers;  ///< in exit order
  SeparationVerdict separation;         ///< of the verified plans, by the independent check
  /// With compare_alone: the same check of the plans made alone.
  std::optional<SeparationVerdict> alone_separation;
  unsigned repair_rounds = 0;  ///< rounds of priority repair tried
  bool reordered = false;      ///< a repaired order stands (LoadJumperPlan::planned_as)
  double wall_s = 0.0;
  size_t verifiedCount() const;
  /// Every jumper has a plan that passed both verifiers, and every pair kept apart.
  bool verified() const { return verifiedCount() == jumpers.size() && separation.separated; }
};

/// Called after each jumper is planned, in the planning order; pass 0 is
/// the landing order, pass k the k-th round of priority repair.
using LoadProgress = std::function<void(size_t done, size_t total, const LoadJumperPlan&, unsigned pass)>;

/// Plans `load` at base.site in base.wind with base.settings (robust
/// planning is not used for loads). Deterministic for a seed and an
/// iteration limit.
LoadPlan planLoad(const PlanRequest& base, const LoadSpec& load, const LoadOptions& options = {},
                  const LoadProgress& progress = {});

/// A jump run moved so that every opening on it is where a plan can start.
struct JumpRunMove {
  LoadSpec moved;      ///< the load with the moved jump run
  std::string change;  ///< the move, in the load file's terms ("200 m further right (\"offset_m\": 400)")
};

/// For a load whose jump run puts an opening where no plan can start in
/// `wind` (a no-fly volume, outside the workspace): the smallest move of the
/// jump run, sideways in 100 m steps up to 1 km and along it in 200 m steps
/// up to 600 m, that puts every opening on it where one can (by
/// openingProblem); nullopt when none does. Jumpers with their own
/// "opening" are left where they are.
std::optional<JumpRunMove> clearJumpRun(const LoadSpec& load, const Site& site, const WindProfile& wind);

/// The tracks of a load's verified plans on its clock, for the separation check and the sheets.
std::vector<LoadTrackRows> loadTrackRows(const std::vector<LoadJumperPlan>& jumpers);

}  // namespace dzbrief
