#include "runtime/cost/norm.h"

#include <cmath>
#include <cstring>

namespace hmpc {
namespace {

struct NormInfo {
  NormType type;
  const char* name;        // in specs
  const char* enumerator;  // in generated C++
  std::vector<std::string> parameters;
};

const std::vector<NormInfo>& Norms() {
  static const std::vector<NormInfo> norms = {
      {NormType::kQuadratic, "quadratic", "kQuadratic", {}},
      {NormType::kSmoothAbs, "smooth_abs", "kSmoothAbs", {"a"}},
      {NormType::kL2Power, "l2_power", "kL2Power", {"a", "p"}},
      {NormType::kSmoothAbsSum, "smooth_abs_sum", "kSmoothAbsSum", {"a"}},
      {NormType::kCosh, "cosh", "kCosh", {"a"}},
      {NormType::kPower, "power", "kPower", {"p"}},
      {NormType::kSoftplus, "softplus", "kSoftplus", {"a"}},
      {NormType::kQuadraticBarrier, "quadratic_barrier", "kQuadraticBarrier", {"lower", "upper"}},
  };
  return norms;
}

// Numerically safe log(1 + exp(z)) and the logistic function.
double Softplus(double z) { return z > 30 ? z : (z < -30 ? std::exp(z) : std::log1p(std::exp(z))); }
double Logistic(double z) {
  if (z >= 0) return 1.0 / (1.0 + std::exp(-z));
  const double e = std::exp(z);
  return e / (1.0 + e);
}

void Zero(double* v, int n) {
  if (v) std::memset(v, 0, sizeof(double) * n);
}

}  // namespace

const char* NormName(NormType type) {
  for (const NormInfo& info : Norms()) {
    if (info.type == type) return info.name;
  }
  return "unknown";
}

bool NormTypeFromName(const std::string& name, NormType* type) {
  for (const NormInfo& info : Norms()) {
    if (name == info.name) {
      *type = info.type;
      return true;
    }
  }
  return false;
}

const char* NormEnumerator(NormType type) {
  for (const NormInfo& info : Norms()) {
    if (info.type == type) return info.enumerator;
  }
  return "kQuadratic";
}

std::vector<std::string> AllNormNames() {
  std::vector<std::string> names;
  for (const NormInfo& info : Norms()) names.push_back(info.name);
  return names;
}

std::vector<std::string> NormParameterNames(NormType type) {
  for (const NormInfo& info : Norms()) {
    if (info.type == type) return info.parameters;
  }
  return {};
}

bool ValidateNorm(const Norm& norm, std::string* why) {
  // The parameters by slot; what each slot means depends on the type (Norm::parameter).
  const double first = norm.parameter[0], second = norm.parameter[1];
  const double a = first;
  switch (norm.type) {
    case NormType::kQuadratic:
      return true;
    case NormType::kSmoothAbs:
    case NormType::kSmoothAbsSum:
    case NormType::kCosh:
    case NormType::kSoftplus:
      if (!(a > 0) || !std::isfinite(a)) {
        *why = std::string(NormName(norm.type)) + " needs a > 0 (a smooths the norm near zero)";
        return false;
      }
      return true;
    case NormType::kL2Power: {
      const double p = second;
      if (!(a > 0) || !std::isfinite(a) || !(p > 0) || !std::isfinite(p)) {
        *why = "l2_power needs a > 0 and p > 0";
        return false;
      }
      return true;
    }
    case NormType::kPower: {
      const double p = first;
      if (!(p >= 2) || !std::isfinite(p)) {
        *why = "power needs p >= 2 (smaller exponents have no Hessian at zero)";
        return false;
      }
      return true;
    }
    case NormType::kQuadraticBarrier: {
      const double lower = first, upper = second;
      if (!std::isfinite(lower) || !std::isfinite(upper) || !(lower <= upper)) {
        *why = "quadratic_barrier needs finite lower <= upper";
        return false;
      }
      return true;
    }
  }
  *why = "unknown norm type";
  return false;
}

double NormValue(const Norm& norm, const double* r, int n) {
  return NormDerivatives(norm, r, n, nullptr, nullptr);
}

double NormDerivatives(const Norm& norm, const double* r, int n, double* g, double* H) {
  Zero(g, n);
  Zero(H, n * n);
  // The parameters by slot; what each slot means depends on the type (Norm::parameter): `a` where the first
  // is a smoothing width, and each case names its own otherwise.
  const double first = norm.parameter[0], second = norm.parameter[1];
  const double a = first;
  double rr = 0;
  for (int i = 0; i < n; i++) rr += r[i] * r[i];

  switch (norm.type) {
    case NormType::kQuadratic: {
      // f = 0.5 r'r;  g = r;  H = I
      for (int i = 0; i < n; i++) {
        if (g) g[i] = r[i];
        if (H) H[i * n + i] = 1;
      }
      return 0.5 * rr;
    }
    case NormType::kSmoothAbs: {
      // f = s - a, s = sqrt(r'r + a^2);  g = r / s;  H = I / s - r r' / s^3
      const double s = std::sqrt(rr + a * a);
      for (int i = 0; i < n; i++) {
        if (g) g[i] = r[i] / s;
        if (H) {  // upper triangle, mirrored: exactly symmetric
          for (int j = i; j < n; j++) {
            H[i * n + j] = H[j * n + i] = (i == j ? 1.0 / s : 0.0) - r[i] * r[j] / (s * s * s);
          }
        }
      }
      return s - a;
    }
    case NormType::kL2Power: {
      // f = q^(p/2) - a^p, q = r'r + a^2;  g = p q^(p/2-1) r;
      // H = p q^(p/2-1) I + p (p-2) q^(p/2-2) r r'
      const double p = second;
      const double q = rr + a * a;
      const double c1 = p * std::pow(q, 0.5 * p - 1);
      const double c2 = p * (p - 2) * std::pow(q, 0.5 * p - 2);
      for (int i = 0; i < n; i++) {
        if (g) g[i] = c1 * r[i];
        if (H) {
          for (int j = i; j < n; j++) H[i * n + j] = H[j * n + i] = (i == j ? c1 : 0.0) + c2 * r[i] * r[j];
        }
      }
      return std::pow(q, 0.5 * p) - std::pow(a, p);
    }
    case NormType::kSmoothAbsSum: {
      // f = sum_i s_i - a, s_i = sqrt(r_i^2 + a^2);  g_i = r_i / s_i;  H_ii = a^2 / s_i^3
      double f = 0;
      for (int i = 0; i < n; i++) {
        const double s = std::sqrt(r[i] * r[i] + a * a);
        f += s - a;
        if (g) g[i] = r[i] / s;
        if (H) H[i * n + i] = a * a / (s * s * s);
      }
      return f;
    }
    case NormType::kCosh: {
      // f = sum_i a^2 (cosh(r_i/a) - 1);  g_i = a sinh(r_i/a);  H_ii = cosh(r_i/a)
      double f = 0;
      for (int i = 0; i < n; i++) {
        const double z = r[i] / a;
        f += a * a * (std::cosh(z) - 1);
        if (g) g[i] = a * std::sinh(z);
        if (H) H[i * n + i] = std::cosh(z);
      }
      return f;
    }
    case NormType::kPower: {
      // f = sum_i |r_i|^p;  g_i = p |r_i|^(p-1) sign(r_i);  H_ii = p (p-1) |r_i|^(p-2)
      const double p = first;
      double f = 0;
      for (int i = 0; i < n; i++) {
        const double x = std::fabs(r[i]);
        f += std::pow(x, p);
        if (g) g[i] = p * std::pow(x, p - 1) * (r[i] < 0 ? -1.0 : 1.0);
        if (H) H[i * n + i] = p * (p - 1) * std::pow(x, p - 2);
      }
      return f;
    }
    case NormType::kSoftplus: {
      // f = sum_i a log(1 + exp(r_i/a));  g_i = sigma(r_i/a);  H_ii = sigma (1 - sigma) / a
      double f = 0;
      for (int i = 0; i < n; i++) {
        const double z = r[i] / a;
        const double sigma = Logistic(z);
        f += a * Softplus(z);
        if (g) g[i] = sigma;
        if (H) H[i * n + i] = sigma * (1 - sigma) / a;
      }
      return f;
    }
    case NormType::kQuadraticBarrier: {
      // f = sum_i 0.5 v_i^2, v_i = r_i - upper above, lower - r_i below, else 0;  g_i = r_i - bound;
      // H_ii = 1 outside [lower, upper], 0 inside
      const double lower = first, upper = second;
      double f = 0;
      for (int i = 0; i < n; i++) {
        double v = 0;
        if (r[i] > upper) v = r[i] - upper;
        if (r[i] < lower) v = r[i] - lower;
        f += 0.5 * v * v;
        if (g) g[i] = v;
        if (H) H[i * n + i] = v != 0 ? 1.0 : 0.0;
      }
      return f;
    }
  }
  return 0;
}

}  // namespace hmpc
