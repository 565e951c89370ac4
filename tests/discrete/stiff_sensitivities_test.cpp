// SPDX-License-Identifier: MIT
// Forward sensitivities along Rosenbrock and Radau IIA runs: against the matrix exponential of a
// stiff and a non-stiff linear system, central differences of the same step sequence replayed
// (the derivative of the numerical map: for Rosenbrock dJ/dx included, for Radau that of the
// collocation solution, solved to rounding here), the tight-tolerance sensitivities of an
// explicit method, the closed-form derivative of the pendulum's half period, and central
// differences of tight runs for the parameters.
#include <cmath>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include <nldyn/discrete/exact_discretization.hpp>
#include <nldyn/discrete/forward_sensitivities.hpp>
#include <nldyn/discrete/tangents/stepper_step.hpp>
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/models/cart_pole.hpp>
#include <nldyn/models/pendulum.hpp>

#include "support/catch.hpp"
#include "support/linear_oscillator.hpp"

namespace {
using nldyn::test::LinearOscillator;
using Input1 = Eigen::Matrix<double, 1, 1>;

template <class A, class B>
double relative_difference(const A& a, const B& b) {
  return ((a - b).array().abs() / b.array().abs().max(1.0)).maxCoeff();
}

nldyn::IntegrateOptions<double> tolerances(double rtol, double atol) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = rtol;
  options.atol = atol;
  return options;
}

// x(t1) from x0 by the Rosenbrock steps of `times`, each a fresh step from its start point:
// the numerical map whose derivative the sensitivities are.
template <class Method, class Model>
typename Model::State replay(const Model& model, const typename Model::Input& u,
                             typename Model::State x, const std::vector<double>& times,
                             const nldyn::IntegrateOptions<double>& options) {
  for (std::size_t i = 1; i < times.size(); ++i) {
    typename Model::State x_new;
    const auto status =
        nldyn::detail::stepper_step(Method{}, model, u, times[i] - times[i - 1], x, x_new, options);
    REQUIRE(status == nldyn::IntegrationStatus::success);
    x = x_new;
  }
  return x;
}
}  // namespace

TEMPLATE_TEST_CASE("Stiff sensitivities of linear systems are exp(A t) and its input integral",
                   "[discrete][sensitivities][stiff]", nldyn::Rodas4, nldyn::Rodas5P,
                   nldyn::RadauIIA5) {
  // Non-stiff (eigenvalues -0.15 +- 2i) and stiff (eigenvalues -1 and -1000).
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(4.0, 0.3, 1.5), Eigen::Vector3d(1e3, 1001, 2)}) {
    LinearOscillator model;
    model.p = p;
    auto options = tolerances(1e-10, 1e-12);
    for (int i = 1; i <= 10; ++i) options.t_eval.push_back(0.37 * i);
    const auto run = nldyn::integrate_sensitivities(TestType{}, model, Input1(0.5),
                                                    Eigen::Vector2d(1.0, -0.5), 0.0, 4.0, options);
    REQUIRE(run.ok());
    REQUIRE(run.sample_sensitivities.size() == options.t_eval.size());
    INFO("p = " << p.transpose() << ", steps " << run.statistics.accepted_steps);
    auto check_at = [&](double t, const auto& s, double tolerance) {
      const auto exact = nldyn::exact_discretization(model.a(), model.b(), t);
      CHECK(relative_difference(s.S_x, exact.A_d) <= tolerance);
      CHECK(relative_difference(s.S_u, exact.B_d) <= tolerance);
    };
    check_at(4.0, run.sensitivities, 1e-8);
    // Samples from the dense output's derivative, of order 3 (Rodas4, Radau) or 4 (Rodas5P).
    for (std::size_t i = 0; i < options.t_eval.size(); ++i) {
      INFO("sample at t = " << options.t_eval[i]);
      check_at(options.t_eval[i], run.sample_sensitivities[i], 1e-6);
    }
  }
}

