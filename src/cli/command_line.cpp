#include "cli/command_line.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "core/diagnostics.h"
#include "core/progress.h"

#ifndef DZBRIEF_VERSION
#define DZBRIEF_VERSION "dev"
#endif

namespace dzbrief {

namespace {

const char* kExitStatus =
    "exit status: 0 success, 1 no safe plan, 2 bad input, 3 internal error,\n"
    "             4 the machine (disk full, no permission, output folder in use)";

/// Lists each subcommand by its one-line summary; the full description
/// opens the subcommand's own --help.
class SummaryFormatter : public CLI::Formatter {
 public:
  std::string make_subcommand(const CLI::App* sub) const override {
    std::stringstream out;
    auto it = summaries.find(sub);
    CLI::detail::format_help(out, sub->get_display_name(), it == summaries.end() ? sub->get_description() : it->second,
                             column_width_);
    return out.str();
  }
  std::map<const CLI::App*, std::string> summaries;
};

/// The subcommand the parse stopped in (the deepest one chosen).
const CLI::App& chosenCommand(const CLI::App& root) {
  const CLI::App* app = &root;
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : app->get_subcommands()) {
      app = sub;
      deeper = true;
      break;
    }
  }
  return *app;
}

std::string commandName(const CLI::App& app) {
  const std::string path = commandPath(app);
  return path.empty() ? "dzbrief" : "dzbrief " + path;
}

/// --help of one command, its usage line naming the whole command.
std::string helpOf(const CLI::App& app) {
  return app.get_parent() ? app.help(commandName(*app.get_parent())) : app.help();
}

std::vector<std::string> longFlagsOf(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options())
    for (const std::string& n : o->get_lnames()) names.push_back("--" + n);
  return names;
}

/// CLI11's messages, in the words the rest of dzbrief uses (the flag first,
/// then what is wrong), with the nearest flag for a typo.
std::string describeParseError(const CLI::ParseError& e, const CLI::App& root) {
  const CLI::App& app = chosenCommand(root);
  const std::string where = commandName(app);
  if (dynamic_cast<const CLI::ExtrasError*>(&e)) {
    for (const std::string& extra : app.remaining()) {
      if (extra.rfind("-", 0) != 0) continue;
      const std::string flag = extra.substr(0, extra.find('='));
      const std::string near = nearestName(flag, longFlagsOf(app));
      return where + ": unknown option " + flag + (near.empty() ? "" : " (did you mean " + near + "?)") +
             " (see " + where + " --help)";
    }
    const std::vector<std::string> rest = app.remaining();
    return where + ": unexpected argument \"" + (rest.empty() ? std::string() : rest.front()) + "\" (see " + where +
           " --help)";
  }
  std::string what = e.what();
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) {
    const std::string flag = what.substr(0, what.find(':'));
    if (what.find("At Most") != std::string::npos) return flag + " is given twice";
    if (what.find("missing") != std::string::npos) return flag + " needs a value";
  }
  if (dynamic_cast<const CLI::RequiredError*>(&e) && app.get_require_subcommand_min() > 0 && app.get_subcommands().empty()) {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    const std::vector<std::string> rest = app.remaining();
    if (!rest.empty() && rest.front().rfind("-", 0) != 0) {
      const std::string near = nearestName(rest.front(), names);
      return where + ": unknown command \"" + rest.front() + "\"" + (near.empty() ? "" : " (did you mean " + near + "?)") +
             " (see " + where + " --help)";
    }
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    return where + ": give a command: " + list + " (see " + where + " --help)";
  }
  return where + ": " + what;
}

}  // namespace

std::vector<Subcommand> declareCommands(CLI::App& root) {
  std::vector<Subcommand> all = {declareBriefCommand(root), declarePlanCommand(root), declareLoadCommand(root)};
  for (Subcommand s : declareSiteCommands(root)) all.push_back(s);
  for (auto declare : {declareBenchCommand, declareCompareCommand, declareForecastCommand, declareVerifyCommand})
    all.push_back(declare(root));
  return all;
}

CLI::App* addSubcommand(CLI::App& parent, const std::string& name, const std::string& summary,
                        const std::string& description, const std::string& footer) {
  CLI::App* app = parent.add_subcommand(name, description);
  if (auto f = std::dynamic_pointer_cast<SummaryFormatter>(parent.get_formatter())) f->summaries[app] = summary;
  app->set_version_flag("--version", "dzbrief " DZBRIEF_VERSION, "Print the version and exit");
  app->add_flag("-q,--quiet", "No progress messages (errors and the result still print)");
  app->footer((footer.empty() ? std::string(kExitStatus) : footer) + "\n");
  return app;
}

std::string nearestName(const std::string& given, const std::vector<std::string>& candidates) {
  // CLI11 2.1 has no suggestions; Levenshtein distance over a few dozen flags.
  std::string best;
  size_t best_distance = std::max<size_t>(2, given.size() / 3) + 1;
  for (const std::string& c : candidates) {
    std::vector<size_t> row(c.size() + 1);
    for (size_t j = 0; j <= c.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= given.size(); ++i) {
      size_t diagonal = row[0];
      row[0] = i;
      for (size_t j = 1; j <= c.size(); ++j) {
        const size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (given[i - 1] == c[j - 1] ? 0 : 1)});
        diagonal = up;
      }
    }
    if (row[c.size()] < best_distance) {
      best_distance = row[c.size()];
      best = c;
    }
  }
  return best;
}

CommandLine::CommandLine() : root_("dzbrief plans safe canopy landing patterns and prints them as briefing sheets.", "dzbrief") {
  root_.set_version_flag("--version", "dzbrief " DZBRIEF_VERSION, "Print the version and exit");
  root_.require_subcommand(1);
  root_.footer("Run \"dzbrief COMMAND --help\" for a command's options.\n\n" + std::string(kExitStatus) + "\n");
  auto formatter = std::make_shared<SummaryFormatter>();
  formatter->column_width(34);
  root_.formatter(formatter);
  subcommands_ = declareCommands(root_);
}

int CommandLine::run(int argc, const char* const* argv) {
  try {
    root_.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(helpOf(chosenCommand(root_)).c_str(), stdout);
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(root_.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return kExitOk;
  } catch (const CLI::CallForVersion& e) {
    std::printf("%s\n", e.what());
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    if (argc <= 1) {
      std::fputs(helpOf(root_).c_str(), stderr);
      return kExitBadInput;
    }
    std::fprintf(stderr, "dzbrief: error: %s\n", describeParseError(e, root_).c_str());
    return kExitBadInput;
  }
  return dispatch();
}

int CommandLine::dispatch() {
  const CLI::App& chosen = chosenCommand(root_);
  for (const Subcommand& s : subcommands_) {
    if (s.app != &chosen) continue;
    try {
      const Args args(chosen);
      setProgressQuiet(args.has("quiet"));
      return s.run(args);
    } catch (const InputError& e) {
      std::fprintf(stderr, "dzbrief: error: %s\n", e.what());
      return kExitBadInput;
    } catch (const EnvironmentError& e) {
      std::fprintf(stderr, "dzbrief: error: %s\n", e.what());
      return kExitEnvironment;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dzbrief: internal error: %s\n", e.what());
      return kExitInternal;
    }
  }
  // A command with subcommands of its own (site) given none.
  std::fputs(helpOf(chosen).c_str(), stderr);
  return kExitBadInput;
}

}  // namespace dzbrief
