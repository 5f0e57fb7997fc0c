// The operator's command as it travels (lcmt_operator_command) and as the agent takes it (AgentCommand): one
// conversion for the planner process and for replay.
#pragma once

#include <string>

#include "hmpc/lcmt_operator_command.hpp"
#include "runtime/agent/agent_command.h"

namespace hmpc {

/// What a command message asks for.
enum class OperatorRequest {
  kAgent,    ///< a cost switch, weight or parameter change: an AgentCommand
  kPause,    ///< stop publishing policies
  kResume,
  kUnknown,  ///< a kind this planner does not know
};

/// Reads `message`; for kAgent fills `command` (its id, cost, term, parameter and values echoed).
OperatorRequest FromOperatorMessage(const lcmt_operator_command& message, AgentCommand* command);

/// "unknown command kind 9 (valid: 1 to 5)".
std::string UnknownKindMessage(const lcmt_operator_command& message);

}  // namespace hmpc
