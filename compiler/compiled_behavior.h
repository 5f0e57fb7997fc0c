// A behavior after every check: the flattened costs over one residual layout, with typed expressions, ready
// for code generation and for `hmpc explain`.
#pragma once

#include <string>
#include <vector>

#include "compiler/typed_expression.h"
#include "runtime/cost/behavior_library.h"

namespace hmpc {
namespace compiler {

/// A slice of the residual vector: one distinct residual expression, shared by every term that uses it.
struct ResidualSlot {
  std::string label;  ///< the first term that uses it
  std::string text;   ///< the expression as written there
  TypedExpression expression;
  int offset = 0;
  int dim = 0;
};

struct CompiledTerm {
  TermDefinition definition;  ///< as the runtime sees it
  int slot = 0;
  std::vector<std::string> overridden_in;
  bool dormant = false;
};

struct CompiledAlteration {
  enum class Target { kParameter, kMocapPos, kMocapQuat };
  Target target = Target::kParameter;
  int offset = 0;   ///< kParameter: offset in the parameter vector
  int object = -1;  ///< kMocapPos, kMocapQuat: the mocap body in the object table
  TypedExpression value;
};

struct CompiledTransition {
  TransitionDefinition definition;
  std::vector<std::string> overridden_in;  ///< classes that replaced it (override_transitions), from the root down
  TypedExpression condition;  ///< when definition.condition_dim > 0
  std::vector<CompiledAlteration> alterations;
};

struct CompiledCost {
  std::string name;
  double max_substep = 0;          ///< CostDefinition::max_substep
  std::string max_substep_origin;  ///< the class that declared it
  std::vector<CompiledTerm> terms;
  std::vector<CompiledTransition> transitions;
  std::vector<bool> uses_slot;  ///< per slot
};

struct CompiledBehavior {
  std::string name;    ///< the library's name (the file's stem)
  std::string source;  ///< the spec file
  std::string robot;   ///< as written in the spec
  std::string model_path;  ///< the model file it was checked against
  std::string content_hash;
  ModelSizes model_sizes;
  std::vector<ParameterDefinition> parameters;
  int parameter_dim = 0;
  std::vector<ObjectReference> objects;
  std::vector<ResidualSlot> slots;
  int residual_dim = 0;
  std::vector<CompiledCost> costs;
  std::string default_cost;
  int transition_count = 0;
  int max_condition_dim = 0;
};

}  // namespace compiler
}  // namespace hmpc
