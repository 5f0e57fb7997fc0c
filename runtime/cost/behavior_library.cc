#include "runtime/cost/behavior_library.h"

namespace hmpc {

int BehaviorLibrary::CostIndex(const std::string& cost_name) const {
  for (size_t i = 0; i < costs.size(); i++) {
    if (costs[i].name == cost_name) return static_cast<int>(i);
  }
  return -1;
}

int BehaviorLibrary::ParameterIndex(const std::string& parameter_name) const {
  for (size_t i = 0; i < parameters.size(); i++) {
    if (parameters[i].name == parameter_name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<double> BehaviorLibrary::DefaultParameters() const {
  std::vector<double> values(parameter_dim, 0.0);
  for (const ParameterDefinition& p : parameters) {
    for (size_t i = 0; i < p.value.size(); i++) values[p.offset + i] = p.value[i];
  }
  return values;
}

bool BehaviorLibrary::Validate(std::string* why) const {
  if (!residual) {
    *why = "behavior library '" + name + "' has no residual function";
    return false;
  }
  if (costs.empty()) {
    *why = "behavior library '" + name + "' has no costs";
    return false;
  }
  for (const CostDefinition& cost : costs) {
    for (const TermDefinition& term : cost.terms) {
      const std::string where = "cost '" + cost.name + "', term '" + term.name + "': ";
      if (term.dim <= 0 || term.residual_offset < 0 || term.residual_offset + term.dim > residual_dim) {
        *why = where + "residual slice [" + std::to_string(term.residual_offset) + ", " +
               std::to_string(term.residual_offset + term.dim) + ") is outside the residual of dimension " +
               std::to_string(residual_dim);
        return false;
      }
      std::string norm_why;
      if (!ValidateNorm(term.norm, &norm_why)) {
        *why = where + norm_why;
        return false;
      }
      if (!(term.weight_min <= term.weight && term.weight <= term.weight_max)) {
        *why = where + "weight " + std::to_string(term.weight) + " is outside its range [" +
               std::to_string(term.weight_min) + ", " + std::to_string(term.weight_max) + "]";
        return false;
      }
    }
  }
  for (const ParameterDefinition& p : parameters) {
    if (p.offset < 0 || p.offset + static_cast<int>(p.value.size()) > parameter_dim) {
      *why = "parameter '" + p.name + "' lies outside the parameter vector";
      return false;
    }
  }
  if (!default_cost.empty() && CostIndex(default_cost) < 0) {
    *why = "default cost '" + default_cost + "' is not a cost of the library";
    return false;
  }
  return true;
}

}  // namespace hmpc
