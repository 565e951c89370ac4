// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The modified divided differences of the variable-order BDF (steppers/bdf.hpp): the backward
/// differences D_j = nabla^j x_n, j = 0..k + 2, of the solution at a constant step h, their
/// predictor, the history term of the corrector, the update after a step, the change of h by
/// the matrix (R U)^T, and the interpolating polynomial (Shampine & Reichelt 1997, section 2;
/// tableaus/bdf.hpp).

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "nldyn/core/scalar_traits.hpp"

namespace nldyn::detail {

/// The backward differences of orders 0..MaxOrder + 2 of states of type State, with the
/// coefficients of Formula (tableaus::Bdf or tableaus::Ndf).
template <class Formula, int MaxOrder, class State>
class BackwardDifferences {
 public:
  using Scalar = typename State::Scalar;
  using Real = real_scalar_t<Scalar>;
  static_assert(MaxOrder >= 1 && MaxOrder <= Formula::max_order,
                "nldyn::BackwardDifferences: MaxOrder must be in 1..5");
  static constexpr int size = MaxOrder + 3;
  /// The dimension of the step-change matrices, k + 1 <= MaxOrder + 1.
  static constexpr std::size_t kMatrixSize = static_cast<std::size_t>(MaxOrder) + 1;

  explicit BackwardDifferences(Eigen::Index n) {
    for (State& d : differences_) d = State::Zero(n);
    for (State& d : rescaled_) d = State::Zero(n);
  }

  /// gamma_k = sum_(j=1..k) 1 / j.
  static constexpr Real gamma(int k) {
    Real sum = 0;
    for (int j = 1; j <= k; ++j) sum += Real(1) / Real(j);
    return sum;
  }
  /// alpha_k = (1 - kappa_k) gamma_k: the corrector reads d - (h / alpha_k) F + psi = 0.
  static constexpr Real alpha(int k) {
    return (Real(1) - static_cast<Real>(Formula::kappa[k])) * gamma(k);
  }
  /// The local error of the order-k formula is error_constant(k) times its correction.
  static constexpr Real error_constant(int k) {
    return static_cast<Real>(Formula::kappa[k]) * gamma(k) + Real(1) / Real(k + 1);
  }

  /// D_0 = x, D_1 = h f (the order-1 history at step h), the higher differences zero.
  void initialize(const State& x, const State& f, const Scalar& h) {
    for (State& d : differences_) d.setZero();
    differences_[0] = x;
    differences_[1] = h * f;
  }

  State& operator[](int j) { return differences_[static_cast<std::size_t>(j)]; }
  const State& operator[](int j) const { return differences_[static_cast<std::size_t>(j)]; }

  /// The predictor sum_(j=0..k) D_j: the interpolating polynomial at t_n + h.
  void predict(int k, State& out) const {
    out = differences_[0];
    for (int j = 1; j <= k; ++j) out += (*this)[j];
  }

  /// psi = (1 / alpha_k) sum_(j=1..k) gamma_j D_j, the history term of the corrector.
  void history(int k, State& out) const {
    out.setZero();
    for (int j = 1; j <= k; ++j) out += gamma(j) * (*this)[j];
    out /= alpha(k);
  }

  /// The differences at t_(n+1) from those at t_n and the order-k correction d = x_(n+1) -
  /// x_pred, which is nabla^(k+1) x_(n+1): D_(k+2) = d - D_(k+1), D_(k+1) = d, and D_j +=
  /// D_(j+1) for j = k..0.
  void update(int k, const State& d) {
    (*this)[k + 2] = d - (*this)[k + 1];
    (*this)[k + 1] = d;
    for (int j = k; j >= 0; --j) (*this)[j] += (*this)[j + 1];
  }

  /// The differences D_0..D_k of the same interpolating polynomial at the step factor h:
  /// D <- (R(factor) U)^T D with R_ij = prod_(m=1..i) (m - 1 - factor j) / m (i, j >= 1), R_0j =
  /// 1, R_i0 = 0, and U = R(1) (Shampine & Reichelt, section 2.2). The polynomial's values at
  /// t_n - m h', m = 0..k, are exact afterwards; the higher differences are left as they are.
  void change_step(int k, const Scalar& factor) {
    Scalar r[kMatrixSize][kMatrixSize];
    Real u[kMatrixSize][kMatrixSize];
    step_change_matrix(k, factor, r);
    step_change_matrix(k, Real(1), u);
    for (int i = 0; i <= k; ++i) {
      State& out = rescaled_[static_cast<std::size_t>(i)];
      out.setZero();
      for (int j = 0; j <= k; ++j) {
        Scalar ru(0);  // (R U)_ji
        for (int m = 0; m <= k; ++m) ru += r[j][m] * u[m][i];
        out += ru * (*this)[j];
      }
    }
    for (int i = 0; i <= k; ++i) (*this)[i] = rescaled_[static_cast<std::size_t>(i)];
  }

  /// The interpolating polynomial of order k at t_n + s h (s in [-1, 0] inside the last step):
  /// D_0 + sum_(j=1..k) D_j prod_(m=0..j-1) (s + m) / (m + 1).
  void interpolate(int k, const Scalar& s, State& out) const {
    out = differences_[0];
    Scalar weight(1);
    for (int j = 1; j <= k; ++j) {
      weight *= (s + Real(j - 1)) / Real(j);
      out += weight * (*this)[j];
    }
  }

 private:
  template <class Value>
  static void step_change_matrix(int k, const Value& factor, Value (&r)[kMatrixSize][kMatrixSize]) {
    for (int j = 0; j <= k; ++j) r[0][j] = Value(1);
    for (int i = 1; i <= k; ++i) {
      r[i][0] = Value(0);
      for (int j = 1; j <= k; ++j) {
        r[i][j] = r[i - 1][j] * (Value(Real(i - 1)) - factor * Real(j)) / Value(Real(i));
      }
    }
  }

  std::array<State, static_cast<std::size_t>(size)> differences_;
  std::array<State, kMatrixSize> rescaled_;  // workspace of change_step
};

}  // namespace nldyn::detail
