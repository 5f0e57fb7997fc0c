// Reading a behavior file into a BehaviorSpec: strict (unknown keys, wrong types and missing fields are
// errors), every error reported with its line and column.
#pragma once

#include "compiler/behavior_spec.h"
#include "compiler/yaml_source.h"

namespace hmpc {
namespace compiler {

/// Reads `source` (already parsed) into `spec`. Returns false when any error was reported; `spec` then holds
/// what could be read, so that later checks can still report their own errors.
bool ReadBehaviorSpec(const YamlSource& source, Diagnostics* diagnostics, BehaviorSpec* spec);

/// True for names the generated code can use: [A-Za-z_][A-Za-z0-9_]*, at most 64 characters.
bool IsIdentifier(const std::string& name);

}  // namespace compiler
}  // namespace hmpc
