#include <cstdio>

#include "cli/commands.h"
#include "core/diagnostics.h"
#include "core/file_io.h"
#include "render/site_layer.h"

namespace dzbrief {

namespace {
const char* kSiteHelp = R"(usage: dzbrief site check SITE.json
       dzbrief site render SITE.json --out MAP.png

check   validates the site file and its GeoJSON map and reports every problem
        with its file, feature and reason (exit 2 if any is an error)
render  draws the site top-down: volumes labelled with their bands in ft and m,
        the landing area, a north arrow and a scale bar
)";
}  // namespace

int siteCommand(const std::vector<std::string>& argv) {
  Args args(argv, {{"out"}, {"help", false}});
  if (args.has("help") || args.positional().empty()) {
    std::fputs(kSiteHelp, args.has("help") ? stdout : stderr);
    return args.has("help") ? kExitOk : kExitBadInput;
  }
  const std::string& action = args.positional()[0];
  if (args.positional().size() != 2) throw InputError("site " + action + ": give exactly one SITE.json");
  const std::string& path = args.positional()[1];
  if (action == "check") {
    if (args.has("out")) throw InputError("site check writes nothing: --out is not used");
    DiagnosticList diags(path);
    auto site = loadSite(path, diags);
    for (const auto& d : diags.items()) std::fprintf(stderr, "%s\n", d.str().c_str());
    if (!site) {
      size_t errors = 0;
      for (const auto& d : diags.items()) errors += d.severity == Diagnostic::Severity::kError;
      std::fprintf(stderr, "dzbrief: %s: %zu error%s\n", path.c_str(), errors, errors == 1 ? "" : "s");
      return kExitBadInput;
    }
    std::printf("%s: OK: %s, %zu features (%zu no-fly volumes), map %s\n", path.c_str(), site->name.c_str(),
                site->map.features.size(), site->noFlyCount(), site->map_path.c_str());
    return kExitOk;
  }
  if (action == "render") {
    auto out = args.get("out");
    if (!out) throw InputError("site render: --out MAP.png is required");
    auto site = loadSiteOrThrow(path);
    AtomicFileSet files;
    files.add(*out, renderSitePng(*site));
    try {
      files.commit();
    } catch (const std::runtime_error& e) {
      throw InputError(std::string("--out: ") + e.what());
    }
    std::fprintf(stderr, "dzbrief: wrote %s\n", out->c_str());
    return kExitOk;
  }
  throw InputError("site: unknown action \"" + action + "\" (use check or render)");
}

}  // namespace dzbrief
