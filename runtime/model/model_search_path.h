// Finding robot model files: a search path that a user can override.
#pragma once

#include <string>
#include <vector>

namespace hmpc {

/// The directories searched for a model file that is not found as given: those of the environment variable
/// HMPC_MODEL_PATH (colon-separated) first, then the MuJoCo samples' model folder of Debian's package.
std::vector<std::string> ModelSearchDirectories();

/// Resolves `file` to an existing path: as given (absolute, or relative to the working directory), then
/// under each search directory. On failure returns false and `error` names every path tried and how to
/// change the search path.
bool ResolveModelPath(const std::string& file, std::string* path, std::string* error);

/// The default robot: the MuJoCo humanoid of libmujoco-samples.
constexpr const char* kDefaultRobotModel = "humanoid/humanoid.xml";

}  // namespace hmpc
