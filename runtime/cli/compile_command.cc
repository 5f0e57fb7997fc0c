// `hmpc compile FILE -o LIB`: a behavior compiled into a shared library that `hmpc run --behaviors LIB`
// loads without rebuilding hmpc.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "compiler/behavior_compiler.h"
#include "compiler/code_generator.h"
#include "compiler/shared_library_builder.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/usage_error.h"

namespace hmpc {

int CompileCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "compile");
  std::string file, output, source_output;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "-o") {
      output = cursor.Value(a);
    } else if (a == "--emit-cpp") {
      source_output = cursor.Value(a);
    } else if (!a.empty() && a[0] == '-') {
      cursor.Unknown(a, {"-o", "--emit-cpp"});
    } else if (file.empty()) {
      file = a;
    } else {
      throw UsageError("compile: one behavior file at a time (got '" + file + "' and '" + a + "')");
    }
  }
  if (file.empty() || (output.empty() && source_output.empty())) {
    throw UsageError("compile: usage: hmpc compile FILE -o LIB.so [--emit-cpp FILE.cc]");
  }
  const auto start = std::chrono::steady_clock::now();
  compiler::Diagnostics diagnostics;
  compiler::CompiledBehavior behavior;
  const bool ok = compiler::CompileBehaviorFile(file, &diagnostics, &behavior);
  std::fputs(diagnostics.FormatText().c_str(), stderr);
  if (!ok) return 1;
  const std::string source = compiler::GenerateBehaviorSource(behavior);
  std::string error;
  if (!source_output.empty() && !compiler::WriteFileIfChanged(source_output, source, &error)) {
    std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
    return 1;
  }
  if (!output.empty() && !compiler::BuildSharedLibrary(compiler::DefaultToolchain(), source, output, &error)) {
    std::fprintf(stderr, "hmpc: error: %s\n", error.c_str());
    return 1;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s: compiled library '%s' (hash %s) to %s in %.2f s\n", file.c_str(), behavior.name.c_str(),
              behavior.content_hash.c_str(), output.empty() ? source_output.c_str() : output.c_str(), seconds);
  return 0;
}

}  // namespace hmpc
