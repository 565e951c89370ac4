// SPDX-License-Identifier: MIT
#include <nldyn/core/signals.hpp>
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/models/duffing.hpp>
#include <nldyn/models/pendulum.hpp>
#include <nldyn/systems/closed_system.hpp>

#include <cmath>
#include <complex>

#include <Eigen/Dense>

#include "support/catch.hpp"
#include "support/reference_systems.hpp"
#include "support/rosenbrock_standard_form.hpp"
#include "support/stiff_systems.hpp"

namespace {

using Tableau = nldyn::tableaus::Rodas4;
using Vector1 = Eigen::Matrix<double, 1, 1>;

using StandardForm = nldyn::test::RosenbrockStandardForm<Tableau>;

// dx/dt = lambda x with its Jacobian: the test equation of linear stability.
struct LinearTest {
  double lambda;
  static constexpr bool is_autonomous = true;
  Vector1 operator()(double, const Vector1& x) const { return Vector1(lambda * x(0)); }
  Vector1 jacobian(double, const Vector1&) const { return Vector1(lambda); }
};

// One fixed step of Rodas4 through its public stage interface.
template <class System, class State>
State rodas_step(const System& system, double t, const State& x, double h) {
  using Method = nldyn::Rodas4;
  nldyn::IntegrationStatistics stats;
  const State f0 = system(t, x);
  typename Method::Jacobian<State> jacobian;
  typename Method::Jacobian<State> w;
  State dfdt;
  nldyn::detail::DifferenceIncrements<State> increments(nldyn::IntegrateOptions<double>{},
                                                        x.size());
  nldyn::detail::system_jacobian(system, t, x, f0, h, increments, jacobian, stats);
  nldyn::detail::system_time_derivative(system, t, x, f0, dfdt, stats);
  typename Method::Factorization<State> lu(x.size());
  Method::factorize<State>(h, jacobian, lu, w);
  typename Method::Stages<State> u;
  State x_new;
  Method::advance(system, t, x, f0, dfdt, h, lu, u, x_new);
  return x_new;
}

}  // namespace

TEST_CASE("Rodas4: coefficients satisfy the order conditions", "[integrators][rosenbrock]") {
  const StandardForm s;
  // The published coefficients have 16 significant digits; inverting Gamma (entries ~30)
  // loses about one more.
  const long double tolerance = 1e-13L;
  for (int i = 0; i < 6; ++i) {
    INFO("stage " << i);
    CHECK(std::abs(s.alpha.row(i).sum() - Tableau::nodes[i]) < tolerance);
    CHECK(std::abs(s.gamma.row(i).sum() - Tableau::gamma_sums[i]) < tolerance);
    CHECK(std::abs(s.gamma(i, i) - Tableau::gamma) < tolerance);
  }
  const auto main = s.order_condition_residuals(s.b);
  for (std::size_t q = 0; q < main.size(); ++q) {
    INFO("order condition " << q << " (4th-order solution)");
    CHECK(std::abs(main[q]) < tolerance);
  }
  const auto embedded = s.order_condition_residuals(s.b_embedded);
  for (std::size_t q = 0; q < 4; ++q) {
    INFO("order condition " << q << " (3rd-order embedded solution)");
    CHECK(std::abs(embedded[q]) < tolerance);
  }
  // The embedded solution is genuinely of order 3: it misses the first order-4 condition.
  CHECK(std::abs(embedded[4]) > 1e-3L);
  // Stiffly accurate: b is the last row of alpha + Gamma.
  CHECK(((s.alpha.row(5) + s.gamma.row(5)).transpose() - s.b).cwiseAbs().maxCoeff() < tolerance);
}

TEST_CASE("Rodas4: L-stable on the linear test equation", "[integrators][rosenbrock]") {
  // R(z) = x_new / x for z = h lambda: |R| <= 1 on the negative axis and R -> 0 as z -> -inf.
  for (double z : {-0.5, -2.0, -10.0, -100.0, -1e4}) {
    const Vector1 x_new = rodas_step(LinearTest{z}, 0.0, Vector1(1.0), 1.0);
    INFO("z = " << z);
    CHECK(std::abs(x_new(0)) <= 1.0);
  }
  const Vector1 far = rodas_step(LinearTest{-1e12}, 0.0, Vector1(1.0), 1.0);
  // R(z) = O(1/z) when R(inf) = 0; 1e-9 leaves room for the constant.
  CHECK(std::abs(far(0)) < 1e-9);
}

