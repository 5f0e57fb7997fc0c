// A received message's values must all be finite before anything uses them.
#pragma once

#include <cmath>
#include <vector>

namespace hmpc {

inline bool AllFinite(const std::vector<double>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace hmpc
