#include "load/load_file.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "core/json_reader.h"
#include "core/unit_words.h"
#include "core/units.h"
#include "site/site_map.h"

namespace dzbrief {

namespace {

std::string classNames(const Site& site) {
  std::string out;
  for (const auto& [name, params] : site.canopy_classes) out += (out.empty() ? "\"" : ", \"") + name + "\"";
  return out.empty() ? "none (add a \"load\": {\"canopy_classes\": {...}} section to the site file)" : out;
}

void readCanopyFigures(JsonObject& o, CanopyParams& c, DiagnosticList& diags) {
  const std::string at = "\"" + o.where() + ".";
  if (auto v = o.string("name")) c.name = *v;
  if (auto v = o.speed("airspeed", true)) c.airspeed_ms = *v;
  if (auto v = o.number("glide_ratio", true)) c.glide_ratio = *v;
  if (auto v = o.number("max_bank_deg", true)) c.max_bank_rad = degToRad(*v);
  o.rejectUnknownKeys();
  if (std::string why = airspeedProblem(c.airspeed_ms); !why.empty()) diags.error(at + "airspeed\": " + why);
  if (std::string why = glideRatioProblem(c.glide_ratio); !why.empty()) diags.error(at + "glide_ratio\": " + why);
  if (std::string why = bankLimitProblem(c.max_bank_rad); !why.empty()) diags.error(at + "max_bank_deg\": " + why);
}

LoadJumperSpec readJumper(const nlohmann::json& value, size_t i, const Site& site, DiagnosticList& diags) {
  LoadJumperSpec j;
  JsonObject o(value, fmt::format("jumpers[{}]", i), diags);
  if (!o.valid()) return j;
  if (auto v = o.string("name", true)) {
    j.name = *v;
    if (std::string why = textProblem(*v); !why.empty()) diags.error("\"" + o.where() + ".name\" " + why);
  }
  const std::string who = j.name.empty() ? o.where() : o.where() + " (" + j.name + ")";
  const nlohmann::json* canopy = o.value("canopy", true);
  if (canopy && canopy->is_string()) {
    j.canopy_class = canopy->get<std::string>();
    const auto& classes = site.canopy_classes;
    if (std::none_of(classes.begin(), classes.end(), [&](const auto& c) { return c.first == j.canopy_class; }))
      diags.error(fmt::format("{}: canopy class \"{}\" is not in the site file {}; its classes are {}. Name one of "
                              "them, or give the canopy's figures: {{\"airspeed_ms\", \"glide_ratio\", \"max_bank_deg\"}}",
                              who, j.canopy_class, site.file, classNames(site)));
  } else if (auto c = canopy ? o.object("canopy") : std::nullopt) {
    CanopyParams params;
    params.name = j.name + "'s canopy";
    readCanopyFigures(*c, params, diags);
    j.canopy = params;
  }
  if (auto h = o.length("opening_height", true)) {
    j.opening_height_m = *h;
    if (!(*h >= 100.0 && *h <= site.workspace.ceiling_m))
      diags.error(fmt::format("{}: opening height {} is outside 330 ft (100 m) to the site's workspace ceiling, {}", who,
                              heightWords(*h), heightWords(site.workspace.ceiling_m)));
  }
  if (auto p = o.object("opening")) {
    auto north = p->number("north_m"), east = p->number("east_m");
    auto lat = p->number("lat_deg"), lon = p->number("lon_deg");
    if (auto hdg = p->number("heading_deg")) j.opening_heading_rad = wrapPi(degToRad(*hdg));
    p->rejectUnknownKeys();
    if (north && east && !lat && !lon)
      j.opening = LocalPoint{*north, *east};
    else if (lat && lon && !north && !east)
      j.opening = site.frame->toLocal({*lat, *lon});
    else
      diags.error(who + ": \"opening\" needs north_m and east_m, or lat_deg and lon_deg (one pair)");
  }
  if (auto t = o.number("exit_s")) {
    j.exit_s = *t;
    if (!(*t >= 0.0 && *t <= 600.0)) diags.error(fmt::format("{}: \"exit_s\" is {}; give 0 to 600 s", who, *t));
  }
  o.rejectUnknownKeys();
  return j;
}

}  // namespace

LoadSpec loadLoadFile(const std::string& path, const Site& site) {
  DiagnosticList diags(path);
  LoadSpec load;
  load.file = path;
  auto doc = readJsonFile(path, diags);
  if (!doc) throw InputError(diags);
  JsonObject root(*doc, "", diags);
  if (!root.valid()) throw InputError(diags);
  root.string("$schema");
  if (auto v = root.string("name", true)) {
    load.name = *v;
    if (std::string why = textProblem(*v); !why.empty()) diags.error("\"name\" " + why);
  }
  if (auto v = root.length("exit_height")) load.exit_height_m = *v;
  if (root.has("exit_spacing_s") && root.has("exit_spacing_m"))
    diags.error("give \"exit_spacing_s\" or \"exit_spacing_m\", not both");
  if (auto v = root.speed("aircraft_ground_speed")) load.aircraft_ground_speed_ms = *v;
  if (!(load.aircraft_ground_speed_ms >= 20.0 && load.aircraft_ground_speed_ms <= 100.0))
    diags.error(fmt::format("\"aircraft_ground_speed\" is {:.0f} kt; give 40 to 190 kt (20 to 100 m/s)",
                            msToKnots(load.aircraft_ground_speed_ms)));
  if (auto v = root.number("exit_spacing_s")) load.exit_spacing_s = *v;
  if (auto v = root.number("exit_spacing_m")) load.exit_spacing_s = *v / load.aircraft_ground_speed_ms;
  if (!(load.exit_spacing_s >= 0.0 && load.exit_spacing_s <= 120.0))
    diags.error(fmt::format("the exit spacing is {:.1f} s; give 0 to 120 s (\"exit_spacing_s\"), or metres along "
                            "the jump run (\"exit_spacing_m\")",
                            load.exit_spacing_s));
  if (auto run = root.object("jump_run")) {
    if (const nlohmann::json* h = run->value("heading_deg"); h && h->is_string()) {
      if (h->get<std::string>() != "into_wind")
        diags.error("\"jump_run.heading_deg\" is a compass heading in degrees, or \"into_wind\"");
    } else if (h && h->is_number() && std::isfinite(h->get<double>())) {
      load.jump_run_heading_rad = wrapPi(degToRad(h->get<double>()));
    } else if (h) {
      diags.error("\"jump_run.heading_deg\" is a compass heading in degrees, or \"into_wind\"");
    }
    if (auto v = run->length("offset")) load.jump_run_offset_m = *v;
    if (auto v = run->length("first_opening_along")) load.first_opening_along_m = *v;
    run->rejectUnknownKeys();
    for (double v : {load.jump_run_offset_m, load.first_opening_along_m})
      if (!(std::abs(v) <= 5000.0)) diags.error("\"jump_run\": offsets and distances must be within 5000 m of the target");
  }
  const nlohmann::json* list = root.value("jumpers", true);
  if (list && list->is_array() && !list->empty()) {
    for (size_t i = 0; i < list->size(); ++i) load.jumpers.push_back(readJumper((*list)[i], i, site, diags));
  } else if (list) {
    diags.error("\"jumpers\" must be a non-empty array of jumpers in exit order, e.g. [{\"name\": \"Ann\", "
                "\"canopy\": \"sport\", \"opening_height_ft\": 3300}]");
  }
  root.rejectUnknownKeys();
  std::set<std::string> names;
  for (size_t i = 0; i < load.jumpers.size(); ++i)
    if (!load.jumpers[i].name.empty() && !names.insert(load.jumpers[i].name).second)
      diags.error(fmt::format("jumpers[{}]: the name \"{}\" is used twice; each jumper's files go in a folder named "
                              "after them, so give each a name of their own",
                              i, load.jumpers[i].name));
  if (load.jumpers.size() > 40) diags.error(fmt::format("{} jumpers: dzbrief plans loads of up to 40", load.jumpers.size()));
  if (load.exit_height_m > feetToMetres(25000.0) || load.exit_height_m < 0)
    diags.error("\"exit_height\" must be from 0 to 25000 ft above the landing area");
  for (size_t i = 0; i < load.jumpers.size(); ++i)
    if (load.jumpers[i].opening_height_m > load.exit_height_m)
      diags.error(fmt::format("jumpers[{}] ({}): opens above the exit height", i, load.jumpers[i].name));
  if (diags.hasErrors()) throw InputError(diags);
  return load;
}

double freefallSeconds(double exit_m, double opening_m) {
  const double drop_ft = metresToFeet(std::max(0.0, exit_m - opening_m));
  const double falling = drop_ft <= 1000.0 ? 10.0 * drop_ft / 1000.0 : 10.0 + 5.5 * (drop_ft - 1000.0) / 1000.0;
  return falling + 3.0;
}

std::vector<LoadJumper> loadJumpers(const LoadSpec& load, const Site& site, const WindProfile& wind) {
  std::vector<LoadJumper> out;
  if (load.jumpers.empty()) return out;
  const double first_h = load.jumpers.front().opening_height_m;
  double heading = 0.0;
  if (load.jump_run_heading_rad) {
    heading = *load.jump_run_heading_rad;
  } else {
    const WindVector w = wind.at(first_h);
    heading = w.isCalm() ? site.final_approach.finalHeading(w) : wrapPi(w.fromRad());
  }
  const LocalPoint target = site.landingTarget();
  const double right = heading + kPi / 2;
  for (size_t i = 0; i < load.jumpers.size(); ++i) {
    const LoadJumperSpec& spec = load.jumpers[i];
    LoadJumper j;
    j.name = spec.name;
    j.exit_index = i;
    j.canopy_label = spec.canopy ? spec.canopy->name : spec.canopy_class;
    if (spec.canopy) {
      j.canopy = *spec.canopy;
    } else {
      for (const auto& [name, params] : site.canopy_classes)
        if (name == spec.canopy_class) j.canopy = params;
    }
    j.exit_clock_s = spec.exit_s ? *spec.exit_s : i * load.exit_spacing_s;
    j.opening_clock_s = j.exit_clock_s + freefallSeconds(load.exit_height_m, spec.opening_height_m);
    j.opening.h = spec.opening_height_m;
    j.opening.heading = spec.opening_heading_rad.value_or(heading);
    if (spec.opening) {
      j.opening.north = spec.opening->north;
      j.opening.east = spec.opening->east;
    } else {
      // The aircraft flies the jump run at its ground speed; each jumper
      // opens below the point they left it.
      const double along = load.first_opening_along_m + j.exit_clock_s * load.aircraft_ground_speed_ms;
      j.opening.north = target.north + along * std::cos(heading) + load.jump_run_offset_m * std::cos(right);
      j.opening.east = target.east + along * std::sin(heading) + load.jump_run_offset_m * std::sin(right);
    }
    out.push_back(j);
  }
  const double zero = std::min_element(out.begin(), out.end(), [](const LoadJumper& a, const LoadJumper& b) {
                        return a.opening_clock_s < b.opening_clock_s;
                      })->opening_clock_s;
  for (LoadJumper& j : out) {
    j.opening_clock_s -= zero;
    j.exit_clock_s -= zero;
  }
  return out;
}

}  // namespace dzbrief
