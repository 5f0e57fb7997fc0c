#include "runtime/cost/behavior_loader.h"

#include <dlfcn.h>

namespace hmpc {

std::unique_ptr<LoadedBehaviorLibrary> LoadedBehaviorLibrary::Open(const std::string& path, std::string* error) {
  // dlopen searches the library path for a bare name; a behavior library is always a file the user names.
  const std::string file = path.find('/') == std::string::npos ? "./" + path : path;
  // RTLD_LOCAL: two behavior libraries may define the same internal names.
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    *error = "cannot load behavior library '" + path + "': " + (why ? why : "unknown error");
    return nullptr;
  }
  using AbiFunction = int (*)();
  using LibraryFunction = const BehaviorLibrary* (*)();
  const auto abi = reinterpret_cast<AbiFunction>(dlsym(handle, "hmpc_behavior_abi_version"));
  const auto get = reinterpret_cast<LibraryFunction>(dlsym(handle, "hmpc_behavior_library"));
  if (!abi || !get) {
    dlclose(handle);
    *error = "'" + path + "' is not an hmpc behavior library (made by `hmpc compile`): it lacks "
             "hmpc_behavior_abi_version or hmpc_behavior_library";
    return nullptr;
  }
  if (abi() != kBehaviorAbiVersion) {
    const int version = abi();
    dlclose(handle);
    *error = "'" + path + "' was compiled for behavior ABI " + std::to_string(version) + ", this program uses " +
             std::to_string(kBehaviorAbiVersion) + "; compile it again with this hmpc";
    return nullptr;
  }
  const BehaviorLibrary* library = get();
  std::string why;
  if (!library || !library->Validate(&why)) {
    dlclose(handle);
    *error = "behavior library '" + path + "' is inconsistent: " + (library ? why : "null library");
    return nullptr;
  }
  return std::unique_ptr<LoadedBehaviorLibrary>(new LoadedBehaviorLibrary(handle, library));
}

LoadedBehaviorLibrary::~LoadedBehaviorLibrary() { dlclose(handle_); }

}  // namespace hmpc
