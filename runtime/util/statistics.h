// Order statistics for timing reports.
#pragma once

#include <vector>

namespace hmpc {

/// The q-quantile (q in [0, 1]) of `values` by linear interpolation between order statistics; 0 if empty.
double Quantile(std::vector<double> values, double q);

inline double Median(const std::vector<double>& values) { return Quantile(values, 0.5); }

/// Peak resident set size of this process in MB.
double PeakRssMb();

}  // namespace hmpc
