// A behavior file as written: what the loader read, with the place of everything, before inheritance is
// resolved and names are checked against the model.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "compiler/diagnostics.h"
#include "runtime/cost/behavior_library.h"
#include "runtime/cost/norm.h"

namespace hmpc {
namespace compiler {

/// An expression as text, with where it starts in the file.
struct ExpressionText {
  std::string text;
  SourceLocation location;  ///< of the first character of `text`
  bool present = false;
};

struct NormSpec {
  Norm norm;
  SourceLocation location;
  bool present = false;
};

struct WeightSpec {
  double value = 0;
  double min = 0;
  double max = 1e4;
  SourceLocation location;
  bool present = false;
};

/// A term in `terms` (all of residual, norm, weight) or in `override` (any of norm, weight).
struct TermSpec {
  std::string name;
  SourceLocation location;
  ExpressionText residual;
  NormSpec norm;
  WeightSpec weight;
  bool dormant = false;  ///< weight 0 on purpose (the operator raises it): no warning
};

struct AlterationSpec {
  ExpressionText target;  ///< a parameter name, mocap_pos(body) or mocap_quat(body)
  ExpressionText value;
};

struct TransitionSpec {
  SourceLocation location;
  std::string name;  ///< `name:`, for a class below to remove or override it; empty when unnamed
  SourceLocation name_location;
  bool restart = false;  ///< `restart: true`: a transition to the cost itself is meant (it re-enters the cost)
  std::string to;
  SourceLocation to_location;
  ExpressionText condition;  ///< `when.residual`; not present for a transition on time alone
  ConditionMeasure measure = ConditionMeasure::kL2;
  Norm norm;
  SourceLocation measure_location;
  bool below = true;
  double threshold = 0;
  double dwell = 0;
  bool predict = true;  ///< `predict: false`: the planner's rollouts do not take this transition
  std::string enabled_by;  ///< `enabled_by: TERM`: tried only while that term of the cost weighs more than 0
  SourceLocation enabled_by_location;
  std::vector<AlterationSpec> alterations;
};

struct NamedReference {
  std::string name;
  SourceLocation location;
};

struct ClassSpec {
  std::string name;
  SourceLocation location;
  NamedReference extends;  ///< empty name: no parent
  /// `mixins: [NAME, ...]`: abstract classes whose terms (their own and inherited) this class adds after its own.
  std::vector<NamedReference> mixins;
  /// `mirror_of: NAME`: this class is NAME's declaration with every name mirrored (BehaviorSpec::mirror).
  NamedReference mirror_of;
  bool abstract = false;
  bool entry = false;  ///< a cost runs start in (operator, scenario): no warning when no transition reaches it
  /// `planning: {max_substep: SECONDS}`: the longest dynamics substep the planner's rollouts take in an
  /// iteration that starts in this cost; 0 when the class does not say (it inherits its parent's).
  double max_substep = 0;
  std::vector<TermSpec> terms;
  std::vector<TermSpec> overrides;
  std::vector<NamedReference> removes;
  std::vector<TransitionSpec> transitions;
  /// `override_transitions: {NAME: TRANSITION}`: an inherited named transition replaced, in its place.
  std::vector<TransitionSpec> transition_overrides;
  std::vector<NamedReference> transition_removes;  ///< `remove_transitions: [NAME, ...]`
};

enum class ParameterType { kScalar, kVector, kPosition };

struct ParameterSpec {
  std::string name;
  SourceLocation location;
  ParameterType type = ParameterType::kScalar;
  std::vector<double> value;
  std::string unit;
  double min = -1e300;
  double max = 1e300;
};

struct ResidualSpec {
  std::string name;
  SourceLocation location;
  ExpressionText expression;
};

/// `mirror:` how a class's mirror image is written: names that start with one prefix of a pair start with the
/// other in the mirror (`left_foot` <-> `right_foot`, `l_stance` <-> `r_stance`), and the named quantities
/// that change sign (a lateral direction).
struct MirrorSpec {
  SourceLocation location;
  std::vector<std::pair<std::string, std::string>> swaps;
  std::vector<std::string> negate;
};

struct BehaviorSpec {
  std::string file;
  std::string name;  ///< the file's stem: the library's name
  NamedReference robot;
  NamedReference default_cost;
  std::vector<NamedReference> imports;  ///< `imports:`, the paths as written (relative to the file's folder)
  MirrorSpec mirror;
  std::vector<ParameterSpec> parameters;
  std::vector<ResidualSpec> residuals;
  std::vector<ClassSpec> classes;
};

}  // namespace compiler
}  // namespace hmpc
