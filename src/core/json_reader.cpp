#include "core/json_reader.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "core/file_io.h"
#include "core/units.h"

namespace dzbrief {

using nlohmann::json;

JsonObject::JsonObject(const json& value, std::string where, DiagnosticList& diags)
    : value_(value), where_(std::move(where)), diags_(&diags) {
  if (!value_.is_object()) {
    diags_->error((where_.empty() ? std::string("the file") : "\"" + where_ + "\"") + " must be a JSON object");
    valid_ = false;
  }
}

std::string JsonObject::name(const std::string& key) const {
  return "\"" + (where_.empty() ? key : where_ + "." + key) + "\"";
}

bool JsonObject::has(const std::string& key) const { return valid_ && value_.contains(key); }

const json* JsonObject::raw(const std::string& key, bool required) {
  seen_.insert(key);
  if (!valid_) return nullptr;
  auto it = value_.find(key);
  if (it == value_.end() || it->is_null()) {
    if (required) diags_->error(name(key) + " is required");
    return nullptr;
  }
  return &*it;
}

void JsonObject::rejectUnknownKeys() {
  if (!valid_) return;
  for (auto it = value_.begin(); it != value_.end(); ++it)
    if (!seen_.count(it.key())) diags_->error(name(it.key()) + " is not a known key");
}

std::optional<std::string> JsonObject::string(const std::string& key, bool required) {
  const json* v = raw(key, required);
  if (!v) return std::nullopt;
  if (!v->is_string()) {
    diags_->error(name(key) + " must be a string");
    return std::nullopt;
  }
  return v->get<std::string>();
}

std::optional<double> JsonObject::number(const std::string& key, bool required) {
  const json* v = raw(key, required);
  if (!v) return std::nullopt;
  if (!v->is_number()) {
    diags_->error(name(key) + " must be a number");
    return std::nullopt;
  }
  double d = v->get<double>();
  if (!std::isfinite(d)) {
    diags_->error(name(key) + " must be finite");
    return std::nullopt;
  }
  return d;
}

std::optional<unsigned> JsonObject::count(const std::string& key, bool required) {
  const json* v = raw(key, required);
  if (!v) return std::nullopt;
  if (!v->is_number_integer() || v->get<long long>() < 0 || v->get<long long>() > 1000000000) {
    diags_->error(name(key) + " must be a whole number from 0 to 1000000000");
    return std::nullopt;
  }
  return static_cast<unsigned>(v->get<long long>());
}

std::optional<bool> JsonObject::boolean(const std::string& key, bool required) {
  const json* v = raw(key, required);
  if (!v) return std::nullopt;
  if (!v->is_boolean()) {
    diags_->error(name(key) + " must be true or false");
    return std::nullopt;
  }
  return v->get<bool>();
}

std::optional<double> JsonObject::length(const std::string& stem, bool required) {
  auto m = number(stem + "_m");
  auto ft = number(stem + "_ft");
  if (m && ft) {
    diags_->error("give " + name(stem + "_m") + " or " + name(stem + "_ft") + ", not both");
    return std::nullopt;
  }
  if (m) return m;
  if (ft) return feetToMetres(*ft);
  if (required && valid_ && !value_.contains(stem + "_m") && !value_.contains(stem + "_ft"))
    diags_->error(name(stem + "_m") + " (or " + name(stem + "_ft") + ") is required");
  return std::nullopt;
}

std::optional<double> JsonObject::speed(const std::string& stem, bool required) {
  struct Unit {
    const char* suffix;
    double to_ms;
  };
  const Unit units[] = {{"_ms", 1.0}, {"_kt", kMsPerKnot}, {"_mph", kMsPerMph}, {"_kmh", kMsPerKmh}};
  std::optional<double> out;
  int given = 0;
  for (const auto& u : units)
    if (auto v = number(stem + u.suffix)) {
      out = *v * u.to_ms;
      ++given;
    }
  if (given > 1) {
    diags_->error("give " + name(stem) + " in one unit only (_ms, _kt, _mph or _kmh)");
    return std::nullopt;
  }
  if (!out && required) diags_->error(name(stem + "_ms") + " (or _kt, _mph, _kmh) is required");
  return out;
}

std::optional<std::vector<double>> JsonObject::numbers(const std::string& key, bool required) {
  const json* v = raw(key, required);
  if (!v) return std::nullopt;
  std::vector<double> out;
  if (v->is_array() && !v->empty())
    for (const auto& e : *v) {
      if (!e.is_number() || !std::isfinite(e.get<double>())) {
        out.clear();
        break;
      }
      out.push_back(e.get<double>());
    }
  if (out.empty()) {
    diags_->error(name(key) + " must be a non-empty array of finite numbers");
    return std::nullopt;
  }
  return out;
}

std::optional<JsonObject> JsonObject::object(const std::string& key, bool required) {
  const json* v = raw(key, required);
  if (!v) return std::nullopt;
  JsonObject child(*v, where_.empty() ? key : where_ + "." + key, *diags_);
  if (!child.valid()) return std::nullopt;
  return child;
}

std::optional<json> readJsonFile(const std::string& path, DiagnosticList& diags) {
  std::string text;
  std::string error;
  if (!readTextFile(path, text, error)) {
    // The diagnostics already name the file; readTextFile's message starts with it too.
    const std::string prefix = path + ": ";
    diags.error(error.rfind(prefix, 0) == 0 ? error.substr(prefix.size()) : error);
    return std::nullopt;
  }
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    diags.error("the file is empty");
    return std::nullopt;
  }
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // what() is "[json.exception.parse_error.101] parse error at line L, column C: ...".
    std::string what = e.what();
    auto pos = what.find("parse error");
    std::ostringstream msg;
    msg << "invalid JSON at byte " << e.byte << ": " << (pos == std::string::npos ? what : what.substr(pos));
    diags.error(msg.str());
  } catch (const std::exception& e) {
    diags.error(std::string("invalid JSON: ") + e.what());
  }
  return std::nullopt;
}

namespace {
// nlohmann's dump prints the shortest text that reads back to the same
// double, so arithmetic noise shows (29.999999999999996, -0.0). Twelve
// significant digits keep a 1e-9 degree position and drop the noise.
void tidyNumbers(nlohmann::json& j) {
  if (j.is_number_float()) {
    const double v = std::strtod(fmt::format("{:.12g}", j.get<double>()).c_str(), nullptr);
    j = v == 0.0 ? 0.0 : v;
  } else if (j.is_structured()) {
    for (auto& item : j) tidyNumbers(item);
  }
}
}  // namespace

std::string jsonFileText(const nlohmann::json& doc, int indent) {
  nlohmann::json tidy = doc;
  tidyNumbers(tidy);
  return tidy.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace dzbrief
