#pragma once
// A plan as dzbrief shows it: searched, verified by the planner, then put
// through the independent check, which shares no code with the search. A
// plan is shown as safe only when both passed it.

#include <vector>

#include "planner/landing_planner.h"
#include "robust/robust_planner.h"
#include "verify/independent_check.h"

namespace dzbrief {

struct CheckedPlan {
  PlanOutcome outcome;  ///< outcome.verified(): both checks passed the plan
  IndependentVerdict independent;
  /// The planner's verifier passed the plan and the independent check did
  /// not: a bug. The plan is withheld (outcome.verified() is false and
  /// outcome.reason gives both verdicts); commands exit 3.
  bool checks_disagree = false;
  /// What the robust stage did (requested: false without settings.robust).
  RobustReport robust;
};

/// planLandingWithRetries (attempts seeds), made robust when the request's
/// settings.robust asks (makeRobust), then the independent check, to
/// the site's main landing areas; when no plan to them passes both checks,
/// to each rank of alternates in turn (off-field areas last). The first
/// verified plan is returned with outcome.landing saying which areas it uses
/// and why the better ones were out of reach; with none, the main areas'
/// outcome. `request.settings.seed` is left at the seed used.
CheckedPlan planAndCheck(PlanRequest& request, unsigned attempts = 1);
/// Puts an outcome of the planner through the independent check (as planAndCheck).
CheckedPlan checkOutcome(const PlanRequest& request, PlanOutcome outcome);

/// The landing choice of one rank of landing areas (indices into the site's
/// features, one of landingAreaGroups): their names, priority and whether off field.
LandingChoice choiceOf(const Site& site, const std::vector<int>& areas);

/// The rows of a verified plan, for the independent check.
std::vector<TrackRow> trackRowsOf(const VerifiedPlan& plan);

}  // namespace dzbrief
