// SPDX-License-Identifier: MIT
// The step loop performs no heap allocation for fixed-size states (DESIGN.md): counted with a
// replaced global operator new, for every method, on a model closed with an input.
#include <nldyn/discrete/discretized_model.hpp>
#include <nldyn/discrete/forward_sensitivities.hpp>
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/models/cart_pole.hpp>
#include <nldyn/models/pendulum.hpp>
#include <nldyn/systems/closed_system.hpp>

#include "support/allocation_counter.hpp"
#include "support/catch.hpp"

namespace {
const auto kSystem =
    nldyn::unforced(nldyn::Pendulum<>(nldyn::PendulumParameters<double>{1.0, 0.1, 1.0}));
const nldyn::Pendulum<>::State kX0(2.5, 0.0);
}  // namespace

TEMPLATE_TEST_CASE("No heap allocation in fixed-step integration", "[integrators][allocation]",
                   nldyn::ExplicitEuler, nldyn::Heun, nldyn::ExplicitMidpoint, nldyn::Ralston3,
                   nldyn::RungeKutta4, nldyn::ThreeEighthsRule) {
  nldyn::IntegrateOptions<double> options;
  options.dt = 1e-3;
  nldyn::IntegrationResult<nldyn::Pendulum<>::State> result;
  const long long allocations = nldyn::test::allocations_during(
      [&] { result = nldyn::integrate(TestType{}, kSystem, kX0, 0.0, 10.0, options); });
  REQUIRE(result.ok());
  CHECK(result.statistics.accepted_steps == 10000);
  CHECK(allocations == 0);
}

TEMPLATE_TEST_CASE("No heap allocation in adaptive integration", "[integrators][allocation]",
                   nldyn::BogackiShampine32, nldyn::DormandPrince54, nldyn::Tsitouras54,
                   nldyn::DormandPrince853, nldyn::Verner76, nldyn::Verner98) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-8;
  options.atol = 1e-8;
  nldyn::IntegrationResult<nldyn::Pendulum<>::State> result;
  const long long allocations = nldyn::test::allocations_during(
      [&] { result = nldyn::integrate(TestType{}, kSystem, kX0, 0.0, 50.0, options); });
  REQUIRE(result.ok());
  CHECK(result.statistics.accepted_steps > 50);
  CHECK(allocations == 0);
}

TEST_CASE("Recording a fixed-step trajectory allocates once per array",
          "[integrators][allocation]") {
  nldyn::IntegrateOptions<double> options;
  options.dt = 1e-3;
  options.record_steps = true;
  nldyn::IntegrationResult<nldyn::Pendulum<>::State> result;
  const long long allocations = nldyn::test::allocations_during(
      [&] { result = nldyn::integrate(nldyn::RungeKutta4{}, kSystem, kX0, 0.0, 10.0, options); });
  CHECK(result.trajectory.size() == 10001);
  CHECK(allocations == 2);  // the reserved times and states, nothing per step
}

TEST_CASE("No heap allocation in discretised steps and their Jacobians",
          "[integrators][allocation][discrete]") {
  const nldyn::CartPole<> model;
  const nldyn::DiscretizedModel<nldyn::RungeKutta4, nldyn::CartPole<>> plant(model, 0.02, 2);
  const nldyn::DiscretizedModel<nldyn::BackwardEuler, nldyn::CartPole<>> implicit(model, 0.02);
  nldyn::CartPole<>::State x(0.3, 0.1, 0.0, 0.0);
  const nldyn::CartPole<>::Input u(1.0);
  double sink = 0;
  const long long allocations = nldyn::test::allocations_during([&] {
    for (int k = 0; k < 1000; ++k) {
      const auto next = plant.step_and_jacobians(x, u);
      const auto stiff = implicit.step_and_jacobians(x, u);
      sink += next.A(0, 0) + stiff.B(1, 0) + plant.step(x, u).x(0);
      x = next.x;
    }
  });
  CHECK(std::isfinite(sink));
  CHECK(allocations == 0);
}

TEMPLATE_TEST_CASE("Forward sensitivities allocate nothing per step",
                   "[integrators][allocation][discrete]", nldyn::DormandPrince54, nldyn::Rodas4,
                   nldyn::RadauIIA5) {
  // The same run over 1 s and 20 s: the allocations (result, samples) do not grow with steps.
  const nldyn::CartPole<> model;
  const nldyn::CartPole<>::State x0(0.3, 0.0, 0.0, 0.0);
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-9;
  options.atol = 1e-9;
  options.t_eval = {0.5, 1.0};
  auto count = [&](double t1) {
    nldyn::SensitivityResult<nldyn::CartPole<>, false> run;
    const long long allocations = nldyn::test::allocations_during([&] {
      run = nldyn::integrate_sensitivities(TestType{}, model, nldyn::CartPole<>::Input(0.5), x0,
                                           0.0, t1, options);
    });
    REQUIRE(run.ok());
    return std::make_pair(allocations, run.statistics.accepted_steps);
  };
  const auto short_run = count(1.0);
  const auto long_run = count(20.0);
  CHECK(long_run.second > 10 * short_run.second);
  CHECK(long_run.first == short_run.first);
}
