#include "compiler/diagnostics.h"

#include <algorithm>
#include <cstdio>

#include "runtime/util/json_writer.h"

namespace hmpc {
namespace compiler {

bool Diagnostics::FirstTime(Severity severity, const SourceLocation& where, const std::string& message) {
  std::string key = severity == Severity::kError ? "e" : "w";
  key += where.file + '\0' + std::to_string(where.line) + ':' + std::to_string(where.column) + '\0' + message;
  return seen_.insert(std::move(key)).second;
}

void Diagnostics::Error(const SourceLocation& where, const std::string& message) {
  if (!FirstTime(Severity::kError, where, message)) return;
  if (error_count_++ < kShownLimit) all_.push_back({Severity::kError, where, message});
}

void Diagnostics::Warning(const SourceLocation& where, const std::string& message) {
  if (!FirstTime(Severity::kWarning, where, message)) return;
  if (warning_count_++ < kShownLimit) all_.push_back({Severity::kWarning, where, message});
}

namespace {

std::vector<Diagnostic> Sorted(const std::vector<Diagnostic>& all) {
  std::vector<Diagnostic> sorted = all;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic& a, const Diagnostic& b) {
    if (a.location.file != b.location.file) return a.location.file < b.location.file;
    if (a.location.line != b.location.line) return a.location.line < b.location.line;
    return a.location.column < b.location.column;
  });
  return sorted;
}

const char* SeverityName(Severity severity) { return severity == Severity::kError ? "error" : "warning"; }

// Levenshtein distance, for "did you mean".
int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); j++) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); i++) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); j++) {
      const int up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string Diagnostics::FormatText() const {
  std::string out;
  for (const Diagnostic& d : Sorted(all_)) {
    out += d.location.file;
    if (d.location.line > 0) out += ":" + std::to_string(d.location.line) + ":" + std::to_string(d.location.column);
    out += std::string(": ") + SeverityName(d.severity) + ": " + d.message + "\n";
  }
  if (error_count_ > kShownLimit) {
    out += "error: too many errors: " + std::to_string(error_count_) + " in all, the first " +
           std::to_string(kShownLimit) + " shown (fix these first: the checks that depend on them were skipped)\n";
  }
  if (warning_count_ > kShownLimit) {
    out += "warning: " + std::to_string(warning_count_ - kShownLimit) + " more warnings not shown\n";
  }
  return out;
}

std::string Diagnostics::FormatJson() const {
  std::string out = "[";
  bool first = true;
  for (const Diagnostic& d : Sorted(all_)) {
    JsonObject object;
    object.Add("file", d.location.file)
        .Add("line", d.location.line)
        .Add("column", d.location.column)
        .Add("severity", SeverityName(d.severity))
        .Add("message", d.message);
    out += (first ? "" : ",") + object.str();
    first = false;
  }
  return out + "]";
}

std::string FormatNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", v);
  return text;
}

std::string SuggestName(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  int best_distance = 1 << 30;
  for (const std::string& c : candidates) {
    const int distance = EditDistance(name, c);
    if (distance < best_distance) {
      best_distance = distance;
      best = c;
    }
  }
  const int tolerance = std::max<int>(1, static_cast<int>(name.size()) / 3);
  if (!best.empty() && best_distance <= tolerance) return " (did you mean '" + best + "'?)";
  if (candidates.empty()) return "";
  std::string list = "; valid: ";
  for (size_t i = 0; i < candidates.size() && i < 12; i++) list += (i ? ", " : "") + candidates[i];
  if (candidates.size() > 12) list += ", ... (" + std::to_string(candidates.size()) + " in all)";
  return list;
}

}  // namespace compiler
}  // namespace hmpc
