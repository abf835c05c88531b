#pragma once
// A load (loads/NAME.json; loads/README.md, loads/load.schema.json): the
// jumpers of one aircraft load in exit order, their canopies and opening
// heights, and the jump run. loadJumpers turns it, for a site and a wind,
// into each canopy's opening state and its time on the load's clock.

#include <optional>
#include <string>
#include <vector>

#include "canopy/canopy_model.h"
#include "canopy/wind.h"
#include "core/diagnostics.h"
#include "site/site.h"

namespace dzbrief {

struct LoadJumperSpec {
  std::string name;
  /// A class of the site file's load.canopy_classes, or "" when the figures are given.
  std::string canopy_class;
  std::optional<CanopyParams> canopy;  ///< the figures, when given in the load
  double opening_height_m = 0.0;       ///< above the landing area
  /// An explicit opening point (metres north/east of the site origin), instead of the jump run's.
  std::optional<LocalPoint> opening;
  std::optional<double> opening_heading_rad;
  /// Seconds after the first exit; nullopt: by the exit spacing.
  std::optional<double> exit_s;
};

struct LoadSpec {
  std::string file;
  std::string name;
  std::vector<LoadJumperSpec> jumpers;
  /// Exit height above the landing area (freefall ends at each jumper's opening height).
  double exit_height_m = feetToMetres(13500.0);
  double exit_spacing_s = 8.0;
  /// The aircraft's ground speed on jump run: spacing in seconds becomes metres along it.
  double aircraft_ground_speed_ms = knotsToMs(80.0);
  /// The jump run: its heading (nullopt: into the wind at the first opening
  /// height), its offset to the right of the landing target (negative: left),
  /// and where along it, from abeam the target, the first canopy opens
  /// (negative: before the target).
  std::optional<double> jump_run_heading_rad;
  double jump_run_offset_m = 0.0;
  double first_opening_along_m = -600.0;
};

/// Reads and checks a load file against `site` (its canopy classes). Throws
/// InputError naming the file, the jumper and the key, with the fix.
LoadSpec loadLoadFile(const std::string& path, const Site& site);

/// One jumper, ready to plan.
struct LoadJumper {
  std::string name;
  size_t exit_index = 0;  ///< 0 for the first out
  CanopyParams canopy;
  std::string canopy_label;  ///< the class name, or the canopy's own name
  FlightState opening;     ///< where the canopy is open and flying
  double exit_clock_s = 0.0;     ///< on the load's clock (0: the first opening)
  double opening_clock_s = 0.0;  ///< when the canopy is open
};

/// Freefall time from `exit_m` to `opening_m` above the ground: the
/// skydiver's rule of thumb of 10 s for the first 1000 ft and 5.5 s per
/// 1000 ft after (about 55 m/s, 120 mph, belly to earth), plus 3 s for the
/// canopy to open. Freefall drift is left out.
double freefallSeconds(double exit_m, double opening_m);

/// The jumpers of `load` at `site` in `wind`: their canopies, opening
/// points on the jump run (or as given) and times on the load's clock, whose
/// zero is the first opening.
std::vector<LoadJumper> loadJumpers(const LoadSpec& load, const Site& site, const WindProfile& wind);

}  // namespace dzbrief
