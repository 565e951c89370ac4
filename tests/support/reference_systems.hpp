// SPDX-License-Identifier: MIT
#pragma once

// Reference ODEs with closed-form solutions, shared by the integrator tests.

#include <cmath>

#include <Eigen/Core>

#include "support/pendulum_exact.hpp"

namespace nldyn::test {

/// The linear oscillator x1' = x2, x2' = -w^2 x1, from x(0) = (1, 0): x1 = cos(w t).
struct LinearOscillator {
  double omega = 1.0;
  template <class Scalar>
  Eigen::Matrix<Scalar, 2, 1> operator()(const Scalar& /*t*/,
                                         const Eigen::Matrix<Scalar, 2, 1>& x) const {
    return Eigen::Matrix<Scalar, 2, 1>(x(1), Scalar(-omega * omega) * x(0));
  }
  Eigen::Vector2d exact(double t) const {
    return {std::cos(omega * t), -omega * std::sin(omega * t)};
  }
};

/// The normalised frictionless pendulum x1'' = -sin(x1) as a plain callable, released from
/// rest at theta0; exact solution from Jacobi elliptic functions.
struct FrictionlessPendulum {
  double theta0 = 2.0;
  template <class Scalar>
  Eigen::Matrix<Scalar, 2, 1> operator()(const Scalar& /*t*/,
                                         const Eigen::Matrix<Scalar, 2, 1>& x) const {
    using std::sin;
    return Eigen::Matrix<Scalar, 2, 1>(x(1), Scalar(-sin(x(0))));
  }
  Eigen::Vector2d initial() const { return {theta0, 0.0}; }
  Eigen::Vector2d exact(double t) const { return pendulum_exact_state(theta0, t); }
};

/// x' = q t^(q-1) with x(0) = 0: x = t^q, a polynomial an order-p method integrates exactly
/// when q <= p.
struct Monomial {
  int q = 1;
  Eigen::Matrix<double, 1, 1> operator()(double t, const Eigen::Matrix<double, 1, 1>&) const {
    return Eigen::Matrix<double, 1, 1>::Constant(q * std::pow(t, q - 1));
  }
};

/// `system` with a right-hand side that breaks down for good (NaN) from its m-th call on.
/// With m running over the calls of a run, the breakdown falls on every kind of evaluation
/// a method makes: a stage, the end derivative, a stage only the interpolant uses, a
/// finite-difference Jacobian, a Newton iteration.
template <class System>
struct BreakingDown {
  System system;
  long breaks_at;
  long* calls;
  Eigen::Vector2d operator()(double t, const Eigen::Vector2d& x) const {
    Eigen::Vector2d f = system(t, x);
    if (++*calls >= breaks_at) f.setConstant(std::nan(""));
    return f;
  }
};

}  // namespace nldyn::test
