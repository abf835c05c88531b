#include "cli/args.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "core/diagnostics.h"
#include "core/units.h"

namespace dzbrief {

std::string commandPath(const CLI::App& app) {
  if (!app.get_parent()) return "";
  const std::string parent = commandPath(*app.get_parent());
  return parent.empty() ? app.get_name() : parent + " " + app.get_name();
}

namespace {

struct Unit {
  const char* suffix;
  double factor;
};

/// The number before one of `units` (longest suffix first), times its factor.
std::optional<double> withUnit(const std::string& what, const std::string& text, const std::vector<Unit>& units) {
  for (const Unit& u : units) {
    const std::string suffix = u.suffix;
    if (text.size() > suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0)
      return parseNumber(what, text.substr(0, text.size() - suffix.size())) * u.factor;
  }
  return std::nullopt;
}

}  // namespace

Args::Args(const CLI::App& command) : app_(command), name_(commandPath(command)) {}

const CLI::Option* Args::option(const std::string& name) const {
  const CLI::Option* o = app_.get_option_no_throw("--" + name);
  if (!o) o = app_.get_option_no_throw(name);  // a positional
  if (!o) throw std::logic_error(name_ + " reads --" + name + ", which it does not declare");
  return o;
}

bool Args::declares(const std::string& name) const {
  return app_.get_option_no_throw("--" + name) || app_.get_option_no_throw(name);
}

bool Args::has(const std::string& name) const { return option(name)->count() > 0; }

std::optional<std::string> Args::get(const std::string& name) const {
  const CLI::Option* o = option(name);
  if (o->count() == 0 || o->results().empty()) return std::nullopt;
  return o->results().back();
}

std::vector<std::string> Args::all(const std::string& name) const { return option(name)->results(); }

std::string Args::required(const std::string& name) const {
  auto v = get(name);
  if (!v)
    throw InputError(name_ + ": --" + name + " " + option(name)->get_type_name() + " is required (see dzbrief " + name_ +
                     " --help)");
  return *v;
}

double parseNumber(const std::string& what, const std::string& text) {
  errno = 0;
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw InputError(what + ": \"" + text + "\" is not a finite number");
  return v;
}

double parseSpeed(const std::string& what, const std::string& text) {
  static const std::vector<Unit> units = {{"m/s", 1.0},         {"km/h", kMsPerKmh}, {"kmh", kMsPerKmh},
                                          {"mph", kMsPerMph},   {"kts", kMsPerKnot}, {"KTS", kMsPerKnot},
                                          {"kt", kMsPerKnot},   {"KT", kMsPerKnot},  {"kn", kMsPerKnot},
                                          {"ms", 1.0}};
  auto v = withUnit(what, text, units);
  if (!v) throw InputError(what + ": \"" + text + "\" needs a unit: kt, ms (m/s), mph or kmh, e.g. 10kt");
  if (*v < 0) throw InputError(what + ": \"" + text + "\" must not be negative");
  if (*v > 100.0) throw InputError(what + ": \"" + text + "\" is not a plausible speed (over 100 m/s, 194 kt)");
  return *v;
}

double parseLength(const std::string& what, const std::string& text) {
  static const std::vector<Unit> units = {{"ft", kMetresPerFoot}, {"m", 1.0}};
  if (auto v = withUnit(what, text, units)) return *v;
  return parseNumber(what, text);
}

std::vector<std::string> splitList(const std::string& what, const std::string& text) {
  std::vector<std::string> out;
  size_t pos = 0;
  while (true) {
    size_t comma = text.find(',', pos);
    std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (item.empty()) throw InputError(what + ": \"" + text + "\" has an empty item");
    out.push_back(item);
    if (comma == std::string::npos) return out;
    pos = comma + 1;
  }
}

std::optional<double> Args::number(const std::string& name) const {
  auto v = get(name);
  if (!v) return std::nullopt;
  return parseNumber("--" + name, *v);
}

std::optional<unsigned> Args::count(const std::string& name) const {
  auto v = get(name);
  if (!v) return std::nullopt;
  const std::string& t = *v;
  bool digits = !t.empty();
  for (char c : t) digits = digits && std::isdigit(static_cast<unsigned char>(c));
  if (!digits) throw InputError("--" + name + ": \"" + t + "\" is not a whole number");
  // More than 10 digits after leading zeros is too large whatever they are
  // (and strtoull's range is not ours).
  const size_t first = std::min(t.find_first_not_of('0'), t.size() - 1);
  const unsigned long long n = t.size() - first <= 10 ? std::strtoull(t.c_str() + first, nullptr, 10) : ~0ull;
  if (n > 4000000000ull) throw InputError("--" + name + ": \"" + t + "\" is too large (at most 4000000000)");
  return static_cast<unsigned>(n);
}

std::optional<double> Args::speed(const std::string& name) const {
  auto v = get(name);
  if (!v) return std::nullopt;
  return parseSpeed("--" + name, *v);
}

std::optional<std::vector<double>> Args::numbers(const std::string& name, size_t n) const {
  auto v = get(name);
  if (!v) return std::nullopt;
  std::vector<double> out;
  for (const std::string& item : splitList("--" + name, *v)) out.push_back(parseNumber("--" + name, item));
  if (out.size() != n)
    throw InputError("--" + name + ": expected " + std::to_string(n) + " comma-separated numbers, got " +
                     std::to_string(out.size()));
  return out;
}

}  // namespace dzbrief
