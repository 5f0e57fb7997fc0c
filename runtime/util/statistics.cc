#include "runtime/util/statistics.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>

namespace hmpc {

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double position = q * (values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(position));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  const double t = position - lo;
  return values[lo] * (1 - t) + values[hi] * t;
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // ru_maxrss is in kB on Linux
}

}  // namespace hmpc
