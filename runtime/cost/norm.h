// Norms: the scalar functions f(r) of a residual r in a cost term w * f(r).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace hmpc {

/// The norm families. Each has an exact value, gradient and full Hessian (see norm.cc for the formulas).
enum class NormType {
  kQuadratic,         ///< 0.5 r'r
  kSmoothAbs,         ///< sqrt(r'r + a^2) - a
  kL2Power,           ///< (r'r + a^2)^(p/2) - a^p
  kSmoothAbsSum,      ///< sum_i sqrt(r_i^2 + a^2) - a
  kCosh,              ///< sum_i a^2 (cosh(r_i / a) - 1)
  kPower,             ///< sum_i |r_i|^p, p >= 2
  kSoftplus,          ///< sum_i a log(1 + exp(r_i / a))
  kQuadraticBarrier,  ///< sum_i 0.5 (r_i - upper)^2 if r_i > upper, 0.5 (lower - r_i)^2 if r_i < lower
};

constexpr int kMaxNormParameters = 2;

/// A norm with its parameters. The meaning of `parameter` is per type: {a} for kSmoothAbs, kSmoothAbsSum,
/// kCosh and kSoftplus; {a, p} for kL2Power; {p} for kPower; {lower, upper} for kQuadraticBarrier.
struct Norm {
  NormType type = NormType::kQuadratic;
  std::array<double, kMaxNormParameters> parameter = {0.0, 0.0};
};

/// The name used in specs and on the command line ("quadratic", "smooth_abs", ...).
const char* NormName(NormType type);

/// The type's enumerator as generated C++ names it ("kSmoothAbs").
const char* NormEnumerator(NormType type);

/// Looks a norm type up by name; false when the name is unknown.
bool NormTypeFromName(const std::string& name, NormType* type);

/// Every norm name, in declaration order (for error messages that list the valid choices).
std::vector<std::string> AllNormNames();

/// The parameter names of a norm type, in order (empty for kQuadratic).
std::vector<std::string> NormParameterNames(NormType type);

/// Checks the parameters of a norm; on failure returns false and says why in `why`.
bool ValidateNorm(const Norm& norm, std::string* why);

/// The value of the norm of r (dimension n).
double NormValue(const Norm& norm, const double* r, int n);

/// Value, gradient (n) and full Hessian (n x n, row-major) of the norm of r. `gradient` and `hessian`
/// may be null when not needed. Returns the value.
double NormDerivatives(const Norm& norm, const double* r, int n, double* gradient, double* hessian);

}  // namespace hmpc
