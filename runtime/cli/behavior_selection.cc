#include "runtime/cli/behavior_selection.h"

#include "runtime/cost/compiled_behaviors.h"

namespace hmpc {

SelectedBehaviors SelectBehaviors(const std::string& name, const std::string& shared_library, std::string* error) {
  SelectedBehaviors selected;
  if (!shared_library.empty()) {
    selected.loaded = LoadedBehaviorLibrary::Open(shared_library, error);
    if (selected.loaded) selected.library = &selected.loaded->library();
    return selected;
  }
  std::string names;
  for (const BehaviorLibrary* library : CompiledBehaviors()) {
    if (library->name == name) {
      selected.library = library;
      return selected;
    }
    names += (names.empty() ? "" : ", ") + library->name;
  }
  *error = "no compiled-in behavior library '" + name + "' (compiled in: " + names + ")";
  return selected;
}

}  // namespace hmpc
