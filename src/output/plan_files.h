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
/// The track for Google Earth: a KML LineString with absolute altitudes (MSL).
std::string planKml(const VerifiedPlan& plan, const Site& site, const std::string& name);
/// The track as GPX 1.1 (trkpt with ele, metres MSL).
std::string planGpx(const VerifiedPlan& plan, const Site& site, const std::string& name);
/// Result, figures and every input used.
nlohmann::json planSummary(const PlanInputs& in, const PlanOutcome& outcome);

/// Writes summary.json always, and plan.csv, plan.geojson, plan.kml and plan.gpx only for a
/// verified plan (stale ones from an earlier run are removed otherwise). Each
/// file appears whole or not at all.
void writePlanFiles(const std::string& dir, const PlanInputs& in, const PlanOutcome& outcome);

}  // namespace dzbrief
