#pragma once
// The files `dzbrief plan` writes: plan.csv, plan.geojson and summary.json.

#include <nlohmann/json.hpp>

#include <string>

#include "planner/landing_planner.h"

namespace dzbrief {

/// One row per verified sample: t_s,north_m,east_m,h_m,heading_deg,bank_deg,lat_deg,lon_deg,cost,...
std::string planCsv(const VerifiedPlan& plan, const LocalFrame& frame, const WindProfile& wind);
/// A LineString of [lon, lat, alt_msl] with the summary in its properties.
std::string planGeoJson(const VerifiedPlan& plan, const Site& site, const nlohmann::json& summary);
/// Result, figures and every input used.
nlohmann::json planSummary(const PlanInputs& in, const PlanOutcome& outcome);

/// Writes summary.json always, and plan.csv and plan.geojson only for a
/// verified plan (stale ones from an earlier run are removed otherwise). Each
/// file appears whole or not at all.
void writePlanFiles(const std::string& dir, const PlanInputs& in, const PlanOutcome& outcome);

}  // namespace dzbrief
