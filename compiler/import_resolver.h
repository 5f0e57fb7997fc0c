// `imports:`: another behavior file's parameters, residuals and classes, joined to this file's as if written
// here, so that a new behavior extends the classes of another instead of copying them.
#pragma once

#include <string>

#include "compiler/behavior_spec.h"
#include "compiler/diagnostics.h"

namespace hmpc {
namespace compiler {

/// Loads every file `spec` imports (paths relative to the folder of the file that names them), recursively,
/// each once, and appends its parameters, residuals and classes to `spec`'s. Reports, at the import that
/// causes it: a file that cannot be read, a cycle of imports, a file for another robot; and a name defined
/// in two of the files, at both places. The imported files' own errors point at their lines.
/// `imported_text` gets the imported files' paths and texts, in the order loaded, for the content hash.
/// False when any of that failed.
bool ResolveImports(BehaviorSpec* spec, Diagnostics* diagnostics, std::string* imported_text);

}  // namespace compiler
}  // namespace hmpc
