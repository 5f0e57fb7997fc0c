#include "runtime/lcm/operator_command_message.h"

namespace hmpc {

OperatorRequest FromOperatorMessage(const lcmt_operator_command& message, AgentCommand* command) {
  switch (message.kind) {
    case lcmt_operator_command::PAUSE: return OperatorRequest::kPause;
    case lcmt_operator_command::RESUME: return OperatorRequest::kResume;
    case lcmt_operator_command::SWITCH_COST: command->kind = AgentCommand::Kind::kSwitchCost; break;
    case lcmt_operator_command::SET_WEIGHT: command->kind = AgentCommand::Kind::kSetWeight; break;
    case lcmt_operator_command::SET_PARAMETER: command->kind = AgentCommand::Kind::kSetParameter; break;
    default: return OperatorRequest::kUnknown;
  }
  command->id = static_cast<unsigned long>(message.id);
  command->cost = message.cost;
  command->term = message.term;
  command->parameter = message.parameter;
  command->values = message.values;
  return OperatorRequest::kAgent;
}

std::string UnknownKindMessage(const lcmt_operator_command& message) {
  return "unknown command kind " + std::to_string(message.kind) + " (valid: 1 to 5)";
}

}  // namespace hmpc
