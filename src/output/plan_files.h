#pragma once
// The files `dzbrief plan` writes: plan.csv, plan.geojson and summary.json.

#include <nlohmann/json.hpp>

#include <string>

#include "core/output_folder.h"
#include "planner/landing_planner.h"
#include "verify/independent_check.h"
#include "weather/wind_sources.h"

namespace dzbrief {

/// One row per verified sample: t_s,north_m,east_m,h_m,heading_deg,bank_deg,lat_deg,lon_deg,cost,...
std::string planCsv(const VerifiedPlan& plan, const LocalFrame& frame, const WindProfile& wind);
/// A LineString of [lon, lat, alt_msl] with the summary in its properties.
std::string planGeoJson(const VerifiedPlan& plan, const Site& site, const nlohmann::json& summary);
/// The track for Google Earth: a KML LineString with absolute altitudes (MSL).
std::string planKml(const VerifiedPlan& plan, const Site& site, const std::string& name);
/// The track as GPX 1.1 (trkpt with ele, metres MSL).
std::string planGpx(const VerifiedPlan& plan, const Site& site, const std::string& name);
/// Where the wind came from: source, valid time (UTC and in the site's zone),
/// gusts, variable direction and every warning about how it was read.
nlohmann::json windSourceSummary(const WindCondition& wind, const std::string& time_zone);
/// The independent check's verdict, step, first failure and clearances.
nlohmann::json independentSummary(const IndependentVerdict& verdict);
/// Result, figures and every input used, with the wind's source and, for a
/// verified plan, the independent check.
nlohmann::json planSummary(const PlanRequest& in, const PlanOutcome& outcome, const WindCondition& wind,
                           const IndependentVerdict& independent);

/// Writes summary.json always, and plan.csv, plan.geojson, plan.kml and plan.gpx only for a
/// verified plan (the folder's manifest removes those of an earlier run otherwise).
void writePlanFiles(OutputFolder& folder, const PlanRequest& in, const PlanOutcome& outcome, const WindCondition& wind,
                    const IndependentVerdict& independent);

}  // namespace dzbrief
