// SPDX-License-Identifier: MIT
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/output/events.hpp>
#include <nldyn/integrators/steppers/tr_bdf2.hpp>
#include <nldyn/models/pendulum.hpp>
#include <nldyn/systems/closed_system.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "support/catch.hpp"
#include "support/reference_systems.hpp"
#include "support/stiff_systems.hpp"

namespace {

using Vector1 = Eigen::Matrix<double, 1, 1>;
using Vector2 = Eigen::Vector2d;
using Tableau = nldyn::tableaus::TrBdf2;

// y' = -y + sin t, y(0) = 1: y = (sin t - cos t) / 2 + 1.5 e^-t.
struct ForcedDecay {
  Vector1 operator()(double t, const Vector1& y) const { return Vector1(-y(0) + std::sin(t)); }
  Vector1 jacobian(double, const Vector1&) const { return Vector1(-1.0); }
  static double exact(double t) { return 0.5 * (std::sin(t) - std::cos(t)) + 1.5 * std::exp(-t); }
};

nldyn::IntegrateOptions<double> tight_newton() {
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-13;
  options.atol = 1e-13;
  return options;
}

// n fixed steps of size (t1 - t0) / n through the stepper interface.
template <class System, class State>
State fixed_steps(const System& system, const State& x0, double t0, double t1, int n) {
  const auto options = tight_newton();
  nldyn::TrBdf2::Stepper<State> stepper(options, x0);
  nldyn::IntegrationStatistics stats;
  REQUIRE(stepper.start(system, t0, x0, false, stats));
  const double h = (t1 - t0) / n;
  State x = x0;
  State x_new = x0;
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i * h;
    REQUIRE(stepper.attempt(system, t, x, h, x_new, stats));
    REQUIRE(stepper.complete(system, t, x, h, t + h, x_new, i + 1 == n, false, stats));
    stepper.accept_step();
    x = x_new;
  }
  return x;
}

// A stiff linear system whose `jacobian` is deliberately wrong (zero): simplified Newton is
// then a fixed-point iteration, contracting only while d h |lambda| < 1.
struct WrongJacobian {
  double lambda = -1e4;
  Vector2 operator()(double, const Vector2& x) const {
    return Vector2(lambda * (x(0) - std::cos(x(1))), 1.0);
  }
  Eigen::Matrix2d jacobian(double, const Vector2&) const { return Eigen::Matrix2d::Zero(); }
};

auto angle = [](double, const Vector2& x) { return x(0); };

}  // namespace

TEST_CASE("TR-BDF2: coefficients", "[integrators][tr_bdf2]") {
  const long double g = Tableau::gamma;
  const long double c[3] = {0, g, 1};
  CHECK(std::abs(g * g - 4 * g + 2) < 1e-18L);
  // BDF2's slope coefficient (1 - g) / (2 - g) equals the trapezoidal d = g / 2.
  CHECK(std::abs((1 - g) / (2 - g) - Tableau::d) < 1e-18L);
  CHECK(std::abs(Tableau::d / (g * (2 - g)) - Tableau::w) < 1e-18L);
  // Order conditions: b to order 2, b_hat to order 3 (A c = (0, d g, w g + d)).
  const long double ac[3] = {0, Tableau::d * g, Tableau::w * g + Tableau::d};
  long double sb = 0, sbc = 0, sh = 0, shc = 0, shc2 = 0, shac = 0, se = 0, sec = 0, sec2 = 0;
  for (int i = 0; i < 3; ++i) {
    sb += Tableau::b[i];
    sbc += Tableau::b[i] * c[i];
    sh += Tableau::b_hat[i];
    shc += Tableau::b_hat[i] * c[i];
    shc2 += Tableau::b_hat[i] * c[i] * c[i];
    shac += Tableau::b_hat[i] * ac[i];
    se += Tableau::e[i];
    sec += Tableau::e[i] * c[i];
    sec2 += Tableau::e[i] * c[i] * c[i];
    CHECK(std::abs(Tableau::b[i] - Tableau::b_hat[i] - Tableau::e[i]) < 1e-18L);
  }
  CHECK(std::abs(sb - 1) < 1e-18L);
  CHECK(std::abs(sbc - 0.5L) < 1e-18L);
  CHECK(std::abs(sh - 1) < 1e-18L);
  CHECK(std::abs(shc - 0.5L) < 1e-18L);
  CHECK(std::abs(shc2 - 1.0L / 3) < 1e-18L);
  CHECK(std::abs(shac - 1.0L / 6) < 1e-18L);
  CHECK(std::abs(se) < 1e-18L);
  CHECK(std::abs(sec) < 1e-18L);
  CHECK(std::abs(sec2) > 0.01L);  // the estimate is genuinely of size h^3
}

