#pragma once
// FlySight 1 and FlySight 2 GPS tracks: reading, finding the canopy flight,
// and estimating from it the wind, the canopy's airspeed and glide, and the
// pilot's bank angle and cost (Fainkich et al., Sec. VI).

#include <map>
#include <string>
#include <vector>

#include "canopy/wind.h"

namespace dzbrief {

struct TrackPoint {
  double t = 0.0;  ///< seconds from the first row
  double lat = 0.0, lon = 0.0, h_msl = 0.0;
  double vel_n = 0.0, vel_e = 0.0, vel_d = 0.0;  ///< m/s, down positive
};

struct Track {
  std::string file;
  std::string format;  ///< "FlySight 1" or "FlySight 2"
  std::string start_time;  ///< UTC time of the first row
  std::vector<TrackPoint> points;
  /// Rows left out, by reason ("impossible coordinates", "a value that is not
  /// a number", "time not after the row before", "no readable time"), with
  /// the first line of each: shown in compare's summary and picture.
  std::map<std::string, size_t> dropped_rows, first_dropped_line;
  /// One sentence per reason, e.g. "3 rows with impossible coordinates (first: line 12)".
  std::vector<std::string> droppedRowNotes() const;
};

/// Reads columns by header name; LF or CRLF; extra or missing optional columns.
/// Rows with impossible coordinates, non-numbers or time that does not
/// increase are left out and counted. Throws InputError naming the file for
/// anything that is not a FlySight track, and for one whose rows are mostly
/// out of time order.
Track parseFlySight(const std::string& text, const std::string& file);
Track loadFlySight(const std::string& path);

/// The canopy flight: from deployment (or the first row, for a track that
/// starts under canopy) to landing. Indices into track.points.
struct CanopyPhase {
  size_t deploy = 0, land = 0;
  bool had_freefall = false;
};
/// Throws InputError when there is no canopy flight or it is too short.
CanopyPhase findCanopyPhase(const Track& track);

/// What the canopy flight says about the wind, the canopy and the pilot, in a
/// north/east frame with the landing point as origin.
struct CanopyFlight {
  std::vector<double> t;                 ///< seconds from deployment
  std::vector<double> north, east, h;    ///< metres; h above the landing point
  std::vector<double> heading;           ///< air-relative heading, rad
  std::vector<double> bank;              ///< estimated from the turn rate, rad
  std::vector<double> cost;              ///< running integral of bank^2 dt
  WindVector wind;                       ///< least-squares mean wind
  double airspeed_ms = 0.0;              ///< true airspeed
  double glide_ratio = 0.0;
  double landing_lat = 0.0, landing_lon = 0.0, landing_h_msl = 0.0;
};

CanopyFlight analyseCanopyFlight(const Track& track, const CanopyPhase& phase);

}  // namespace dzbrief
