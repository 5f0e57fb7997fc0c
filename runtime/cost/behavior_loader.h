// Loading a behavior library compiled into a shared library (`hmpc compile FILE -o LIB`) without rebuilding
// the runtime.
#pragma once

#include <memory>
#include <string>

#include "runtime/cost/behavior_library.h"

namespace hmpc {

/// A behavior library from a shared object. The object stays loaded as long as this lives; everything that
/// holds the library (agents, bound models) must be gone before it is destroyed.
class LoadedBehaviorLibrary {
 public:
  /// Opens `path`, checks its ABI version and the library's consistency. Null and why on failure.
  static std::unique_ptr<LoadedBehaviorLibrary> Open(const std::string& path, std::string* error);
  ~LoadedBehaviorLibrary();
  LoadedBehaviorLibrary(const LoadedBehaviorLibrary&) = delete;
  LoadedBehaviorLibrary& operator=(const LoadedBehaviorLibrary&) = delete;

  const BehaviorLibrary& library() const { return *library_; }

 private:
  LoadedBehaviorLibrary(void* handle, const BehaviorLibrary* library) : handle_(handle), library_(library) {}
  void* handle_;
  const BehaviorLibrary* library_;
};

}  // namespace hmpc
