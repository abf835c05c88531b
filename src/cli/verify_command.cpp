#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "core/diagnostics.h"
#include "core/file_io.h"
#include "core/units.h"
#include "verify/independent_check.h"

namespace dzbrief {

namespace {

const char* kDescription =
    "Puts any trajectory in the plan.csv contract through the independent safety\n"
    "check: a plan from dzbrief or another tool, a pattern drawn by hand, an edited\n"
    "plan. It re-flies the track with RK4 from its first row with its own bank\n"
    "(the canopy model must reproduce it within 0.5 m and 1 deg), and checks the\n"
    "track and the re-flight against every rule of the site: the canopy's bank\n"
    "limit, the workspace, every no-fly volume (GEOS), the final-approach heading\n"
    "and bank below the final height, and touchdown in the landing area at least\n"
    "the site's margin inside its edge. Writes nothing.\n\n"
    "The track: a CSV with the columns t_s,north_m,east_m,h_m,heading_deg,bank_deg\n"
    "(metres from the site origin and above the landing area, compass degrees,\n"
    "bank positive right, held from each row on); lat_deg,lon_deg are checked\n"
    "against north/east when present; wind_north_ms,wind_east_ms give the wind by\n"
    "height when no wind flag does (default: those columns, else the site's wind).";

const char* kExits =
    "exit status of verify: 0 the track is safe; 1 it is not (the first broken\n"
    "rule, with its time and place, is printed); 2 bad input";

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

int runVerify(const Args& args) {
  const std::string site_path = args.required("site");
  const std::string track_path = args.required("track");
  auto site = loadSiteForCommand(site_path);
  PlanRequest in = requestFromFlags(*site, args);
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

}  // namespace

Subcommand declareVerifyCommand(CLI::App& root) {
  CLI::App* app = addSubcommand(root, "verify", "Put any trajectory through the independent safety check: dzbrief verify --site S --track F", kDescription, kExits);
  declareSiteFlag(*app);
  addValueFlag(*app, "track", "FILE", "The trajectory (required)", "Required");
  declareCanopyFlags(*app);
  declarePointWindFlags(*app);
  declareForecastWindFlags(*app, false);
  return {app, runVerify};
}

}  // namespace dzbrief
