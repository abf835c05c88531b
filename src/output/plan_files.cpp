#include "output/plan_files.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/file_io.h"
#include "core/json_reader.h"
#include "core/time.h"
#include "core/units.h"

#ifndef DZBRIEF_VERSION
#define DZBRIEF_VERSION "dev"
#endif

namespace dzbrief {

using nlohmann::json;

std::string planCsv(const VerifiedPlan& plan, const LocalFrame& frame, const WindProfile& wind) {
  std::string out = "t_s,north_m,east_m,h_m,heading_deg,bank_deg,lat_deg,lon_deg,cost,wind_north_ms,wind_east_ms\n";
  // Times print in milliseconds. A sample that falls within half a
  // millisecond of the one before (an event on a regular step) replaces it,
  // so t_s strictly increases as printed and the event (e.g. touchdown) is kept.
  std::vector<std::pair<long long, std::string>> rows;
  char row[320];
  for (const FlightSample& s : plan.samples) {
    const long long ms = std::llround(s.t * 1000.0);
    GeoPoint g = frame.toGeo({s.state.north, s.state.east});
    WindVector w = wind.at(s.state.h);
    std::snprintf(row, sizeof row, "%.3f,%.3f,%.3f,%.3f,%.3f,%.4f,%.9f,%.9f,%.6f,%.3f,%.3f\n", ms / 1000.0, s.state.north,
                  s.state.east, s.state.h, headingDeg(s.state.heading), radToDeg(s.bank), g.lat_deg, g.lon_deg,
                  s.state.cost, w.north, w.east);
    if (!rows.empty() && rows.back().first >= ms)
      rows.back().second = row;
    else
      rows.emplace_back(ms, row);
  }
  for (const auto& r : rows) out += r.second;
  return out;
}

std::string planGeoJson(const VerifiedPlan& plan, const Site& site, const json& summary) {
  json coords = json::array();
  for (const FlightSample& s : plan.samples) {
    GeoPoint g = site.frame->toGeo({s.state.north, s.state.east});
    coords.push_back({std::round(g.lon_deg * 1e9) / 1e9, std::round(g.lat_deg * 1e9) / 1e9,
                      std::round((s.state.h + site.field_elevation_m) * 1e3) / 1e3});
  }
  json doc = {{"type", "FeatureCollection"},
              {"features",
               json::array({{{"type", "Feature"},
                             {"properties", summary},
                             {"geometry", {{"type", "LineString"}, {"coordinates", coords}}}}})}};
  return jsonFileText(doc, 1);
}

namespace {
std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}
}  // namespace

std::string planKml(const VerifiedPlan& plan, const Site& site, const std::string& name) {
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n<name>" + xmlEscape(name) + "</name>\n"
      "<Style id=\"track\"><LineStyle><color>ff0080ff</color><width>3</width></LineStyle></Style>\n"
      "<Placemark>\n<name>" + xmlEscape(name) + "</name>\n<styleUrl>#track</styleUrl>\n"
      "<LineString>\n<altitudeMode>absolute</altitudeMode>\n<coordinates>\n";
  char buf[96];
  for (const FlightSample& s : plan.samples) {
    GeoPoint g = site.frame->toGeo({s.state.north, s.state.east});
    std::snprintf(buf, sizeof buf, "%.9f,%.9f,%.2f\n", g.lon_deg, g.lat_deg, s.state.h + site.field_elevation_m);
    out += buf;
  }
  return out + "</coordinates>\n</LineString>\n</Placemark>\n</Document>\n</kml>\n";
}

std::string planGpx(const VerifiedPlan& plan, const Site& site, const std::string& name) {
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<gpx version=\"1.1\" creator=\"dzbrief\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n<trk>\n<name>" +
      xmlEscape(name) + "</name>\n<trkseg>\n";
  char buf[128];
  for (const FlightSample& s : plan.samples) {
    GeoPoint g = site.frame->toGeo({s.state.north, s.state.east});
    std::snprintf(buf, sizeof buf, "<trkpt lat=\"%.9f\" lon=\"%.9f\"><ele>%.2f</ele></trkpt>\n", g.lat_deg, g.lon_deg,
                  s.state.h + site.field_elevation_m);
    out += buf;
  }
  return out + "</trkseg>\n</trk>\n</gpx>\n";
}

