// Requests a user makes of a running MPC agent; applied between planning iterations.
#pragma once

#include <string>
#include <vector>

namespace hmpc {

/// One request. Weight changes name a term of a cost ("" means the active cost); parameters are set whole.
struct AgentCommand {
  enum class Kind { kSetWeight, kSwitchCost, kSetParameter };
  Kind kind = Kind::kSetWeight;
  std::string cost;       ///< kSwitchCost: the cost to switch to; kSetWeight: the cost whose weight changes
  std::string term;       ///< kSetWeight
  std::string parameter;  ///< kSetParameter
  std::vector<double> values;  ///< kSetWeight: one value; kSetParameter: the parameter's values
  unsigned long id = 0;   ///< echoed in the result
};

/// A command to submit once the robot's time reaches `time` (seconds from the start of a run; those at 0 are
/// applied before the first planning iteration).
struct ScheduledCommand {
  double time = 0;
  AgentCommand command;
};

/// What became of a command: accepted, or rejected with the reason.
struct CommandResult {
  unsigned long id = 0;
  bool accepted = false;
  std::string message;
  double time = 0;  ///< state time of the iteration that applied it
};

}  // namespace hmpc
