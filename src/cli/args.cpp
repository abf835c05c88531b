#include "cli/args.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "core/diagnostics.h"
#include "core/units.h"

namespace dzbrief {

Args::Args(const std::vector<std::string>& argv, const std::vector<FlagSpec>& specs) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      if (!a.empty() && a[0] == '-' && a.size() > 1 && !std::isdigit(static_cast<unsigned char>(a[1])))
        throw InputError("unknown option " + a + " (see --help)");
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2), value;
    bool inline_value = false;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    const FlagSpec* spec = nullptr;
    for (const auto& s : specs)
      if (s.name == name) spec = &s;
    if (!spec) throw InputError("unknown option --" + name + " (see --help)");
    if (values_.count(name) && !spec->repeatable) throw InputError("--" + name + " is given twice");
    if (spec->takes_value && !inline_value) {
      if (i + 1 >= argv.size() || argv[i + 1].rfind("--", 0) == 0)
        throw InputError("--" + name + " needs a value");
      value = argv[++i];
    } else if (!spec->takes_value && inline_value) {
      throw InputError("--" + name + " takes no value");
    }
    if (spec->takes_value && value.empty()) throw InputError("--" + name + " needs a value");
    values_[name].push_back(value);
  }
}

std::optional<std::string> Args::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second.back();
}

std::string Args::required(const std::string& name, const std::string& command, const std::string& placeholder) const {
  auto v = get(name);
  if (!v)
    throw InputError(command + ": --" + name + " " + placeholder + " is required (see dzbrief " + command + " --help)");
  return *v;
}

void Args::rejectPositional(const std::string& command) const {
  if (!positional_.empty()) throw InputError(command + ": unexpected argument \"" + positional_[0] + "\"");
}

std::vector<std::string> Args::all(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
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
  struct Unit {
    const char* suffix;
    double to_ms;
  };
  const Unit units[] = {{"m/s", 1.0}, {"kmh", kMsPerKmh}, {"km/h", kMsPerKmh}, {"mph", kMsPerMph},
                        {"kts", kMsPerKnot}, {"kt", kMsPerKnot}, {"ms", 1.0}};
  for (const auto& u : units) {
    std::string suffix = u.suffix;
    if (text.size() > suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0) {
      double v = parseNumber(what, text.substr(0, text.size() - suffix.size()));
      if (v < 0) throw InputError(what + ": \"" + text + "\" must not be negative");
      if (v * u.to_ms > 100.0) throw InputError(what + ": \"" + text + "\" is not a plausible wind (over 100 m/s)");
      return v * u.to_ms;
    }
  }
  throw InputError(what + ": \"" + text + "\" needs a unit: kt, ms (m/s), mph or kmh, e.g. 10kt");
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
  bool digits = !t.empty() && t.size() <= 10;
  for (char c : t) digits = digits && std::isdigit(static_cast<unsigned char>(c));
  unsigned long long n = digits ? std::strtoull(t.c_str(), nullptr, 10) : 0;
  if (!digits || n > 4000000000ull) throw InputError("--" + name + ": \"" + t + "\" is not a whole number");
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
  size_t pos = 0;
  while (true) {
    size_t comma = v->find(',', pos);
    out.push_back(parseNumber("--" + name, v->substr(pos, comma == std::string::npos ? std::string::npos : comma - pos)));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (out.size() != n)
    throw InputError("--" + name + ": expected " + std::to_string(n) + " comma-separated numbers, got " +
                     std::to_string(out.size()));
  return out;
}

}  // namespace dzbrief
