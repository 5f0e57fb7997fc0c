// The syntax tree of a residual expression, as parsed (before names and dimensions are checked).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace hmpc {
namespace compiler {

struct Expression {
  enum class Kind {
    kNumber,     ///< 1.5
    kName,       ///< qvel, stand_height, torso (a name; what it means is decided by the checker)
    kTypedName,  ///< site:hand (an MJCF object of an explicit type)
    kList,       ///< [a, b, c]: concatenation of vectors
    kNegate,     ///< -a
    kBinary,     ///< a + b, a - b, a * b, a / b
    kCall,       ///< f(a, b)
    kSwizzle,    ///< a.xy
    kIndex,      ///< a[2]
    kSlice,      ///< a[6:], a[0:3]
  };

  Kind kind = Kind::kNumber;
  int position = 0;  ///< character offset in the expression text, for error messages
  double number = 0;
  std::string name;       ///< kName, kTypedName (the object name), kCall (the function), kSwizzle (letters)
  std::string type_name;  ///< kTypedName: body, site, geom, joint, actuator, sensor
  char op = 0;            ///< kBinary
  int index = 0;          ///< kIndex; kSlice begin
  int end = -1;           ///< kSlice end (exclusive), -1 for open
  std::vector<std::unique_ptr<Expression>> args;
};

/// Parses `text`. On a syntax error returns null and sets `error` and `error_position` (a character offset).
/// Nesting deeper than kMaxExpressionDepth and texts longer than kMaxExpressionLength are errors.
std::unique_ptr<Expression> ParseExpression(const std::string& text, std::string* error, int* error_position);

constexpr int kMaxExpressionDepth = 64;
constexpr size_t kMaxExpressionLength = 4096;

}  // namespace compiler
}  // namespace hmpc