TEST_CASE("TR-BDF2: fixed steps converge with order 2", "[integrators][tr_bdf2]") {
  SECTION("linear oscillator") {
    const nldyn::test::LinearOscillator oscillator{1.0};
    double previous = 0;
    for (int n : {40, 80, 160, 320}) {
      const Vector2 x = fixed_steps(oscillator, Vector2(1.0, 0.0), 0.0, 5.0, n);
      const double error = (x - oscillator.exact(5.0)).norm();
      if (previous > 0) {
        const double order = std::log2(previous / error);
        INFO("n = " << n << ", error " << error << ", observed order " << order);
        CHECK(std::abs(order - 2.0) < 0.1);
      }
      previous = error;
    }
  }
  SECTION("y' = -y + sin t") {
    double previous = 0;
    for (int n : {20, 40, 80, 160}) {
      const Vector1 y = fixed_steps(ForcedDecay{}, Vector1(1.0), 0.0, 3.0, n);
      const double error = std::abs(y(0) - ForcedDecay::exact(3.0));
      if (previous > 0) {
        const double order = std::log2(previous / error);
        INFO("n = " << n << ", error " << error << ", observed order " << order);
        CHECK(std::abs(order - 2.0) < 0.1);
      }
      previous = error;
    }
  }
}

TEST_CASE("TR-BDF2: the error estimate is the local error, O(h^3)", "[integrators][tr_bdf2]") {
  const nldyn::test::FrictionlessPendulum pendulum{2.0};
  const double t = 0.4;
  const Vector2 x = pendulum.exact(t);
  const auto options = tight_newton();
  const nldyn::ErrorTolerances<Vector2> tolerances(options, 2);
  double previous = 0;
  for (double h : {0.04, 0.02, 0.01, 0.005}) {
    nldyn::TrBdf2::Stepper<Vector2> stepper(options, x);
    nldyn::IntegrationStatistics stats;
    REQUIRE(stepper.start(pendulum, t, x, false, stats));
    Vector2 x_new;
    REQUIRE(stepper.attempt(pendulum, t, x, h, x_new, stats));
    const double estimate = stepper.error(h, x, x_new);
    const double actual = tolerances.norm(Vector2(x_new - pendulum.exact(t + h)), x, x_new);
    INFO("h = " << h << ", estimate / local error " << estimate / actual);
    // The third-order companion makes the estimate asymptotically correct.
    CHECK(std::abs(estimate / actual - 1.0) < 0.2);
    if (previous > 0) {
      const double order = std::log2(previous / estimate);
      INFO("observed order of the estimate " << order);
      CHECK(std::abs(order - 3.0) < 0.15);
    }
    previous = estimate;
  }
}

