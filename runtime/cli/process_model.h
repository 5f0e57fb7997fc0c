// The robot model a process of the LCM system works on (hmpc control, hmpc estimate): its file found on the
// model search path and loaded as the robot's own.
#pragma once

#include <string>

#include "runtime/model/robot_models.h"

namespace hmpc {

/// Loads `model_file` (as given or on the model search path) into a model, its path in `path`. Null after
/// printing "hmpc COMMAND: error: ..." when it is not found or does not load.
UniqueModel LoadProcessModel(const std::string& command, const std::string& model_file, std::string* path);

}  // namespace hmpc
