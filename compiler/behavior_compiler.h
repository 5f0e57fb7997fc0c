// The compiler's front end: a behavior file in, every error of it out, or a CompiledBehavior.
#pragma once

#include <string>

#include "compiler/compiled_behavior.h"
#include "compiler/diagnostics.h"

namespace hmpc {
namespace compiler {

/// Loads, checks and lays out the behavior in `path` (the robot model is loaded with MuJoCo to check every
/// name and dimension). True when there were no errors; warnings may still have been reported.
bool CompileBehaviorFile(const std::string& path, Diagnostics* diagnostics, CompiledBehavior* behavior);

/// The same, from text in memory; `path` names it in messages and locates a relative robot model.
bool CompileBehaviorText(const std::string& path, std::string text, Diagnostics* diagnostics,
                         CompiledBehavior* behavior);

/// 64-bit FNV-1a of `bytes`, as 16 hex digits.
std::string ContentHash(const std::string& bytes);

}  // namespace compiler
}  // namespace hmpc
