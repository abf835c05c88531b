// dzbrief: safe canopy landing patterns and briefing sheets for a dropzone.

#include <ompl/util/Console.h>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "core/diagnostics.h"

#ifndef DZBRIEF_VERSION
#define DZBRIEF_VERSION "dev"
#endif

namespace {

const char* kHelp = R"(usage: dzbrief COMMAND [options]

commands:
  brief    the day's briefing sheets: dzbrief brief --site sites/elsinore.json --out DIR
  plan     plan and verify one landing: dzbrief plan --site sites/paper-sample.json --out DIR
  site     check or render a site: dzbrief site check sites/elsinore.json
  bench    the paper's runtime and sensitivity analyses, methods side by side
  compare  a FlySight canopy flight against the planner (cost and ROG)
  forecast download the day's Open-Meteo forecast for a site: dzbrief forecast --site S --out F
  verify   put any trajectory through the independent safety check: dzbrief verify --site S --track plan.csv

Run "dzbrief COMMAND --help" for a command's options.

exit status: 0 success, 1 no safe plan, 2 bad input, 3 internal error,
             4 the machine (disk full, no permission, output folder in use)
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace dzbrief;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::fputs(kHelp, args.empty() ? stderr : stdout);
    return args.empty() ? kExitBadInput : kExitOk;
  }
  if (args[0] == "--version") {
    std::printf("dzbrief %s\n", DZBRIEF_VERSION);
    return kExitOk;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  try {
    if (command == "plan") return planCommand(args);
    if (command == "brief") return briefCommand(args);
    if (command == "site") return siteCommand(args);
    if (command == "bench") return benchCommand(args);
    if (command == "compare") return compareCommand(args);
    if (command == "forecast") return forecastCommand(args);
    if (command == "verify") return verifyCommand(args);
    std::fprintf(stderr, "dzbrief: error: unknown command \"%s\" (see dzbrief --help)\n", command.c_str());
    return kExitBadInput;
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
