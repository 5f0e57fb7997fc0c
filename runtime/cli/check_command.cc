// `hmpc check FILE...`: the CI check of behavior specs. Full validation of every file, then a test compile of
// all the generated code with -Wall -Wextra -Werror.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "compiler/behavior_compiler.h"
#include "compiler/code_generator.h"
#include "compiler/shared_library_builder.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/usage_error.h"
#include "runtime/util/json_writer.h"

namespace hmpc {

int CheckCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "check");
  std::vector<std::string> files;
  bool json = false;
  bool compile = true;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--format") {
      const std::string format = cursor.Value(a);
      if (format != "text" && format != "json") throw UsageError("check: --format is text or json, got '" + format + "'");
      json = format == "json";
    } else if (a == "--no-compile") {
      compile = false;
    } else if (!a.empty() && a[0] == '-') {
      cursor.Unknown(a, {"--format", "--no-compile"});
    } else {
      files.push_back(a);
    }
  }
  if (files.empty()) throw UsageError("check: name one or more behavior files (behaviors/*.yaml)");

  const auto start = std::chrono::steady_clock::now();
  compiler::Diagnostics diagnostics;
  std::vector<compiler::CompiledBehavior> behaviors(files.size());
  std::vector<bool> ok(files.size());
  for (size_t i = 0; i < files.size(); i++) ok[i] = compiler::CompileBehaviorFile(files[i], &diagnostics, &behaviors[i]);

  // One translation unit for all files that passed (a compiler start per file would cost most of the time);
  // per file only when that fails, to say which.
  std::string compile_error;
  bool compiled = true;
  if (compile && !diagnostics.HasErrors()) {
    std::string all;
    bool unique = true;
    for (size_t i = 0; i < files.size(); i++) {
      for (size_t j = 0; j < i; j++) unique = unique && behaviors[i].name != behaviors[j].name;
      all += compiler::GenerateBehaviorSource(behaviors[i]);
    }
    const compiler::CxxToolchain toolchain = compiler::DefaultToolchain();
    if (!unique || !compiler::CheckCompiles(toolchain, all, &compile_error)) {
      for (size_t i = 0; i < files.size(); i++) {
        std::string error;
        if (!compiler::CheckCompiles(toolchain, compiler::GenerateBehaviorSource(behaviors[i]), &error)) {
          diagnostics.Error({files[i], 0, 0}, "internal compiler error: the generated code does not compile; please "
                                              "report it with this file\n" + error);
          ok[i] = false;
          compiled = false;
        }
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int warnings = diagnostics.warning_count();

  if (json) {
    std::vector<std::string> results;
    for (size_t i = 0; i < files.size(); i++) {
      JsonObject o;
      o.Add("file", files[i]).Add("ok", static_cast<bool>(ok[i]));
      if (ok[i]) {
        std::vector<std::string> costs;
        for (const compiler::CompiledCost& c : behaviors[i].costs) costs.push_back(JsonQuote(c.name));
        o.Add("library", behaviors[i].name)
            .Add("content_hash", behaviors[i].content_hash)
            .AddRaw("costs", costs)
            .Add("residual_dim", behaviors[i].residual_dim)
            .Add("parameter_dim", behaviors[i].parameter_dim);
      }
      results.push_back(o.str());
    }
    JsonObject o;
    o.AddRaw("files", results)
        .Add("errors", diagnostics.error_count())
        .Add("warnings", warnings)
        .Add("compiled", compile && compiled && !diagnostics.HasErrors())
        .Add("seconds", seconds);
    std::string out = o.str();
    out.pop_back();  // splice the diagnostics array into the object
    out += ",\"diagnostics\":" + diagnostics.FormatJson() + "}";
    std::printf("%s\n", out.c_str());
  } else {
    std::fputs(diagnostics.FormatText().c_str(), stderr);
    for (size_t i = 0; i < files.size(); i++) {
      if (!ok[i]) continue;
      int terms = 0;
      for (const compiler::CompiledCost& c : behaviors[i].costs) terms += static_cast<int>(c.terms.size());
      std::printf("%s: ok: %zu costs, %d terms, %d residual rows, hash %s\n", files[i].c_str(), behaviors[i].costs.size(),
                  terms, behaviors[i].residual_dim, behaviors[i].content_hash.c_str());
    }
    std::printf("%zu files, %d errors, %d warnings%s, %.2f s\n", files.size(), diagnostics.error_count(), warnings,
                !compile ? ", not compiled (--no-compile)" : diagnostics.HasErrors() ? "" : ", generated code compiles",
                seconds);
  }
  return diagnostics.HasErrors() ? 1 : 0;
}

}  // namespace hmpc
