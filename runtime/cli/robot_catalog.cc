#include "runtime/cli/robot_catalog.h"

#include "compiler/robot_description_loader.h"

namespace hmpc {
namespace {

struct Catalog {
  std::vector<RobotDescription> descriptions;
  std::string errors;
};

const Catalog& TheCatalog() {
  static const Catalog catalog = [] {
    Catalog c;
    compiler::Diagnostics diagnostics;
    for (const RobotFile& f : BuiltinRobotFiles()) {
      RobotDescription r;
      if (compiler::ParseRobotDescription(f.path, f.text, &diagnostics, &r)) c.descriptions.push_back(std::move(r));
    }
    c.errors = diagnostics.FormatText();
    return c;
  }();
  return catalog;
}

}  // namespace

const std::vector<RobotDescription>& BuiltinRobotDescriptions() { return TheCatalog().descriptions; }

const std::string& BuiltinRobotErrors() { return TheCatalog().errors; }

const RobotDescription* FindRobotDescription(const std::string& model) {
  for (const RobotDescription& r : BuiltinRobotDescriptions()) {
    if (r.model == model) return &r;
  }
  return nullptr;
}

bool ResolvePlanningContacts(const BehaviorLibrary& library, std::optional<PlanningContacts> choice,
                             PlanningModelOptions* options, std::string* error) {
  const RobotDescription* robot = FindRobotDescription(library.robot_model);
  options->contacts = choice ? *choice : robot ? robot->contacts : PlanningContacts::kMujoco;
  if (options->contacts != PlanningContacts::kSmooth) return true;
  if (!robot || robot->smooth.geoms.empty()) {
    *error = "robot '" + library.robot_model + "' has no smooth planning contacts (declare them in a " +
             "behaviors/robots/ description; see spec/robot.md)" +
             (BuiltinRobotErrors().empty() ? "" : "; the built-in descriptions report:\n" + BuiltinRobotErrors());
    return false;
  }
  options->smooth = robot->smooth;
  return true;
}

}  // namespace hmpc
