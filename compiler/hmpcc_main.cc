// hmpcc: the build-time half of the compiler. CMake runs it to turn behaviors/*.yaml into C++ and to write
// the registry of compiled-in behaviors. Users call `hmpc check|explain|compile` instead.
//
//   hmpcc generate SPEC OUT.cc [DEPFILE]
//   hmpcc registry OUT.cc NAME...
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "compiler/behavior_compiler.h"
#include "compiler/code_generator.h"
#include "compiler/shared_library_builder.h"

namespace {

int Usage() {
  std::fprintf(stderr, "usage: hmpcc generate SPEC OUT.cc [DEPFILE]\n       hmpcc registry OUT.cc NAME...\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hmpc::compiler;
  if (argc < 3) return Usage();
  const std::string command = argv[1];
  std::string error;
  if (command == "generate" && (argc == 4 || argc == 5)) {
    Diagnostics diagnostics;
    CompiledBehavior behavior;
    const bool ok = CompileBehaviorFile(argv[2], &diagnostics, &behavior);
    std::fputs(diagnostics.FormatText().c_str(), stderr);
    if (!ok) return 1;
    if (!WriteFileIfChanged(argv[3], GenerateBehaviorSource(behavior), &error)) {
      std::fprintf(stderr, "hmpcc: %s\n", error.c_str());
      return 1;
    }
    if (argc == 5) {
      // The generated file depends on the spec and on the robot model it was checked against.
      char spec_path[PATH_MAX];
      const std::string spec = realpath(argv[2], spec_path) ? spec_path : argv[2];
      const std::string depfile = std::string(argv[3]) + ": " + spec + " " + behavior.model_path + "\n";
      if (!WriteFileIfChanged(argv[4], depfile, &error)) {
        std::fprintf(stderr, "hmpcc: %s\n", error.c_str());
        return 1;
      }
    }
    return 0;
  }
  if (command == "registry") {
    std::vector<std::string> names(argv + 3, argv + argc);
    if (!WriteFileIfChanged(argv[2], GenerateRegistrySource(names), &error)) {
      std::fprintf(stderr, "hmpcc: %s\n", error.c_str());
      return 1;
    }
    return 0;
  }
  return Usage();
}
