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

std::optional<RobotDescription> FindRobot(const std::string& name, std::string* error) {
  const bool file = name.find('/') != std::string::npos ||
                    (name.size() > 5 && (name.compare(name.size() - 5, 5, ".yaml") == 0 ||
                                         name.compare(name.size() - 4, 4, ".yml") == 0));
  if (file) {
    compiler::Diagnostics diagnostics;
    RobotDescription r;
    if (compiler::LoadRobotDescriptionFile(name, &diagnostics, &r)) return r;
    *error = diagnostics.FormatText();
    while (!error->empty() && error->back() == '\n') error->pop_back();
    return std::nullopt;
  }
  std::string names;
  for (const RobotDescription& r : BuiltinRobotDescriptions()) {
    if (r.name == name) return r;
    names += (names.empty() ? "" : ", ") + r.name;
  }
  *error = "unknown robot '" + name + "' (valid: " + names + ", or a description file FILE.yaml)";
  return std::nullopt;
}

const RobotDescription* FindRobotDescription(const std::string& model) {
  for (const RobotDescription& r : BuiltinRobotDescriptions()) {
    if (r.model == model) return &r;
  }
  return nullptr;
}

bool FindLibraryRobot(const BehaviorLibrary& library, const std::string& description_file,
                      std::optional<RobotDescription>* robot, std::string* error) {
  robot->reset();
  if (description_file.empty()) {
    if (const RobotDescription* builtin = FindRobotDescription(library.robot_model)) *robot = *builtin;
    return true;
  }
  // A path, even without a folder: the flag names a file.
  *robot = FindRobot(description_file.find('/') == std::string::npos ? "./" + description_file : description_file,
                     error);
  if (!*robot) return false;
  if ((*robot)->model != library.robot_model) {
    *error = description_file + " describes '" + (*robot)->model + "', not the behaviors' robot '" +
             library.robot_model + "'";
    robot->reset();
    return false;
  }
  return true;
}

bool ResolvePlanningContacts(const BehaviorLibrary& library, std::optional<PlanningContacts> choice,
                             PlanningModelOptions* options, std::string* error, const std::string& description_file) {
  std::optional<RobotDescription> robot;
  if (!FindLibraryRobot(library, description_file, &robot, error)) return false;
  if (ChoosePlanningContacts(robot ? &*robot : nullptr, library.robot_model, choice, options, error)) return true;
  if (!BuiltinRobotErrors().empty()) *error += "; the built-in descriptions report:\n" + BuiltinRobotErrors();
  return false;
}

}  // namespace hmpc
