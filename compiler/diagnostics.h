// Errors and warnings with their place in a spec file, printed as `file:line:col: error: message`.
#pragma once

#include <set>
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

/// Collects every diagnostic of a run, so that one run reports all the errors of a file, up to kShownLimit of
/// each severity: past that they are counted, not kept, and `Stopped()` tells the compiler to check no further.
class Diagnostics {
 public:
  static constexpr int kShownLimit = 50;

  void Error(const SourceLocation& where, const std::string& message);
  void Warning(const SourceLocation& where, const std::string& message);
  bool HasErrors() const { return error_count_ > 0; }
  /// Every distinct error reported, those past the limit included.
  int error_count() const { return error_count_; }
  int warning_count() const { return warning_count_; }
  /// True once kShownLimit errors are in: later phases would mostly report what follows from these.
  bool Stopped() const { return error_count_ >= kShownLimit; }
  /// The kept diagnostics: the first kShownLimit of each severity.
  const std::vector<Diagnostic>& all() const { return all_; }
  /// Sorted by file, line and column, one per line: `file:line:col: error: message`; then a line for those
  /// past the limit.
  std::string FormatText() const;
  /// A JSON array of {file, line, column, severity, message}.
  std::string FormatJson() const;

 private:
  /// False when this diagnostic was reported before: an inherited term is checked once per cost that has it.
  bool FirstTime(Severity severity, const SourceLocation& where, const std::string& message);

  std::vector<Diagnostic> all_;
  std::set<std::string> seen_;  // severity, place and message of every diagnostic reported
  int error_count_ = 0;
  int warning_count_ = 0;
};

/// A number as people write it in messages: 0.1, 2, 1e+04.
std::string FormatNumber(double v);

/// " (did you mean 'x'?)" when a candidate is close to `name`, else "; valid: a, b, c" (at most 12 listed).
std::string SuggestName(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace compiler
}  // namespace hmpc
