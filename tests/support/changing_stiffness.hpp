// SPDX-License-Identifier: MIT
#pragma once

// A scalar problem whose stiffness changes during the run while its solution does not:
// y' = -lambda(t) (y - sin t) + cos t, y(0) = 0, solved by y = sin t for every lambda, with the
// exact Jacobian -lambda(t). Three profiles of lambda:
// - constant: lambda = 1, the control (the method's own error on a non-stiff problem);
// - falling: lambda = 1 + 1e5 exp(-r t), from 1e5 to 1 (r = 1: by t ~ 12; r = 5: by t ~ 2.5);
// - window: lambda = 1 + 1e5 exp(-((t - 3) / 0.5)^8), which switches on near t = 2.5 and off
//   near t = 3.5 within about 0.2, so that one long step on the stiff plateau ends where the
//   problem is not stiff at all.
// Used by tests/integrators/falling_stiffness_test.cpp and benchmarks/stiffness_window.cpp.

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Core>

#include <nldyn/integrators/integrate.hpp>

namespace nldyn::test {

enum class StiffnessProfile { constant, falling, window };

struct ChangingStiffness {
  using State = Eigen::Matrix<double, 1, 1>;
  StiffnessProfile profile = StiffnessProfile::constant;
  double rate = 1.0;  // of the falling profile

  double lambda(double t) const {
    switch (profile) {
      case StiffnessProfile::falling:
        return 1.0 + 1e5 * std::exp(-rate * t);
      case StiffnessProfile::window:
        return 1.0 + 1e5 * std::exp(-std::pow((t - 3.0) / 0.5, 8));
      case StiffnessProfile::constant:
        break;
    }
    return 1.0;
  }
  State operator()(double t, const State& y) const {
    return State(-lambda(t) * (y(0) - std::sin(t)) + std::cos(t));
  }
  Eigen::Matrix<double, 1, 1> jacobian(double t, const State& /*y*/) const {
    return Eigen::Matrix<double, 1, 1>(-lambda(t));
  }
};

/// One run at rtol = atol = tol over [0, t1], recording every accepted step: its worst
/// |y - sin t| over the steps, in tolerances, or -1 when the run failed.
template <class Method>
inline double worst_error_in_tolerances(const ChangingStiffness& problem, double tol, double t1,
                                        IntegrationStatistics* statistics = nullptr) {
  IntegrateOptions<double> options;
  options.rtol = tol;
  options.atol = tol;
  options.record_steps = true;
  const auto result = integrate(Method{}, problem, ChangingStiffness::State(0.0), 0.0, t1, options);
  if (statistics != nullptr) *statistics = result.statistics;
  if (!result.ok()) return -1;
  double worst = 0;
  for (std::size_t i = 0; i < result.trajectory.times.size(); ++i) {
    const double t = result.trajectory.times[i];
    worst = std::max(worst, std::abs(result.trajectory.states[i](0) - std::sin(t)));
  }
  return worst / tol;
}

}  // namespace nldyn::test
