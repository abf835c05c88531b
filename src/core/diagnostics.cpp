#include "core/diagnostics.h"

#include <sstream>

namespace dzbrief {

std::string Diagnostic::str() const {
  std::ostringstream out;
  if (!file.empty()) out << file << ": ";
  if (severity == Severity::kWarning) out << "warning: ";
  if (feature_index >= 0) {
    out << "feature " << feature_index;
    if (!feature_name.empty()) out << " '" << feature_name << "'";
    out << ": ";
  }
  out << message;
  return out.str();
}

void DiagnosticList::error(std::string message, int feature_index, std::string feature_name) {
  items_.push_back({Diagnostic::Severity::kError, file_, feature_index, std::move(feature_name), std::move(message)});
}

void DiagnosticList::warning(std::string message, int feature_index, std::string feature_name) {
  items_.push_back({Diagnostic::Severity::kWarning, file_, feature_index, std::move(feature_name), std::move(message)});
}

void DiagnosticList::append(const DiagnosticList& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

bool DiagnosticList::hasErrors() const {
  for (const auto& d : items_)
    if (d.severity == Diagnostic::Severity::kError) return true;
  return false;
}

namespace {
std::string joinErrors(const DiagnosticList& list) {
  std::string out;
  for (const auto& d : list.items()) {
    if (d.severity != Diagnostic::Severity::kError) continue;
    if (!out.empty()) out += "\n";
    out += d.str();
  }
  return out.empty() ? "invalid input" : out;
}
}  // namespace

InputError::InputError(const std::string& message) : std::runtime_error(message) {}

InputError::InputError(DiagnosticList diagnostics)
    : std::runtime_error(joinErrors(diagnostics)), diagnostics_(std::move(diagnostics)) {}

}  // namespace dzbrief
