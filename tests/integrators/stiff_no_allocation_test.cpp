// SPDX-License-Identifier: MIT
// The Jacobian-using (Rosenbrock, Radau IIA, BDF, TR-BDF2, implicit) and structure-preserving
// steppers perform no heap allocation for fixed-size states, the LU factorisations included
// (DESIGN.md).
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/steppers/bdf.hpp>
#include <nldyn/integrators/steppers/radau_iia.hpp>
#include <nldyn/models/cart_pole.hpp>
#include <nldyn/models/pendulum.hpp>
#include <nldyn/systems/closed_system.hpp>

#include "support/allocation_counter.hpp"
#include "support/catch.hpp"
#include "support/stiff_systems.hpp"

namespace {
const auto kPendulum =
    nldyn::unforced(nldyn::Pendulum<>(nldyn::PendulumParameters<double>{1.0, 0.1, 1.0}));
const nldyn::Pendulum<>::State kX0(2.5, 0.0);
}  // namespace

TEST_CASE("No heap allocation in Rosenbrock integration", "[integrators][allocation]") {
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-8;
  nldyn::IntegrationResult<nldyn::Pendulum<>::State> result;
  const long long allocations = nldyn::test::allocations_during(
      [&] { result = nldyn::integrate(nldyn::Rodas4{}, kPendulum, kX0, 0.0, 50.0, options); });
  REQUIRE(result.ok());
  CHECK(result.statistics.lu_factorizations > 50);
  CHECK(allocations == 0);
}

TEST_CASE("No heap allocation in Radau IIA integration", "[integrators][allocation][radau]") {
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-8;
  for (int i = 0; i <= 10; ++i) options.t_eval.push_back(5.0 * i);
  nldyn::IntegrationResult<nldyn::Pendulum<>::State> result;
  result.trajectory.times.reserve(32);
  result.trajectory.states.reserve(32);
  // The integrate call sizes its result's trajectory once; the steps themselves allocate nothing.
  const long long plain = nldyn::test::allocations_during(
      [&] { result = nldyn::integrate(nldyn::RadauIIA5{}, kPendulum, kX0, 0.0, 50.0, options); });
  REQUIRE(result.ok());
  CHECK(result.statistics.lu_factorizations > 10);
  options.t_eval.clear();
  const long long bare = nldyn::test::allocations_during(
      [&] { result = nldyn::integrate(nldyn::RadauIIA5{}, kPendulum, kX0, 0.0, 50.0, options); });
  REQUIRE(result.ok());
  CHECK(bare == 0);
  CHECK(plain <= 4);  // the samples' two vectors, independent of the step count
}

TEMPLATE_TEST_CASE("No heap allocation in implicit and structure-preserving integration",
                   "[integrators][allocation]", nldyn::BackwardEuler, nldyn::ImplicitMidpoint,
                   nldyn::Trapezoidal, nldyn::SemiImplicitEuler, nldyn::SymplecticEuler,
                   nldyn::StormerVerlet) {
  nldyn::IntegrateOptions<double> options;
  options.dt = 1e-2;
  nldyn::IntegrationResult<nldyn::Pendulum<>::State> result;
  const long long allocations = nldyn::test::allocations_during(
      [&] { result = nldyn::integrate(TestType{}, kPendulum, kX0, 0.0, 10.0, options); });
  REQUIRE(result.ok());
  CHECK(result.statistics.accepted_steps == 1000);
  CHECK(allocations == 0);
}

TEST_CASE("No heap allocation in symplectic Euler's momentum form (cart-pole)",
          "[integrators][allocation]") {
  nldyn::IntegrateOptions<double> options;
  options.dt = 1e-2;
  const auto system = nldyn::unforced(nldyn::CartPole<>());
  nldyn::IntegrationResult<nldyn::CartPole<>::State> result;
  const long long allocations = nldyn::test::allocations_during([&] {
    result = nldyn::integrate(nldyn::SymplecticEuler{}, system,
                              nldyn::CartPole<>::State(2.5, 0.0, 0.0, 0.0), 0.0, 10.0, options);
  });
  REQUIRE(result.ok());
  CHECK(result.statistics.accepted_steps == 1000);
  CHECK(allocations == 0);
}

