// Whether an operator command can apply to a behavior library: one set of rules for the agent, which refuses
// what breaks them at run time, and for the command line, which refuses it before a run.
#pragma once

#include <string>

#include "runtime/agent/agent_command.h"
#include "runtime/cost/behavior_library.h"

namespace hmpc {

/// Why `command` cannot apply to `library` while cost `active_cost` is active (a weight that names no cost is the
/// active cost's), with the valid choices where a name is wrong; empty when it can.
std::string CommandError(const BehaviorLibrary& library, const AgentCommand& command, int active_cost);

}  // namespace hmpc
