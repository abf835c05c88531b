#include "site/site.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/json_reader.h"
#include "core/time.h"
#include "core/units.h"

namespace dzbrief {

namespace {

namespace fs = std::filesystem;

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

void readCanopy(JsonObject& o, CanopyParams& c, DiagnosticList& diags) {
  const std::string at = "\"" + o.where() + ".";
  if (auto v = o.string("name")) {
    c.name = *v;
    if (std::string why = textProblem(*v); !why.empty()) diags.error(at + "name\" " + why);
  }
  if (auto v = o.speed("airspeed")) c.airspeed_ms = *v;
  if (auto v = o.number("glide_ratio")) c.glide_ratio = *v;
  if (auto v = o.number("max_bank_deg")) c.max_bank_rad = degToRad(*v);
  o.rejectUnknownKeys();
  if (std::string why = airspeedProblem(c.airspeed_ms); !why.empty()) diags.error(at + "airspeed\": " + why);
  if (std::string why = glideRatioProblem(c.glide_ratio); !why.empty()) diags.error(at + "glide_ratio\": " + why);
  if (std::string why = bankLimitProblem(c.max_bank_rad); !why.empty()) diags.error(at + "max_bank_deg\": " + why);
}

// The "load" section: how far apart a load's canopies keep (site/traffic.h),
// and the canopy classes a load file may name.
void readLoad(JsonObject& o, Site& site, DiagnosticList& diags) {
  if (auto sep = o.object("separation")) {
    SeparationRule& r = site.separation;
    if (auto v = sep->length("horizontal")) r.horizontal_m = *v;
    if (auto v = sep->length("vertical")) r.vertical_m = *v;
    if (auto v = sep->length("touchdown_spacing")) r.touchdown_spacing_m = *v;
    if (auto v = sep->number("touchdown_interval_s")) r.touchdown_interval_s = *v;
    if (auto v = sep->string("touchdown")) {
      if (*v == "spread")
        r.touchdown = SeparationRule::Touchdown::kSpread;
      else if (*v == "sequence")
        r.touchdown = SeparationRule::Touchdown::kSequence;
      else
        diags.error("\"load.separation.touchdown\" must be \"spread\" (each canopy lands on a spot of its own) or "
                    "\"sequence\" (on the same spot, touchdown_interval_s apart), not \"" + *v + "\"");
    }
    sep->rejectUnknownKeys();
    auto within = [&](const char* key, double v, double lo, double hi, const char* unit) {
      if (!(v >= lo && v <= hi))
        diags.error(fmt::format("\"load.separation.{}\" is {}; give {} to {} {}", key, v, lo, hi, unit));
    };
    within("horizontal_m", r.horizontal_m, 5, 1000, "m");
    within("vertical_m", r.vertical_m, 3, 500, "m");
    within("touchdown_spacing_m", r.touchdown_spacing_m, 0, 500, "m");
    within("touchdown_interval_s", r.touchdown_interval_s, 0, 600, "s");
  }
  if (auto classes = o.object("canopy_classes")) {
    for (const auto& [key, value] : classes->asJson().items()) {
      if (auto c = classes->object(key)) {
        CanopyParams params = site.canopy;
        params.name = key;
        readCanopy(*c, params, diags);
        site.canopy_classes.emplace_back(key, params);
      }
    }
  }
  o.rejectUnknownKeys();
}

}  // namespace

std::optional<WindVector> readWindObject(JsonObject& o, DiagnosticList& diags) {
  auto from = o.number("from_deg");
  auto speed = o.speed("speed");
  auto north = o.number("north_ms");
  auto east = o.number("east_ms");
  o.rejectUnknownKeys();
  if ((from || speed) && (north || east)) {
    diags.error("\"" + o.where() + "\": give from_deg and speed, or north_ms and east_ms, not both");
    return std::nullopt;
  }
  if (from || speed) {
    if (!from || !speed) {
      diags.error("\"" + o.where() + "\": from_deg and speed_* go together");
      return std::nullopt;
    }
    if (*speed < 0) {
      diags.error("\"" + o.where() + ".speed\" must not be negative");
      return std::nullopt;
    }
    return WindVector::fromDirection(degToRad(*from), *speed);
  }
  return WindVector{north.value_or(0.0), east.value_or(0.0)};
}

FlightState Site::openingState(const WindProfile& wind) const {
  FlightState s;
  s.h = opening.height_m;
  if (opening.kind == OpeningSpec::Kind::kFixed) {
    s.north = opening.position.north;
    s.east = opening.position.east;
    s.heading = opening.heading_rad;
    return s;
  }
  // Upwind of the target, heading into the wind (the jump run's direction).
  WindVector surface = wind.surface();
  double into = !surface.isCalm() ? surface.fromRad() : final_approach.calm_heading_rad;
  LocalPoint target = landingTarget();
  s.north = target.north + opening.upwind_distance_m * std::cos(into);
  s.east = target.east + opening.upwind_distance_m * std::sin(into);
  s.heading = wrapPi(into);
  return s;
}

LocalPoint Site::landingTarget() const {
  for (const auto& f : map.features)
    if (f.kind == FeatureKind::kLandingArea) {
      Point2 c = f.drawn.centroid();
      return {c.y(), c.x()};
    }
  return {};
}

size_t Site::noFlyCount() const {
  size_t n = 0;
  for (const auto& f : map.features) n += f.kind == FeatureKind::kNoFly;
  return n;
}

namespace {

void readIdentity(JsonObject& root, const std::string& path, Site& site, DiagnosticList& diags) {
  root.string("$schema");  // for editors (sites/site.schema.json); dzbrief checks the file itself
  if (auto v = root.string("name", true)) {
    site.name = *v;
    if (v->empty()) diags.error("\"name\" must not be empty");
    if (std::string why = textProblem(*v); !why.empty()) diags.error("\"name\" " + why);
  }
  if (auto map = root.string("map", true)) site.map_path = (fs::path(path).parent_path() / *map).lexically_normal().string();
  if (auto o = root.object("origin", true)) {
    auto lat = o->number("lat_deg", true);
    auto lon = o->number("lon_deg", true);
    o->rejectUnknownKeys();
    if (lat && lon) site.origin = {*lat, *lon};
    if (lat && std::abs(*lat) > 89.0) diags.error("\"origin.lat_deg\" must be within +-89");
    if (lon && std::abs(*lon) > 180.0) diags.error("\"origin.lon_deg\" must be within +-180");
  }
  if (auto e = root.length("field_elevation")) site.field_elevation_m = *e;
}

void readFixedOpening(JsonObject& opening, Site& site, DiagnosticList& diags) {
  auto north = opening.number("north_m");
  auto east = opening.number("east_m");
  auto lat = opening.number("lat_deg");
  auto lon = opening.number("lon_deg");
  if ((north || east) && (lat || lon)) {
    diags.error("\"opening\": give north_m/east_m or lat_deg/lon_deg, not both");
  } else if (lat && lon) {
    site.opening.position = site.frame->toLocal({*lat, *lon});
  } else if (north && east) {
    site.opening.position = {*north, *east};
  } else {
    diags.error("\"opening\" needs north_m and east_m, lat_deg and lon_deg, or \"rule\": \"upwind\"");
  }
  if (auto hdg = opening.number("heading_deg", true)) site.opening.heading_rad = wrapPi(degToRad(*hdg));
}

void readOpening(JsonObject& opening, Site& site, DiagnosticList& diags) {
  auto rule = opening.string("rule");
  if (auto h = opening.length("height", true)) site.opening.height_m = *h;
  if (rule) {
    if (*rule != "upwind") diags.error("\"opening.rule\" must be \"upwind\" (or leave it out for a fixed point)");
    site.opening.kind = OpeningSpec::Kind::kUpwind;
    if (auto d = opening.length("distance", true)) site.opening.upwind_distance_m = *d;
  } else {
    readFixedOpening(opening, site, diags);
  }
  opening.rejectUnknownKeys();
  if (!(site.opening.height_m > 0.0)) diags.error("\"opening.height\" must be above the landing area");
}

void readWorkspace(JsonObject& w, Workspace& ws, DiagnosticList& diags) {
  if (auto half = w.length("half_width")) ws = {-*half, *half, -*half, *half, ws.ceiling_m};
  if (auto v = w.number("north_min_m")) ws.north_min = *v;
  if (auto v = w.number("north_max_m")) ws.north_max = *v;
  if (auto v = w.number("east_min_m")) ws.east_min = *v;
  if (auto v = w.number("east_max_m")) ws.east_max = *v;
  if (auto v = w.length("ceiling")) ws.ceiling_m = *v;
  w.rejectUnknownKeys();
  if (!(ws.north_min < ws.north_max && ws.east_min < ws.east_max))
    diags.error("\"workspace\": each minimum must be below its maximum");
  if (!(ws.ceiling_m > 0.0)) diags.error("\"workspace.ceiling\" must be positive");
}

/// The "final_approach" section: the law's figures, and the site's landing rules kept there.
void readFinalApproach(JsonObject& f, FinalApproachRules& r, LandingRules& rules, DiagnosticList& diags) {
  if (auto v = f.length("handover")) r.handover_m = *v;
  if (auto v = f.length("final")) r.final_m = *v;
  if (auto v = f.number("gain")) r.gain = *v;
  if (auto v = f.number("heading_tolerance_deg")) r.heading_tolerance_rad = degToRad(*v);
  if (auto v = f.number("bank_tolerance_deg")) r.bank_tolerance_rad = degToRad(*v);
  if (auto v = f.length("goal_height")) r.goal_height_m = *v;
  if (auto v = f.length("touchdown_margin")) rules.touchdown_margin_m = *v;
  if (auto v = f.length("volume_clearance")) rules.volume_clearance_m = *v;
  if (auto v = f.number("calm_heading_deg")) r.calm_heading_rad = wrapPi(degToRad(*v));
  if (f.has("landing_headings_deg"))
    if (auto list = f.numbers("landing_headings_deg"))
      for (double h : *list) r.landing_headings_rad.push_back(wrapPi(degToRad(h)));
  if (auto v = f.speed("max_crosswind")) rules.max_crosswind_ms = *v;
  f.rejectUnknownKeys();
  if (!(r.final_m > 0.0 && r.final_m <= r.handover_m))
    diags.error("\"final_approach\": final must be positive and not above handover");
  if (!(r.gain > 0.0 && r.gain <= 5.0)) diags.error("\"final_approach.gain\" must be between 0 and 5");
  if (!(r.goal_height_m >= 0.0)) diags.error("\"final_approach.goal_height\" must not be negative");
  if (!(rules.touchdown_margin_m >= 0.0 && rules.touchdown_margin_m <= 500.0))
    diags.error("\"final_approach.touchdown_margin\" must be from 0 to 500 m");
  if (!(rules.volume_clearance_m >= 0.0 && rules.volume_clearance_m <= 500.0))
    diags.error("\"final_approach.volume_clearance\" must be from 0 to 500 m (1640 ft)");
}

/// The "pattern" section: the decision height and the rules that keep turns
/// high (both verifiers enforce them; the simulator only reads them).
void readPattern(JsonObject& p, Site& site, DiagnosticList& diags) {
  FinalApproachRules& r = site.final_approach;
  if (auto v = p.length("decision_height")) site.decision_height_m = *v;
  const auto below = p.length("max_bank_below");
  const auto limit = p.number("max_bank_below_deg");
  if (below.has_value() != limit.has_value())
    diags.error("\"pattern\": give \"max_bank_below_ft\" (or _m) and \"max_bank_below_deg\" together, e.g. 1000 ft and 15");
  if (below && limit) {
    r.low_bank_height_m = *below;
    r.low_bank_limit_rad = degToRad(*limit);
    if (!(*below > 0.0)) diags.error("\"pattern.max_bank_below\" must be above the ground");
    if (!(*limit > 0.0 && *limit <= 60.0)) diags.error("\"pattern.max_bank_below_deg\" must be from 0 to 60 degrees");
  }
  if (auto v = p.number("handover_heading_tolerance_deg")) {
    r.handover_heading_tolerance_rad = degToRad(*v);
    if (!(*v > 0.0 && *v <= 180.0))
      diags.error("\"pattern.handover_heading_tolerance_deg\" must be from 0 to 180 degrees");
  }
  p.rejectUnknownKeys();
  if (!(site.decision_height_m > 0.0)) diags.error("\"pattern.decision_height\" must be above the ground");
}

/// "alternate", "time_zone" and "max_variable_wind".
void readBriefingKeys(JsonObject& root, Site& site, DiagnosticList& diags) {
  if (auto v = root.string("alternate")) {
    site.alternate = *v;
    if (std::string why = textProblem(*v, true); !why.empty()) diags.error("\"alternate\" " + why);
  }
  if (auto v = root.string("time_zone")) {
    try {
      checkTimeZone("\"time_zone\"", *v);
      site.time_zone = *v;
    } catch (const InputError& e) {
      diags.error(e.what());
    }
  } else {
    diags.warning("no \"time_zone\": forecast times are shown in UTC (add e.g. \"time_zone\": \"America/Los_Angeles\")");
  }
  if (auto v = root.speed("max_variable_wind")) {
    site.max_variable_wind_ms = *v;
    if (!(*v >= 0.0 && *v < 30.0)) diags.error("\"max_variable_wind\" must be from 0 to 30 m/s (58 kt)");
  }
}

/// Every section after the origin (which the frame needs first).
void readSections(JsonObject& root, Site& site, DiagnosticList& diags) {
  if (auto opening = root.object("opening", true)) readOpening(*opening, site, diags);
  if (auto c = root.object("canopy")) readCanopy(*c, site.canopy, diags);
  if (auto w = root.object("wind"))
    if (auto v = readWindObject(*w, diags)) site.wind = WindProfile(*v);
  if (auto w = root.object("workspace")) readWorkspace(*w, site.workspace, diags);
  if (auto f = root.object("final_approach")) readFinalApproach(*f, site.final_approach, site.landing_rules, diags);
  if (auto p = root.object("pattern")) readPattern(*p, site, diags);
  if (auto l = root.object("load")) readLoad(*l, site, diags);
  if (auto p = root.object("planner")) site.planner_section = p->asJson();  // the planner reads it
  readBriefingKeys(root, site, diags);
  root.rejectUnknownKeys();
  if (site.opening.height_m > site.workspace.ceiling_m)
    diags.error("the opening height (" + fmt(site.opening.height_m) + " m) is above the workspace ceiling (" +
                fmt(site.workspace.ceiling_m) + " m)");
}

}  // namespace

std::unique_ptr<Site> loadSite(const std::string& path, DiagnosticList& out) {
  DiagnosticList diags(path);
  auto site = std::make_unique<Site>();
  site->file = path;
  auto doc = readJsonFile(path, diags);
  std::optional<JsonObject> root;
  if (doc) root.emplace(*doc, "", diags);
  if (root && root->valid()) readIdentity(*root, path, *site, diags);
  if (!root || !root->valid() || diags.hasErrors()) {
    out.append(diags);
    return nullptr;
  }
  site->frame = std::make_unique<LocalFrame>(site->origin);
  readSections(*root, *site, diags);
  if (!site->map_path.empty() && !diags.hasErrors()) {
    // The map's own error names the map; this one names the site file that points to it.
    std::error_code ec;
    if (!fs::exists(site->map_path, ec))
      diags.error("\"map\" points to " + site->map_path +
                  ", which does not exist; give the map's path relative to this site file's folder");
    site->map = loadSiteMap(site->map_path, *site->frame, diags);
    if (!diags.hasErrors()) checkSiteConsistency(*site, diags);
  }
  out.append(diags);
  if (out.hasErrors()) return nullptr;
  return site;
}

std::unique_ptr<Site> loadSiteOrThrow(const std::string& path, std::vector<Diagnostic>* warnings) {
  DiagnosticList diags(path);
  auto site = loadSite(path, diags);
  if (!site) throw InputError(diags);
  if (warnings)
    for (const auto& d : diags.items())
      if (d.severity == Diagnostic::Severity::kWarning) warnings->push_back(d);
  return site;
}

std::unique_ptr<Site> squareLandingSite(const std::string& file, const std::string& name, GeoPoint centre,
                                        double elevation_m, double half_width_m, double reach_m, double ceiling_m) {
  auto site = std::make_unique<Site>();
  site->file = file;
  site->name = name;
  site->origin = centre;
  site->field_elevation_m = elevation_m;
  site->frame = std::make_unique<LocalFrame>(site->origin);
  SiteFeature lz;
  lz.name = "Landing square";
  lz.kind = FeatureKind::kLandingArea;
  const double a = half_width_m;
  Polygon2 square;
  for (auto [x, y] : {std::pair{-a, -a}, {a, -a}, {a, a}, {-a, a}}) square.push_back(Point2(x, y));
  lz.drawn = lz.area = Area({PolygonWithHoles2(square)});
  site->map.path = file;
  site->map.features.push_back(lz);
  site->workspace = {-reach_m, reach_m, -reach_m, reach_m, ceiling_m};
  site->opening.height_m = ceiling_m / 2;  // a placeholder inside the workspace: the caller gives the opening
  DiagnosticList diags(file);
  checkSiteConsistency(*site, diags);
  if (diags.hasErrors()) throw InputError(diags);
  return site;
}

namespace {
std::string latitudeFirstHint(const Site& site, const CGAL::Bbox_2& b) {
  if (!site.frame) return "";
  try {
    const GeoPoint c = site.frame->toGeo({(b.ymin() + b.ymax()) / 2, (b.xmin() + b.xmax()) / 2});
    return latitudeFirstHint(c.lon_deg, c.lat_deg, site.origin);
  } catch (const std::runtime_error&) {
    return "";  // a hint only: the error stands without it
  }
}
}  // namespace

void checkSiteConsistency(const Site& site, DiagnosticList& diags) {
  DiagnosticList local(site.map_path);
  const SiteFeature* landing = nullptr;
  for (const auto& f : site.map.features)
    if (f.kind == FeatureKind::kLandingArea && !landing) landing = &f;
  if (!landing) local.error("no landing area: add a feature with \"kind\": \"landing_area\"");

  const Workspace& ws = site.workspace;
  for (const auto& f : site.map.features) {
    const CGAL::Bbox_2& b = f.area.bbox();
    // "Far" outside: more than the workspace's own size away.
    double margin = std::max(ws.north_max - ws.north_min, ws.east_max - ws.east_min);
    if (b.xmin() > ws.east_max + margin || b.xmax() < ws.east_min - margin || b.ymin() > ws.north_max + margin ||
        b.ymax() < ws.north_min - margin)
      local.error("lies far outside the workspace (is the origin or the map right?)" + latitudeFirstHint(site, b), f.index,
                  f.name);
    if (f.kind == FeatureKind::kLandingArea) {
      if (b.xmin() < ws.east_min || b.xmax() > ws.east_max || b.ymin() < ws.north_min || b.ymax() > ws.north_max)
        local.error("landing area extends outside the workspace", f.index, f.name);
      continue;
    }
    if (!landing || f.band.floor_m > site.final_approach.goal_height_m) continue;
    // A no-fly volume at the ground that covers the whole landing area leaves nowhere to land.
    Point2 c = landing->drawn.centroid();
    if (f.area.contains(c.y(), c.x()))
      local.error("covers the landing area '" + landing->name + "' at the ground", f.index, f.name);
  }
  diags.append(local);

  DiagnosticList own(site.file);
  // Why an opening point is unusable, or "".
  auto openingProblem = [&](const FlightState& s) -> std::string {
    const std::string where = " (" + fmt(s.north) + " m N, " + fmt(s.east) + " m E, " + fmt(s.h) + " m)";
    if (!ws.contains(s.north, s.east, s.h)) return "outside the workspace" + where;
    for (const auto& f : site.map.features)
      if (f.kind == FeatureKind::kNoFly && f.band.contains(s.h) && f.area.contains(s.north, s.east))
        return "inside no-fly volume " + std::to_string(f.index) + " '" + f.name + "'" + where;
    return "";
  };
  if (site.opening.kind == OpeningSpec::Kind::kFixed) {
    if (std::string why = openingProblem(site.openingState(site.wind)); !why.empty())
      own.error("the opening point is " + why);
  } else if (landing) {
    // The upwind rule moves the opening with the wind: sweep every direction.
    std::map<std::string, std::vector<int>> bad;  // problem -> directions
    for (int deg = 0; deg < 360; deg += 5) {
      const WindProfile wind(WindVector::fromDirection(degToRad(deg), 5.0));
      if (std::string why = openingProblem(site.openingState(wind)); !why.empty())
        bad[why.substr(0, why.find(" ("))].push_back(deg);
    }
    for (const auto& [why, dirs] : bad) {
      std::string list;
      for (size_t i = 0; i < dirs.size(); ++i) {
        size_t j = i;
        while (j + 1 < dirs.size() && dirs[j + 1] == dirs[j] + 5) ++j;
        char buf[32];
        std::snprintf(buf, sizeof buf, i == j ? "%03d" : "%03d-%03d", dirs[i], dirs[j]);
        list += (list.empty() ? "" : ", ") + std::string(buf);
        i = j;
      }
      own.warning("with the upwind opening rule, a wind from " + list + " deg puts the opening " + why +
                  ": those conditions will have no plan (change opening.distance or use a fixed opening)");
    }
  }
  diags.append(own);
}

}  // namespace dzbrief
