// The planner's tuning flags, one parser for every command that takes them (`hmpc run`, `hmpc bench plan`,
// `hmpc plan`, and `hmpc up`, which hands them on to `hmpc plan`).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "runtime/cli/usage_error.h"
#include "runtime/planner/ilqg/ilqg_planner.h"
#include "runtime/planner/ilqg/planner_settings.h"

namespace hmpc {

/// The planner settings named on one command line: the top layer of robot defaults < behavior < scenario <
/// flags, whatever the order of the flags and the scenario on the line.
class PlannerFlagValues {
 public:
  /// When `flag` is one of PlannerFlags(), reads its value from `cursor` and returns true; otherwise returns
  /// false and consumes nothing. A value out of range is a UsageError naming the flag. A flag given twice
  /// keeps the last value.
  bool Parse(const std::string& flag, ArgumentCursor& cursor);

  /// The named settings (the others unset).
  const PlannerSettings& settings() const { return settings_; }
  /// The planning contacts `--planning-contacts mujoco|smooth` named, if it was given (also in settings()).
  std::optional<PlanningContacts> planning_contacts() const { return settings_.planning_contacts; }
  /// The robot description file `--robot-description FILE.yaml` named (empty: the built-in one).
  const std::string& robot_description() const { return robot_description_; }
  /// Sets the named settings in `options`, leaving the others as they are.
  void ApplyTo(IlqgOptions* options) const { settings_.ApplyTo(options); }

  /// The named settings as flags again (numbers at full precision), for a command that hands them on.
  std::vector<std::string> ToArguments() const;

 private:
  PlannerSettings settings_;
  std::string robot_description_;
};

/// The settings the tuning flags set beyond threads and knots, as commands print them: "substep 0.01 s, fd stride
/// 1, sweeps 1, line-search batch 0, prediction on, plan ahead on" ("substep none" for one Euler step per knot
/// interval).
std::string DescribeTuning(const IlqgOptions& options);

/// The costs whose iterations integrate in other substeps than the planner's own (a cost's `planning:
/// {max_substep}`), by substep: "0.01 s in stand, walk, halt"; empty when there are none.
std::string DescribeCostSubsteps(const IlqgPlanner& planner, const BehaviorLibrary& library);

/// The flags PlannerFlagValues takes: --threads, --knots, --horizon, --fd-stride, --substep, --sweeps,
/// --ls-batch, --no-predict, --no-plan-ahead, --planning-contacts, --robot-description.
const std::vector<std::string>& PlannerFlags();

}  // namespace hmpc
