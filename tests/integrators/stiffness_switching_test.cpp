// SPDX-License-Identifier: MIT
// StiffnessSwitching (steppers/stiffness_switching.hpp): Dormand-Prince 5(4) until Hairer's
// stiffness test fires, then a stiff method. On a non-stiff problem the run is Dormand-Prince's
// exactly; on stiff problems the switch happens, the stiff phase needs far fewer evaluations
// than the explicit method alone, and the result matches the reference.
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/steppers/stiffness_switching.hpp>
#include <nldyn/models/pendulum.hpp>
#include <nldyn/systems/closed_system.hpp>

#include <cmath>

#include "support/allocation_counter.hpp"
#include "support/catch.hpp"
#include "support/reference_systems.hpp"
#include "support/stiff_systems.hpp"

namespace {
nldyn::IntegrateOptions<double> tolerances(double rtol, double atol) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = rtol;
  options.atol = atol;
  return options;
}
}  // namespace

TEST_CASE("Stiffness switching: a non-stiff run is Dormand-Prince's, step for step",
          "[integrators][stiffness_switching]") {
  const nldyn::test::FrictionlessPendulum pendulum{2.0};
  auto options = tolerances(1e-8, 1e-8);
  for (int i = 0; i <= 20; ++i) options.t_eval.push_back(2.5 * i);
  const auto dp54 =
      nldyn::integrate(nldyn::DormandPrince54{}, pendulum, pendulum.initial(), 0.0, 50.0, options);
  const auto composite = nldyn::integrate(nldyn::StiffnessSwitching<>{}, pendulum,
                                          pendulum.initial(), 0.0, 50.0, options);
  REQUIRE(dp54.ok());
  REQUIRE(composite.ok());
  CHECK_FALSE(composite.probably_stiff_at.has_value());
  CHECK(composite.x == dp54.x);
  CHECK(composite.trajectory.states == dp54.trajectory.states);
  CHECK(composite.statistics.accepted_steps == dp54.statistics.accepted_steps);
  CHECK(composite.statistics.rhs_evaluations == dp54.statistics.rhs_evaluations);
  CHECK(composite.statistics.jacobian_evaluations == 0);
}

TEMPLATE_TEST_CASE("Stiffness switching: the stiff method takes over on Robertson",
                   "[integrators][stiffness_switching]", nldyn::Bdf, nldyn::RadauIIA5) {
  const nldyn::test::Robertson rober;
  const Eigen::Vector3d x0(1.0, 0.0, 0.0);
  const auto options = tolerances(1e-6, 1e-10);
  const auto composite = nldyn::integrate(
      nldyn::StiffnessSwitching<nldyn::DormandPrince54, TestType>{}, rober, x0, 0.0, 40.0, options);
  const auto stiff = nldyn::integrate(TestType{}, rober, x0, 0.0, 40.0, options);
  const auto explicit_only =
      nldyn::integrate(nldyn::DormandPrince54{}, rober, x0, 0.0, 40.0, options);
  REQUIRE(composite.ok());
  REQUIRE(stiff.ok());
  REQUIRE(explicit_only.ok());
  REQUIRE(composite.probably_stiff_at.has_value());
  INFO("switched at t = " << *composite.probably_stiff_at << "; F: composite "
                          << composite.statistics.rhs_evaluations << ", stiff "
                          << stiff.statistics.rhs_evaluations << ", DP54 "
                          << explicit_only.statistics.rhs_evaluations);
  // Robertson turns stiff within its first time unit (y2's time constant is ~1e-4).
  CHECK(*composite.probably_stiff_at < 1.0);
  CHECK(composite.statistics.jacobian_evaluations > 0);
  // The stiff phase: far fewer evaluations than the explicit method's stability-bound steps.
  CHECK(composite.statistics.rhs_evaluations * 5 < explicit_only.statistics.rhs_evaluations);
  // Radau IIA 5 at rtol 1e-12 as the reference.
  const auto reference =
      nldyn::integrate(nldyn::RadauIIA5{}, rober, x0, 0.0, 40.0, tolerances(1e-12, 1e-16));
  REQUIRE(reference.ok());
  CHECK(nldyn::test::mescd(composite.x, reference.x, 1e-6, 1e-10) >= 5.0);
}

TEST_CASE("Stiffness switching: the test set's van der Pol oscillator (eps = 1e-6)",
          "[integrators][stiffness_switching]") {
  using nldyn::test::VanDerPol;
  const auto options = tolerances(1e-6, 1e-6);  // the test set's atol = rtol
  const auto composite = nldyn::integrate(nldyn::StiffnessSwitching<>{}, VanDerPol{},
                                          VanDerPol::initial(), 0.0, VanDerPol::t_end, options);
  const auto bdf = nldyn::integrate(nldyn::Bdf{}, VanDerPol{}, VanDerPol::initial(), 0.0,
                                    VanDerPol::t_end, options);
  REQUIRE(composite.ok());
  REQUIRE(bdf.ok());
  REQUIRE(composite.probably_stiff_at.has_value());
  const double digits = nldyn::test::mescd(composite.x, VanDerPol::reference(), 1e-6, 1e-6);
  INFO("switched at " << *composite.probably_stiff_at << ", digits " << digits << ", F "
                      << composite.statistics.rhs_evaluations << " against the BDF's "
                      << bdf.statistics.rhs_evaluations);
  // Stiff from the start (|lambda| ~ 3e6): the explicit phase is the test's 15 steps and a few.
  CHECK(*composite.probably_stiff_at < 1e-3);
  // The BDF's own bound at this tolerance (bdf_test.cpp), and its work within 20 % (measured
  // 14 %: from the switch on, the BDF runs a different step sequence from the explicit step).
  CHECK(digits >= 6.0 - 1.6);
  CHECK(5 * composite.statistics.rhs_evaluations <= 6 * bdf.statistics.rhs_evaluations);
}

TEST_CASE("Stiffness switching: no heap allocation",
          "[integrators][stiffness_switching][allocation]") {
  const nldyn::test::Robertson rober;
  const auto options = tolerances(1e-6, 1e-10);
  nldyn::IntegrationResult<Eigen::Vector3d> result;
  const long long allocations = nldyn::test::allocations_during([&] {
    result = nldyn::integrate(nldyn::StiffnessSwitching<>{}, rober, Eigen::Vector3d(1, 0, 0), 0.0,
                              40.0, options);
  });
  REQUIRE(result.ok());
  REQUIRE(result.probably_stiff_at.has_value());
  CHECK(allocations == 0);
}
