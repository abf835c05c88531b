#pragma once
// A day's briefing: one checked plan per wind condition, planned in
// parallel, and the files that show them (a sheet per condition, the index,
// the PDF, KML/GPX per verified plan and summary.json).

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pilot/wind_envelope.h"
#include "planner/holding_area.h"
#include "planner/plan_request.h"
#include "render/briefing_sheet.h"
#include "studies/checked_plan.h"
#include "weather/wind_sources.h"

namespace dzbrief {

struct BriefingCondition {
  std::string name;  ///< file stem of its sheet, e.g. wind-270-10kt
  WindCondition wind;
};

/// A wind that is not from a forecast (a grid point, flags, a site default),
/// labelled wind-DDD-SSkt (calm: direction 000).
WindCondition whatIfCondition(const WindProfile& wind, const std::string& source);

/// Every direction at every speed (speeds outer), named wind-DDD-SSkt, each
/// marked as a what-if rather than a forecast.
std::vector<BriefingCondition> windGridConditions(const std::vector<double>& from_deg,
                                                  const std::vector<double>& speeds_ms);
/// The forecast's conditions, named by their labels (made unique with -2, -3).
std::vector<BriefingCondition> forecastConditions(const std::vector<WindCondition>& winds);

/// The surface winds of the other conditions valid within
/// kForecastSpreadWindowS of condition i's time (none without one): what
/// `--robust forecast` spreads over, with the condition's own gusts.
std::vector<WindProfile> forecastNeighbours(const std::vector<BriefingCondition>& conditions, size_t i);

struct Briefing {
  std::vector<BriefingCondition> conditions;
  std::vector<PlanRequest> requests;  ///< one per condition
  std::vector<CheckedPlan> plans;     ///< one per condition
  std::vector<HoldingArea> holding;   ///< one per condition (found: false without a plan)
  std::vector<WindEnvelope> envelope; ///< one per condition (computed: false without a plan)
  /// One per condition: why the warm start withheld a cheaper plan from a
  /// neighbour's (the two checks disagreed on it; a bug to report), or empty.
  /// The condition keeps its earlier plan, which passed both.
  std::vector<std::string> warm_start_withheld;
  /// One per condition: the cost of the first pass's plan when a round
  /// from a neighbour's plan replaced it by a cheaper one (the sheet's),
  /// or none (and none when the first pass found no plan).
  std::vector<std::optional<double>> warm_started_from_cost;
  double wall_s = 0.0;

  size_t verifiedCount() const;
  bool checksDisagree() const;
};

/// Called once per finished condition (from the planning threads, one at a time).
using BriefingProgress = std::function<void(size_t done, size_t total, const BriefingCondition&, const CheckedPlan&)>;

/// Plans every condition from `base` with its wind (`jobs` at a time); a
/// condition whose search finds nothing is tried once more with the next seed.
/// A condition the inputs rule out (e.g. an opening inside a volume for that
/// wind) gets no plan, with the reason.
Briefing planBriefing(const PlanRequest& base, std::vector<BriefingCondition> conditions, unsigned jobs,
                      const BriefingProgress& progress);

/// For a what-if condition of a wind grid: the wind range this sheet is the
/// nearest for (halfway to its neighbours in direction and in speed), and
/// the neighbouring sheets' names; "" for a forecast condition.
std::string bracketText(const std::vector<BriefingCondition>& conditions, size_t i);

/// Where each condition's thumbnail goes in index.png, and its caption.
std::vector<IndexCell> indexCells(const std::vector<BriefingCondition>& conditions, const std::vector<CheckedPlan>& plans);

/// The files of a briefing, by name. `date` is printed on sheets whose wind
/// has no valid time of its own.
std::vector<std::pair<std::string, std::string>> briefingFiles(const Briefing& briefing, const std::string& date,
                                                               unsigned jobs);

}  // namespace dzbrief
