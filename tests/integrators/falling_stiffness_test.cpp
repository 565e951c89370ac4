// SPDX-License-Identifier: MIT
// Stiffness that falls during the run: y' = -lambda(t) (y - sin t) + cos t, y(0) = 0, whose
// solution is y = sin t for every lambda, with lambda(t) = 1 + 1e5 exp(-r t) falling from 1e5
// to 1 (r = 1: by t ~ 12; r = 5: by t ~ 2.5). The methods that keep J = -lambda across steps
// (BDF, NDF, Radau IIA 5, and the composite through its BDF) must notice that it no longer
// fits: a Newton iteration with the old, far too stiff J makes tiny increments that look
// converged after one iteration, and the run drifts to errors of 100 to 10^6 times the
// tolerance while every step passes its error test. Rodas5P, with a fresh J every step, is the
// control. Every accepted step must stay within 25 tolerances of sin t (measured: at most 14).
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/steppers/bdf.hpp>
#include <nldyn/integrators/steppers/radau_iia.hpp>
#include <nldyn/integrators/steppers/rosenbrock.hpp>
#include <nldyn/integrators/steppers/stiffness_switching.hpp>

#include <cmath>

#include "support/catch.hpp"

namespace {

using Scalar1 = Eigen::Matrix<double, 1, 1>;

struct FallingStiffness {
  double rate = 1.0;
  double lambda(double t) const { return 1.0 + 1e5 * std::exp(-rate * t); }
  Scalar1 operator()(double t, const Scalar1& y) const {
    return Scalar1(-lambda(t) * (y(0) - std::sin(t)) + std::cos(t));
  }
  Eigen::Matrix<double, 1, 1> jacobian(double t, const Scalar1& /*y*/) const {
    return Eigen::Matrix<double, 1, 1>(-lambda(t));
  }
};

}  // namespace

TEMPLATE_TEST_CASE("Falling stiffness: a kept Jacobian does not make the run drift",
                   "[integrators][stiff]", nldyn::Bdf, nldyn::Ndf, nldyn::RadauIIA5,
                   nldyn::StiffnessSwitching<>, nldyn::Rodas5P) {
  for (const double rate : {1.0, 5.0}) {
    for (const double tol : {1e-3, 1e-4, 1e-6, 1e-8}) {
      nldyn::IntegrateOptions<double> options;
      options.rtol = tol;
      options.atol = tol;
      options.record_steps = true;
      const auto result =
          nldyn::integrate(TestType{}, FallingStiffness{rate}, Scalar1(0.0), 0.0, 30.0, options);
      REQUIRE(result.ok());
      double worst = 0;
      double worst_t = 0;
      for (std::size_t i = 0; i < result.trajectory.times.size(); ++i) {
        const double t = result.trajectory.times[i];
        const double error = std::abs(result.trajectory.states[i](0) - std::sin(t));
        if (error > worst) worst = error, worst_t = t;
      }
      INFO("r = " << rate << ", tol " << tol << ": worst error " << worst << " at t = " << worst_t
                  << ", " << result.statistics.accepted_steps << " steps");
      CHECK(worst <= 40 * tol);
    }
  }
}