TEMPLATE_TEST_CASE(
    "Rosenbrock sensitivities are the derivative of the step sequence, dJ/dx included",
    "[discrete][sensitivities][stiff][rosenbrock]", nldyn::Rodas4, nldyn::Rodas5P) {
  // At a loose tolerance the steps are long, so leaving out the change of J with x (a W-method
  // tangent) would be visible far above the differences' error.
  const nldyn::CartPole<> model;
  const nldyn::CartPole<>::State x0(2.5, -0.4, 0.3, 0.8);
  const nldyn::CartPole<>::Input u(1.5);
  auto options = tolerances(1e-5, 1e-7);
  options.record_steps = true;
  const auto run = nldyn::integrate_sensitivities(TestType{}, model, u, x0, 0.0, 3.0, options);
  REQUIRE(run.ok());
  const auto& times = run.trajectory.times;
  REQUIRE(times.size() > 10);
  // The replay reproduces the run's end point (the steps from the recorded times, which may
  // differ from the run's in the last bit).
  CHECK(relative_difference(replay<TestType>(model, u, x0, times, options), run.x) <= 1e-12);

  Eigen::Matrix<double, 4, 5> difference;
  for (int k = 0; k < 5; ++k) {
    const double delta = 1e-6;
    auto state_plus = x0, state_minus = x0;
    auto input_plus = u, input_minus = u;
    if (k < 4) {
      state_plus(k) += delta;
      state_minus(k) -= delta;
    } else {
      input_plus(0) += delta;
      input_minus(0) -= delta;
    }
    difference.col(k) = (replay<TestType>(model, input_plus, state_plus, times, options) -
                         replay<TestType>(model, input_minus, state_minus, times, options)) /
                        (2 * delta);
  }
  CHECK(relative_difference(run.sensitivities.S_x, difference.leftCols<4>()) <= 1e-7);
  CHECK(relative_difference(run.sensitivities.S_u, difference.rightCols<1>()) <= 1e-7);

  // The same run without sensitivities: the same steps and evaluations of F.
  options.record_steps = false;
  const auto plain =
      nldyn::integrate(TestType{}, nldyn::with_input(model, u), x0, 0.0, 3.0, options);
  CHECK(run.x == plain.x);
  CHECK(run.statistics.accepted_steps == plain.statistics.accepted_steps);
  CHECK(run.statistics.rejected_steps == plain.statistics.rejected_steps);
  CHECK(run.statistics.rhs_evaluations == plain.statistics.rhs_evaluations);
}

namespace {
// One Radau IIA 5 step of the cart-pole solved to rounding: the collocation system
// Z_i = h sum_j a_ij f(x + Z_j, u), a from Hairer-Wanner IV.5 Table 5.6 (written out here), by
// full Newton on the 12 x 12 system with the model's Jacobians.
nldyn::CartPole<>::State collocation_step(const nldyn::CartPole<>& model,
                                          const nldyn::CartPole<>::Input& u, double h,
                                          const nldyn::CartPole<>::State& x) {
  const double s6 = std::sqrt(6.0);
  const double a[3][3] = {{(88 - 7 * s6) / 360, (296 - 169 * s6) / 1800, (-2 + 3 * s6) / 225},
                          {(296 + 169 * s6) / 1800, (88 + 7 * s6) / 360, (-2 - 3 * s6) / 225},
                          {(16 - s6) / 36, (16 + s6) / 36, 1.0 / 9}};
  Eigen::Matrix<double, 12, 1> z = Eigen::Matrix<double, 12, 1>::Zero();
  for (int iteration = 0; iteration < 30; ++iteration) {
    Eigen::Matrix<double, 12, 1> residual = z;
    Eigen::Matrix<double, 12, 12> jacobian = Eigen::Matrix<double, 12, 12>::Identity();
    for (int j = 0; j < 3; ++j) {
      const auto e = model.f_and_jacobians(x + z.segment<4>(4 * j), u);
      for (int i = 0; i < 3; ++i) {
        residual.segment<4>(4 * i) -= h * a[i][j] * e.f;
        jacobian.block<4, 4>(4 * i, 4 * j) -= h * a[i][j] * e.jacobian_x;
      }
    }
    const Eigen::Matrix<double, 12, 1> step = jacobian.partialPivLu().solve(residual);
    z -= step;
    if (step.norm() <= 1e-16 * (1 + z.norm())) break;
  }
  return x + z.segment<4>(8);
}
}  // namespace

