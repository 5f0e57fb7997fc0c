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
bool HasDiagnostic(const CompileResult& result, compiler::Severity severity, int line, int column,
                   const std::string& substring);

}  // namespace test
}  // namespace hmpc
