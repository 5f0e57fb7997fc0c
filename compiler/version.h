// The compiler's version: part of every content hash, so that generated code is rebuilt when the compiler
// changes what it generates. Bump it with any change to the generated code.
#pragma once

namespace hmpc {
namespace compiler {

constexpr const char* kCompilerVersion = "hmpc-compiler 2";

}  // namespace compiler
}  // namespace hmpc
