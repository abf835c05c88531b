#include "output/plan_files.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <date/date.h>
#include <fmt/format.h>
#include <glib.h>

#include "core/file_io.h"
#include "core/json_reader.h"
#include "core/time.h"
#include "core/units.h"
#include "pattern/pattern.h"

#ifndef DZBRIEF_VERSION
#define DZBRIEF_VERSION "dev"
#endif

namespace dzbrief {

using nlohmann::json;

std::string planCsv(const VerifiedPlan& plan, const LocalFrame& frame, const WindProfile& wind, double t0_s) {
  std::string out = "t_s,north_m,east_m,h_m,heading_deg,bank_deg,lat_deg,lon_deg,cost,wind_north_ms,wind_east_ms\n";
  // Times print in milliseconds. A sample that falls within half a
  // millisecond of the one before (an event on a regular step) replaces it,
  // so t_s strictly increases as printed and the event (e.g. touchdown) is kept.
  std::vector<std::pair<long long, std::string>> rows;
  char row[320];
  for (const FlightSample& s : plan.samples) {
    const long long ms = std::llround((t0_s + s.t) * 1000.0);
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


std::vector<KeyPoint> keyPoints(const PlanRequest& in, const VerifiedPlan& plan) {
  const auto& s = plan.samples;
  std::vector<KeyPoint> out;
  if (s.empty()) return out;
  const FinalApproachRules& r = in.site->final_approach;
  out.push_back({"Opening", "open the canopy here", s.front()});
  const PatternDescription pattern = describePattern(s, r.finalHeading(in.wind.surface()));
  std::vector<KeyPoint> timed;
  for (size_t k = 0; k < pattern.turns.size(); ++k) {
    const Turn& t = pattern.turns[k];
    for (const FlightSample& p : s)
      if (p.t >= t.start_t_s) {
        timed.push_back({"Turn " + std::to_string(k + 1),
                         fmt::format("{} {:.0f} deg, bank up to {:.0f} deg, from {:.0f} ft to {:.0f} ft", t.right ? "right" : "left",
                                     radToDeg(t.heading_change_rad), radToDeg(t.max_bank_rad), metresToFeet(t.start_h_m),
                                     metresToFeet(t.end_h_m)),
                         p});
        break;
      }
  }
  auto crossing = [&](double h, const char* name, const std::string& what) {
    for (size_t i = 1; i < s.size(); ++i)
      if (s[i - 1].state.h > h && s[i].state.h <= h) {
        timed.push_back({name, what, s[i]});
        return;
      }
  };
  crossing(in.site->decision_height_m, "Decision height",
           fmt::format("{:.0f} ft: in the holding area, commit to the pattern", metresToFeet(in.site->decision_height_m)));
  crossing(r.handover_m, "Hand-over", fmt::format("{:.0f} ft: straight at the final heading from here", metresToFeet(r.handover_m)));
  crossing(r.final_m, "Final", fmt::format("{:.0f} ft: wings level on {:03.0f} deg", metresToFeet(r.final_m),
                                             headingDeg(r.finalHeading(in.wind.surface()))));
  std::stable_sort(timed.begin(), timed.end(), [](const KeyPoint& a, const KeyPoint& b) { return a.at.t < b.at.t; });
  out.insert(out.end(), timed.begin(), timed.end());
  out.push_back({"Touchdown", "", s.back()});
  return out;
}

namespace {

// GDAL's KML and LIBKML writers make placemarks from features, but neither
// writes a gx:Track (time-stamped positions) or extruded polygons at an
// altitude band, which is what makes the plan play back in Google Earth; so
// these few elements are written here, with every text escaped by GLib.
std::string xmlEscape(const std::string& text) {
  gchar* escaped = g_markup_escape_text(text.c_str(), static_cast<gssize>(text.size()));
  std::string out(escaped);
  g_free(escaped);
  return out;
}

std::string isoTime(UtcTime opening, double t_s) {
  const auto ms = std::chrono::time_point_cast<std::chrono::milliseconds>(opening) +
                  std::chrono::milliseconds(std::llround(t_s * 1000.0));
  return date::format("%FT%TZ", ms);
}

std::string kmlRing(const Site& site, const std::vector<Point2>& ring, double alt_msl) {
  std::string out = "<LinearRing><coordinates>";
  for (size_t i = 0; i <= ring.size(); ++i) {
    const Point2& p = ring[i % ring.size()];
    const GeoPoint g = site.frame->toGeo({CGAL::to_double(p.y()), CGAL::to_double(p.x())});
    out += fmt::format("{:.9f},{:.9f},{:.1f} ", g.lon_deg, g.lat_deg, alt_msl);
  }
  return out + "</coordinates></LinearRing>";
}

/// A feature's outline as KML polygons at alt_msl (extruded to the ground when asked).
std::string kmlPolygons(const Site& site, const Area& area, double alt_msl, bool extrude) {
  std::string out;
  for (const auto& part : area.parts()) {
    out += fmt::format("<Polygon><extrude>{}</extrude><altitudeMode>{}</altitudeMode><outerBoundaryIs>", extrude ? 1 : 0,
                       alt_msl > 0 ? "absolute" : "clampToGround");
    out += kmlRing(site, std::vector<Point2>(part.outer_boundary().vertices_begin(), part.outer_boundary().vertices_end()), alt_msl);
    out += "</outerBoundaryIs>";
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h)
      out += "<innerBoundaryIs>" + kmlRing(site, std::vector<Point2>(h->vertices_begin(), h->vertices_end()), alt_msl) +
             "</innerBoundaryIs>";
    out += "</Polygon>";
  }
  return out;
}

}  // namespace

std::string planKml(const PlanRequest& in, const VerifiedPlan& plan, const std::string& name, UtcTime opening) {
  const Site& site = *in.site;
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\" xmlns:gx=\"http://www.google.com/kml/ext/2.2\">\n<Document>\n<name>" +
      xmlEscape(name) + "</name>\n"
      "<Style id=\"track\"><LineStyle><color>ff0080ff</color><width>3</width></LineStyle></Style>\n"
      "<Style id=\"point\"><IconStyle><scale>0.8</scale></IconStyle></Style>\n"
      "<Style id=\"nofly\"><LineStyle><color>ff1a1ad9</color><width>2</width></LineStyle><PolyStyle><color>551a1ad9</color></PolyStyle></Style>\n"
      "<Style id=\"landing\"><LineStyle><color>ff40a633</color><width>2</width></LineStyle><PolyStyle><color>8840a633</color></PolyStyle></Style>\n"
      "<Folder><name>Plan</name>\n<Placemark>\n<name>" + xmlEscape(name) + "</name>\n<styleUrl>#track</styleUrl>\n"
      "<gx:Track>\n<altitudeMode>absolute</altitudeMode>\n";
  std::string coords;
  for (const FlightSample& s : plan.samples) {
    const GeoPoint g = site.frame->toGeo({s.state.north, s.state.east});
    out += "<when>" + isoTime(opening, in.opening_clock_s + s.t) + "</when>\n";
    coords += fmt::format("<gx:coord>{:.9f} {:.9f} {:.2f}</gx:coord>\n", g.lon_deg, g.lat_deg, s.state.h + site.field_elevation_m);
  }
  out += coords + "</gx:Track>\n</Placemark>\n";
  for (const KeyPoint& k : keyPoints(in, plan)) {
    const GeoPoint g = site.frame->toGeo({k.at.state.north, k.at.state.east});
    out += "<Placemark><name>" + xmlEscape(k.name) + "</name><description>" +
           xmlEscape(fmt::format("{:.0f} ft ({:.0f} m) AGL at {:.1f} s{}{}", metresToFeet(k.at.state.h), k.at.state.h, k.at.t,
                                 k.what.empty() ? "" : ": ", k.what)) +
           "</description><styleUrl>#point</styleUrl><TimeStamp><when>" + isoTime(opening, in.opening_clock_s + k.at.t) +
           "</when></TimeStamp><Point><altitudeMode>absolute</altitudeMode><coordinates>" +
           fmt::format("{:.9f},{:.9f},{:.2f}", g.lon_deg, g.lat_deg, k.at.state.h + site.field_elevation_m) +
           "</coordinates></Point></Placemark>\n";
  }
  out += "</Folder>\n<Folder><name>Site volumes</name>\n";
  for (const SiteFeature& f : site.map.features) {
    const bool landing = f.kind == FeatureKind::kLandingArea;
    out += "<Placemark><name>" + xmlEscape(f.name) + "</name><description>" +
           xmlEscape(landing ? "landing area" : "no fly " + std::string(f.reason.empty() ? "" : f.reason + ", ") +
                                                fmt::format("{:.0f} to {} ft", metresToFeet(f.band.floor_m),
                                                            f.band.unlimited() ? std::string("any height") : fmt::format("{:.0f}", metresToFeet(f.band.ceiling_m)))) +
           "</description><styleUrl>#" + (landing ? "landing" : "nofly") + "</styleUrl><MultiGeometry>";
    if (landing) {
      out += kmlPolygons(site, f.drawn, 0.0, false);
    } else {
      // A ground-up volume is its top extruded to the ground; one aloft is its floor and its top.
      const double top = site.field_elevation_m + std::min(f.band.ceiling_m, site.workspace.ceiling_m);
      out += kmlPolygons(site, f.drawn, top, f.band.floor_m <= 0);
      if (f.band.floor_m > 0) out += kmlPolygons(site, f.drawn, site.field_elevation_m + f.band.floor_m, false);
    }
    out += "</MultiGeometry></Placemark>\n";
  }
  return out + "</Folder>\n</Document>\n</kml>\n";
}

std::string planGpx(const PlanRequest& in, const VerifiedPlan& plan, const std::string& name, UtcTime opening) {
  // Written by hand for the same reason as the KML: GDAL's GPX writer needs a
  // layer per element type and field mapping for <time>, more code than this.
  const Site& site = *in.site;
  std::string out =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<gpx version=\"1.1\" creator=\"dzbrief " DZBRIEF_VERSION "\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n"
      "<metadata><name>" + xmlEscape(name) + "</name><time>" + isoTime(opening, 0.0) + "</time></metadata>\n";
  for (const KeyPoint& k : keyPoints(in, plan)) {
    const GeoPoint g = site.frame->toGeo({k.at.state.north, k.at.state.east});
    out += fmt::format("<wpt lat=\"{:.9f}\" lon=\"{:.9f}\"><ele>{:.2f}</ele><time>{}</time><name>{}</name><desc>{}</desc></wpt>\n",
                       g.lat_deg, g.lon_deg, k.at.state.h + site.field_elevation_m, isoTime(opening, in.opening_clock_s + k.at.t),
                       xmlEscape(k.name), xmlEscape(fmt::format("{:.0f} ft AGL{}{}", metresToFeet(k.at.state.h),
                                                                 k.what.empty() ? "" : ": ", k.what)));
  }
  out += "<trk>\n<name>" + xmlEscape(name) + "</name>\n<trkseg>\n";
  for (const FlightSample& s : plan.samples) {
    const GeoPoint g = site.frame->toGeo({s.state.north, s.state.east});
    out += fmt::format("<trkpt lat=\"{:.9f}\" lon=\"{:.9f}\"><ele>{:.2f}</ele><time>{}</time></trkpt>\n", g.lat_deg,
                       g.lon_deg, s.state.h + site.field_elevation_m, isoTime(opening, in.opening_clock_s + s.t));
  }
  return out + "</trkseg>\n</trk>\n</gpx>\n";
}

std::string planFlySightCsv(const VerifiedPlan& plan, const Site& site, UtcTime opening) {
  // FlySight 1's TRACK.CSV: a header row, a units row, then 5 Hz rows. The
  // accuracies are those of a perfect fix, since the plan is exact.
  std::string out =
      "time,lat,lon,hMSL,velN,velE,velD,hAcc,vAcc,sAcc,heading,cAcc,gpsFix,numSV\n"
      ",(deg),(deg),(m),(m/s),(m/s),(m/s),(m),(m),(m/s),(deg),(deg),,\n";
  const auto& s = plan.samples;
  double next_t = s.empty() ? 0.0 : s.front().t;
  for (size_t i = 1; i < s.size(); ++i) {
    if (s[i].t + 1e-9 < next_t && i + 1 < s.size()) continue;
    next_t = s[i].t + 0.2;
    const FlightSample& a = s[i - 1];
    const FlightSample& b = s[i];
    const double dt = std::max(b.t - a.t, 1e-6);
    const double vn = (b.state.north - a.state.north) / dt, ve = (b.state.east - a.state.east) / dt;
    const double vd = (a.state.h - b.state.h) / dt;
    const GeoPoint g = site.frame->toGeo({b.state.north, b.state.east});
    out += fmt::format("{},{:.7f},{:.7f},{:.3f},{:.2f},{:.2f},{:.2f},0.500,0.500,0.10,{:.5f},0.10000,3,12\n",
                       isoTime(opening, b.t), g.lat_deg, g.lon_deg, b.state.h + site.field_elevation_m, vn, ve, vd,
                       headingDeg(std::atan2(ve, vn)));
  }
  return out;
}

UtcTime openingTime(const WindCondition& wind, const Site& site, const std::string& date) {
  if (wind.valid_utc) return *wind.valid_utc;
  const std::string day = date.empty() ? dateInZone(nowUtc(), site.time_zone) : date;
  if (auto t = parseLocalDateTime(day + "T12:00", site.time_zone)) return *t;
  return nowUtc();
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

json windEnvelopeSummary(const WindEnvelope& e) {
  json failure = nullptr;
  if (e.failed)
    failure = {{"rule", safetyRuleName(e.failure.rule)},
               {"detail", e.failure.describe()},
               {"wind", {{"from_deg", e.failure_from_deg}, {"speed_kt", e.failure_speed_kt}}}};
  json stresses = json::array();
  for (const StressFlight& s : e.stresses)
    stresses.push_back({{"what", s.what},
                        {"safe", s.left_out ? json(nullptr) : json(s.safe)},
                        {"left_out", s.left_out},
                        {"rule", s.safe ? json(nullptr) : json(safetyRuleName(s.failure.rule))},
                        {"detail", s.safe ? json(nullptr) : json(s.failure.describe())}});
  const json from_deg = e.level < 0 ? json(nullptr) : e.calm() ? json::array({0, 360}) : json::array({e.fromLo(), e.fromHi()});
  return {{"from_deg", from_deg},
          {"any_direction", e.calm()},
          {"speed_kt", e.level >= 0 ? json::array({e.speedLo(), e.speedHi()}) : json(nullptr)},
          {"level", e.level},
          {"box_steps",
           {{"speed", {e.speed_steps_lo, e.speed_steps_hi}},
            {"direction", {e.direction_steps_lo, e.direction_steps_hi}},
            {"speed_at_forecast_direction", {e.speed_steps_alone_lo, e.speed_steps_alone_hi}},
            {"direction_at_forecast_speed", {e.direction_steps_alone_lo, e.direction_steps_alone_hi}}}},
          {"speed_step_kt", e.speed_step_kt},
          {"direction_step_deg", e.direction_step_deg},
          {"flights", e.flights},
          {"winds_left_out", e.left_out},
          {"time_s", e.time_s},
          {"pilot_model", "follows the track (src/pilot/pilot_model.h)"},
          {"first_failure", failure},
          {"stresses", stresses},
          {"words", e.words()},
          {"stress_words", e.stressWords()}};
}

json robustSummary(const RobustReport& r) {
  json failure = nullptr;
  // A gap between the winds flown is no flight's failure: its detail is the
  // thin margin, not a place where a rule broke.
  if (r.no_final)  // no flight's failure: no final exists in that wind (windWithoutAFinal)
    failure = {{"rule", "no_final"},
               {"detail", r.no_final->why},
               {"between_grid_winds", false},
               {"wind", {{"from_deg", r.no_final->from_deg}, {"speed_kt", r.no_final->speed_kt}}}};
  else if (r.verdict.failed)
    failure = {{"rule", safetyRuleName(r.verdict.failure.rule)},
               {"detail", r.verdict.between_grid_winds
                              ? "between the winds flown, the margin is thinner than they move the track: " +
                                    r.verdict.failure.detail
                              : r.verdict.failure.describe()},
               {"between_grid_winds", r.verdict.between_grid_winds},
               {"wind", {{"from_deg", r.verdict.failure_from_deg}, {"speed_kt", r.verdict.failure_speed_kt}}}};
  return {{"spec", r.spec.text()},
          {"from_forecast", r.spec.from_forecast},
          {"speed_kt", r.spec.speed_kt},
          {"direction_deg", r.spec.direction_deg},
          {"robust", r.robust},
          {"nominal_was_robust", r.nominal_was_robust},
          {"flights", r.verdict.flights},
          {"winds_left_out", r.verdict.left_out},
          {"nominal_cost", r.nominal_cost},
          {"cost", r.cost},
          {"evaluations", r.evaluations},
          {"search_winds_added", r.winds_added},
          {"time_s", r.time_s},
          {"first_failure", failure},
          {"words", r.words()}};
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
          {"touchdown_inside_edge_m", v.touchdown_inside_edge_m ? json(*v.touchdown_inside_edge_m) : json(nullptr)},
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
            {"touchdown_margin_m", site.landing_rules.touchdown_margin_m},
            {"handover_heading_tolerance_deg", radToDeg(r.handover_heading_tolerance_rad)},
            {"max_bank_below_m", r.low_bank_height_m > 0 ? json(r.low_bank_height_m) : json(nullptr)},
            {"max_bank_below_deg", r.low_bank_height_m > 0 ? json(radToDeg(r.low_bank_limit_rad)) : json(nullptr)},
            {"decision_height_m", site.decision_height_m}}}};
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
void addPlanFigures(json& s, const Site& site, const WindProfile& wind, const PlanOutcome& o,
                    const IndependentVerdict& independent) {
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
  const PatternDescription pattern = describePattern(p.samples, site.final_approach.finalHeading(wind.surface()));
  json turns = json::array();
  for (const Turn& t : pattern.turns)
    turns.push_back({{"start_t_s", t.start_t_s},
                     {"end_t_s", t.end_t_s},
                     {"start_h_m", t.start_h_m},
                     {"end_h_m", t.end_h_m},
                     {"direction", t.right ? "right" : "left"},
                     {"heading_change_deg", radToDeg(t.heading_change_rad)},
                     {"max_bank_deg", radToDeg(t.max_bank_rad)},
                     {"track_before_deg", headingDeg(t.track_before_rad)},
                     {"track_after_deg", headingDeg(t.track_after_rad)},
                     {"crab_after_deg", radToDeg(t.crab_after_rad)},
                     {"ground_speed_after_kt", msToKnots(t.ground_speed_after_ms)}});
  s["turns"] = turns;
  json legs = json::array();
  for (const Leg& l : pattern.legs)
    legs.push_back({{"name", l.name.empty() ? json(nullptr) : json(l.name)},
                    {"start_t_s", l.start_t_s},
                    {"start_h_m", l.start_h_m},
                    {"end_h_m", l.end_h_m},
                    {"track_deg", headingDeg(l.track_rad)}});
  s["pattern"] = {{"standard", pattern.standard},
                  {"left_hand", pattern.standard ? json(pattern.left_hand) : json(nullptr)},
                  {"words", pattern.words()},
                  {"legs", legs}};
}

}  // namespace

