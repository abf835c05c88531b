// dzbrief site check / site render.

#include <cstdio>
#include <filesystem>

#include "cli/commands.h"
#include "cli/request_flags.h"
#include "core/diagnostics.h"
#include "core/file_io.h"
#include "planner/plan_request.h"
#include "render/site_layer.h"
#include "site/site_map.h"

namespace dzbrief {

namespace {

/// Every problem of one site file, printed; whether it has no error.
bool checkOne(const std::string& path) {
  DiagnosticList diags(path);
  auto site = loadSite(path, diags);
  if (site) readPlannerSettings(site->planner_section, diags);
  for (const auto& d : diags.items()) std::fprintf(stderr, "%s\n", d.str().c_str());
  if (!site || diags.hasErrors()) {
    size_t errors = 0;
    for (const auto& d : diags.items()) errors += d.severity == Diagnostic::Severity::kError;
    std::fprintf(stderr, "dzbrief: %s: %zu error%s\n", path.c_str(), errors, errors == 1 ? "" : "s");
    return false;
  }
  std::printf("%s: OK: %s, %zu features (%zu no-fly volumes), map %s\n", path.c_str(), site->name.c_str(),
              site->map.features.size(), site->noFlyCount(), site->map_path.c_str());
  return true;
}

/// The site's map in RFC 7946 orientation, written to a new file.
void writeOrientedMap(const std::string& site_path, const std::string& out) {
  auto site = loadSiteForCommand(site_path);
  std::error_code ec;
  if (std::filesystem::exists(out, ec))
    throw InputError("--fix-orientation: " + out + " already exists: give a new file name (dzbrief overwrites no map)");
  AtomicFileSet files;
  files.add(out, geoJsonInRfc7946Orientation(site->map_path));
  try {
    files.commit();
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("--fix-orientation: ") + e.what());
  }
  std::fprintf(stderr, "dzbrief: wrote %s (the map of %s in RFC 7946 orientation; point \"map\" at it to use it)\n",
               out.c_str(), site_path.c_str());
}

int runCheck(const Args& args) {
  const std::vector<std::string> sites = args.all("sites");
  if (args.has("fix-orientation")) {
    if (sites.size() != 1) throw InputError("--fix-orientation: give exactly one site file, not " + std::to_string(sites.size()));
    writeOrientedMap(sites.front(), *args.get("fix-orientation"));
    return kExitOk;
  }
  bool all_ok = true;
  for (const std::string& path : sites) all_ok = checkOne(path) && all_ok;
  return all_ok ? kExitOk : kExitBadInput;
}

int runRender(const Args& args) {
  const std::string out = args.required("out");
  auto site = loadSiteForCommand(*args.get("site-file"));
  AtomicFileSet files;
  files.add(out, renderSitePng(*site));
  try {
    files.commit();
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("--out: ") + e.what());
  }
  std::fprintf(stderr, "dzbrief: wrote %s\n", out.c_str());
  return kExitOk;
}

}  // namespace

std::vector<Subcommand> declareSiteCommands(CLI::App& root) {
  CLI::App* site = addSubcommand(root, "site", "Check or render sites: dzbrief site check sites/elsinore.json",
                                 "Checks or renders site definitions.", "");
  site->require_subcommand(1);
  CLI::App* check = addSubcommand(*site, "check", "Validate site files and their maps",
                                  "Validates site files and their maps and reports every problem with its file,\n"
                                  "feature and reason.",
                                  "exit status of site check: 0 every site is usable; 2 some site has an error");
  check->add_option("sites", "Site files, e.g. sites/elsinore.json")->type_name("SITE.json")
      ->required()
      ->expected(1, CLI::detail::expected_max_vector_size)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args();
  addValueFlag(*check, "fix-orientation", "NEW.geojson",
               "Write the site's GeoJSON map to a new file with RFC 7946 ring orientation (outer rings\n"
               "counter-clockwise, holes clockwise), properties kept; never overwrites a file",
               "Options");
  CLI::App* render = addSubcommand(*site, "render", "Draw a site top-down as a PNG",
                                   "Draws the site top-down: volumes labelled with their bands in ft and m,\n"
                                   "the landing area, a north arrow and a scale bar.",
                                   "exit status of site render: 0 written; 2 bad input; 4 the machine");
  render->add_option("site-file", "The site file")->type_name("SITE.json")->required();
  addValueFlag(*render, "out", "MAP.png", "Where to write the picture (required)", "Required");
  return {{check, runCheck}, {render, runRender}};
}

}  // namespace dzbrief