TEST_CASE("Rodas4: fixed steps converge with order 4", "[integrators][rosenbrock]") {
  // A non-autonomous nonlinear problem: the forced, damped pendulum with an exact dF/dt.
  const auto system =
      nldyn::with_signal(nldyn::Pendulum<>(nldyn::PendulumParameters<double>{1.0, 0.3, 1.0}),
                         nldyn::CosineSignal<>{0.8, 1.7});
  const Eigen::Vector2d x0(1.0, 0.0);
  nldyn::IntegrateOptions<double> reference_options;
  reference_options.rtol = 1e-13;
  reference_options.atol = 1e-13;
  const auto reference =
      nldyn::integrate(nldyn::DormandPrince853{}, system, x0, 0.0, 2.0, reference_options);
  REQUIRE(reference.ok());
  double previous = 0;
  for (int n : {20, 40, 80, 160}) {
    Eigen::Vector2d x = x0;
    const double h = 2.0 / n;
    for (int i = 0; i < n; ++i) x = rodas_step(system, i * h, x, h);
    const double error = (x - reference.x).norm();
    if (previous > 0) {
      const double order = std::log2(previous / error);
      INFO("n = " << n << ", observed order " << order);
      CHECK(std::abs(order - 4.0) < 0.2);  // the bound for observed orders
    }
    previous = error;
  }
}

TEST_CASE("Rodas4: the embedded estimate has order 3 under step halving",
          "[integrators][rosenbrock]") {
  const nldyn::test::FrictionlessPendulum pendulum{2.0};
  const Eigen::Vector2d x = pendulum.exact(0.4);
  double previous = 0;
  for (double h : {0.08, 0.04, 0.02}) {
    // The local error of the embedded solution is x_new - embedded = U_6 ~ h^4.
    using Method = nldyn::Rodas4;
    nldyn::IntegrationStatistics stats;
    const Eigen::Vector2d f0 = pendulum(0.4, x);
    Method::Jacobian<Eigen::Vector2d> jacobian;
    Method::Jacobian<Eigen::Vector2d> w;
    Eigen::Vector2d dfdt;
    nldyn::detail::DifferenceIncrements<Eigen::Vector2d> increments(
        nldyn::IntegrateOptions<double>{}, 2);
    nldyn::detail::system_jacobian(pendulum, 0.4, x, f0, h, increments, jacobian, stats);
    nldyn::detail::system_time_derivative(pendulum, 0.4, x, f0, dfdt, stats);
    Method::Factorization<Eigen::Vector2d> lu;
    Method::factorize<Eigen::Vector2d>(h, jacobian, lu, w);
    Method::Stages<Eigen::Vector2d> u;
    Eigen::Vector2d x_new;
    Method::advance(pendulum, 0.4, x, f0, dfdt, h, lu, u, x_new);
    const double estimate = u[5].norm();
    if (previous > 0) {
      const double order = std::log2(previous / estimate);
      INFO("h = " << h << ", observed order " << order);
      CHECK(std::abs(order - 4.0) < 0.2);  // local error h^(3+1) of the order-3 solution
    }
    previous = estimate;
  }
}

TEST_CASE("Rodas4: dense output is accurate between steps", "[integrators][rosenbrock]") {
  const nldyn::test::LinearOscillator oscillator{3.0};
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-9;
  options.atol = 1e-9;
  for (int i = 0; i <= 50; ++i) options.t_eval.push_back(0.1 * i);
  const auto result =
      nldyn::integrate(nldyn::Rodas4{}, oscillator, Eigen::Vector2d(1.0, 0.0), 0.0, 5.0, options);
  REQUIRE(result.ok());
  REQUIRE(result.trajectory.size() == options.t_eval.size());
  double worst = 0;
  for (std::size_t i = 0; i < result.trajectory.size(); ++i) {
    worst =
        std::max(worst, (result.trajectory.states[i] - oscillator.exact(result.trajectory.times[i]))
                            .cwiseAbs()
                            .maxCoeff());
  }
  // Global error at rtol 1e-9 over ~2.4 periods, plus the order-3 interpolant's own error.
  CHECK(worst < 1e-6);
  CHECK(result.statistics.accepted_steps < 1000);
}

