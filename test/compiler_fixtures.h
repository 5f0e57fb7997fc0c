// Helpers for compiler tests: compile a spec given as text, and look for a diagnostic.
#pragma once

#include <string>

#include "compiler/behavior_compiler.h"
#include "compiler/diagnostics.h"

namespace hmpc {
namespace test {

/// The result of compiling one in-memory spec named "spec.yaml".
struct CompileResult {
  bool ok = false;
  compiler::Diagnostics diagnostics;
  compiler::CompiledBehavior behavior;
  std::string text() const { return diagnostics.FormatText(); }
};

CompileResult CompileSpec(const std::string& yaml);

/// True when a diagnostic of `severity` at line:column contains `substring` (column 0: any column).
/// The 1-based column of the first `token` on line `line` (from 1) of `text`; -1 when the line lacks it.
int ColumnOf(const std::string& text, int line, const std::string& token);

bool HasDiagnostic(const CompileResult& result, compiler::Severity severity, int line, int column,
                   const std::string& substring);

}  // namespace test
}  // namespace hmpc
