// Scenario files (spec/scenario.md): YAML read as strictly as behaviors, every name checked against the
// behavior library the scenario runs, into a Scenario the runtime runs.
#pragma once

#include <string>
#include <vector>

#include "compiler/diagnostics.h"
#include "runtime/cost/behavior_library.h"
#include "runtime/scenario/scenario.h"

namespace hmpc {
namespace compiler {

/// Parses the scenario file `file` whose text is `text`. `libraries` are those a scenario may name in
/// `behavior:`; the costs, terms and parameters it names are checked against that one. Every error goes to
/// `diagnostics` with its place; true when there was none. The scenario's name is the file's stem.
bool ParseScenario(const std::string& file, const std::string& text,
                   const std::vector<const BehaviorLibrary*>& libraries, Diagnostics* diagnostics,
                   Scenario* scenario);

/// The same, read from the file at `path`.
bool LoadScenarioFile(const std::string& path, const std::vector<const BehaviorLibrary*>& libraries,
                      Diagnostics* diagnostics, Scenario* scenario);

}  // namespace compiler
}  // namespace hmpc
