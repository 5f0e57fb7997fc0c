#include "runtime/cost/behavior_library.h"

namespace hmpc {
namespace {

struct ConditionMeasureInfo {
  ConditionMeasure measure;
  const char* name;
  const char* enumerator;
};
constexpr ConditionMeasureInfo kConditionMeasures[] = {{ConditionMeasure::kL2, "l2", "kL2"},
                                                       {ConditionMeasure::kMaxAbs, "max_abs", "kMaxAbs"},
                                                       {ConditionMeasure::kValue, "value", "kValue"},
                                                       {ConditionMeasure::kNorm, "norm", "kNorm"}};

}  // namespace

const char* ConditionMeasureName(ConditionMeasure measure) {
  for (const ConditionMeasureInfo& m : kConditionMeasures) {
    if (m.measure == measure) return m.name;
  }
  return "l2";
}

const char* ConditionMeasureEnumerator(ConditionMeasure measure) {
  for (const ConditionMeasureInfo& m : kConditionMeasures) {
    if (m.measure == measure) return m.enumerator;
  }
  return "kL2";
}

bool ConditionMeasureFromName(const std::string& name, ConditionMeasure* measure) {
  for (const ConditionMeasureInfo& m : kConditionMeasures) {
    if (m.measure != ConditionMeasure::kNorm && name == m.name) {
      *measure = m.measure;
      return true;
    }
  }
  return false;
}

std::vector<std::string> ConditionMeasureNames() {
  std::vector<std::string> names;
  for (const ConditionMeasureInfo& m : kConditionMeasures) {
    if (m.measure != ConditionMeasure::kNorm) names.push_back(m.name);
  }
  return names;
}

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

std::vector<std::vector<double>> BehaviorLibrary::DefaultWeights() const {
  std::vector<std::vector<double>> weights;
  for (const CostDefinition& cost : costs) {
    weights.emplace_back();
    for (const TermDefinition& t : cost.terms) weights.back().push_back(t.weight);
  }
  return weights;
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
    if (!(cost.max_substep >= 0 && cost.max_substep <= kMaxCostSubstep)) {
      *why = "cost '" + cost.name + "': max_substep " + std::to_string(cost.max_substep) + " is outside [0, " +
             std::to_string(kMaxCostSubstep) + "] seconds";
      return false;
    }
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
  std::vector<bool> seen(transition_count, false);
  for (size_t c = 0; c < costs.size(); c++) {
    for (const TransitionDefinition& t : costs[c].transitions) {
      const std::string where = "cost '" + costs[c].name + "', transition " + std::to_string(t.index) + ": ";
      if (t.index < 0 || t.index >= transition_count || seen[t.index]) {
        *why = where + "index is outside [0, " + std::to_string(transition_count) + ") or used twice";
        return false;
      }
      seen[t.index] = true;
      if (t.from_cost != static_cast<int>(c) || t.to_cost < 0 || t.to_cost >= static_cast<int>(costs.size())) {
        *why = where + "from/to cost index is wrong";
        return false;
      }
      if (t.enabled_by_term < -1 || t.enabled_by_term >= static_cast<int>(costs[c].terms.size())) {
        *why = where + "enabled_by term index " + std::to_string(t.enabled_by_term) + " is not a term of the cost";
        return false;
      }
      if (t.condition_dim < 0 || t.condition_dim > max_condition_dim ||
          (t.measure == ConditionMeasure::kValue && t.condition_dim != 1)) {
        *why = where + "condition dimension " + std::to_string(t.condition_dim) + " does not fit its measure";
        return false;
      }
      std::string norm_why;
      if (t.measure == ConditionMeasure::kNorm && !ValidateNorm(t.norm, &norm_why)) {
        *why = where + norm_why;
        return false;
      }
      if ((t.condition_dim > 0 && !condition) || (!t.alterations.empty() && !alteration)) {
        *why = where + "the library has no condition or alteration function";
        return false;
      }
    }
  }
  for (const ParameterDefinition& p : parameters) {
    if (p.offset < 0 || p.offset + static_cast<int>(p.value.size()) > parameter_dim) {
      *why = "parameter '" + p.name + "' lies outside the parameter vector";
      return false;
    }
    for (double v : p.value) {
      if (!(p.min <= v && v <= p.max)) {
        *why = "parameter '" + p.name + "': default value " + std::to_string(v) + " is outside its range";
        return false;
      }
    }
  }
  if (!default_cost.empty() && CostIndex(default_cost) < 0) {
    *why = "default cost '" + default_cost + "' is not a cost of the library";
    return false;
  }
  return true;
}

}  // namespace hmpc
