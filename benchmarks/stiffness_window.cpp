// SPDX-License-Identifier: MIT
// Changing stiffness (tests/support/changing_stiffness.hpp): the worst error over the accepted
// steps, in tolerances, of every nldyn stiff method on the falling and window profiles and on
// the control lambda = 1, with the F evaluations and steps of each run (counts, nothing timed).
// BENCHMARKS.md 4b, "A stiffness window".
//
//   nldyn_stiffness_window
#include <nldyn/integrators/steppers/bdf.hpp>
#include <nldyn/integrators/steppers/explicit_runge_kutta.hpp>
#include <nldyn/integrators/steppers/radau_iia.hpp>
#include <nldyn/integrators/steppers/rosenbrock.hpp>
#include <nldyn/integrators/steppers/stiffness_switching.hpp>
#include <nldyn/integrators/steppers/tr_bdf2.hpp>

#include <cstdio>

#include "support/changing_stiffness.hpp"

namespace {

using nldyn::test::ChangingStiffness;
using nldyn::test::StiffnessProfile;

template <class Method>
void rows(const char* name) {
  struct Case {
    const char* label;
    ChangingStiffness problem;
    double t1;
  };
  const Case cases[] = {{"window", {StiffnessProfile::window, 0.0}, 6.0},
                        {"lambda = 1 on [0, 6]", {}, 6.0},
                        {"falling, r = 1", {StiffnessProfile::falling, 1.0}, 30.0},
                        {"falling, r = 5", {StiffnessProfile::falling, 5.0}, 30.0}};
  for (const Case& c : cases) {
    std::printf("| %s | %s |", name, c.label);
    for (const double tol : {1e-3, 1e-4, 1e-6, 1e-8}) {
      nldyn::IntegrationStatistics s;
      const double worst = nldyn::test::worst_error_in_tolerances<Method>(c.problem, tol, c.t1, &s);
      if (worst < 0) {
        std::printf(" failed |");
      } else {
        std::printf(" %.3g (%ld F, %ld steps) |", worst, static_cast<long>(s.rhs_evaluations),
                    static_cast<long>(s.accepted_steps));
      }
    }
    std::printf("\n");
  }
}

}  // namespace

int main() {
  std::printf("# Changing stiffness: worst error in tolerances (F, steps), rtol = atol = tol\n\n");
  std::printf("| method | profile | tol 1e-3 | 1e-4 | 1e-6 | 1e-8 |\n|---|---|---|---|---|---|\n");
  rows<nldyn::Rodas4>("Rodas4");
  rows<nldyn::Rodas5P>("Rodas5P");
  rows<nldyn::RadauIIA5>("Radau IIA 5");
  rows<nldyn::TrBdf2>("TR-BDF2");
  rows<nldyn::Bdf>("BDF");
  rows<nldyn::Ndf>("NDF");
  rows<nldyn::StiffnessSwitching<>>("DP54 -> BDF");
  rows<nldyn::StiffnessSwitching<nldyn::DormandPrince54, nldyn::Rodas4>>("DP54 -> Rodas4");
  return 0;
}
