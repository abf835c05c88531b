#pragma once
// Reading user JSON objects with clear errors: wrong types, non-finite
// numbers, missing or unknown keys, and quantities given in metres or feet;
// and writing JSON files.

#include <nlohmann/json.hpp>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/diagnostics.h"

namespace dzbrief {

class JsonObject {
 public:
  /// `where` names the object in messages, e.g. "opening".
  JsonObject(const nlohmann::json& value, std::string where, DiagnosticList& diags);
  /// Reports keys never asked for. Call after reading.
  void rejectUnknownKeys();
  bool valid() const { return valid_; }
  bool has(const std::string& key) const;

  std::optional<std::string> string(const std::string& key, bool required = false);
  std::optional<double> number(const std::string& key, bool required = false);
  std::optional<unsigned> count(const std::string& key, bool required = false);
  std::optional<bool> boolean(const std::string& key, bool required = false);
  /// A length given as key_m or key_ft (never both), in metres.
  std::optional<double> length(const std::string& stem, bool required = false);
  /// A speed given as key_ms, key_kt, key_mph or key_kmh, in m/s.
  std::optional<double> speed(const std::string& stem, bool required = false);
  /// A non-empty array of finite numbers.
  std::optional<std::vector<double>> numbers(const std::string& key, bool required = false);
  /// A nested object; nullopt when absent or not an object.
  std::optional<JsonObject> object(const std::string& key, bool required = false);

  /// The value as written (marked as read), for a caller that reads a
  /// shape of its own (an array of objects, a string or an object); nullptr
  /// when absent.
  const nlohmann::json* value(const std::string& key, bool required = false) { return raw(key, required); }

  std::string where() const { return where_; }
  /// The object as written, for a reader in a higher module.
  const nlohmann::json& asJson() const { return value_; }

 private:
  const nlohmann::json* raw(const std::string& key, bool required);
  std::string name(const std::string& key) const;

  const nlohmann::json& value_;
  std::string where_;
  DiagnosticList* diags_;
  std::set<std::string> seen_;
  bool valid_ = true;
};

/// Parses a whole file as JSON; reports unreadable files and syntax errors
/// (with the byte offset) and returns nullopt then.
std::optional<nlohmann::json> readJsonFile(const std::string& path, DiagnosticList& diags);

/// JSON text for a file we write, ending in a newline. Bytes that are not
/// UTF-8 (a path in a Latin-1 folder) become U+FFFD instead of an exception.
std::string jsonFileText(const nlohmann::json& doc, int indent = 2);

}  // namespace dzbrief
