#include "runtime/cost/cost_derivatives.h"

#include <algorithm>
#include <cstring>

namespace hmpc {

double CostValue(const CostDefinition& cost, const double* weights, const double* residual) {
  double value = 0;
  for (size_t k = 0; k < cost.terms.size(); k++) {
    const TermDefinition& term = cost.terms[k];
    if (weights[k] == 0) continue;
    value += weights[k] * NormValue(term.norm, residual + term.residual_offset, term.dim);
  }
  return value;
}

CostDerivatives::CostDerivatives(int residual_dim, int ndx, int nu) : nr_(residual_dim), ndx_(ndx), nu_(nu) {
  const int nz = ndx + nu;
  columns_.resize(nz);
  jacobian_.resize(static_cast<size_t>(nr_) * nz);
  weighted_.resize(static_cast<size_t>(nr_) * nz);
  gradient_.resize(nr_);
  hessian_.resize(static_cast<size_t>(nr_) * nr_);
  gz_.resize(nz);
  hz_.resize(static_cast<size_t>(nz) * nz);
}

double CostDerivatives::Compute(const CostDefinition& cost, const double* weights, const double* residual,
                                const double* C, const double* D, double scale, double* lx, double* lu,
                                double* lxx, double* luu, double* lux) {
  const int nu = D ? nu_ : 0;
  const int nz = ndx_ + nu;
  std::fill(gz_.begin(), gz_.begin() + nz, 0.0);
  std::fill(hz_.begin(), hz_.begin() + static_cast<size_t>(nz) * nz, 0.0);
  double value = 0;

  for (size_t k = 0; k < cost.terms.size(); k++) {
    const TermDefinition& term = cost.terms[k];
    const double w = weights[k] * scale;
    if (w == 0) continue;
    const int n = term.dim;
    const double* r = residual + term.residual_offset;
    value += w * NormDerivatives(term.norm, r, n, gradient_.data(), hessian_.data());

    // The columns of z = (x, u) on which this term depends at all.
    int nc = 0;
    for (int c = 0; c < nz; c++) {
      for (int i = 0; i < n; i++) {
        const int row = term.residual_offset + i;
        const double v = c < ndx_ ? C[row * ndx_ + c] : D[row * nu_ + (c - ndx_)];
        if (v != 0) {
          columns_[nc++] = c;
          break;
        }
      }
    }
    if (nc == 0) continue;
    for (int i = 0; i < n; i++) {
      const int row = term.residual_offset + i;
      for (int j = 0; j < nc; j++) {
        const int c = columns_[j];
        jacobian_[i * nc + j] = c < ndx_ ? C[row * ndx_ + c] : D[row * nu_ + (c - ndx_)];
      }
    }
    // gradient: J' f'
    for (int j = 0; j < nc; j++) {
      double s = 0;
      for (int i = 0; i < n; i++) s += jacobian_[i * nc + j] * gradient_[i];
      gz_[columns_[j]] += w * s;
    }
    // Gauss-Newton Hessian: J' f'' J, with W = f'' J first.
    for (int i = 0; i < n; i++) {
      for (int j = 0; j < nc; j++) {
        double s = 0;
        for (int l = 0; l < n; l++) s += hessian_[i * n + l] * jacobian_[l * nc + j];
        weighted_[i * nc + j] = s;
      }
    }
    for (int a = 0; a < nc; a++) {
      for (int b = a; b < nc; b++) {
        double s = 0;
        for (int i = 0; i < n; i++) s += jacobian_[i * nc + a] * weighted_[i * nc + b];
        hz_[columns_[a] * nz + columns_[b]] += w * s;
      }
    }
  }

  // Mirror the upper triangle and split z into (x, u) blocks.
  for (int a = 0; a < nz; a++) {
    for (int b = 0; b < a; b++) hz_[a * nz + b] = hz_[b * nz + a];
  }
  for (int a = 0; a < ndx_; a++) {
    lx[a] = gz_[a];
    std::memcpy(lxx + a * ndx_, hz_.data() + a * nz, sizeof(double) * ndx_);
  }
  if (D && lu) {
    for (int a = 0; a < nu_; a++) {
      lu[a] = gz_[ndx_ + a];
      std::memcpy(luu + a * nu_, hz_.data() + (ndx_ + a) * nz + ndx_, sizeof(double) * nu_);
      std::memcpy(lux + a * ndx_, hz_.data() + (ndx_ + a) * nz, sizeof(double) * ndx_);
    }
  }
  return value;
}

}  // namespace hmpc
