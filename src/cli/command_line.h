#pragma once
// The dzbrief command line: every subcommand and its flags, declared once
// with CLI11, so that --help is generated from what each command accepts.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/args.h"

namespace dzbrief {

/// One subcommand: its CLI11 app (owned by the CommandLine's root) and what
/// runs when it is chosen.
struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int(const Args&)> run;
};

class CommandLine {
 public:
  CommandLine();
  /// Parses and runs; returns the process exit status (see ExitCode). Every
  /// error is printed to stderr as "dzbrief: error: ...".
  int run(int argc, const char* const* argv);

  const CLI::App& root() const { return root_; }
  /// Every subcommand, nested ones (site check) included.
  const std::vector<Subcommand>& subcommands() const { return subcommands_; }

 private:
  int dispatch();
  CLI::App root_;
  std::vector<Subcommand> subcommands_;
};

/// Declares a subcommand of `parent` with the flags every command has
/// (-h/--help, --version, -q/--quiet). `summary` lists it in its parent's
/// --help, `description` opens its own, and `footer` (its exit statuses)
/// follows its flags.
CLI::App* addSubcommand(CLI::App& parent, const std::string& name, const std::string& summary,
                        const std::string& description, const std::string& footer);

/// The nearest of `candidates` to `given` by edit distance, if it is close
/// enough to be a likely typo; empty otherwise.
std::string nearestName(const std::string& given, const std::vector<std::string>& candidates);

}  // namespace dzbrief
