// Errors and warnings with their place in a spec file, printed as `file:line:col: error: message`.
#pragma once

#include <string>
#include <vector>

namespace hmpc {
namespace compiler {

/// A place in a source file; line and column count from 1 (0 when unknown).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

enum class Severity { kError, kWarning };

struct Diagnostic {
  Severity severity = Severity::kError;
  SourceLocation location;
  std::string message;
};

/// Collects every diagnostic of a run, so that one run reports all the errors of a file.
class Diagnostics {
 public:
  void Error(const SourceLocation& where, const std::string& message);
  void Warning(const SourceLocation& where, const std::string& message);

  bool HasErrors() const { return error_count_ > 0; }
  int error_count() const { return error_count_; }
  const std::vector<Diagnostic>& all() const { return all_; }

  /// Sorted by file, line and column, one per line: `file:line:col: error: message`.
  std::string FormatText() const;
  /// A JSON array of {file, line, column, severity, message}.
  std::string FormatJson() const;

 private:
  bool Seen(Severity severity, const SourceLocation& where, const std::string& message) const;
  std::vector<Diagnostic> all_;
  int error_count_ = 0;
};

/// A number as people write it in messages: 0.1, 2, 1e+04.
std::string FormatNumber(double v);

/// " (did you mean 'x'?)" when a candidate is close to `name`, else "; valid: a, b, c" (at most 12 listed).
std::string SuggestName(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace compiler
}  // namespace hmpc
