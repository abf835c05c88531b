#pragma once
// How robust plans are, on a site's brief grid: for each wind condition,
// whether the nominal plan survives boxes of wind error (flown by the pilot
// model, judged by the independent check); what planning for one box
// (robust/robust_planner.h) costs in bank effort and time; and whether the
// robust plan survives a denser grid of winds than it was planned with.

#include <optional>
#include <string>
#include <vector>

#include "planner/plan_request.h"
#include "studies/briefing.h"

namespace dzbrief {

struct RobustStudy {
  /// The boxes the nominal plans are tried in.
  std::vector<RobustSpec> boxes = {{2, 10}, {4, 10}, {6, 10}, {2, 20}, {4, 20}, {6, 20}};
  /// The box the robust plans are planned for.
  RobustSpec spec{4, 20};
  /// Steps each side of the denser grid the robust plans are checked in
  /// (8: 289 winds, against the 81 they were accepted with and the 25 of the search).
  int dense_steps = 8;
  unsigned jobs = 1;  ///< conditions at a time (one search thread each)
};

struct RobustRow {
  std::string condition;
  std::optional<double> nominal_cost;  ///< none: no verified nominal plan
  double nominal_s = 0.0;
  std::vector<bool> survives;  ///< per box: the nominal plan passed every flight
  bool robust = false;         ///< a plan robust for the spec was found (or the nominal one was)
  double robust_cost = 0.0;
  double robust_s = 0.0;  ///< the robust stage alone
  size_t dense_flights = 0, dense_left_out = 0;
  bool dense_pass = false;
  std::string dense_failure;  ///< the denser grid's first failure, if any
};

struct RobustStudyResult {
  std::vector<RobustRow> rows;
  /// condition,nominal_cost,nominal_s,survives_<S>kt_<D>deg...,robust,robust_cost,
  /// cost_ratio,robust_s,dense_flights,dense_left_out,dense_pass,dense_failure
  std::string csv;
};

/// Plans each condition once for the forecast alone (base.settings, one
/// thread), tries that plan in every box, then makes it robust for
/// study.spec and checks the result in the denser grid.
RobustStudyResult runRobustStudy(const PlanRequest& base, const std::vector<BriefingCondition>& conditions,
                                 const RobustStudy& study);

}  // namespace dzbrief
