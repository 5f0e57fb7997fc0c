// Checking a parsed expression against the model and the spec's names: the result is a typed expression.
#pragma once

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "compiler/expression.h"
#include "compiler/model_catalog.h"
#include "compiler/typed_expression.h"
#include "runtime/cost/behavior_library.h"

namespace hmpc {
namespace compiler {

/// The MJCF objects the generated code refers to, each once; their order is BehaviorLibrary::objects.
class ObjectTable {
 public:
  /// Index of (type, name), added when new. `size` as in ObjectReference::size.
  int Add(mjtObj type, const std::string& name, int size);
  const std::vector<ObjectReference>& objects() const { return objects_; }

 private:
  std::vector<ObjectReference> objects_;
};

struct ParameterSymbol {
  std::string name;
  int offset = 0;
  int dim = 0;
};

/// The spec's own names that expressions may use besides the built-ins.
/// Looked up by name for every name an expression uses, so a map and a set: a file's check stays n log n.
struct NameScope {
  std::map<std::string, ParameterSymbol> parameters;
  std::set<std::string> residual_names;
  /// Resolves a named residual: true and the typed expression, or false and why (a cycle, an error in it).
  std::function<bool(const std::string& name, TypedExpression* out, std::string* why)> residual;
  bool allow_time_in_cost = true;
};

/// The names the language defines (they cannot be parameter or residual names).
const std::vector<std::string>& BuiltinNames();
/// The functions of the language, for messages.
const std::vector<std::string>& BuiltinFunctions();

/// Checks `e`. On failure returns false with a message and the character position it refers to.
bool CheckExpression(const Expression& e, const ModelCatalog& model, const NameScope& scope, ObjectTable* objects,
                     ModelSizes* sizes, TypedExpression* out, std::string* error, int* error_position);

/// "scalar", "3-vector", "3x3 matrix".
std::string ShapeName(const Shape& shape);

}  // namespace compiler
}  // namespace hmpc
