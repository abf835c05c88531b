#pragma once
// Winds from the sources a morning briefing starts from: a profile CSV, a
// METAR, a NOAA winds-aloft (FB) bulletin, or an Open-Meteo forecast saved as
// JSON. Every source becomes one or more WindConditions: a profile with
// heights above the landing area plus what the sheet must say about it (the
// source, its valid time, gusts, and anything that was reinterpreted).
// Errors name the file, the line or field, and the problem.
//
// Formats are detected by their structure, never by a token somewhere in the
// text: a file that is none of them is refused.

#include <optional>
#include <string>
#include <vector>

#include "canopy/wind.h"
#include "core/time.h"

namespace dzbrief {

/// What a source covers.
enum class WindCoverage {
  kSurface,  ///< one observed surface wind (METAR)
  kAloft,    ///< levels aloft only, none near the ground (FB)
  kProfile,  ///< from the ground up (a profile CSV, an Open-Meteo forecast)
};

/// One condition a source gives (an Open-Meteo file gives one per hour).
struct WindCondition {
  std::string label;   ///< for file names: "fb-ONT-2026-12-12-1000"
  std::string source;  ///< in words: "FB winds aloft ONT, based on 12 Dec 12:00Z, valid 18:00Z (for use 14-21Z)"
  WindCoverage coverage = WindCoverage::kProfile;
  WindProfile wind;
  /// The lowest level is a surface wind (a METAR, a 10 m forecast level or a
  /// CSV level at 0 ft); otherwise the lowest level aloft is used down to the ground.
  bool surface_measured = false;
  SurfaceWindSpread spread;           ///< gusts, variable direction
  std::optional<UtcTime> valid_utc;   ///< when this wind is valid (observed, or forecast for)
  std::vector<std::string> warnings;  ///< every reinterpretation: shown on the sheet and in summary.json
};

struct WindSourceOptions {
  double field_elevation_m = 0.0;  ///< to turn MSL heights into heights above the landing area
  std::string station;             ///< FB: the station's identifier, e.g. ONT
  /// Appended when an FB bulletin comes without a station: how the caller's
  /// user gives one (the command line says "--station ID").
  std::string station_advice;
  std::string time_zone = "UTC";   ///< the site's, for labels
  /// METAR and FB times give only the day of the month: the month is the one
  /// that puts them nearest this time (the briefing date, or now).
  UtcTime reference_utc{};
};

/// CSV with the header alt_ft,from_deg,speed_kt (heights above the landing area).
WindCondition parseProfileCsv(const std::string& text, const std::string& file);
/// A file of METAR/SPECI reports, one per line (wrapped lines indented); the newest is used.
WindCondition parseMetar(const std::string& text, const std::string& file, const WindSourceOptions& options);
/// The station's line of an FB bulletin: levels 3000, 6000, ... ft MSL, groups
/// placed under the header's columns.
WindCondition parseWindsAloft(const std::string& text, const std::string& file, const WindSourceOptions& options);
/// Open-Meteo hourly arrays: height levels (wind_speed_10m, ...), pressure
/// levels (wind_speed_925hPa with geopotential_height_925hPa, MSL) and wind_gusts_10m.
std::vector<WindCondition> parseOpenMeteo(const std::string& text, const std::string& file,
                                          const WindSourceOptions& options);

/// Reads `path` (a regular file, at most 64 MiB) and parses it by its structure.
std::vector<WindCondition> loadWinds(const std::string& path, const WindSourceOptions& options);

/// Several sources for one briefing: at most one surface observation (a METAR)
/// and at most one source aloft or from the ground up. The observation is the
/// wind at 0 ft; the other source's levels above 100 ft AGL follow, and the
/// profile interpolates between them (this fills FB's gap near the station).
/// Forecast levels at or below 100 ft are replaced by the observation. Each
/// condition of the upper source gives one combined condition. `names` are the
/// files, in the same order, for messages.
std::vector<WindCondition> combineWinds(const std::vector<std::vector<WindCondition>>& sources,
                                        const std::vector<std::string>& names);

/// The conditions valid from `from` to `to` inclusive (either may be absent).
/// Throws InputError when none is left, naming the range and what the file covers.
std::vector<WindCondition> selectValidTimes(std::vector<WindCondition> conditions, std::optional<UtcTime> from,
                                            std::optional<UtcTime> to, const std::string& time_zone);

}  // namespace dzbrief
