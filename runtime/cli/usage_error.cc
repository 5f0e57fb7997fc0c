#include "runtime/cli/usage_error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace hmpc {
namespace {

std::string Short(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
}

}  // namespace

std::string ArgumentCursor::Value(const std::string& flag) {
  if (done()) throw UsageError(command_ + ": " + flag + " needs a value");
  return Next();
}

double ArgumentCursor::Number(const std::string& flag, double min, double max) {
  const std::string text = Value(flag);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v) || v < min || v > max) {
    throw UsageError(command_ + ": " + flag + " expects a number in [" + Short(min) + ", " + Short(max) +
                     "], got '" + text + "'");
  }
  return v;
}

int ArgumentCursor::Integer(const std::string& flag, int min, int max) {
  const std::string text = Value(flag);
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < min || v > max) {
    throw UsageError(command_ + ": " + flag + " expects an integer in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + text + "'");
  }
  return static_cast<int>(v);
}

void ArgumentCursor::Unknown(const std::string& arg, const std::vector<std::string>& valid) const {
  std::string list;
  for (size_t i = 0; i < valid.size(); i++) list += (i ? ", " : "") + valid[i];
  throw UsageError(command_ + ": unknown argument '" + arg + "' (valid: " + list + ")");
}

}  // namespace hmpc
