// SPDX-License-Identifier: MIT
#pragma once

// What the adaptive benchmark and the controller sweep share: the exact solution of their
// pendulum problem, and odeint's adaptive loop written out so that it can count.

#include <array>
#include <cmath>
#include <cstdint>

#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/math/special_functions/jacobi_elliptic.hpp>
#include <boost/numeric/odeint/stepper/controlled_step_result.hpp>

#include "benchmark_support.hpp"

namespace nldyn::bench {

constexpr double kAdaptiveT1 = 1000.0;  // about 100 periods of the theta0 = 2.5 swing

/// The frictionless pendulum (a = 1) released at rest from theta0, at time t:
///     theta = 2 asin(k sn(K - t, k)),  theta' = -2 k cn(K - t, k),  k = sin(theta0 / 2),
/// with K = K(k) the complete elliptic integral of the first kind (Boost.Math).
inline std::array<double, 2> exact_pendulum(double t, double theta0 = kPendulumTheta0) {
  const double k = std::sin(theta0 / 2.0);
  const double quarter_period = boost::math::ellint_1(k);
  // sn and cn have period 4K: reducing the argument first keeps Boost's argument reduction
  // (and its accuracy) out of the comparison. fmod is exact.
  const double u = std::fmod(quarter_period - t, 4.0 * quarter_period);
  double cn = 0.0;
  double dn = 0.0;
  const double sn = boost::math::jacobi_elliptic(k, u, &cn, &dn);
  return {2.0 * std::asin(k * sn), -2.0 * k * cn};
}

/// The plain pendulum in odeint's signature, counting its evaluations.
struct CountingPendulum {
  std::int64_t* evaluations;
  PlainPendulum rhs;
  void operator()(const std::array<double, 2>& x, std::array<double, 2>& dxdt, double) const {
    ++*evaluations;
    rhs(x.data(), dxdt.data());
  }
};

struct OdeintSteps {
  std::int64_t accepted = 0;
  std::int64_t rejected = 0;
};

/// The loop of odeint's integrate_adaptive from t = 0 to t1 (clamp the last step onto t1,
/// retry rejected steps), written out to count the rejections; initial step dt.
template <class ControlledStepper, class System, class State>
OdeintSteps odeint_adaptive_loop(ControlledStepper& stepper, const System& system, State& x,
                                 double t1, double dt) {
  OdeintSteps steps;
  double t = 0.0;
  while (t < t1) {
    if (t + dt > t1) dt = t1 - t;
    if (stepper.try_step(system, x, t, dt) == boost::numeric::odeint::success) {
      ++steps.accepted;
    } else {
      ++steps.rejected;
    }
  }
  return steps;
}

}  // namespace nldyn::bench