json planSummary(const PlanRequest& in, const PlanOutcome& o, const WindCondition& wind, const IndependentVerdict& independent) {
  json s = {{"dzbrief_version", DZBRIEF_VERSION},
            {"summary_version", kSummaryVersion},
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
    addPlanFigures(s, *in.site, in.wind, o, independent);
  } else {
    s["cost"] = nullptr;
    s["flight_time_s"] = nullptr;
    s["reason"] = o.reason;
  }
  return s;
}

void writePlanFiles(OutputFolder& folder, const PlanRequest& in, const PlanOutcome& outcome, const WindCondition& wind,
                    const IndependentVerdict& independent, const RobustReport& robust) {
  json summary = planSummary(in, outcome, wind, independent);
  if (robust.requested) summary["robust"] = robustSummary(robust);
  std::vector<std::pair<std::string, std::string>> files;
  if (outcome.verified()) {
    files.emplace_back("plan.csv", planCsv(outcome.plan, *in.site->frame, in.wind));
    files.emplace_back("plan.geojson", planGeoJson(outcome.plan, *in.site, summary));
    const UtcTime opening = openingTime(wind, *in.site);
    files.emplace_back("plan.kml", planKml(in, outcome.plan, in.site->name + " landing plan", opening));
    files.emplace_back("plan.gpx", planGpx(in, outcome.plan, in.site->name + " landing plan", opening));
    files.emplace_back("plan-flysight.csv", planFlySightCsv(outcome.plan, *in.site, opening));
  }
  files.emplace_back("summary.json", jsonFileText(summary));
  folder.commit(std::move(files));
}

}  // namespace dzbrief