TEST_CASE("TR-BDF2: L-stable on the linear test equation", "[integrators][tr_bdf2]") {
  for (double z : {-0.5, -2.0, -10.0, -100.0, -1e4, -1e8}) {
    struct Linear {
      double lambda;
      Vector1 operator()(double, const Vector1& x) const { return Vector1(lambda * x(0)); }
      Vector1 jacobian(double, const Vector1&) const { return Vector1(lambda); }
    };
    const Vector1 x = fixed_steps(Linear{z}, Vector1(1.0), 0.0, 1.0, 1);
    INFO("z = " << z << ", R(z) = " << x(0));
    CHECK(std::abs(x(0)) <= 1.0);
    if (z <= -1e8) CHECK(std::abs(x(0)) < 1e-7);  // R(z) = O(1/z)
  }
}

TEST_CASE("TR-BDF2: Robertson kinetics against the reference solutions",
          "[integrators][tr_bdf2][stiff]") {
  const nldyn::test::Robertson robertson;
  const Eigen::Vector3d y0(1.0, 0.0, 0.0);
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-10;
  nldyn::IntegrateOptions<double> tight = options;
  tight.rtol = 1e-12;
  tight.atol = 1e-16;

  SECTION("to t = 40 against a tight Rodas4 run") {
    const auto tr = nldyn::integrate(nldyn::TrBdf2{}, robertson, y0, 0.0, 40.0, options);
    const auto rodas = nldyn::integrate(nldyn::Rodas4{}, robertson, y0, 0.0, 40.0, options);
    const auto reference = nldyn::integrate(nldyn::Rodas4{}, robertson, y0, 0.0, 40.0, tight);
    REQUIRE(tr.ok());
    REQUIRE(rodas.ok());
    REQUIRE(reference.ok());
    const auto& s = tr.statistics;
    const auto& r = rodas.statistics;
    WARN("Robertson to t = 40, rtol 1e-6: TR-BDF2 steps "
         << s.accepted_steps << " (+" << s.rejected_steps << " rejected), F " << s.rhs_evaluations
         << ", J " << s.jacobian_evaluations << ", LU " << s.lu_factorizations << ", Newton "
         << s.newton_iterations << "; Rodas4 steps " << r.accepted_steps << " (+"
         << r.rejected_steps << "), F " << r.rhs_evaluations << ", J " << r.jacobian_evaluations
         << ", LU " << r.lu_factorizations);
    // Error per step, order 2: the global error is ~N tol (tol^(2/3) proportional); measured
    // 0.85e-5, 2.6e-5, 2.2e-5 relative at rtol 1e-6 (and 1.4e-6 at rtol 1e-8).
    for (int i = 0; i < 3; ++i) {
      const double relative = std::abs(tr.x(i) - reference.x(i)) / std::abs(reference.x(i));
      INFO("component " << i << ", relative error " << relative);
      CHECK(relative <= 40 * options.rtol);
    }
    // Runge-Kutta stages and simplified Newton preserve y1 + y2 + y3 = 1 (J has zero column
    // sums, so every Newton increment and the filtered estimate have zero sum).
    CHECK_THAT(tr.x.sum(), WithinAbs(1.0, 1e-13));
    CHECK(s.finite_difference_jacobians == 0);
    CHECK(s.jacobian_evaluations <= s.accepted_steps + s.rejected_steps);
    CHECK(s.lu_factorizations <= s.accepted_steps + s.rejected_steps);
  }

  SECTION("to t = 1e11 against the IVP test set") {
    // Mazzia and Magherini, "Test Set for IVP Solvers" (University of Bari), problem ROBER:
    // y(1e11) computed with RADAU in extended precision (rtol = atol = 1.1e-18).
    const Eigen::Vector3d published(0.2083340149701255e-07, 0.8333360770334713e-13,
                                    0.9999999791665050e+00);
    nldyn::IntegrateOptions<double> long_run = options;
    long_run.atol_components = {1e-12, 1e-20, 1e-12};  // y2 falls to ~1e-13
    const auto tr = nldyn::integrate(nldyn::TrBdf2{}, robertson, y0, 0.0, 1e11, long_run);
    const auto rodas = nldyn::integrate(nldyn::Rodas4{}, robertson, y0, 0.0, 1e11, long_run);
    REQUIRE(tr.ok());
    REQUIRE(rodas.ok());
    const auto& s = tr.statistics;
    const auto& r = rodas.statistics;
    WARN("Robertson to t = 1e11, rtol 1e-6: TR-BDF2 steps "
         << s.accepted_steps << " (+" << s.rejected_steps << " rejected), F " << s.rhs_evaluations
         << ", J " << s.jacobian_evaluations << ", LU " << s.lu_factorizations << ", Newton "
         << s.newton_iterations << "; Rodas4 steps " << r.accepted_steps << " (+"
         << r.rejected_steps << "), F " << r.rhs_evaluations << ", J " << r.jacobian_evaluations
         << ", LU " << r.lu_factorizations);
    for (int i = 0; i < 3; ++i) {
      const double error = std::abs(tr.x(i) - published(i));
      const double scale =
          long_run.atol_components[static_cast<std::size_t>(i)] + long_run.rtol * published(i);
      INFO("component " << i << ", TR-BDF2 relative error " << error / published(i)
                        << ", in tolerances " << error / scale << "; Rodas4 relative error "
                        << std::abs(rodas.x(i) - published(i)) / published(i));
      if (i == 1) {
        // y2 is slaved to y1 there (quasi-steady): it inherits y1's relative error.
        CHECK(error / published(i) <= 1e-4);
      } else {
        CHECK(error <= 3 * scale);
      }
    }
    CHECK(s.finite_difference_jacobians == 0);
  }

  SECTION("without a Jacobian, finite differences give the same answer") {
    const auto analytic = nldyn::integrate(nldyn::TrBdf2{}, robertson, y0, 0.0, 40.0, options);
    const auto plain =
        nldyn::integrate(nldyn::TrBdf2{}, nldyn::test::RobertsonPlain{}, y0, 0.0, 40.0, options);
    REQUIRE(plain.ok());
    CHECK(plain.statistics.finite_difference_jacobians == plain.statistics.jacobian_evaluations);
    CHECK(plain.statistics.jacobian_evaluations > 0);
    CHECK((plain.x - analytic.x).cwiseAbs().maxCoeff() < 1e-6);
  }
}

