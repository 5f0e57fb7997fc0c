#include "test/compiler_fixtures.h"

namespace hmpc {
namespace test {

CompileResult CompileSpec(const std::string& yaml) {
  CompileResult result;
  result.ok = compiler::CompileBehaviorText("spec.yaml", yaml, &result.diagnostics, &result.behavior);
  return result;
}

bool HasDiagnostic(const CompileResult& result, compiler::Severity severity, int line, int column,
                   const std::string& substring) {
  for (const compiler::Diagnostic& d : result.diagnostics.all()) {
    if (d.severity == severity && d.location.line == line && (column == 0 || d.location.column == column) &&
        d.message.find(substring) != std::string::npos) {
      return true;
    }
  }
  return false;
}

int ColumnOf(const std::string& text, int line, const std::string& token) {
  size_t start = 0;
  for (int l = 1; l < line; l++) start = text.find('\n', start) + 1;
  const size_t at = text.substr(start, text.find('\n', start) - start).find(token);
  return at == std::string::npos ? -1 : static_cast<int>(at) + 1;
}

}  // namespace test
}  // namespace hmpc
