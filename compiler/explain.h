// `hmpc explain`: the flattened view of one cost of a compiled behavior.
#pragma once

#include <string>

#include "compiler/compiled_behavior.h"

namespace hmpc {
namespace compiler {

/// Every term with the class it comes from (and the classes that overrode it), its residual, dimension, norm
/// and weight range; then the transitions in the order they are tried, with their alterations. Text for people.
std::string ExplainCostText(const CompiledBehavior& behavior, int cost);
/// The same as one JSON object.
std::string ExplainCostJson(const CompiledBehavior& behavior, int cost);

/// "smooth_abs(a=0.1)".
std::string DescribeNorm(const Norm& norm);
/// "l2 below 0.1", "value above 1.1", "smooth_abs(a=0.1) below 2".
std::string DescribeCondition(const TransitionDefinition& transition);

}  // namespace compiler
}  // namespace hmpc