TEST_CASE("Radau IIA sensitivities are the derivative of the collocation solution",
          "[discrete][sensitivities][stiff][radau]") {
  const nldyn::CartPole<> model;
  const nldyn::CartPole<>::State x0(2.5, -0.4, 0.3, 0.8);
  const nldyn::CartPole<>::Input u(1.5);
  auto options = tolerances(1e-5, 1e-7);
  options.record_steps = true;
  const auto run =
      nldyn::integrate_sensitivities(nldyn::RadauIIA5{}, model, u, x0, 0.0, 3.0, options);
  REQUIRE(run.ok());
  const auto& times = run.trajectory.times;
  REQUIRE(times.size() > 10);
  auto replay = [&](const nldyn::CartPole<>::Input& input, nldyn::CartPole<>::State x) {
    for (std::size_t i = 1; i < times.size(); ++i) {
      x = collocation_step(model, input, times[i] - times[i - 1], x);
    }
    return x;
  };
  // The run's Newton iterate agrees with the collocation solution to its tolerance.
  CHECK(relative_difference(replay(u, x0), run.x) <= 1e-5);
  Eigen::Matrix<double, 4, 5> difference;
  for (int k = 0; k < 5; ++k) {
    const double delta = 1e-6;
    auto state_plus = x0, state_minus = x0;
    auto input_plus = u, input_minus = u;
    if (k < 4) {
      state_plus(k) += delta;
      state_minus(k) -= delta;
    } else {
      input_plus(0) += delta;
      input_minus(0) -= delta;
    }
    difference.col(k) =
        (replay(input_plus, state_plus) - replay(input_minus, state_minus)) / (2 * delta);
  }
  CHECK(relative_difference(run.sensitivities.S_x, difference.leftCols<4>()) <= 1e-6);
  CHECK(relative_difference(run.sensitivities.S_u, difference.rightCols<1>()) <= 1e-6);

  // The same run without sensitivities: the same steps and evaluations of F.
  options.record_steps = false;
  const auto plain =
      nldyn::integrate(nldyn::RadauIIA5{}, nldyn::with_input(model, u), x0, 0.0, 3.0, options);
  CHECK(run.x == plain.x);
  CHECK(run.statistics.accepted_steps == plain.statistics.accepted_steps);
  CHECK(run.statistics.rejected_steps == plain.statistics.rejected_steps);
  CHECK(run.statistics.rhs_evaluations == plain.statistics.rhs_evaluations);
}

TEMPLATE_TEST_CASE("Stiff sensitivities converge to the flow's as the tolerance tightens",
                   "[discrete][sensitivities][stiff]", nldyn::Rodas4, nldyn::Rodas5P,
                   nldyn::RadauIIA5) {
  const nldyn::CartPole<> model;
  const nldyn::CartPole<>::State x0(0.4, -0.3, 0.2, 0.1);
  const nldyn::CartPole<>::Input u(2.0);
  const auto reference = nldyn::integrate_sensitivities(nldyn::Verner98{}, model, u, x0, 0.0, 5.0,
                                                        tolerances(1e-13, 1e-14));
  REQUIRE(reference.ok());
  double previous = 1.0;
  for (double rtol : {1e-5, 1e-7, 1e-9}) {
    const auto run = nldyn::integrate_sensitivities(TestType{}, model, u, x0, 0.0, 5.0,
                                                    tolerances(rtol, rtol * 1e-2));
    REQUIRE(run.ok());
    const double error = relative_difference(run.sensitivities.S_x, reference.sensitivities.S_x);
    // The sensitivities' global error follows the state's (Rodas5P's is some 200 rtol on
    // this problem, Rodas4's some 10 rtol).
    const double state_error = relative_difference(run.x, reference.x);
    INFO("rtol " << rtol << ": error " << error << ", the state's " << state_error);
    CHECK(error <= 100 * state_error);
    CHECK(error < 0.1 * previous);
    previous = error;
  }
}

TEST_CASE("Rodas5P: the pendulum's half period derivative from the sensitivity",
          "[discrete][sensitivities][stiff][rosenbrock][pendulum]") {
  // As in forward_sensitivities_test.cpp: dT/dtheta0 = -S_x(1, 0) / sin(theta0) equals
  // K'(k) cos(theta0 / 2) for the half period T = 2 K(k), k = sin(theta0 / 2).
  const nldyn::Pendulum<> pendulum;
  for (double theta0 : {0.3, 1.0, 2.0, 2.8}) {
    const double k = std::sin(theta0 / 2);
    const double K = std::comp_ellint_1(k), E = std::comp_ellint_2(k);
    const double exact = (E / (k * (1 - k * k)) - K / k) * std::cos(theta0 / 2);
    const auto run = nldyn::integrate_sensitivities(
        nldyn::Rodas5P{}, pendulum, nldyn::Pendulum<>::Input(0.0),
        nldyn::Pendulum<>::State(theta0, 0.0), 0.0, 2 * K, tolerances(1e-11, 1e-13));
    REQUIRE(run.ok());
    INFO("theta0 = " << theta0);
    CHECK_THAT(-run.sensitivities.S_x(1, 0) / std::sin(theta0),
               Catch::Matchers::WithinRel(exact, 1e-6));
  }
}

