// Which behavior library a command runs: one compiled into this program, or a shared library given with
// --behaviors.
#pragma once

#include <memory>
#include <string>

#include "runtime/cost/behavior_loader.h"

namespace hmpc {

struct SelectedBehaviors {
  std::unique_ptr<LoadedBehaviorLibrary> loaded;  ///< set when the library came from a shared object
  const BehaviorLibrary* library = nullptr;
};

/// The compiled-in library named `name`, or, when `shared_library` is not empty, the library in that file.
/// Null library and why on failure (the message lists the compiled-in libraries).
SelectedBehaviors SelectBehaviors(const std::string& name, const std::string& shared_library, std::string* error);

}  // namespace hmpc
