#include "studies/checked_plan.h"

namespace dzbrief {

std::vector<TrackRow> trackRowsOf(const VerifiedPlan& plan) {
  std::vector<TrackRow> rows;
  rows.reserve(plan.samples.size());
  for (const FlightSample& s : plan.samples)
    rows.push_back({s.t, s.state.north, s.state.east, s.state.h, s.state.heading, s.bank});
  return rows;
}

CheckedPlan checkOutcome(const PlanRequest& request, PlanOutcome outcome) {
  CheckedPlan c;
  c.outcome = std::move(outcome);
  if (!c.outcome.verified()) return c;
  c.independent = checkTrackIndependently(*request.site, request.canopy, request.wind, trackRowsOf(c.outcome.plan));
  if (!c.independent.verified) {
    c.checks_disagree = true;
    c.outcome.status = PlanStatus::kWithheld;
    c.outcome.reason = "the planner's verifier passed this plan but the independent check did not: " +
                       c.independent.failure->describe() + ". The plan is withheld; please report this.";
  }
  return c;
}

CheckedPlan planAndCheck(PlanRequest& request, unsigned attempts) {
  return checkOutcome(request, planLandingWithRetries(request, attempts));
}

}  // namespace dzbrief
