#include "runtime/cli/scenario_catalog.h"

#include <algorithm>

#include "compiler/scenario_loader.h"
#include "runtime/cost/compiled_behaviors.h"

namespace hmpc {
namespace {

struct Catalog {
  std::vector<Scenario> scenarios;
  std::string errors;
};

const Catalog& TheCatalog() {
  static const Catalog catalog = [] {
    Catalog c;
    compiler::Diagnostics diagnostics;
    for (const ScenarioFile& f : BuiltinScenarioFiles()) {
      Scenario s;
      if (compiler::ParseScenario(f.path, f.text, CompiledBehaviors(), &diagnostics, &s)) {
        c.scenarios.push_back(std::move(s));
      }
    }
    std::sort(c.scenarios.begin(), c.scenarios.end(),
              [](const Scenario& a, const Scenario& b) { return a.name < b.name; });
    c.errors = diagnostics.FormatText();
    return c;
  }();
  return catalog;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

const std::vector<Scenario>& BuiltinScenarios() { return TheCatalog().scenarios; }

const std::string& BuiltinScenarioErrors() { return TheCatalog().errors; }

std::string FormatScenarioList(const std::string& indent, bool with_files) {
  size_t width = 0;
  for (const Scenario& s : BuiltinScenarios()) width = std::max(width, s.name.size());
  std::string out;
  for (const Scenario& s : BuiltinScenarios()) {
    out += indent + s.name + std::string(width - s.name.size(), ' ') + "  " + s.description;
    out += with_files ? "  (" + s.source + ")\n" : "\n";
  }
  return out;
}

std::string BuiltinScenarioNames() {
  std::string names;
  for (const Scenario& s : BuiltinScenarios()) names += (names.empty() ? "" : ", ") + s.name;
  return names;
}

std::optional<Scenario> FindScenario(const std::string& name, std::string* error) {
  if (EndsWith(name, ".yaml") || EndsWith(name, ".yml") || name.find('/') != std::string::npos) {
    compiler::Diagnostics diagnostics;
    Scenario s;
    if (compiler::LoadScenarioFile(name, CompiledBehaviors(), &diagnostics, &s)) return s;
    *error = diagnostics.FormatText();
    while (!error->empty() && error->back() == '\n') error->pop_back();
    return std::nullopt;
  }
  for (const Scenario& s : BuiltinScenarios()) {
    if (s.name == name) return s;
  }
  *error = "unknown scenario '" + name + "' (valid: " + BuiltinScenarioNames() + ", or a scenario file FILE.yaml)";
  return std::nullopt;
}

}  // namespace hmpc
