// Compiling generated behavior code with the system's C++ compiler: into a shared library the runtime loads
// (`hmpc compile`), or only checked (`hmpc check`).
#pragma once

#include <string>
#include <vector>

namespace hmpc {
namespace compiler {

struct CxxToolchain {
  std::string compiler = "c++";          ///< $CXX when set
  std::vector<std::string> include_dirs;  ///< hmpc's source root (for runtime/cost/*.h) and MuJoCo's
  /// Optimization and target flags: those hmpc's built-in behaviors were compiled with (-O2 when none).
  std::vector<std::string> codegen_flags;
};

/// The toolchain this program was built with: $CXX or c++; the include directory from $HMPC_INCLUDE_DIR or the
/// source tree this program was built from.
CxxToolchain DefaultToolchain();

/// Compiles `source` (a C++ text) into the shared library `output`. False and the compiler's output in
/// `error` on failure.
bool BuildSharedLibrary(const CxxToolchain& toolchain, const std::string& source, const std::string& output,
                        std::string* error);

/// Compiles `source` with -fsyntax-only -Wall -Wextra -Werror. False and the compiler's output on failure.
bool CheckCompiles(const CxxToolchain& toolchain, const std::string& source, std::string* error);

/// Writes `text` to `path` unless it already holds exactly that (so build tools see no change). False and why.
bool WriteFileIfChanged(const std::string& path, const std::string& text, std::string* error);

}  // namespace compiler
}  // namespace hmpc
