#include "studies/checked_plan.h"

#include "site/site_map.h"

namespace dzbrief {

std::vector<TrackRow> trackRowsOf(const VerifiedPlan& plan) {
  std::vector<TrackRow> rows;
  rows.reserve(plan.samples.size());
  for (const FlightSample& s : plan.samples)
    rows.push_back({s.t, s.state.north, s.state.east, s.state.h, s.state.heading, s.bank});
  return rows;
}

LandingChoice choiceOf(const Site& site, const std::vector<int>& areas) {
  LandingChoice c;
  for (int i : areas) {
    const SiteFeature& f = site.map.features[static_cast<size_t>(i)];
    c.name += (c.name.empty() ? "" : " or ") + f.name;
    c.priority = f.priority;
    c.off_field = f.off_field;
  }
  return c;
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

namespace {

CheckedPlan planRobustlyAndCheck(PlanRequest& request, unsigned attempts) {
  PlanOutcome outcome = planLandingWithRetries(request, attempts);
  RobustReport robust = makeRobust(request, outcome);
  CheckedPlan c = checkOutcome(request, std::move(outcome));
  c.robust = std::move(robust);
  return c;
}

}  // namespace

CheckedPlan planAndCheck(PlanRequest& request, unsigned attempts) {
  const std::vector<std::vector<int>> ranks = landingAreaGroups(request.site->map.features);
  if (ranks.size() <= 1) {
    CheckedPlan c = planRobustlyAndCheck(request, attempts);
    if (!ranks.empty()) c.outcome.landing = choiceOf(*request.site, ranks.front());
    return c;
  }
  const unsigned first_seed = request.settings.seed;
  std::vector<std::pair<std::string, std::string>> passed_over;
  CheckedPlan main;
  for (size_t r = 0; r < ranks.size(); ++r) {
    PlanRequest attempt = request;
    attempt.landing_areas = ranks[r];
    attempt.settings.seed = first_seed;
    CheckedPlan c = planRobustlyAndCheck(attempt, attempts);
    c.outcome.landing = choiceOf(*request.site, ranks[r]);
    c.outcome.landing.passed_over = passed_over;
    // A disagreement is a bug to report, not a reason to look elsewhere.
    if (c.outcome.verified() || c.checks_disagree) {
      request.settings.seed = attempt.settings.seed;
      return c;
    }
    passed_over.emplace_back(c.outcome.landing.name, c.outcome.reason);
    if (r == 0) main = std::move(c);
  }
  main.outcome.reason += " (no alternate landing area was reachable either)";
  main.outcome.landing.passed_over = passed_over;
  return main;
}

}  // namespace dzbrief