TEST_CASE("TR-BDF2: Robertson to 1e11 with the test set's tolerances",
          "[integrators][tr_bdf2][stiff]") {
  // The Bari test set's ROBER (atol = 1e-4 rtol): steps grow to ~1e10, the stiffness within a
  // step falls, and a Newton iteration that let one increment decide ended these runs with
  // step_size_underflow or wrong by 8-11 digits (RELIABILITY.md 26). Measured mescd now: 5.31,
  // 6.29 and 7.19 at rtol 1e-4, 1e-6 and 1e-8.
  using Problem = nldyn::test::RobertsonTestSet;
  for (const double rtol : {1e-4, 1e-6, 1e-8}) {
    nldyn::IntegrateOptions<double> options;
    options.rtol = rtol;
    options.atol = rtol * Problem::atol_per_rtol;
    const auto result = nldyn::integrate(nldyn::TrBdf2{}, Problem{}, Problem::initial(), 0.0,
                                         Problem::t_end, options);
    INFO("rtol " << rtol << ": status " << static_cast<int>(result.status) << " at t = " << result.t
                 << ", " << result.statistics.accepted_steps << " steps");
    REQUIRE(result.ok());
    const double digits =
        nldyn::test::mescd(result.x, Problem::reference(), options.rtol, options.atol);
    INFO("mescd " << digits);
    CHECK(digits >= -std::log10(rtol) - 1.5);
  }
}

