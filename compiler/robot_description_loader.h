// Robot planning descriptions (spec/robot.md): YAML read as strictly as behaviors, every geom checked against
// the robot's MJCF model.
#pragma once

#include <string>

#include "compiler/diagnostics.h"
#include "runtime/model/robot_description.h"

namespace hmpc {
namespace compiler {

/// Parses the description `file` whose text is `text`; its `model:` is resolved relative to the file's folder,
/// then along the model search path, and loaded to check the contact geoms. Every error goes to `diagnostics`
/// with its place; true when there was none. The description's name is the file's stem.
bool ParseRobotDescription(const std::string& file, const std::string& text, Diagnostics* diagnostics,
                           RobotDescription* description);

/// The same, read from the file at `path`.
bool LoadRobotDescriptionFile(const std::string& path, Diagnostics* diagnostics, RobotDescription* description);

}  // namespace compiler
}  // namespace hmpc