json windSourceSummary(const WindCondition& w, const std::string& zone) {
  json s = {{"source", w.source},
            {"label", w.label},
            {"surface_measured", w.surface_measured},
            {"valid_utc", w.valid_utc ? json(formatInZone(*w.valid_utc, "UTC", "%Y-%m-%dT%H:%M:%SZ")) : json(nullptr)},
            {"valid_local", w.valid_utc ? json(formatInZone(*w.valid_utc, zone, "%Y-%m-%dT%H:%M:%S%z")) : json(nullptr)},
            {"time_zone", zone},
            {"gust_kt", w.spread.gust_ms > 0 ? json(msToKnots(w.spread.gust_ms)) : json(nullptr)},
            {"variable_direction", w.spread.any_direction},
            {"warnings", w.warnings}};
  if (w.spread.from_range_rad)
    s["direction_range_deg"] = {headingDeg(w.spread.from_range_rad->first), headingDeg(w.spread.from_range_rad->second)};
  return s;
}

json independentSummary(const IndependentVerdict& v) {
  json failure = nullptr;
  if (v.failure)
    failure = {{"rule", safetyRuleName(v.failure->rule)},
               {"t_s", v.failure->t_s},
               {"north_m", v.failure->north_m},
               {"east_m", v.failure->east_m},
               {"h_m", v.failure->h_m},
               {"detail", v.failure->detail}};
  return {{"verified", v.verified},
          {"step_s", v.step_s},
          {"failure", failure},
          {"min_clearance_m", v.min_clearance_m},
          {"max_track_deviation_m", v.max_track_deviation_m},
          {"chord_bound_m", v.chord_bound_m}};
}

namespace {

json windSummary(const PlanRequest& in) {
  const WindVector surface = in.wind.surface();
  json levels = json::array();
  for (const auto& l : in.wind.levels())
    levels.push_back({{"height_m", l.height_m},
                      {"height_ft", metresToFeet(l.height_m)},
                      {"in_descent", l.height_m <= in.start.h},
                      {"from_deg", headingDeg(l.wind.fromRad())},
                      {"speed_ms", l.wind.speed()},
                      {"speed_kt", msToKnots(l.wind.speed())},
                      {"north_ms", l.wind.north},
                      {"east_ms", l.wind.east}});
  return {{"from_deg", headingDeg(surface.fromRad())},
          {"speed_ms", surface.speed()},
          {"speed_kt", msToKnots(surface.speed())},
          {"north_ms", surface.north},
          {"east_ms", surface.east},
          {"levels", levels}};
}

/// The site, the opening, the canopy and the rules the plan was made under.
json inputsSummary(const PlanRequest& in) {
  const Site& site = *in.site;
  const GeoPoint start_geo = site.frame->toGeo({in.start.north, in.start.east});
  const FinalApproachRules& r = site.final_approach;
  return {{"site",
           {{"file", site.file},
            {"name", site.name},
            {"map", site.map_path},
            {"origin", {{"lat_deg", site.origin.lat_deg}, {"lon_deg", site.origin.lon_deg}}},
            {"field_elevation_m", site.field_elevation_m}}},
          {"start",
           {{"north_m", in.start.north},
            {"east_m", in.start.east},
            {"h_m", in.start.h},
            {"h_ft", metresToFeet(in.start.h)},
            {"heading_deg", headingDeg(in.start.heading)},
            {"lat_deg", start_geo.lat_deg},
            {"lon_deg", start_geo.lon_deg}}},
          {"canopy",
           {{"name", in.canopy.name},
            {"airspeed_ms", in.canopy.airspeed_ms},
            {"airspeed_kt", msToKnots(in.canopy.airspeed_ms)},
            {"glide_ratio", in.canopy.glide_ratio},
            {"max_bank_deg", radToDeg(in.canopy.max_bank_rad)}}},
          {"final_approach",
           {{"handover_m", r.handover_m},
            {"final_m", r.final_m},
            {"gain", r.gain},
            {"heading_tolerance_deg", radToDeg(r.heading_tolerance_rad)},
            {"bank_tolerance_deg", radToDeg(r.bank_tolerance_rad)},
            {"goal_height_m", r.goal_height_m},
            {"touchdown_margin_m", site.landing_rules.touchdown_margin_m}}}};
}

/// How the search ran.
json searchSummary(const PlanRequest& in, const PlanOutcome& o) {
  return {{"method", methodName(in.settings.method)},
          {"seed", in.settings.seed},
          {"threads", in.settings.threads},
          {"search_seed", o.search_seed},
          {"iterations", o.search.iterations},
          {"tree_states", o.search.tree_states},
          {"pruned_states", o.search.pruned_states},
          {"witnesses", o.search.witnesses},
          {"planning_time_s", o.search.planning_time_s},
          {"budget", {{"time_s", in.settings.iterations > 0 ? json(nullptr) : json(in.settings.time_s)},
                      {"iterations", in.settings.iterations > 0 ? json(in.settings.iterations) : json(nullptr)}}},
          {"planner",
           {{"step_s", in.settings.step_s},
            {"min_steps", in.settings.min_steps},
            {"max_steps", in.settings.max_steps},
            {"selection_radius_m", in.settings.selection_radius_m},
            {"pruning_radius_m", in.settings.pruning_radius_m},
            {"max_witnesses", in.settings.max_witnesses}}},
          {"volumes_checked", o.volumes_checked},
          {"sst_cost", o.sst_cost > 0 ? json(o.sst_cost) : json(nullptr)},
          {"polish_evaluations", o.polish_evaluations}};
}

/// The verified plan's figures, touchdown and bank schedule, into s.
void addPlanFigures(json& s, const Site& site, const PlanOutcome& o, const IndependentVerdict& independent) {
  const VerifiedPlan& p = o.plan;
  const FlightSample& last = p.samples.back();
  const GeoPoint td = site.frame->toGeo({last.state.north, last.state.east});
  s["cost"] = p.cost;
  s["flight_time_s"] = p.flight_time_s;
  s["max_bank_deg"] = radToDeg(p.max_bank_rad);
  s["handover_time_s"] = p.handover_time_s;
  s["final_leg_m"] = p.final_leg_m;
  s["final_ground_speed_ms"] = p.final_ground_speed_ms;
  s["final_ground_speed_kt"] = msToKnots(p.final_ground_speed_ms);
  s["samples"] = p.samples.size();
  s["verification_step_s"] = kVerifyStep;
  s["max_chord_error_m"] = p.max_chord_error_m;
  s["independent_check"] = independentSummary(independent);
  s["touchdown"] = {{"north_m", last.state.north},
                    {"east_m", last.state.east},
                    {"lat_deg", td.lat_deg},
                    {"lon_deg", td.lon_deg},
                    {"heading_deg", headingDeg(last.state.heading)}};
  json schedule = json::array();
  for (const auto& seg : o.search.schedule)
    schedule.push_back({{"bank_deg", radToDeg(seg.bank_start)}, {"duration_s", seg.duration_s}});
  s["schedule"] = schedule;
}

}  // namespace