TEST_CASE("TR-BDF2: the stiff mass-spring under a held load", "[integrators][tr_bdf2][stiff]") {
  // As for Rodas4 (rosenbrock_test.cpp): 500 N applied at rest to the hardening spring
  // (k = 1e4, a = 10, c = 1e2); it rings down in ~0.1 s and then holds the static deflection.
  const double force = 500.0;
  const auto system =
      nldyn::with_input(nldyn::test::stiff_mass_spring_model(), Eigen::Matrix<double, 1, 1>(force));
  const Vector2 x0(0.0, 0.0);
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-9;
  options.t_eval = {0.01, 0.03, 0.06, 0.1, 0.2, 1000.0};
  nldyn::IntegrateOptions<double> tight = options;
  tight.rtol = 1e-12;
  tight.atol = 1e-15;
  const auto tr = nldyn::integrate(nldyn::TrBdf2{}, system, x0, 0.0, 1000.0, options);
  const auto rodas = nldyn::integrate(nldyn::Rodas4{}, system, x0, 0.0, 1000.0, tight);
  REQUIRE(tr.ok());
  REQUIRE(rodas.ok());
  INFO("TR-BDF2 steps " << tr.statistics.accepted_steps << ", tight Rodas4 steps "
                        << rodas.statistics.accepted_steps);
  for (std::size_t i = 0; i + 1 < options.t_eval.size(); ++i) {
    INFO("t = " << options.t_eval[i]);
    const Vector2& reference = rodas.trajectory.states[i];
    // Deflections ~0.05 m, speeds ~3 m/s: the ring-down's phase error of an order-2 method
    // at rtol 1e-6 per step (measured up to 9e-4 relative at t = 0.03).
    CHECK((tr.trajectory.states[i] - reference).cwiseAbs().maxCoeff() <
          2e-3 * reference.cwiseAbs().maxCoeff());
  }
  // The static deflection k y + k a^2 y^3 = F by Cardano (p = 1 / a^2, q = -F / (k a^2)).
  const double p = 1e-2;
  const double q = -force / 1e6;
  const double root = std::sqrt(q * q / 4 + p * p * p / 27);
  const double y_static = std::cbrt(-q / 2 + root) + std::cbrt(-q / 2 - root);
  CHECK(std::abs(tr.x(0) - y_static) < 1e-6 * y_static);
  CHECK(std::abs(tr.x(1)) < 1e-9);
  CHECK(std::abs(tr.x(0) - rodas.x(0)) < 1e-6 * y_static);
  // L-stable: once the transient has decayed the steps grow far beyond 1 / |lambda|.
  CHECK(tr.statistics.accepted_steps < 1000);
}

