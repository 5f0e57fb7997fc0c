// `hmpc explain FILE [COST]`: the flattened cost, term by term, with where each term comes from.
#include <cstdio>
#include <string>
#include <vector>

#include "compiler/behavior_compiler.h"
#include "compiler/explain.h"
#include "runtime/cli/commands.h"
#include "runtime/cli/usage_error.h"

namespace hmpc {

int ExplainCommand(const std::vector<std::string>& args) {
  ArgumentCursor cursor(args, "explain");
  std::vector<std::string> positional;
  bool json = false;
  while (!cursor.done()) {
    const std::string a = cursor.Next();
    if (a == "--format") {
      const std::string format = cursor.Value(a);
      if (format != "text" && format != "json") throw UsageError("explain: --format is text or json, got '" + format + "'");
      json = format == "json";
    } else if (!a.empty() && a[0] == '-') {
      cursor.Unknown(a, {"--format"});
    } else {
      positional.push_back(a);
    }
  }
  if (positional.empty() || positional.size() > 2) throw UsageError("explain: usage: hmpc explain FILE [COST] [--format text|json]");

  compiler::Diagnostics diagnostics;
  compiler::CompiledBehavior behavior;
  const bool ok = compiler::CompileBehaviorFile(positional[0], &diagnostics, &behavior);
  std::fputs(diagnostics.FormatText().c_str(), stderr);
  if (!ok) return 1;
  std::vector<std::string> names;
  for (const compiler::CompiledCost& c : behavior.costs) names.push_back(c.name);
  if (positional.size() == 1) {
    std::printf("%s: costs:", positional[0].c_str());
    for (const std::string& n : names) std::printf(" %s%s", n.c_str(), n == behavior.default_cost ? " (default)" : "");
    std::printf("\n(hmpc explain %s COST shows one)\n", positional[0].c_str());
    return 0;
  }
  for (size_t i = 0; i < names.size(); i++) {
    if (names[i] == positional[1]) {
      const int index = static_cast<int>(i);
      std::printf("%s\n", json ? compiler::ExplainCostJson(behavior, index).c_str()
                               : compiler::ExplainCostText(behavior, index).c_str());
      return 0;
    }
  }
  std::fprintf(stderr, "hmpc: error: %s has no cost '%s'%s\n", positional[0].c_str(), positional[1].c_str(),
               compiler::SuggestName(positional[1], names).c_str());
  return 1;
}

}  // namespace hmpc