TEST_CASE("Rodas4: Robertson kinetics with far fewer steps than Dormand-Prince 5(4)",
          "[integrators][rosenbrock][stiff]") {
  const nldyn::test::Robertson robertson;
  const Eigen::Vector3d y0(1.0, 0.0, 0.0);
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-10;  // y2 is ~1e-5: an absolute tolerance below it
  nldyn::IntegrateOptions<double> tight = options;
  tight.rtol = 1e-12;
  tight.atol = 1e-16;
  const auto rodas = nldyn::integrate(nldyn::Rodas4{}, robertson, y0, 0.0, 40.0, options);
  const auto reference = nldyn::integrate(nldyn::Rodas4{}, robertson, y0, 0.0, 40.0, tight);
  const auto dopri = nldyn::integrate(nldyn::DormandPrince54{}, robertson, y0, 0.0, 40.0, options);
  REQUIRE(rodas.ok());
  REQUIRE(reference.ok());
  REQUIRE(dopri.ok());
  CHECK(rodas.statistics.accepted_steps * 50 <= dopri.statistics.accepted_steps);
  // The tight run agrees with an independent method at a tight tolerance.
  nldyn::IntegrateOptions<double> dop853_options = options;
  dop853_options.rtol = 1e-11;
  dop853_options.atol = 1e-15;
  const auto dop853 =
      nldyn::integrate(nldyn::DormandPrince853{}, robertson, y0, 0.0, 40.0, dop853_options);
  REQUIRE(dop853.ok());
  for (int i = 0; i < 3; ++i) {
    // Both runs are accurate to ~1e-10 relative; y2 ~ 1e-5 needs the relative form.
    CHECK(std::abs(reference.x(i) - dop853.x(i)) <= 1e-9 * std::abs(dop853.x(i)));
  }
  // rtol 1e-6 per step, accumulated over ~100 steps of a contracting problem.
  for (int i = 0; i < 3; ++i) {
    CHECK(std::abs(rodas.x(i) - reference.x(i)) <= 1e-5 * std::abs(reference.x(i)) + 1e-9);
  }
  // Rosenbrock methods conserve linear invariants (here y1 + y2 + y3 = 1) to rounding.
  CHECK_THAT(rodas.x.sum(), Catch::Matchers::WithinAbs(1.0, 1e-13));
  CHECK(rodas.statistics.finite_difference_jacobians == 0);
  // One J at the start and one at each accepted step's end (the end check, kept for the next
  // step); no trial fails the end check here.
  CHECK(rodas.statistics.jacobian_evaluations == rodas.statistics.accepted_steps + 1);
  CHECK(rodas.statistics.lu_factorizations ==
        rodas.statistics.accepted_steps + rodas.statistics.rejected_steps);
}

