// Class inheritance (section IV-B of the seed): each concrete class flattened into the cost it defines.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "compiler/behavior_spec.h"

namespace hmpc {
namespace compiler {

struct FlatTerm {
  TermSpec term;       ///< residual, norm and weight after every override
  std::string origin;  ///< the class that declared the term
  std::vector<std::string> overridden_in;  ///< classes that changed it, from the root down
};

struct FlatTransition {
  TransitionSpec transition;
  std::string origin;                      ///< the class that declared it
  std::vector<std::string> overridden_in;  ///< classes that replaced it (override_transitions), from the root down
};

/// A concrete class with everything it inherits: terms in declaration order from the root class down, then
/// transitions, its own first, then its parent's, and so on up.
struct FlatCost {
  std::string name;
  SourceLocation location;
  std::vector<FlatTerm> terms;
  std::vector<FlatTransition> transitions;
  double max_substep = 0;          ///< the nearest class's `planning: {max_substep}`; 0 when none says
  std::string max_substep_origin;  ///< the class that said it
};

/// Flattens every concrete class of `spec`. Reports missing parents, cycles, overrides and removals of terms
/// and named transitions that are not inherited, terms and transition names added twice, and a cost with a
/// transition to itself not marked `restart: true`. Returns the costs in file order; `unresolved` gets the names
/// of the classes (abstract or not) that could not be flattened, each for an error reported once at its root.
std::vector<FlatCost> ResolveClasses(const BehaviorSpec& spec, Diagnostics* diagnostics,
                                     std::set<std::string>* unresolved);

}  // namespace compiler
}  // namespace hmpc
