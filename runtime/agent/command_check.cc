#include "runtime/agent/command_check.h"

#include <cmath>
#include <vector>

namespace hmpc {
namespace {

std::string Valid(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return " (valid: " + (list.empty() ? std::string("none") : list) + ")";
}

std::string CostChoices(const BehaviorLibrary& library) {
  std::vector<std::string> names;
  for (const CostDefinition& c : library.costs) names.push_back(c.name);
  return Valid(names);
}

}  // namespace

std::string CommandError(const BehaviorLibrary& library, const AgentCommand& c, int active_cost) {
  switch (c.kind) {
    case AgentCommand::Kind::kSwitchCost:
      if (library.CostIndex(c.cost) < 0) return "unknown cost '" + c.cost + "'" + CostChoices(library);
      return "";
    case AgentCommand::Kind::kSetWeight: {
      const int cost_index = c.cost.empty() ? active_cost : library.CostIndex(c.cost);
      if (cost_index < 0 || cost_index >= static_cast<int>(library.costs.size())) {
        return "unknown cost '" + c.cost + "'" + CostChoices(library);
      }
      const CostDefinition& cost = library.costs[cost_index];
      std::vector<std::string> terms;
      const TermDefinition* term = nullptr;
      for (const TermDefinition& t : cost.terms) {
        terms.push_back(t.name);
        if (t.name == c.term) term = &t;
      }
      if (!term) return "cost '" + cost.name + "' has no term '" + c.term + "'" + Valid(terms);
      if (c.values.size() != 1 || !std::isfinite(c.values[0])) return "a weight is one finite number";
      if (c.values[0] < term->weight_min || c.values[0] > term->weight_max) {
        return "weight " + std::to_string(c.values[0]) + " of term '" + term->name + "' is outside [" +
               std::to_string(term->weight_min) + ", " + std::to_string(term->weight_max) + "]";
      }
      return "";
    }
    case AgentCommand::Kind::kSetParameter: {
      const int index = library.ParameterIndex(c.parameter);
      if (index < 0) {
        std::vector<std::string> names;
        for (const ParameterDefinition& p : library.parameters) names.push_back(p.name);
        return "unknown parameter '" + c.parameter + "'" + Valid(names);
      }
      const ParameterDefinition& p = library.parameters[index];
      if (c.values.size() != p.value.size()) {
        return "parameter '" + p.name + "' has " + std::to_string(p.value.size()) + " values, got " +
               std::to_string(c.values.size());
      }
      for (double v : c.values) {
        if (!std::isfinite(v)) return "parameter values must be finite";
        if (v < p.min || v > p.max) {
          return "parameter '" + p.name + "': value " + std::to_string(v) + " is outside [" + std::to_string(p.min) +
                 ", " + std::to_string(p.max) + "]";
        }
      }
      return "";
    }
  }
  return "unknown command";
}

}  // namespace hmpc
