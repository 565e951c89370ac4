// SPDX-License-Identifier: MIT
// Stiffness that changes during the run while the solution does not (support/
// changing_stiffness.hpp: y' = -lambda(t) (y - sin t) + cos t, solution sin t; lambda falls from
// 1e5 to 1, or a window of stiffness switches on and off within about 0.2).
// Methods that keep J = -lambda across steps (BDF, NDF, Radau IIA 5, the composite through its
// BDF) must notice that it no longer fits; so must TR-BDF2, whose J is fresh at each step's
// start but whose stages lie up to a long step later. A Newton iteration with a far too stiff J
// makes tiny increments that look converged after one iteration, and the run drifts to errors
// of 100 to 10^6 times the tolerance while every step passes its error test (RELIABILITY.md 22,
// 26). The Rosenbrock methods, linearly implicit, are damped the same way by the start's W and
// rely on their end check (RELIABILITY.md 27). Every accepted step must stay within 40 (falling)
// or 60 (window) tolerances of sin t, or within twice the method's own worst error on lambda = 1
// over the same interval, when that is larger (TR-BDF2, of order 2, at tight tolerances: 130
// tolerances at 1e-8 on lambda = 1).
#include <nldyn/integrators/steppers/bdf.hpp>
#include <nldyn/integrators/steppers/explicit_runge_kutta.hpp>
#include <nldyn/integrators/steppers/radau_iia.hpp>
#include <nldyn/integrators/steppers/rosenbrock.hpp>
#include <nldyn/integrators/steppers/stiffness_switching.hpp>
#include <nldyn/integrators/steppers/tr_bdf2.hpp>

#include <algorithm>

#include "support/catch.hpp"
#include "support/changing_stiffness.hpp"

namespace {

using nldyn::test::ChangingStiffness;
using nldyn::test::StiffnessProfile;

template <class Method>
void check_profile(const ChangingStiffness& problem, double t1, double bound) {
  for (const double tol : {1e-3, 1e-4, 1e-6, 1e-8}) {
    const double control =
        nldyn::test::worst_error_in_tolerances<Method>(ChangingStiffness{}, tol, t1);
    const double worst = nldyn::test::worst_error_in_tolerances<Method>(problem, tol, t1);
    INFO("tol " << tol << ": worst error " << worst << " tolerances, " << control
                << " on lambda = 1");
    REQUIRE(control >= 0);
    REQUIRE(worst >= 0);
    CHECK(worst <= std::max(bound, 2 * control));
  }
}

}  // namespace

TEMPLATE_TEST_CASE("Falling stiffness: a kept Jacobian does not make the run drift",
                   "[integrators][stiff]", nldyn::Bdf, nldyn::Ndf, nldyn::RadauIIA5,
                   nldyn::StiffnessSwitching<>, nldyn::TrBdf2, nldyn::Rodas4, nldyn::Rodas5P) {
  for (const double rate : {1.0, 5.0}) {
    INFO("r = " << rate);
    check_profile<TestType>(ChangingStiffness{StiffnessProfile::falling, rate}, 30.0, 40.0);
  }
}

// Rodas4 and Rodas5P have no Newton iteration to check: their stages are filtered by the
// start's W throughout the step, and before their end check they reached 1e3 tolerances here at
// rtol 1e-3 and 1e-4 (RELIABILITY.md 27).
TEMPLATE_TEST_CASE("A stiffness window: a step off the stiff plateau is not falsely accepted",
                   "[integrators][stiff]", nldyn::Bdf, nldyn::Ndf, nldyn::RadauIIA5,
                   nldyn::StiffnessSwitching<>, nldyn::TrBdf2, nldyn::Rodas4, nldyn::Rodas5P,
                   (nldyn::StiffnessSwitching<nldyn::DormandPrince54, nldyn::Rodas4>)) {
  check_profile<TestType>(ChangingStiffness{StiffnessProfile::window}, 6.0, 60.0);
}
