// The scenarios `hmpc run`, `plan`, `up`, `replay` and the tests run: the built-in ones (behaviors/scenarios/,
// embedded at build time) by name, and a user's scenario file by path.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "runtime/scenario/scenario.h"

namespace hmpc {

/// A scenario file's name (relative to the repository root) and text.
struct ScenarioFile {
  const char* path;
  const char* text;
};

/// The built-in scenario files (generated at build time by scripts/embed-files.cmake).
const std::vector<ScenarioFile>& BuiltinScenarioFiles();

/// The built-in scenarios, parsed and checked against the compiled-in behaviors once, in name order. One
/// that does not check is left out, and BuiltinScenarioErrors() says why.
const std::vector<Scenario>& BuiltinScenarios();
/// The errors of the built-in scenarios (`file:line:col: error: ...` lines); empty when every one checks.
const std::string& BuiltinScenarioErrors();

/// The built-in scenario named `name`, or, when `name` ends in .yaml or .yml or holds a '/', the scenario in
/// that file, checked against the compiled-in behaviors. Empty, with the reason (for a file, every error with
/// its place; for a name, the valid names) in `error`.
std::optional<Scenario> FindScenario(const std::string& name, std::string* error);

/// The built-in scenarios, a line each: `indent`, the name (padded so that the descriptions line up), the
/// description, and with `with_files` the file in parentheses.
std::string FormatScenarioList(const std::string& indent, bool with_files);

/// The built-in scenarios' names, comma-separated, for messages.
std::string BuiltinScenarioNames();

}  // namespace hmpc
