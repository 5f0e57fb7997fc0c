// Generated C++ for a compiled behavior: readable, deterministic (same input, same bytes).
#pragma once

#include <string>
#include <vector>

#include "compiler/compiled_behavior.h"

namespace hmpc {
namespace compiler {

/// The C++ source of `behavior`. It defines hmpc::behaviors::<name>_library() returning the library and, when compiled
/// with -DHMPC_BEHAVIOR_SHARED_LIBRARY, the entry points a shared library exports (hmpc_behavior_library and
/// hmpc_behavior_abi_version).
std::string GenerateBehaviorSource(const CompiledBehavior& behavior);

/// The registry of the behaviors compiled into a program: defines hmpc::CompiledBehaviors().
std::string GenerateRegistrySource(const std::vector<std::string>& library_names);

}  // namespace compiler
}  // namespace hmpc
