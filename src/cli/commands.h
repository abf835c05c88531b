#pragma once
// The dzbrief subcommands. Each declares its flags (for parsing and --help)
// and runs from the parsed Args: it builds a request, calls a library
// function or study, and prints. Each returns the process exit status.

#include <vector>

#include "cli/command_line.h"

namespace dzbrief {

/// Exit statuses, documented in --help and the README.
enum ExitCode : int {
  kExitOk = 0,          ///< a verified plan (or every sheet) was written
  kExitNoSafePlan = 1,  ///< no safe plan for the (or some) condition
  kExitBadInput = 2,    ///< bad flags, site files, maps or other input
  kExitInternal = 3,    ///< a bug
  kExitEnvironment = 4, ///< the machine: a full disk, no permission, an output folder locked by another run
};

/// Every subcommand, declared under `root`.
std::vector<Subcommand> declareCommands(CLI::App& root);

Subcommand declarePlanCommand(CLI::App& root);
Subcommand declareBriefCommand(CLI::App& root);
Subcommand declareLoadCommand(CLI::App& root);
std::vector<Subcommand> declareSiteCommands(CLI::App& root);
Subcommand declareBenchCommand(CLI::App& root);
Subcommand declareCompareCommand(CLI::App& root);
Subcommand declareForecastCommand(CLI::App& root);
Subcommand declareVerifyCommand(CLI::App& root);

}  // namespace dzbrief
