#pragma once
// The files `dzbrief plan` writes: plan.csv, plan.geojson and summary.json.

#include <nlohmann/json.hpp>

#include <string>

#include "core/output_folder.h"
#include "core/time.h"
#include "pilot/wind_envelope.h"
#include "robust/robust_planner.h"
#include "planner/landing_planner.h"
#include "verify/independent_check.h"
#include "weather/wind_sources.h"

namespace dzbrief {

/// One row per verified sample: t_s,north_m,east_m,h_m,heading_deg,bank_deg,lat_deg,lon_deg,cost,...
/// t_s counts from t0_s at the opening (a load's clock; 0 for one plan).
std::string planCsv(const VerifiedPlan& plan, const LocalFrame& frame, const WindProfile& wind, double t0_s = 0.0);
/// A LineString of [lon, lat, alt_msl] with the summary in its properties.
std::string planGeoJson(const VerifiedPlan& plan, const Site& site, const nlohmann::json& summary);
/// A point a pilot briefs: the opening, each turn's start, the decision
/// height, the hand-over, the final height and touchdown, in time order.
struct KeyPoint {
  std::string name;
  std::string what;  ///< what to do there ("" for none)
  FlightSample at;
};
std::vector<KeyPoint> keyPoints(const PlanRequest& in, const VerifiedPlan& plan);

/// For Google Earth: the track as a time-stamped gx:Track (absolute
/// altitudes, MSL; the opening at `opening` plus in.opening_clock_s, so that
/// a load's tracks share one clock), a placemark per key point, and
/// the site's volumes as polygons at their bands.
std::string planKml(const PlanRequest& in, const VerifiedPlan& plan, const std::string& name, UtcTime opening);
/// GPX 1.1: a waypoint per key point and the track, each point with ele (m MSL) and time.
std::string planGpx(const PlanRequest& in, const VerifiedPlan& plan, const std::string& name, UtcTime opening);
/// The plan as a FlySight 1 TRACK.CSV (5 Hz), so that FlySight Viewer and
/// `dzbrief compare` can lay it over a flown track.
std::string planFlySightCsv(const VerifiedPlan& plan, const Site& site, UtcTime opening);
/// When a plan's opening is timed in its files: the wind's valid time, or
/// else noon in the site's zone on `date` (YYYY-MM-DD; today when empty).
UtcTime openingTime(const WindCondition& wind, const Site& site, const std::string& date = "");
/// Where the wind came from: source, valid time (UTC and in the site's zone),
/// gusts, variable direction and every warning about how it was read.
nlohmann::json windSourceSummary(const WindCondition& wind, const std::string& time_zone);
/// summary.json's "wind_envelope": {"from_deg": [lo, hi], "speed_kt": [lo, hi],
/// "flights", "level", "first_failure": {"rule", "wind": {"from_deg", "speed_kt"}, ...} | null}.
nlohmann::json windEnvelopeSummary(const WindEnvelope& envelope);
/// summary.json's "robust": the box asked for and what the robust stage found.
nlohmann::json robustSummary(const RobustReport& report);
/// The independent check's verdict, step, first failure and clearances.
nlohmann::json independentSummary(const IndependentVerdict& verdict);
/// The version of summary.json's layout (README, "Output files"): raised
/// whenever a key changes meaning or goes away.
constexpr int kSummaryVersion = 2;

/// Result, figures and every input used, with the wind's source and, for a
/// verified plan, the independent check.
nlohmann::json planSummary(const PlanRequest& in, const PlanOutcome& outcome, const WindCondition& wind,
                           const IndependentVerdict& independent);

/// Writes summary.json always, and plan.csv, plan.geojson, plan.kml, plan.gpx and
/// plan-flysight.csv only for a
/// verified plan (the folder's manifest removes those of an earlier run otherwise).
/// With a requested `robust` report, summary.json says what it found.
void writePlanFiles(OutputFolder& folder, const PlanRequest& in, const PlanOutcome& outcome, const WindCondition& wind,
                    const IndependentVerdict& independent, const RobustReport& robust = {});

}  // namespace dzbrief