json planSummary(const PlanRequest& in, const PlanOutcome& o, const WindCondition& wind, const IndependentVerdict& independent) {
  json s = {{"dzbrief_version", DZBRIEF_VERSION},
            {"status", planStatusName(o.status)},
            {"solved", o.search.found},
            {"verified", o.verified()},
            {"wind", windSummary(in)},
            {"wind_source", windSourceSummary(wind, in.site->time_zone)}};
  s.update(searchSummary(in, o));
  s.update(inputsSummary(in));
  json passed = json::array();
  for (const auto& [name, why] : o.landing.passed_over) passed.push_back({{"name", name}, {"reason", why}});
  s["landing_area"] = {{"name", o.landing.name},
                       {"priority", o.landing.priority},
                       {"off_field", o.landing.off_field},
                       {"alternate", o.verified() && o.landing.alternate()},
                       {"passed_over", passed}};
  if (o.verified()) {
    addPlanFigures(s, *in.site, o, independent);
  } else {
    s["cost"] = nullptr;
    s["flight_time_s"] = nullptr;
    s["reason"] = o.reason;
  }
  return s;
}

void writePlanFiles(OutputFolder& folder, const PlanRequest& in, const PlanOutcome& outcome, const WindCondition& wind,
                    const IndependentVerdict& independent) {
  json summary = planSummary(in, outcome, wind, independent);
  std::vector<std::pair<std::string, std::string>> files;
  if (outcome.verified()) {
    files.emplace_back("plan.csv", planCsv(outcome.plan, *in.site->frame, in.wind));
    files.emplace_back("plan.geojson", planGeoJson(outcome.plan, *in.site, summary));
    files.emplace_back("plan.kml", planKml(outcome.plan, *in.site, in.site->name + " landing plan"));
    files.emplace_back("plan.gpx", planGpx(outcome.plan, *in.site, in.site->name + " landing plan"));
  }
  files.emplace_back("summary.json", jsonFileText(summary));
  folder.commit(std::move(files));
}

}  // namespace dzbrief
