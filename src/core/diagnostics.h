#pragma once
// Problems found in user input, each naming the file, the feature and the problem.

#include <stdexcept>
#include <string>
#include <vector>

namespace dzbrief {

struct Diagnostic {
  enum class Severity { kError, kWarning };
  Severity severity = Severity::kError;
  std::string file;
  int feature_index = -1;  ///< -1 when the problem is not about one feature
  std::string feature_name;
  std::string message;

  /// "FILE: feature 2 'Runway': MESSAGE" (or "FILE: MESSAGE").
  std::string str() const;
};

/// Collects diagnostics for one input file.
class DiagnosticList {
 public:
  explicit DiagnosticList(std::string file = {}) : file_(std::move(file)) {}
  void error(std::string message, int feature_index = -1, std::string feature_name = {});
  void warning(std::string message, int feature_index = -1, std::string feature_name = {});
  void append(const DiagnosticList& other);
  bool hasErrors() const;
  const std::vector<Diagnostic>& items() const { return items_; }
  const std::string& file() const { return file_; }
  void setFile(std::string file) { file_ = std::move(file); }

 private:
  std::string file_;
  std::vector<Diagnostic> items_;
};

/// Thrown for bad input; what() lists every error, one per line.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message);
  explicit InputError(DiagnosticList diagnostics);
  const DiagnosticList& diagnostics() const { return diagnostics_; }

 private:
  DiagnosticList diagnostics_;
};

/// Thrown when the machine, not the input, stops a command: a full disk, a
/// folder without permission, an output folder locked by another run.
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dzbrief