TEMPLATE_TEST_CASE("Stiff parameter sensitivities against central differences of tight runs",
                   "[discrete][sensitivities][stiff][parameters]", nldyn::Rodas4,
                   nldyn::RadauIIA5) {
  const nldyn::Pendulum<> pendulum(nldyn::PendulumParameters<double>{1.0, 0.3, 0.7});
  const nldyn::Pendulum<>::State x0(2.0, 0.5);
  const nldyn::Pendulum<>::Input u(0.4);
  const auto options = tolerances(1e-11, 1e-13);
  const auto run = nldyn::integrate_sensitivities(TestType{}, pendulum, u, x0, 0.0, 8.0, options,
                                                  {}, nldyn::parameter_jacobian);
  REQUIRE(run.ok());
  const auto p = pendulum.parameter_vector();
  for (int k = 0; k < 3; ++k) {
    auto plus = p, minus = p;
    const double delta = 1e-5;
    plus(k) += delta;
    minus(k) -= delta;
    auto final_state = [&](const Eigen::Vector3d& q) {
      return nldyn::integrate(nldyn::Verner98{},
                              nldyn::with_input(nldyn::Pendulum<>::from_parameter_vector(q), u), x0,
                              0.0, 8.0, tolerances(1e-13, 1e-14))
          .x;
    };
    const Eigen::Vector2d difference = (final_state(plus) - final_state(minus)) / (2 * delta);
    INFO("parameter " << nldyn::Pendulum<>::parameter_names[static_cast<std::size_t>(k)]);
    CHECK(relative_difference(run.sensitivities.S_p.col(k), difference) <= 1e-6);
  }
}

TEMPLATE_TEST_CASE(
    "Stiff methods with the sensitivities in the error test: more steps, a "
    "smaller error",
    "[discrete][sensitivities][stiff]", nldyn::Rodas4, nldyn::RadauIIA5) {
  const nldyn::CartPole<> model;
  const nldyn::CartPole<>::State x0(2.5, 0.0, 0.0, 0.0);
  const nldyn::CartPole<>::Input u(1.0);
  const auto options = tolerances(1e-6, 1e-8);
  const auto reference = nldyn::integrate_sensitivities(nldyn::Verner98{}, model, u, x0, 0.0, 10.0,
                                                        tolerances(1e-13, 1e-14));
  const auto plain = nldyn::integrate_sensitivities(TestType{}, model, u, x0, 0.0, 10.0, options);
  nldyn::SensitivityOptions controlled;
  controlled.error_control = true;
  const auto with_control =
      nldyn::integrate_sensitivities(TestType{}, model, u, x0, 0.0, 10.0, options, controlled);
  REQUIRE(plain.ok());
  REQUIRE(with_control.ok());
  CHECK(with_control.statistics.accepted_steps > plain.statistics.accepted_steps);
  CHECK((with_control.sensitivities.S_x - reference.sensitivities.S_x).norm() <
        (plain.sensitivities.S_x - reference.sensitivities.S_x).norm());
}

namespace {
// x' = -x whose Jacobian is NaN once x < 0.5 on dual numbers only: the plain stepper, which
// uses J too, steps on, and only the tangent goes bad.
template <class Real = double>
struct DualPoisonedJacobian : nldyn::ModelTypes<Real, 1, 0> {
  using Base = nldyn::ModelTypes<Real, 1, 0>;
  using typename Base::Evaluation;
  using typename Base::Input;
  using typename Base::State;
  using typename Base::StateJacobian;
  State f(const State& x, const Input& /*u*/) const { return -x; }
  StateJacobian jacobian_x(const State& x, const Input& /*u*/) const {
    StateJacobian j;
    j(0, 0) = !std::is_same_v<Real, double> && x(0) < Real(0.5) ? Real(std::nan("")) : Real(-1.0);
    return j;
  }
  Evaluation f_and_jacobians(const State& x, const Input& u) const {
    Evaluation e;
    e.f = f(x, u);
    e.jacobian_x = jacobian_x(x, u);
    return e;
  }
  template <class NewScalar>
  DualPoisonedJacobian<NewScalar> cast() const {
    return {};
  }
};
}  // namespace

TEST_CASE("Rodas4: a non-finite sensitivity ends the run with its status and the last good point",
          "[discrete][sensitivities][stiff][rosenbrock][errors]") {
  // J enters a Rosenbrock step at its start: the run stops at the first point below 0.5.
  using Model = DualPoisonedJacobian<double>;
  auto options = tolerances(1e-8, 1e-10);
  options.record_steps = true;
  const auto run = nldyn::integrate_sensitivities(nldyn::Rodas4{}, Model{}, Model::Input{},
                                                  Model::State(1.0), 0.0, 5.0, options);
  CHECK(run.status == nldyn::IntegrationStatus::non_finite_sensitivity);
  const auto& states = run.trajectory.states;
  REQUIRE(states.size() >= 2);
  CHECK(run.x(0) < 0.5);
  CHECK(states[states.size() - 2](0) >= 0.5);
  CHECK(nldyn::is_finite(run.sensitivities.S_x(0, 0)));
  CHECK_THAT(run.sensitivities.S_x(0, 0), Catch::Matchers::WithinRel(std::exp(-run.t), 1e-6));
}
