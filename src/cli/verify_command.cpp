#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "cli/commands.h"
#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/units.h"
#include "verify/independent_check.h"

namespace dzbrief {

namespace {

const char* kVerifyHelp = R"(usage: dzbrief verify --site SITE.json --track FILE [wind flags] [--speed V] [--glide LD]

Puts any trajectory in the plan.csv contract through the independent safety
check: a plan from dzbrief or another tool, a pattern drawn by hand, an edited
plan. It re-flies the track with RK4 from its first row with its own bank
(the canopy model must reproduce it within 0.5 m and 1 deg), and checks the
track and the re-flight against every rule of the site: the canopy's bank
limit, the workspace, every no-fly volume (GEOS), the final-approach heading
and bank below the final height, and touchdown in the landing area at least
the site's margin inside its edge. Writes nothing.

The track: a CSV with the columns t_s,north_m,east_m,h_m,heading_deg,bank_deg
(metres from the site origin and above the landing area, compass degrees,
bank positive right, held from each row on); lat_deg,lon_deg are checked
against north/east when present; wind_north_ms,wind_east_ms give the wind by
height when no wind flag does.

options:
  --site SITE.json      the site file (required)
  --track FILE          the trajectory (required)
  --wind-from DEG --wind-speed VALUE, or --winds FILE [...] with --station,
  --hour, --from, --to, --date: the wind, as for dzbrief plan (default: the
                        track's wind columns, else the site's wind)
  --speed V  --glide LD the canopy (default: the site's)

exit status:
  0  the track is safe
  1  it is not: the first broken rule, with its time and place, is printed
  2  bad input
)";

std::vector<std::string> cellsOf(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string c; std::getline(in, c, ',');) out.push_back(c);
  return out;
}

struct TrackFile {
  std::vector<TrackRow> rows;
  std::vector<WindLevel> wind;  // from the wind columns, if any
};

TrackFile readTrack(const std::string& path, const LocalFrame& frame) {
  std::string text, error;
  if (!readTextFile(path, text, error, 256u << 20)) throw InputError(error);
  std::istringstream in(text);
  std::string header;
  std::getline(in, header);
  if (!header.empty() && header.back() == '\r') header.pop_back();
  std::map<std::string, size_t> col;
  const std::vector<std::string> names = cellsOf(header);
  for (size_t i = 0; i < names.size(); ++i) col[names[i]] = i;
  for (const char* need : {"t_s", "north_m", "east_m", "h_m", "heading_deg", "bank_deg"})
    if (!col.count(need))
      throw InputError(path + ": the header has no \"" + need +
                       "\" column (a track needs t_s,north_m,east_m,h_m,heading_deg,bank_deg; see dzbrief verify --help)");
  const bool geo = col.count("lat_deg") && col.count("lon_deg");
  const bool wind = col.count("wind_north_ms") && col.count("wind_east_ms");
  TrackFile out;
  std::string line;
  for (size_t line_no = 2; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = cellsOf(line);
    auto value = [&](const char* name) {
      const size_t i = col.at(name);
      if (i >= cells.size()) throw InputError(path + ": line " + std::to_string(line_no) + " has no " + name);
      return parseNumber(path + ": line " + std::to_string(line_no) + ", " + name, cells[i]);
    };
    TrackRow r{value("t_s"), value("north_m"), value("east_m"), value("h_m"), wrapPi(degToRad(value("heading_deg"))),
               degToRad(value("bank_deg"))};
    if (geo) {
      const LocalPoint p = frame.toLocal({value("lat_deg"), value("lon_deg")});
      if (std::hypot(p.north - r.north, p.east - r.east) > 1.0)
        throw InputError(path + ": line " + std::to_string(line_no) +
                         ": lat_deg/lon_deg are more than 1 m from north_m/east_m in this site's frame (is it the right site?)");
    }
    if (wind && (out.wind.empty() || std::abs(out.wind.back().height_m - r.h) > 1.0))
      out.wind.push_back({r.h, {value("wind_north_ms"), value("wind_east_ms")}});
    out.rows.push_back(r);
  }
  if (out.rows.size() < 2) throw InputError(path + ": a track needs at least 2 rows");
  return out;
}

}  // namespace

int verifyCommand(const std::vector<std::string>& argv) {
  std::vector<FlagSpec> flags;
  for (const auto& f : kConditionFlags)
    if (f.name == "site" || f.name == "wind-from" || f.name == "wind-speed" || f.name == "speed" || f.name == "glide" ||
        f.name == "help" || f.name == "winds" || f.name == "station" || f.name == "hour" || f.name == "from" ||
        f.name == "to" || f.name == "date")
      flags.push_back(f);
  flags.push_back({"track"});
  Args args(argv, flags);
  if (args.has("help")) {
    std::fputs(kVerifyHelp, stdout);
    return kExitOk;
  }
  args.rejectPositional("verify");
  const std::string site_path = args.required("site", "verify", "SITE.json");
  const std::string track_path = args.required("track", "verify", "FILE");
  auto site = loadSiteOrThrow(site_path);
  PlanInputs in = inputsFromFlags(*site, args);
  const TrackFile track = readTrack(track_path, *site->frame);
  if (std::vector<WindCondition> winds = windsFromFlags(*site, args); !winds.empty()) {
    if (winds.size() != 1) throw InputError("the winds hold " + std::to_string(winds.size()) + " times; pick one with --hour or --from/--to");
    in.wind = winds.front().wind;
  } else if (!args.has("wind-from") && !track.wind.empty()) {
    in.wind = WindProfile(track.wind);
  }
  const IndependentVerdict v = checkTrackIndependently(*site, in.canopy, in.wind, track.rows);
  if (v.verified) {
    std::printf("%s: safe: every rule of %s holds (re-flown by RK4 every %.2f s; the track is within %.2f m of it)\n",
                track_path.c_str(), site->name.c_str(), v.step_s, v.max_track_deviation_m);
    return kExitOk;
  }
  std::printf("%s: NOT SAFE: %s\n", track_path.c_str(), v.failure->describe().c_str());
  return kExitNoSafePlan;
}

}  // namespace dzbrief
