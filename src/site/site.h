#pragma once
// A site definition (sites/NAME.json): where the site is, its map, and the
// defaults for the canopy, the wind and the opening point.

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "canopy/canopy_model.h"
#include "canopy/flight.h"
#include "canopy/wind.h"
#include <nlohmann/json.hpp>

#include "core/diagnostics.h"
#include "core/units.h"
#include "site/geo_frame.h"
#include "site/site_map.h"
#include "site/traffic.h"

namespace dzbrief {

/// Where the canopy opens: a fixed point, or a distance upwind of the landing
/// area (heading into the wind), which suits a jump run flown into the wind.
struct OpeningSpec {
  enum class Kind { kFixed, kUpwind };
  Kind kind = Kind::kFixed;
  LocalPoint position;       ///< kFixed
  double heading_rad = 0.0;  ///< kFixed
  double upwind_distance_m = 0.0;  ///< kUpwind
  double height_m = 1000.0;
};

/// The planning workspace: a north/east box and a ceiling.
struct Workspace {
  double north_min = -1500, north_max = 1500, east_min = -1500, east_max = 1500;
  double ceiling_m = 1500;
  bool contains(double north, double east, double h) const {
    return north >= north_min && north <= north_max && east >= east_min && east <= east_max && h >= 0.0 &&
           h <= ceiling_m;
  }
};

/// What a site demands of a landing beyond flying it: policy the simulator
/// never uses, checked by both verifiers. The site file keeps these keys in
/// its "final_approach" section.
struct LandingRules {
  double touchdown_margin_m = 0.0;  ///< touchdown at least this far inside a landing area's edge
  /// Every no-fly volume kept at least this far from the flight, beyond its
  /// own buffer: the planner keeps it (see ConstraintSet), both verifiers check it.
  double volume_clearance_m = 0.0;
  /// Largest crosswind on the final a site accepts, m/s.
  double max_crosswind_ms = std::numeric_limits<double>::infinity();
};

struct Site {
  std::string file;  ///< as given
  std::string name;
  std::string map_path;  ///< resolved against the site file's folder
  GeoPoint origin;
  double field_elevation_m = 0.0;  ///< landing area, metres MSL
  std::unique_ptr<LocalFrame> frame;
  SiteMap map;
  OpeningSpec opening;
  CanopyParams canopy;
  WindProfile wind;
  FinalApproachRules final_approach;
  LandingRules landing_rules;
  /// The pattern-entry (decision) height: the sheet marks where the plan
  /// passes it and the holding area there (the "pattern" section).
  double decision_height_m = 304.8;  // 1000 ft
  Workspace workspace;
  /// The site file's "planner" section as written (null: none); the
  /// planner reads it (see planner/plan_request.h).
  nlohmann::json planner_section;
  std::string alternate;  ///< advice when no safe plan exists
  std::string time_zone = "UTC";  ///< IANA name: forecast times are shown in it
  /// A surface wind of unknown direction (METAR VRB) up to this speed is
  /// planned as calm; above it there is no plan.
  double max_variable_wind_ms = knotsToMs(6.0);
  /// How far apart the canopies of a load keep (the "load" section).
  SeparationRule separation;
  /// Canopy classes a load file may name ("student", "sport", ...), in the
  /// site file's order; a class's figures default to the site's canopy.
  std::vector<std::pair<std::string, CanopyParams>> canopy_classes;

  /// The opening state for a wind (the upwind rule needs it).
  FlightState openingState(const WindProfile& wind) const;
  /// Centroid of the first landing area, metres north/east.
  LocalPoint landingTarget() const;
  size_t noFlyCount() const;
};

/// Reads {"from_deg", "speed_kt"|...} or {"north_ms", "east_ms"}.
std::optional<WindVector> readWindObject(class JsonObject& o, DiagnosticList& diags);

/// Loads and validates a site file and its map. Every problem found goes to
/// diags; returns nullptr if any is an error.
std::unique_ptr<Site> loadSite(const std::string& path, DiagnosticList& diags);
/// As above, throwing InputError with all errors. The warnings go to
/// `warnings` when given (the library prints nothing).
std::unique_ptr<Site> loadSiteOrThrow(const std::string& path, std::vector<Diagnostic>* warnings = nullptr);

/// A site of nothing but a square landing area, for a flight recorded where
/// dzbrief has no site file (dzbrief compare). The origin is the square's
/// centre; the workspace reaches `reach_m` each way up to `ceiling_m`. Checked
/// like any loaded site (checkSiteConsistency); throws InputError otherwise.
std::unique_ptr<Site> squareLandingSite(const std::string& file, const std::string& name, GeoPoint centre,
                                        double elevation_m, double half_width_m, double reach_m, double ceiling_m);

/// Checks that need the whole site: a landing area exists and is usable, the
/// opening point is clear (for an upwind rule, for every wind direction in 5
/// degree steps: a warning names the directions that put it in a volume or
/// outside the workspace), features lie near the workspace.
void checkSiteConsistency(const Site& site, DiagnosticList& diags);

}  // namespace dzbrief
