#pragma once
// The parsed flags of one subcommand, read by name. CLI11 declares and parses
// the flags (see cli/command_line.h); this reads their values with the
// project's unit rules, and every error it throws is an InputError naming the
// flag.

#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
}

namespace dzbrief {

class Args {
 public:
  /// `command` must outlive this and must have been parsed. Asking for a
  /// flag `command` does not declare is a bug (std::logic_error), so that no
  /// command reads a flag its --help does not list.
  explicit Args(const CLI::App& command);

  /// The subcommand's path, e.g. "plan" or "site check".
  const std::string& command() const { return name_; }
  bool has(const std::string& name) const;
  /// Whether the command declares the flag at all.
  bool declares(const std::string& name) const;
  std::optional<std::string> get(const std::string& name) const;
  /// Every value of a repeatable flag or positional list, in the order given.
  std::vector<std::string> all(const std::string& name) const;
  /// The value of a flag the command cannot run without; throws InputError
  /// "COMMAND: --NAME PLACEHOLDER is required (see dzbrief COMMAND --help)".
  std::string required(const std::string& name) const;

  std::optional<double> number(const std::string& name) const;
  std::optional<unsigned> count(const std::string& name) const;
  /// A speed with its unit (see parseSpeed), in m/s.
  std::optional<double> speed(const std::string& name) const;
  /// Exactly n comma-separated finite numbers.
  std::optional<std::vector<double>> numbers(const std::string& name, size_t n) const;

 private:
  const CLI::Option* option(const std::string& name) const;

  const CLI::App& app_;
  std::string name_;
};

/// A subcommand's path below the root, e.g. "site check" ("" for the root).
std::string commandPath(const CLI::App& app);

/// Parses a finite number; throws InputError mentioning `what` otherwise.
double parseNumber(const std::string& what, const std::string& text);
/// A speed with its unit, in m/s: kt, KT, kn, kts (knots); ms, m/s; mph;
/// kmh, km/h. A bare number is an error: at a US dropzone "10" may mean
/// knots or m/s.
double parseSpeed(const std::string& what, const std::string& text);
/// A length with its unit, in metres: ft or m. A bare number is metres.
double parseLength(const std::string& what, const std::string& text);
/// Comma-separated, non-empty items.
std::vector<std::string> splitList(const std::string& what, const std::string& text);

}  // namespace dzbrief