TEST_CASE("TR-BDF2: events, t_eval and backward integration", "[integrators][tr_bdf2]") {
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-8;
  options.atol = 1e-8;

  SECTION("the pendulum's quarter period") {
    const auto system = nldyn::unforced(nldyn::Pendulum<>{});
    for (double theta0 : {0.2, 1.0, 2.0}) {
      INFO("theta0 = " << theta0);
      const auto result = nldyn::integrate(
          nldyn::TrBdf2{}, system, Vector2(theta0, 0.0), 0.0, 100.0, options,
          nldyn::events(nldyn::terminal_event(angle, nldyn::EventDirection::falling)));
      REQUIRE(result.status == nldyn::IntegrationStatus::stopped_by_event);
      REQUIRE(result.events.size() == 1);
      const double quarter = std::comp_ellint_1(std::sin(theta0 / 2));
      CHECK_THAT(result.events[0].t, WithinRel(quarter, 1e-5));
      CHECK(std::abs(result.x(0)) <= 1e-10);
    }
  }

  SECTION("a bouncing ball: polynomial motion, exact events") {
    const double g = 9.81;
    const double e = 0.8;
    auto ball = [g](double, const Vector2& x) { return Vector2(x(1), -g); };
    auto ground = nldyn::reset_event([](double, const Vector2& x) { return x(0); },
                                     nldyn::EventDirection::falling,
                                     [e](double, Vector2& x) { x(1) = -e * x(1); });
    const auto result = nldyn::integrate(nldyn::TrBdf2{}, ball, Vector2(2.0, 0.0), 0.0, 5.0,
                                         options, nldyn::events(ground));
    REQUIRE(result.ok());
    const double t1 = std::sqrt(2 * 2.0 / g);
    std::vector<double> expected{t1};
    double flight = 2 * e * t1;
    while (expected.back() + flight < 5.0) {
      expected.push_back(expected.back() + flight);
      flight *= e;
    }
    REQUIRE(result.events.size() == expected.size());
    for (std::size_t n = 0; n < expected.size(); ++n) {
      CHECK_THAT(result.events[n].t, WithinAbs(expected[n], 1e-9));
    }
  }

  SECTION("t_eval forward and backward on the linear oscillator") {
    const nldyn::test::LinearOscillator oscillator{3.0};
    for (double t1 : {5.0, -5.0}) {
      INFO("t1 = " << t1);
      auto sampled = options;
      for (int i = 0; i <= 50; ++i) sampled.t_eval.push_back(t1 * i / 50.0);
      const auto result =
          nldyn::integrate(nldyn::TrBdf2{}, oscillator, Vector2(1.0, 0.0), 0.0, t1, sampled);
      REQUIRE(result.ok());
      REQUIRE(result.trajectory.size() == sampled.t_eval.size());
      double worst = 0;
      for (std::size_t i = 0; i < result.trajectory.size(); ++i) {
        const Vector2 exact = oscillator.exact(result.trajectory.times[i]);
        worst = std::max(worst, (result.trajectory.states[i] - exact).cwiseAbs().maxCoeff());
      }
      // rtol 1e-8 per step accumulated over ~2.4 periods by an order-2 method (measured
      // 5.3e-5 at the end), plus the interpolant's error.
      CHECK(worst < 1e-4);
      CHECK((result.x - oscillator.exact(t1)).cwiseAbs().maxCoeff() < 1e-4);
    }
  }
}

TEST_CASE("TR-BDF2: a wrong Jacobian makes Newton fail, never NaN", "[integrators][tr_bdf2]") {
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-9;
  const Vector2 x0(0.0, 0.0);
  SECTION("recovered by smaller steps") {
    const auto result = nldyn::integrate(nldyn::TrBdf2{}, WrongJacobian{}, x0, 0.0, 1.0, options);
    REQUIRE(result.ok());
    CHECK(result.statistics.rejected_steps > 0);
    // On the slow manifold x0 = cos(x1) (x1 = t), up to the O(1 / |lambda|) lag.
    CHECK(std::abs(result.x(0) - std::cos(1.0)) < 1e-3);
    CHECK(result.x.allFinite());
  }
  SECTION("or ended with a status") {
    options.max_steps = 50;  // too few for the fixed-point iteration's small steps
    const auto result = nldyn::integrate(nldyn::TrBdf2{}, WrongJacobian{}, x0, 0.0, 1.0, options);
    CHECK_FALSE(result.ok());
    CHECK(result.status == nldyn::IntegrationStatus::step_limit_reached);
    CHECK(result.x.allFinite());
    CHECK(result.t < 1.0);
  }
  SECTION("a blow-up ends where it happens") {
    const auto blow_up = [](double, const Vector1& x) { return Vector1(x(0) * x(0)); };
    const auto result = nldyn::integrate(nldyn::TrBdf2{}, blow_up, Vector1(1.0), 0.0, 2.0,
                                         nldyn::IntegrateOptions<double>{});
    CHECK_FALSE(result.ok());
    CHECK(std::abs(result.t - 1.0) < 1e-2);
    CHECK(std::isfinite(result.x(0)));
  }
  SECTION("misuse") {
    options.newton.max_iterations = 0;
    CHECK_THROWS_AS(nldyn::integrate(nldyn::TrBdf2{}, WrongJacobian{}, x0, 0.0, 1.0, options),
                    std::invalid_argument);
  }
}
