// The robots' planning descriptions (behaviors/robots/*.yaml, embedded at build time) and the planning
// contacts a run uses: the robot's default, or the one `--planning-contacts` names.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "runtime/cost/behavior_library.h"
#include "runtime/model/robot_description.h"
#include "runtime/model/robot_models.h"

namespace hmpc {

/// A description file's name (relative to the repository root) and text.
struct RobotFile {
  const char* path;
  const char* text;
};

/// The built-in description files (generated at build time by scripts/embed-files.cmake).
const std::vector<RobotFile>& BuiltinRobotFiles();

/// The built-in descriptions, parsed and checked once; one that does not check is left out, and
/// BuiltinRobotErrors() says why.
const std::vector<RobotDescription>& BuiltinRobotDescriptions();
const std::string& BuiltinRobotErrors();

/// The built-in description named `name` (its file's stem), or, when `name` ends in .yaml or .yml or holds a
/// '/', the description in that file, checked. Empty, with the reason (for a file, every error with its place;
/// for a name, the valid names) in `error`.
std::optional<RobotDescription> FindRobot(const std::string& name, std::string* error);

/// The description of the robot model `model` (a behavior library's robot_model), or null.
const RobotDescription* FindRobotDescription(const std::string& model);

/// The planning description of `library`'s robot: the built-in one (unset where the robot has none), or the
/// file `description_file` when not empty (`--robot-description`; it must describe the library's robot).
/// False and why when the file does not check or describes another robot.
bool FindLibraryRobot(const BehaviorLibrary& library, const std::string& description_file,
                      std::optional<RobotDescription>* robot, std::string* error);

/// FindLibraryRobot, then ChoosePlanningContacts with `choice`: the planning contacts of a model built
/// outside the run builder (which chooses them itself from RunRequest::robot_description).
bool ResolvePlanningContacts(const BehaviorLibrary& library, std::optional<PlanningContacts> choice,
                             PlanningModelOptions* options, std::string* error,
                             const std::string& description_file = "");

}  // namespace hmpc
