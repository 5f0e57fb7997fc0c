// Every norm's gradient and Hessian against central finite differences, and the Hessian's symmetry.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "runtime/cost/norm.h"
#include "test/fixtures/numerical_differentiation.h"

namespace hmpc {
namespace {

std::vector<Norm> AllNorms() {
  std::vector<Norm> norms;
  auto add = [&](NormType t, double a, double p) {
    Norm n;
    n.type = t;
    n.parameter = {a, p};
    norms.push_back(n);
  };
  add(NormType::kQuadratic, 0, 0);
  add(NormType::kSmoothAbs, 0.1, 0);
  add(NormType::kL2Power, 0.2, 1.5);
  add(NormType::kL2Power, 0.3, 3);
  add(NormType::kSmoothAbsSum, 0.1, 0);
  add(NormType::kCosh, 0.5, 0);
  add(NormType::kPower, 2.5, 0);
  add(NormType::kPower, 4, 0);
  add(NormType::kSoftplus, 0.2, 0);
  add(NormType::kQuadraticBarrier, -0.3, 0.4);
  return norms;
}

TEST_CASE("every norm type is covered by the derivative test", "[norm]") {
  std::vector<std::string> covered;
  for (const Norm& n : AllNorms()) covered.push_back(NormName(n.type));
  for (const std::string& name : AllNormNames()) {
    INFO("norm " << name);
    CHECK(std::find(covered.begin(), covered.end(), name) != covered.end());
  }
}

TEST_CASE("norm gradients and Hessians match finite differences", "[norm]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.5, 1.5);
  const double h = 1e-6;
  for (const Norm& norm : AllNorms()) {
    std::string why;
    REQUIRE(ValidateNorm(norm, &why));
    for (int n : {1, 2, 5}) {
      for (int trial = 0; trial < 20; trial++) {
        std::vector<double> r(n);
        for (double& v : r) v = uniform(rng);
        // Keep barrier samples away from its kinks, where the Hessian jumps.
        if (norm.type == NormType::kQuadraticBarrier) {
          for (double& v : r) {
            if (std::fabs(v - norm.parameter[0]) < 1e-3 || std::fabs(v - norm.parameter[1]) < 1e-3) v += 0.01;
          }
        }
        std::vector<double> g(n), H(n * n);
        const double f = NormDerivatives(norm, r.data(), n, g.data(), H.data());
        INFO("norm " << NormName(norm.type) << " n " << n << " trial " << trial);
        CHECK(f == Approx(NormValue(norm, r.data(), n)));
        // The gradient against differences of the value, the Hessian against differences of the gradient.
        const std::vector<double> fd = test::CentralGradient(
            [&](const std::vector<double>& x) { return NormValue(norm, x.data(), n); }, r, h);
        const std::vector<double> hd = test::CentralJacobian(
            [&](const std::vector<double>& x) {
              std::vector<double> gx(n);
              NormDerivatives(norm, x.data(), n, gx.data(), nullptr);
              return gx;
            },
            r, h);
        for (int i = 0; i < n; i++) {
          CHECK(g[i] == Approx(fd[i]).epsilon(1e-5).margin(1e-7));
          for (int j = 0; j < n; j++) {
            CHECK(H[j * n + i] == Approx(hd[j * n + i]).epsilon(1e-4).margin(1e-6));
            CHECK(H[i * n + j] == H[j * n + i]);
          }
        }
      }
    }
  }
}

TEST_CASE("norms are zero at zero and smooth-abs is linear far away", "[norm]") {
  const double zero[3] = {0, 0, 0};
  for (const Norm& norm : AllNorms()) {
    if (norm.type == NormType::kSoftplus) continue;  // softplus is a one-sided penalty, a log 2 at zero
    INFO("norm " << NormName(norm.type));
    CHECK(NormValue(norm, zero, 3) == Approx(0).margin(1e-12));
  }
  Norm smooth_abs;
  smooth_abs.type = NormType::kSmoothAbs;
  smooth_abs.parameter = {0.01, 0};
  const double far[2] = {30, 40};
  CHECK(NormValue(smooth_abs, far, 2) == Approx(50 - 0.01).epsilon(1e-6));
}

TEST_CASE("invalid norm parameters are rejected with a reason", "[norm]") {
  Norm n;
  std::string why;
  n.type = NormType::kSmoothAbs;
  n.parameter = {0, 0};
  CHECK_FALSE(ValidateNorm(n, &why));
  CHECK(why.find("a > 0") != std::string::npos);
  n.type = NormType::kPower;
  n.parameter = {1.5, 0};
  CHECK_FALSE(ValidateNorm(n, &why));
  n.type = NormType::kQuadraticBarrier;
  n.parameter = {1, -1};
  CHECK_FALSE(ValidateNorm(n, &why));
  NormType t;
  CHECK(NormTypeFromName("smooth_abs", &t));
  CHECK(t == NormType::kSmoothAbs);
  CHECK_FALSE(NormTypeFromName("smoothabs", &t));
}

}  // namespace
}  // namespace hmpc