TEST_CASE("No heap allocation with a finite-difference Jacobian", "[integrators][allocation]") {
  const auto plain = [](double, const Eigen::Vector2d& x) {
    return Eigen::Vector2d(x(1), -std::sin(x(0)));
  };
  nldyn::IntegrateOptions<double> options;
  nldyn::IntegrationResult<Eigen::Vector2d> result;
  const long long allocations = nldyn::test::allocations_during(
      [&] { result = nldyn::integrate(nldyn::Rodas4{}, plain, kX0, 0.0, 20.0, options); });
  REQUIRE(result.ok());
  CHECK(result.statistics.finite_difference_jacobians > 0);
  CHECK(allocations == 0);
}

TEST_CASE("No heap allocation in TR-BDF2 integration", "[integrators][allocation][tr_bdf2]") {
  const auto pendulum =
      nldyn::unforced(nldyn::Pendulum<>(nldyn::PendulumParameters<double>{1.0, 0.1, 1.0}));
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  nldyn::IntegrationResult<nldyn::Pendulum<>::State> result;
  const long long allocations = nldyn::test::allocations_during([&] {
    result = nldyn::integrate(nldyn::TrBdf2{}, pendulum, nldyn::Pendulum<>::State(2.5, 0.0), 0.0,
                              50.0, options);
  });
  REQUIRE(result.ok());
  CHECK(result.statistics.lu_factorizations > 50);
  CHECK(result.statistics.newton_iterations > 100);
  CHECK(allocations == 0);
}

TEST_CASE("No heap allocation in TR-BDF2 with a finite-difference Jacobian",
          "[integrators][allocation][tr_bdf2]") {
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-10;
  nldyn::IntegrationResult<Eigen::Vector3d> result;
  const long long allocations = nldyn::test::allocations_during([&] {
    result = nldyn::integrate(nldyn::TrBdf2{}, nldyn::test::RobertsonPlain{},
                              Eigen::Vector3d(1.0, 0.0, 0.0), 0.0, 40.0, options);
  });
  REQUIRE(result.ok());
  CHECK(result.statistics.finite_difference_jacobians > 0);
  CHECK(allocations == 0);
}

TEMPLATE_TEST_CASE("No heap allocation in BDF and NDF integration",
                   "[integrators][allocation][bdf]", nldyn::Bdf, nldyn::Ndf) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-8;
  for (int i = 0; i <= 10; ++i) options.t_eval.push_back(5.0 * i);
  nldyn::IntegrationResult<nldyn::Pendulum<>::State> result;
  result.trajectory.times.reserve(32);
  result.trajectory.states.reserve(32);
  const long long plain = nldyn::test::allocations_during(
      [&] { result = nldyn::integrate(TestType{}, kPendulum, kX0, 0.0, 50.0, options); });
  REQUIRE(result.ok());
  CHECK(result.statistics.lu_factorizations > 10);
  options.t_eval.clear();
  const long long bare = nldyn::test::allocations_during(
      [&] { result = nldyn::integrate(TestType{}, kPendulum, kX0, 0.0, 50.0, options); });
  REQUIRE(result.ok());
  CHECK(bare == 0);
  CHECK(plain <= 4);  // the samples' two vectors, independent of the step count
}

TEST_CASE("No heap allocation in BDF with a finite-difference Jacobian",
          "[integrators][allocation][bdf]") {
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-10;
  nldyn::IntegrationResult<Eigen::Vector3d> result;
  const long long allocations = nldyn::test::allocations_during([&] {
    result = nldyn::integrate(nldyn::Bdf{}, nldyn::test::RobertsonPlain{},
                              Eigen::Vector3d(1.0, 0.0, 0.0), 0.0, 1e5, options);
  });
  REQUIRE(result.ok());
  CHECK(result.statistics.finite_difference_jacobians > 0);
  CHECK(allocations == 0);
}
