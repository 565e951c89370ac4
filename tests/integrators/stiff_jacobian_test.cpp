// SPDX-License-Identifier: MIT
// The finite-difference Jacobian of the Jacobian-using methods, and Jacobians attached to plain
// callables (with_jacobian.hpp).
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/systems/with_jacobian.hpp>

#include <cmath>
#include <stdexcept>

#include <Eigen/Core>

#include "support/catch.hpp"
#include "support/stiff_systems.hpp"

namespace {

const Eigen::Vector3d kRobertsonY0(1.0, 0.0, 0.0);

nldyn::IntegrateOptions<double> tolerances(double rtol, double atol) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = rtol;
  options.atol = atol;
  return options;
}

}  // namespace

TEST_CASE("Finite-difference Jacobian: Rodas4 on Robertson to t = 1e11 as with the analytic one",
          "[integrators][rosenbrock][jacobian]") {
  const Eigen::Vector3d reference = nldyn::test::robertson_reference_1e11();
  // The same F without a Jacobian; declared autonomous, so that the two runs differ only in J.
  const auto plain = nldyn::autonomous(nldyn::test::RobertsonPlain{});
  STATIC_REQUIRE(!nldyn::provides_jacobian_v<decltype(plain), Eigen::Vector3d>);
  for (const double rtol : {1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
    for (const double atol_ratio : {1e-4, 1e-6}) {
      const auto options = tolerances(rtol, rtol * atol_ratio);
      INFO("rtol " << options.rtol << ", atol " << options.atol);
      const auto analytic = nldyn::integrate(nldyn::Rodas4{}, nldyn::test::Robertson{},
                                             kRobertsonY0, 0.0, 1e11, options);
      const auto differenced =
          nldyn::integrate(nldyn::Rodas4{}, plain, kRobertsonY0, 0.0, 1e11, options);
      REQUIRE(analytic.ok());
      REQUIRE(differenced.ok());
      const double digits_analytic =
          nldyn::test::mescd(analytic.x, reference, options.rtol, options.atol);
      const double digits_differenced =
          nldyn::test::mescd(differenced.x, reference, options.rtol, options.atol);
      INFO("mescd analytic " << digits_analytic << ", differenced " << digits_differenced);
      INFO("steps analytic " << analytic.statistics.accepted_steps << ", differenced "
                             << differenced.statistics.accepted_steps);
      // Equal accuracy within half a digit, and both at least the digits rtol asks for.
      CHECK(std::abs(digits_differenced - digits_analytic) <= 0.5);
      CHECK(digits_differenced >= -std::log10(rtol));
      // Step counts within 10 %: the difference quotient changes J, not the step sequence.
      const auto steps = [](const auto& r) {
        return static_cast<double>(r.statistics.accepted_steps + r.statistics.rejected_steps);
      };
      CHECK(std::abs(steps(differenced) - steps(analytic)) <= 0.1 * steps(analytic));
      CHECK(differenced.statistics.finite_difference_jacobians ==
            differenced.statistics.jacobian_evaluations);
      CHECK(differenced.statistics.finite_difference_time_derivatives == 0);
    }
  }
}

TEST_CASE("Finite-difference Jacobian: the increment rule is an option",
          "[integrators][rosenbrock][jacobian]") {
  const auto plain = nldyn::autonomous(nldyn::test::RobertsonPlain{});
  auto options = tolerances(1e-8, 1e-12);
  const auto cvode = nldyn::integrate(nldyn::Rodas4{}, plain, kRobertsonY0, 0.0, 1e11, options);
  options.jacobian_differences.increment = nldyn::DifferenceIncrement::state_and_atol;
  const auto scipy = nldyn::integrate(nldyn::Rodas4{}, plain, kRobertsonY0, 0.0, 1e11, options);
  options.jacobian_differences.increment = nldyn::DifferenceIncrement::hairer;
  const auto hairer = nldyn::integrate(nldyn::Rodas4{}, plain, kRobertsonY0, 0.0, 1e11, options);
  REQUIRE(cvode.ok());
  REQUIRE(scipy.ok());
  REQUIRE(hairer.ok());
  const Eigen::Vector3d reference = nldyn::test::robertson_reference_1e11();
  // Hairer's increment, never below ~4.7e-11, is far above y2 ~ 1e-13 late in the run: the
  // y2^2 term corrupts J, and the run needs many times the steps for fewer digits.
  CHECK(hairer.statistics.accepted_steps > 5 * cvode.statistics.accepted_steps);
  CHECK(nldyn::test::mescd(hairer.x, reference, 1e-8, 1e-12) + 2 <
        nldyn::test::mescd(cvode.x, reference, 1e-8, 1e-12));
  CHECK(std::abs(nldyn::test::mescd(scipy.x, reference, 1e-8, 1e-12) -
                 nldyn::test::mescd(cvode.x, reference, 1e-8, 1e-12)) < 0.5);

  options.jacobian_differences.factor = 1.5;
  CHECK_THROWS_AS(nldyn::integrate(nldyn::Rodas4{}, plain, kRobertsonY0, 0.0, 1.0, options),
                  std::invalid_argument);
  options.jacobian_differences.factor = 0.0;
  CHECK_THROWS_WITH(nldyn::integrate(nldyn::Rodas4{}, plain, kRobertsonY0, 0.0, 1.0, options),
                    Catch::Matchers::Contains("jacobian_differences.factor"));
}

TEST_CASE("with_jacobian: a lambda with an attached Jacobian needs no differences",
          "[integrators][systems][jacobian]") {
  const nldyn::test::Robertson robertson;
  const auto rhs = [robertson](double t, const Eigen::Vector3d& y) -> Eigen::Vector3d {
    return robertson(t, y);
  };
  const auto jacobian = [robertson](double t, const Eigen::Vector3d& y) -> Eigen::Matrix3d {
    return robertson.jacobian(t, y);
  };
  const auto system = nldyn::autonomous(nldyn::with_jacobian(rhs, jacobian));
  using System = decltype(system);
  STATIC_REQUIRE(nldyn::provides_jacobian_v<System, Eigen::Vector3d>);
  STATIC_REQUIRE(nldyn::is_autonomous_v<System>);
  // The same in the other order, and with callables of the state alone.
  const auto swapped = nldyn::with_jacobian(nldyn::autonomous(rhs), jacobian);
  STATIC_REQUIRE(nldyn::is_autonomous_v<decltype(swapped)>);
  STATIC_REQUIRE(nldyn::provides_jacobian_v<decltype(swapped), Eigen::Vector3d>);
  const auto state_only = nldyn::autonomous(nldyn::with_jacobian(
      [robertson](const Eigen::Vector3d& y) -> Eigen::Vector3d { return robertson(0.0, y); },
      [robertson](const Eigen::Vector3d& y) -> Eigen::Matrix3d {
        return robertson.jacobian(0.0, y);
      }));
  STATIC_REQUIRE(nldyn::provides_jacobian_v<decltype(state_only), Eigen::Vector3d>);
  // A lambda alone: neither Jacobian nor autonomy.
  STATIC_REQUIRE(!nldyn::provides_jacobian_v<decltype(rhs), Eigen::Vector3d>);
  STATIC_REQUIRE(!nldyn::is_autonomous_v<decltype(rhs)>);

  const auto options = tolerances(1e-8, 1e-12);
  const auto reference =
      nldyn::integrate(nldyn::Rodas4{}, robertson, kRobertsonY0, 0.0, 40.0, options);
  for (const auto& run :
       {nldyn::integrate(nldyn::Rodas4{}, system, kRobertsonY0, 0.0, 40.0, options),
        nldyn::integrate(nldyn::Rodas4{}, swapped, kRobertsonY0, 0.0, 40.0, options),
        nldyn::integrate(nldyn::Rodas4{}, state_only, kRobertsonY0, 0.0, 40.0, options)}) {
    REQUIRE(run.ok());
    // The struct with jacobian() and is_autonomous and the attached lambdas are one system:
    // the same steps, bit for bit.
    CHECK(run.statistics.finite_difference_jacobians == 0);
    CHECK(run.statistics.finite_difference_time_derivatives == 0);
    CHECK(run.statistics.rhs_evaluations == reference.statistics.rhs_evaluations);
    CHECK(run.statistics.accepted_steps == reference.statistics.accepted_steps);
    CHECK(run.x == reference.x);
  }

  // Without autonomy the Rosenbrock method differences dF/dt: one more F per step start.
  const auto timed = nldyn::with_jacobian(rhs, jacobian);
  const auto run = nldyn::integrate(nldyn::Rodas4{}, timed, kRobertsonY0, 0.0, 40.0, options);
  REQUIRE(run.ok());
  CHECK(run.statistics.finite_difference_jacobians == 0);
  CHECK(run.statistics.finite_difference_time_derivatives == run.statistics.accepted_steps);
  CHECK(run.statistics.rhs_evaluations ==
        reference.statistics.rhs_evaluations + run.statistics.accepted_steps);
}

TEST_CASE("with_time_derivative: an exact dF/dt for a forced linear system",
          "[integrators][systems][jacobian]") {
  // x' = -1000 (x - cos t) - sin t has the solution x = cos t + (x0 - 1) e^(-1000 t).
  using Vector1 = Eigen::Matrix<double, 1, 1>;
  const auto rhs = [](double t, const Vector1& x) -> Vector1 {
    return Vector1(-1000.0 * (x(0) - std::cos(t)) - std::sin(t));
  };
  const auto system = nldyn::with_time_derivative(
      nldyn::with_jacobian(rhs, [](double, const Vector1&) -> Vector1 { return Vector1(-1000.0); }),
      [](double t, const Vector1&) -> Vector1 {
        return Vector1(-1000.0 * std::sin(t) - std::cos(t));
      });
  STATIC_REQUIRE(nldyn::provides_time_derivative_v<decltype(system), Vector1>);
  STATIC_REQUIRE(!nldyn::is_autonomous_v<decltype(system)>);
  const auto options = tolerances(1e-9, 1e-12);
  const auto run = nldyn::integrate(nldyn::Rodas4{}, system, Vector1(2.0), 0.0, 2.0, options);
  REQUIRE(run.ok());
  CHECK(run.statistics.finite_difference_time_derivatives == 0);
  CHECK(run.statistics.finite_difference_jacobians == 0);
  CHECK(std::abs(run.x(0) - (std::cos(2.0) + std::exp(-2000.0))) < 1e-8);
}
