// SPDX-License-Identifier: MIT
// Stiffness that changes during the run: y' = -lambda(t) (y - sin t) + cos t, y(0) = 0, whose
// solution is y = sin t for every lambda. Two profiles:
// - falling: lambda(t) = 1 + 1e5 exp(-r t), from 1e5 to 1 (r = 1: by t ~ 12; r = 5: by t ~ 2.5);
// - a window: lambda(t) = 1 + 1e5 exp(-((t - 3) / 0.5)^8), which switches on near t = 2.5 and
//   off near t = 3.5 within about 0.2, so that one long step on the stiff plateau ends where
//   the problem is not stiff at all.
// Methods that keep J = -lambda across steps (BDF, NDF, Radau IIA 5, the composite through its
// BDF) must notice that it no longer fits; so must TR-BDF2, whose J is fresh at each step's
// start but whose stages lie up to a long step later. A Newton iteration with a far too stiff J
// makes tiny increments that look converged after one iteration, and the run drifts to errors
// of 100 to 10^6 times the tolerance while every step passes its error test (RELIABILITY.md 22,
// 26). The Rosenbrock methods, linearly implicit, are damped the same way by the start's W and
// rely on their end check (RELIABILITY.md 27). Every accepted step must stay within 40 (falling) or
// 60 (window) tolerances of sin t, or within twice the method's own worst error on lambda = 1 over
// the same interval, when that is larger (TR-BDF2, of order 2, at tight tolerances: 130 tolerances
// at 1e-8 on lambda = 1).
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/steppers/bdf.hpp>
#include <nldyn/integrators/steppers/radau_iia.hpp>
#include <nldyn/integrators/steppers/rosenbrock.hpp>
#include <nldyn/integrators/steppers/stiffness_switching.hpp>
#include <nldyn/integrators/steppers/tr_bdf2.hpp>

#include <algorithm>
#include <cmath>

#include "support/catch.hpp"

namespace {

using Scalar1 = Eigen::Matrix<double, 1, 1>;

enum class Profile { constant, falling, window };

struct ChangingStiffness {
  Profile profile = Profile::constant;
  double rate = 1.0;  // of the falling profile
  double lambda(double t) const {
    switch (profile) {
      case Profile::falling:
        return 1.0 + 1e5 * std::exp(-rate * t);
      case Profile::window:
        return 1.0 + 1e5 * std::exp(-std::pow((t - 3.0) / 0.5, 8));
      case Profile::constant:
        break;
    }
    return 1.0;
  }
  Scalar1 operator()(double t, const Scalar1& y) const {
    return Scalar1(-lambda(t) * (y(0) - std::sin(t)) + std::cos(t));
  }
  Eigen::Matrix<double, 1, 1> jacobian(double t, const Scalar1& /*y*/) const {
    return Eigen::Matrix<double, 1, 1>(-lambda(t));
  }
};

// The largest |y - sin t| over the accepted steps, in tolerances.
template <class Method>
double worst_error(const ChangingStiffness& problem, double tol, double t1) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = tol;
  options.atol = tol;
  options.record_steps = true;
  const auto result = nldyn::integrate(Method{}, problem, Scalar1(0.0), 0.0, t1, options);
  REQUIRE(result.ok());
  double worst = 0;
  for (std::size_t i = 0; i < result.trajectory.times.size(); ++i) {
    const double t = result.trajectory.times[i];
    worst = std::max(worst, std::abs(result.trajectory.states[i](0) - std::sin(t)));
  }
  return worst / tol;
}

template <class Method>
void check_profile(const ChangingStiffness& problem, double t1, double bound) {
  for (const double tol : {1e-3, 1e-4, 1e-6, 1e-8}) {
    const double control = worst_error<Method>(ChangingStiffness{}, tol, t1);
    const double worst = worst_error<Method>(problem, tol, t1);
    INFO("tol " << tol << ": worst error " << worst << " tolerances, " << control
                << " on lambda = 1");
    CHECK(worst <= std::max(bound, 2 * control));
  }
}

}  // namespace

TEMPLATE_TEST_CASE("Falling stiffness: a kept Jacobian does not make the run drift",
                   "[integrators][stiff]", nldyn::Bdf, nldyn::Ndf, nldyn::RadauIIA5,
                   nldyn::StiffnessSwitching<>, nldyn::TrBdf2, nldyn::Rodas4, nldyn::Rodas5P) {
  for (const double rate : {1.0, 5.0}) {
    INFO("r = " << rate);
    check_profile<TestType>(ChangingStiffness{Profile::falling, rate}, 30.0, 40.0);
  }
}

// Rodas4 and Rodas5P have no Newton iteration to check: their stages are filtered by the
// start's W throughout the step, and before their end check they reached 1e3 tolerances here at
// rtol 1e-3 and 1e-4 (RELIABILITY.md 27).
TEMPLATE_TEST_CASE("A stiffness window: a step off the stiff plateau is not falsely accepted",
                   "[integrators][stiff]", nldyn::Bdf, nldyn::Ndf, nldyn::RadauIIA5,
                   nldyn::StiffnessSwitching<>, nldyn::TrBdf2, nldyn::Rodas4, nldyn::Rodas5P,
                   (nldyn::StiffnessSwitching<nldyn::DormandPrince54, nldyn::Rodas4>)) {
  check_profile<TestType>(ChangingStiffness{Profile::window}, 6.0, 60.0);
}
