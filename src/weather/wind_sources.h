#pragma once
// Winds from the sources a morning briefing starts from: a profile CSV, a
// METAR, a NOAA winds-aloft (FB) bulletin, or an Open-Meteo forecast saved as
// JSON. Every source becomes one or more WindProfiles with heights above the
// landing area. Errors name the file, the line or field, and the problem.

#include <string>
#include <vector>

#include "canopy/wind.h"

namespace dzbrief {

/// One condition a forecast gives: a label (e.g. the hour) and its profile.
struct WindCondition {
  std::string label;  ///< "2026-12-12T10:00", "METAR", "profile"
  WindProfile wind;
  std::string note;   ///< e.g. "variable direction treated as calm"
};

struct WindSourceOptions {
  double field_elevation_m = 0.0;  ///< to turn MSL heights into heights above the landing area
  std::string station;             ///< FB: the station's identifier, e.g. ONT
  int hour = -1;                   ///< Open-Meteo: hour of the day to pick (-1: every hour)
};

/// CSV with the header alt_ft,from_deg,speed_kt (heights above the landing area).
WindProfile parseProfileCsv(const std::string& text, const std::string& file);
/// The wind group of a METAR (dddffKT, dddffGggKT, VRBffKT, 00000KT).
WindCondition parseMetar(const std::string& text, const std::string& file);
/// The station's line of an FB bulletin: levels 3000, 6000, ... ft MSL.
WindProfile parseWindsAloft(const std::string& text, const std::string& file, const WindSourceOptions& options);
/// Open-Meteo hourly arrays: height levels (wind_speed_10m, ...) and pressure
/// levels (wind_speed_925hPa with geopotential_height_925hPa, MSL).
std::vector<WindCondition> parseOpenMeteo(const std::string& text, const std::string& file,
                                          const WindSourceOptions& options);

/// Reads `path` and parses it by its content: JSON (Open-Meteo), a CSV with
/// the profile header, an FB bulletin, or a METAR.
std::vector<WindCondition> loadWinds(const std::string& path, const WindSourceOptions& options);

}  // namespace dzbrief
