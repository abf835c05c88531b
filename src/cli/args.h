#pragma once
// Command-line flags: --name VALUE or --name=VALUE, each at most once unless
// declared repeatable.
// Every parse error is an InputError naming the flag.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dzbrief {

struct FlagSpec {
  std::string name;  ///< without the leading "--"
  bool takes_value = true;
  bool repeatable = false;  ///< may be given more than once (see Args::all)
};

class Args {
 public:
  /// Positional arguments are collected in order; flags not in `specs` are errors.
  Args(const std::vector<std::string>& argv, const std::vector<FlagSpec>& specs);

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  std::optional<std::string> get(const std::string& name) const;
  /// Every value of a repeatable flag, in the order given.
  std::vector<std::string> all(const std::string& name) const;
  const std::vector<std::string>& positional() const { return positional_; }
  /// The value of a flag `command` cannot run without; throws InputError
  /// "COMMAND: --NAME PLACEHOLDER is required (see dzbrief COMMAND --help)".
  std::string required(const std::string& name, const std::string& command, const std::string& placeholder) const;
  /// Throws InputError naming the first positional argument, if any.
  void rejectPositional(const std::string& command) const;

  std::optional<double> number(const std::string& name) const;
  std::optional<unsigned> count(const std::string& name) const;
  /// "10kt", "5ms", "5m/s", "12mph" or "20kmh", in m/s. A bare number is an
  /// error: at a US dropzone "10" may mean knots or m/s.
  std::optional<double> speed(const std::string& name) const;
  /// Exactly n comma-separated finite numbers.
  std::optional<std::vector<double>> numbers(const std::string& name, size_t n) const;

 private:
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
};

/// Parses a finite number; throws InputError mentioning `what` otherwise.
double parseNumber(const std::string& what, const std::string& text);
/// Parses a speed with its unit (see Args::speed), in m/s.
double parseSpeed(const std::string& what, const std::string& text);

}  // namespace dzbrief