TEST_CASE("Rodas4: a callable without a Jacobian falls back to finite differences",
          "[integrators][rosenbrock]") {
  const Eigen::Vector3d y0(1.0, 0.0, 0.0);
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-10;
  const auto analytic =
      nldyn::integrate(nldyn::Rodas4{}, nldyn::test::Robertson{}, y0, 0.0, 40.0, options);
  const auto plain =
      nldyn::integrate(nldyn::Rodas4{}, nldyn::test::RobertsonPlain{}, y0, 0.0, 40.0, options);
  REQUIRE(plain.ok());
  CHECK(analytic.statistics.finite_difference_jacobians == 0);
  CHECK(plain.statistics.finite_difference_jacobians == plain.statistics.jacobian_evaluations);
  CHECK(plain.statistics.jacobian_evaluations == plain.statistics.accepted_steps + 1);
  // F: the first point, the initial-step probe, 5 stages per attempt, F at each accepted
  // step's end (the end check), 3 difference columns per Jacobian, and the difference dF/dt
  // at each step's start.
  const auto& st = plain.statistics;
  CHECK(st.rhs_evaluations == 2 + 5 * (st.accepted_steps + st.rejected_steps) + st.accepted_steps +
                                  3 * st.jacobian_evaluations + st.accepted_steps);
  // Forward differences are accurate to ~sqrt(eps): the same answer to the tolerance.
  CHECK((plain.x - analytic.x).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("Rodas4: exact dF/dt from a signal's derivative", "[integrators][rosenbrock]") {
  const auto model = nldyn::test::stiff_mass_spring_model();
  const auto system = nldyn::with_signal(model, nldyn::CosineSignal<>{100.0, 2.0, 0.3});
  STATIC_REQUIRE(!decltype(system)::is_autonomous);
  STATIC_REQUIRE(decltype(system)::provides_time_derivative);
  STATIC_REQUIRE(decltype(nldyn::unforced(model))::is_autonomous);
  const Eigen::Vector2d x(0.01, -0.2);
  const double t = 0.7;
  // dF/dt = df/du du/dt = [0; 1/m] (-A w sin(w t + phi)).
  const Eigen::Vector2d exact(0.0, -100.0 * 2.0 * std::sin(2.0 * t + 0.3));
  CHECK((system.time_derivative(t, x) - exact).cwiseAbs().maxCoeff() < 1e-12);

  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-8;
  options.atol = 1e-11;
  const Eigen::Vector2d x0(0.0, 0.0);
  const auto rodas = nldyn::integrate(nldyn::Rodas4{}, system, x0, 0.0, 3.0, options);
  options.rtol = 1e-13;
  options.atol = 1e-15;
  const auto reference = nldyn::integrate(nldyn::DormandPrince853{}, system, x0, 0.0, 3.0, options);
  REQUIRE(rodas.ok());
  REQUIRE(reference.ok());
  // The exact dF/dt costs no evaluation of F (compare the finite-difference count above).
  const auto& st = rodas.statistics;
  CHECK(st.rhs_evaluations == 2 + 5 * (st.accepted_steps + st.rejected_steps) + st.accepted_steps);
  // The forced response is ~0.01 m; rtol 1e-8 per step over a few hundred steps.
  CHECK((rodas.x - reference.x).cwiseAbs().maxCoeff() < 1e-8);
}

TEST_CASE("Rodas4: the stiff mass-spring against Dormand-Prince 5(4)",
          "[integrators][rosenbrock][stiff]") {
  // The parameters: eigenvalues -50 +- 86.6i, so Dormand-Prince is held at its
  // stability boundary |h lambda| ~ 3.3 for the whole interval once the transient has decayed.
  const auto system = nldyn::unforced(nldyn::test::stiff_mass_spring_model());
  const Eigen::Vector2d x0(0.1, 0.0);  // a y0 = 1: the hardening term doubles the force
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-9;
  options.t_eval = {0.02, 0.05, 0.1, 0.2};
  nldyn::IntegrateOptions<double> tight = options;
  tight.rtol = 1e-13;
  tight.atol = 1e-15;
  const auto rodas = nldyn::integrate(nldyn::Rodas4{}, system, x0, 0.0, 10.0, options);
  const auto dopri = nldyn::integrate(nldyn::DormandPrince54{}, system, x0, 0.0, 10.0, options);
  const auto reference = nldyn::integrate(nldyn::DormandPrince853{}, system, x0, 0.0, 10.0, tight);
  REQUIRE(rodas.ok());
  REQUIRE(dopri.ok());
  REQUIRE(reference.ok());
  for (std::size_t i = 0; i < options.t_eval.size(); ++i) {
    INFO("t = " << options.t_eval[i]);
    // Amplitude 0.1 m: rtol 1e-6 accumulated over the transient's ~100 steps.
    CHECK((rodas.trajectory.states[i] - reference.trajectory.states[i]).cwiseAbs().maxCoeff() <
          1e-5);
  }
  CHECK(rodas.x.cwiseAbs().maxCoeff() < 1e-8);  // at rest to the tolerance, like the reference
  // Dormand-Prince needs at least T |lambda| / 3.3 ~ 300 steps at its stability limit.
  CHECK(dopri.statistics.accepted_steps > 300);
  CHECK(rodas.statistics.accepted_steps < dopri.statistics.accepted_steps);
}

TEST_CASE("Rodas4: the stiff mass-spring under a held load, >= 50x fewer steps than DP5",
          "[integrators][rosenbrock][stiff]") {
  // The parameters (k = 1e4, c = 1e2, hardening a = 10) with a constant force of
  // 500 N applied at rest: the response rings down with time constant 2m/c = 0.02 s and then
  // holds the static deflection. Over [0, 10] that is barely stiff (the test above: the
  // transient costs any accurate method ~250 steps); held for 1000 s, 5e4 time constants,
  // Dormand-Prince stays at its stability limit h ~ 3.3 / |lambda| = 0.033 s throughout while
  // Rodas4, L-stable, lengthens its steps once the transient has decayed.
  const double force = 500.0;
  const auto system =
      nldyn::with_input(nldyn::test::stiff_mass_spring_model(), Eigen::Matrix<double, 1, 1>(force));
  const Eigen::Vector2d x0(0.0, 0.0);
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-9;
  options.t_eval = {0.01, 0.03, 0.06, 0.1, 0.2, 1000.0};
  nldyn::IntegrateOptions<double> tight = options;
  tight.rtol = 1e-13;
  tight.atol = 1e-16;
  const double t1 = 1000.0;
  const auto rodas = nldyn::integrate(nldyn::Rodas4{}, system, x0, 0.0, t1, options);
  const auto dopri = nldyn::integrate(nldyn::DormandPrince54{}, system, x0, 0.0, t1, options);
  nldyn::IntegrateOptions<double> reference_options = tight;
  reference_options.t_eval.pop_back();
  const auto reference =
      nldyn::integrate(nldyn::DormandPrince853{}, system, x0, 0.0, 0.2, reference_options);
  REQUIRE(rodas.ok());
  REQUIRE(dopri.ok());
  REQUIRE(reference.ok());

  INFO("Rodas4 steps " << rodas.statistics.accepted_steps << ", DP5 steps "
                       << dopri.statistics.accepted_steps);
  CHECK(rodas.statistics.accepted_steps * 50 <= dopri.statistics.accepted_steps);
  // DP5's count is its stability limit, not accuracy: T |lambda| / 3.3 with |lambda| ~ 100.
  CHECK(dopri.statistics.accepted_steps > 25'000);

  // The transient against DOP853 at rtol 1e-13: deflections of ~0.05 m and speeds of
  // ~3 m/s, rtol 1e-6 per step over the ~200 steps of the ring-down.
  for (std::size_t i = 0; i + 1 < options.t_eval.size(); ++i) {
    INFO("t = " << options.t_eval[i]);
    const Eigen::Vector2d& exact = reference.trajectory.states[i];
    CHECK((rodas.trajectory.states[i] - exact).cwiseAbs().maxCoeff() <
          1e-5 * exact.cwiseAbs().maxCoeff());
  }
  // The held state against the closed form: k y + k a^2 y^3 = F, the real root of the
  // depressed cubic y^3 + p y + q = 0 with p = 1/a^2 = 1e-2 and q = -F/(k a^2), by Cardano.
  const double p = 1e-2;
  const double q = -force / 1e6;
  const double root = std::sqrt(q * q / 4 + p * p * p / 27);
  const double y_static = std::cbrt(-q / 2 + root) + std::cbrt(-q / 2 - root);
  REQUIRE(y_static > 0.0);
  CHECK(std::abs(rodas.x(0) - y_static) < 1e-6 * y_static);
  CHECK(std::abs(rodas.x(1)) < 1e-9);
  CHECK(std::abs(rodas.trajectory.states.back()(0) - y_static) < 1e-6 * y_static);
  CHECK(std::abs(dopri.x(0) - y_static) < 1e-6 * y_static);
}

TEST_CASE("Rodas4: the overdamped stiff mass-spring with >= 50x fewer steps",
          "[integrators][rosenbrock][stiff]") {
  // c = 1e4 N s/m separates the time scales: a slow mode -k/c = -1/s and a fast one
  // -c/m = -1e4/s, the classic stiff situation.
  const auto system = nldyn::unforced(nldyn::test::stiff_mass_spring_model(1e4));
  const Eigen::Vector2d x0(0.1, 0.0);
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-9;
  nldyn::IntegrateOptions<double> tight = options;
  tight.rtol = 1e-12;
  tight.atol = 1e-15;
  const auto rodas = nldyn::integrate(nldyn::Rodas4{}, system, x0, 0.0, 10.0, options);
  const auto reference = nldyn::integrate(nldyn::Rodas4{}, system, x0, 0.0, 10.0, tight);
  const auto dopri = nldyn::integrate(nldyn::DormandPrince54{}, system, x0, 0.0, 10.0, options);
  REQUIRE(rodas.ok());
  REQUIRE(dopri.ok());
  CHECK(rodas.statistics.accepted_steps * 50 <= dopri.statistics.accepted_steps);
  // y(10) ~ 0.1 e^-10 ~ 4.5e-6 m: rtol 1e-6 with atol 1e-9 accumulated over the run.
  CHECK(std::abs(rodas.x(0) - reference.x(0)) < 1e-8);
}

TEST_CASE("Rodas4: statuses and misuse", "[integrators][rosenbrock]") {
  // x' = x^2 from x(0) = 1 blows up at t = 1.
  const auto blow_up = [](double, const Vector1& x) { return Vector1(x(0) * x(0)); };
  nldyn::IntegrateOptions<double> options;
  const auto result = nldyn::integrate(nldyn::Rodas4{}, blow_up, Vector1(1.0), 0.0, 2.0, options);
  CHECK_FALSE(result.ok());
  // The failure is located at the pole (a linearly implicit step may land just beyond it).
  CHECK(std::abs(result.t - 1.0) < 1e-3);
  CHECK(std::isfinite(result.x(0)));
  options.rtol = -1;
  CHECK_THROWS_AS(nldyn::integrate(nldyn::Rodas4{}, blow_up, Vector1(1.0), 0.0, 0.5, options),
                  std::invalid_argument);
}
