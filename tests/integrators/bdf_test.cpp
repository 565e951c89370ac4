// SPDX-License-Identifier: MIT
// The variable-order BDF and NDF (steppers/bdf.hpp): the backward differences' step change and
// interpolation (exact for polynomials), the order-k formulas' convergence at constant step and
// their error estimate on a linear problem with a closed-form solution, the Bari test set's
// reference solutions, agreement with Radau IIA 5, Jacobian and LU reuse, finite-difference
// Jacobians, t_eval, events, backward runs, dynamic-size states and invalid options.
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/output/events.hpp>
#include <nldyn/integrators/steppers/bdf.hpp>
#include <nldyn/integrators/steppers/detail/backward_differences.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "support/catch.hpp"
#include "support/random.hpp"
#include "support/reference_systems.hpp"
#include "support/stiff_systems.hpp"

namespace {

using Vector3 = Eigen::Vector3d;
using Vector2 = Eigen::Vector2d;

nldyn::IntegrateOptions<double> tolerances(double rtol, double atol) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = rtol;
  options.atol = atol;
  return options;
}

/// nabla^j of the values v(t_n - m h), m = 0..k: sum_i (-1)^i binomial(j, i) v(t_n - i h).
template <class Function>
Vector3 backward_difference(const Function& v, double t_n, double h, int j) {
  Vector3 sum = Vector3::Zero();
  double binomial = 1;
  for (int i = 0; i <= j; ++i) {
    sum += ((i % 2 == 0) ? 1.0 : -1.0) * binomial * v(t_n - i * h);
    binomial = binomial * (j - i) / (i + 1);
  }
  return sum;
}

/// A random vector polynomial of degree `degree`, p(t) = sum_i a_i t^i.
struct Polynomial {
  Eigen::Matrix<double, 3, 6> coefficients = Eigen::Matrix<double, 3, 6>::Zero();
  int degree = 0;
  Vector3 operator()(double t) const {
    Vector3 value = Vector3::Zero();
    for (int i = degree; i >= 0; --i) value = value * t + coefficients.col(i);
    return value;
  }
};

/// y' = A y with A = [-a b; -b -a]: y(t) = e^(-a t) [cos bt, sin bt; -sin bt, cos bt] y(0).
struct DampedRotation {
  double a = 1.0;
  double b = 4.0;
  Eigen::Matrix2d matrix() const {
    Eigen::Matrix2d m;
    m << -a, b, -b, -a;
    return m;
  }
  Vector2 exact(double t) const {
    const Vector2 y0(1.0, 0.5);
    const double c = std::cos(b * t), s = std::sin(b * t);
    return std::exp(-a * t) * Vector2(c * y0(0) + s * y0(1), -s * y0(0) + c * y0(1));
  }
};

template <class Formula>
using Differences2 = nldyn::detail::BackwardDifferences<Formula, 5, Vector2>;

/// The differences of the exact solution at t_n, step h, order k (exact history).
template <class Formula>
Differences2<Formula> exact_history(const DampedRotation& problem, double t_n, double h, int k) {
  Differences2<Formula> d(2);
  for (int j = 0; j <= k; ++j) {
    Vector2 sum = Vector2::Zero();
    double binomial = 1;
    for (int i = 0; i <= j; ++i) {
      sum += ((i % 2 == 0) ? 1.0 : -1.0) * binomial * problem.exact(t_n - i * h);
      binomial = binomial * (j - i) / (i + 1);
    }
    d[j] = sum;
  }
  return d;
}

/// One step of the order-k formula at constant h on the linear problem, its corrector solved
/// exactly: (I - c A) d = c A x_pred - psi. Returns the correction d; `x_new` = x_pred + d.
template <class Formula>
Vector2 linear_step(const Differences2<Formula>& d, const Eigen::Matrix2d& a, double h, int k,
                    Vector2& x_new) {
  Vector2 predicted, history;
  d.predict(k, predicted);
  d.history(k, history);
  const double c = h / Differences2<Formula>::alpha(k);
  const Vector2 correction = (Eigen::Matrix2d::Identity() - c * a)
                                 .partialPivLu()
                                 .solve(Vector2(c * a * predicted - history));
  x_new = predicted + correction;
  return correction;
}

}  // namespace

TEST_CASE("BDF differences: the step change is exact for polynomials of degree <= k",
          "[integrators][bdf]") {
  nldyn::test::Random random(23);
  using Differences = nldyn::detail::BackwardDifferences<nldyn::tableaus::Bdf, 5, Vector3>;
  for (int k = 1; k <= 5; ++k) {
    for (int trial = 0; trial < 20; ++trial) {
      Polynomial p;
      p.degree = k;
      p.coefficients.leftCols(k + 1) = Eigen::Matrix<double, 3, Eigen::Dynamic>::NullaryExpr(
          3, k + 1, [&] { return random.uniform(-1.0, 1.0); });
      const double t_n = random.uniform(-1.0, 1.0);
      const double h = random.uniform(0.05, 0.5);
      const double factor = random.uniform(0.2, 10.0);  // the controller's bounds
      Differences d(3);
      for (int j = 0; j <= k; ++j) d[j] = backward_difference(p, t_n, h, j);
      d.change_step(k, factor);
      // The differences of the same polynomial at the new step, from its values.
      for (int j = 0; j <= k; ++j) {
        const Vector3 expected = backward_difference(p, t_n, factor * h, j);
        INFO("k " << k << ", j " << j << ", factor " << factor);
        // Rounding of the values (|p| <= ~6) amplified by the differences' binomial sums.
        CHECK((d[j] - expected).cwiseAbs().maxCoeff() <= 1e-12 * std::pow(factor + 1, k));
      }
    }
  }
}

TEST_CASE("BDF differences: prediction and interpolation are exact for polynomials of degree k",
          "[integrators][bdf]") {
  nldyn::test::Random random(29);
  using Differences = nldyn::detail::BackwardDifferences<nldyn::tableaus::Ndf, 5, Vector3>;
  for (int k = 1; k <= 5; ++k) {
    Polynomial p;
    p.degree = k;
    p.coefficients.leftCols(k + 1) = Eigen::Matrix<double, 3, Eigen::Dynamic>::NullaryExpr(
        3, k + 1, [&] { return random.uniform(-1.0, 1.0); });
    const double t_n = 0.3, h = 0.2;
    Differences d(3);
    for (int j = 0; j <= k; ++j) d[j] = backward_difference(p, t_n, h, j);
    Vector3 value;
    d.predict(k, value);
    CHECK((value - p(t_n + h)).cwiseAbs().maxCoeff() < 1e-13);
    for (int i = 0; i < 20; ++i) {
      const double s = random.uniform(-1.0, 0.0);
      d.interpolate(k, s, value);
      CHECK((value - p(t_n + s * h)).cwiseAbs().maxCoeff() < 1e-13);
    }
  }
}

TEMPLATE_TEST_CASE("BDF formulas: the order-k formula converges at order k at constant step",
                   "[integrators][bdf]", nldyn::tableaus::Bdf, nldyn::tableaus::Ndf) {
  const DampedRotation problem;
  const Eigen::Matrix2d a = problem.matrix();
  constexpr double t_end = 1.0;
  for (int k = 1; k <= 5; ++k) {
    double errors[3] = {};
    for (int level = 0; level < 3; ++level) {
      const int steps = 40 << level;
      const double h = t_end / steps;
      auto d = exact_history<TestType>(problem, 0.0, h, k);  // exact starting values
      Vector2 x_new;
      for (int n = 0; n < steps; ++n) d.update(k, linear_step(d, a, h, k, x_new));
      errors[level] = (d[0] - problem.exact(t_end)).norm();
      CHECK((d[0] - x_new).norm() < 1e-15);  // D_0 is the new solution after the update
    }
    for (int level = 1; level < 3; ++level) {
      const double observed = std::log2(errors[level - 1] / errors[level]);
      INFO(TestType::name << " order " << k << ": errors " << errors[level - 1] << " -> "
                          << errors[level]);
      CHECK(std::abs(observed - k) < 0.1);
    }
  }
}

TEMPLATE_TEST_CASE("BDF formulas: the local error and its estimate at constant step",
                   "[integrators][bdf]", nldyn::tableaus::Bdf, nldyn::tableaus::Ndf) {
  // From exact history the formula's residual is error_constant_k h^(k+1) x^(k+1) (Shampine &
  // Reichelt, eq. (3)); the leading coefficient of x_new is alpha_k, so the local error is
  // x_new - x(t + h) = error_constant_k / alpha_k h^(k+1) x^(k+1) + O(h^(k+2)). The estimate
  // error_constant_k d, d = nabla^(k+1) x_new = (1 + error_constant_k / alpha_k) h^(k+1) x^(k+1)
  // + ..., is that error times alpha_k + error_constant_k.
  const DampedRotation problem;
  const Eigen::Matrix2d a = problem.matrix();
  using Differences = Differences2<TestType>;
  for (int k = 1; k <= 5; ++k) {
    const double h = 2e-3;
    const auto d = exact_history<TestType>(problem, 0.0, h, k);
    Vector2 x_new;
    const Vector2 correction = linear_step(d, a, h, k, x_new);
    const Vector2 local_error = x_new - problem.exact(h);
    Eigen::Matrix2d power = Eigen::Matrix2d::Identity();
    for (int i = 0; i <= k; ++i) power = power * a;
    const Vector2 derivative = power * problem.exact(h);  // x^(k+1)(t + h)
    const double constant = Differences::error_constant(k);
    const double alpha = Differences::alpha(k);
    const Vector2 leading = constant / alpha * std::pow(h, k + 1) * derivative;
    const Vector2 estimate = constant * correction;
    INFO(TestType::name << " order " << k << ": local error " << local_error.transpose()
                        << ", leading term " << leading.transpose() << ", estimate "
                        << estimate.transpose());
    // O(h) relative agreement: within 3 % at h = 2e-3 (|A| ~ 4, (k + 1) h |A| < 0.05).
    CHECK((local_error - leading).norm() <= 0.03 * leading.norm());
    CHECK((estimate - (alpha + constant) * local_error).norm() <=
          0.03 * (alpha + constant) * local_error.norm());
  }
}

namespace {

struct Reached {
  double rtol;
  double digits;  // mescd the run must reach
};

template <class Problem, class Method>
void check_digits(Method method, const Reached& reached) {
  const auto options = tolerances(reached.rtol, reached.rtol * Problem::atol_per_rtol);
  const auto result =
      nldyn::integrate(method, Problem{}, Problem::initial(), 0.0, Problem::t_end, options);
  REQUIRE(result.ok());
  const double digits =
      nldyn::test::mescd(result.x, Problem::reference(), options.rtol, options.atol);
  const auto& s = result.statistics;
  INFO(Method::name << " rtol " << reached.rtol << ": mescd " << digits << ", steps "
                    << s.accepted_steps << ", F " << s.rhs_evaluations << ", J "
                    << s.jacobian_evaluations << ", LU " << s.lu_factorizations);
  CHECK(digits >= reached.digits);
  // The counts agree with one another: with the analytic Jacobian every F is a Newton
  // iteration, except the one at the start and the initial step's.
  CHECK(s.rhs_evaluations == s.newton_iterations + 2);
  CHECK(s.newton_iterations <= Method::max_newton_iterations *
                                   (s.accepted_steps + s.rejected_steps + s.jacobian_evaluations));
  CHECK(s.newton_iterations >= s.accepted_steps);
  CHECK(s.finite_difference_jacobians == 0);
  // Reuse: at most one Jacobian per 8 steps and one LU per 2 (a new J or c needs a new LU).
  CHECK(s.jacobian_evaluations * 8 <= s.accepted_steps);
  CHECK(s.lu_factorizations * 2 <= s.accepted_steps);
  CHECK(s.lu_factorizations >= s.jacobian_evaluations);
}

}  // namespace

TEMPLATE_TEST_CASE("BDF: the Bari test set's reference solutions", "[integrators][bdf]", nldyn::Bdf,
                   nldyn::Ndf) {
  // mescd against -log10(rtol). BDFs control the local error per step; on OREGO and VDPOL
  // the global error grows 1-2 digits beyond it, as CVODE's does (BENCHMARKS.md 4b). The bounds
  // hold with >= 0.3 digit of margin at every tolerance of the benchmark's grid from 1e-4 to
  // 1e-8 (measured worst: HIRES 1.33, OREGO 2.07, ROBER 0.53, VDPOL 1.30 digits below).
  // Digits below -log10(rtol) each problem may fall at rtol = 1e-4, 1e-6, 1e-8.
  constexpr double hires = 1.7, orego = 2.4, rober = 0.9, vdpol = 1.6;
  for (double rtol : {1e-4, 1e-6, 1e-8}) {
    const double digits = -std::log10(rtol);
    check_digits<nldyn::test::Hires>(TestType{}, {rtol, digits - hires});
    check_digits<nldyn::test::Orego>(TestType{}, {rtol, digits - orego});
    check_digits<nldyn::test::RobertsonTestSet>(TestType{}, {rtol, digits - rober});
    check_digits<nldyn::test::VanDerPol>(TestType{}, {rtol, digits - vdpol});
  }
}

TEST_CASE("BDF: agrees with Radau IIA 5 on the van der Pol oscillator at tight tolerance",
          "[integrators][bdf]") {
  nldyn::test::VanDerPol vdpol;
  vdpol.epsilon = 1e-3;  // two relaxation jumps on [0, 2]
  const auto radau = nldyn::integrate(nldyn::RadauIIA5{}, vdpol, vdpol.initial(), 0.0, 2.0,
                                      tolerances(1e-13, 1e-13));
  REQUIRE(radau.ok());
  for (double rtol : {1e-8, 1e-10}) {
    const auto bdf =
        nldyn::integrate(nldyn::Bdf{}, vdpol, vdpol.initial(), 0.0, 2.0, tolerances(rtol, rtol));
    REQUIRE(bdf.ok());
    const double digits = nldyn::test::mescd(bdf.x, radau.x, rtol, rtol);
    INFO("rtol " << rtol << ": " << digits << " digits against Radau, steps "
                 << bdf.statistics.accepted_steps);
    CHECK(digits >= -1.5 - std::log10(rtol));
  }
}

TEST_CASE("BDF: a finite-difference Jacobian reaches the analytic run's accuracy on ROBER",
          "[integrators][bdf][jacobian]") {
  const nldyn::test::RobertsonTestSet rober;
  const auto plain = nldyn::autonomous(nldyn::test::RobertsonPlain{});
  for (double rtol : {1e-6, 1e-10}) {
    const auto options = tolerances(rtol, 1e-4 * rtol);
    const auto analytic =
        nldyn::integrate(nldyn::Bdf{}, rober, rober.initial(), 0.0, rober.t_end, options);
    const auto differenced =
        nldyn::integrate(nldyn::Bdf{}, plain, rober.initial(), 0.0, rober.t_end, options);
    REQUIRE(analytic.ok());
    REQUIRE(differenced.ok());
    const auto reference = rober.reference();
    CHECK(std::abs(nldyn::test::mescd(analytic.x, reference, options.rtol, options.atol) -
                   nldyn::test::mescd(differenced.x, reference, options.rtol, options.atol)) <=
          0.5);
    const double steps = static_cast<double>(analytic.statistics.accepted_steps);
    CHECK(std::abs(static_cast<double>(differenced.statistics.accepted_steps) - steps) <=
          0.1 * steps);
    const auto& s = differenced.statistics;
    CHECK(s.finite_difference_jacobians == s.jacobian_evaluations);
    // Each difference Jacobian costs 3 F, plus F at the predicted point when J is refreshed.
    CHECK(s.rhs_evaluations >= s.newton_iterations + 2 + 3 * s.jacobian_evaluations);
    CHECK(s.rhs_evaluations <= s.newton_iterations + 2 + 4 * s.jacobian_evaluations);
  }
}

TEMPLATE_TEST_CASE("BDF: t_eval samples from the interpolating polynomial", "[integrators][bdf]",
                   nldyn::Bdf, nldyn::Ndf) {
  const nldyn::test::FrictionlessPendulum pendulum{2.0};
  auto options = tolerances(1e-9, 1e-9);
  for (int i = 0; i <= 40; ++i) options.t_eval.push_back(0.25 * i);
  const auto result =
      nldyn::integrate(TestType{}, pendulum, pendulum.initial(), 0.0, 10.0, options);
  REQUIRE(result.ok());
  REQUIRE(result.trajectory.size() == options.t_eval.size());
  double worst = 0;
  for (std::size_t i = 0; i < result.trajectory.size(); ++i) {
    const double t = result.trajectory.times[i];
    CHECK(t == options.t_eval[i]);
    worst =
        std::max(worst, (result.trajectory.states[i] - pendulum.exact(t)).cwiseAbs().maxCoeff());
  }
  // The end state's global error at this tolerance, measured: the samples stay on its scale.
  const double end_error = (result.x - pendulum.exact(10.0)).cwiseAbs().maxCoeff();
  INFO("worst sample error " << worst << ", end error " << end_error);
  CHECK(worst < 1e-6);
  CHECK(worst <= 3 * std::max(end_error, 1e-9));
  // Sampling costs no evaluation of F and leaves the steps as they were.
  options.t_eval.clear();
  const auto plain = nldyn::integrate(TestType{}, pendulum, pendulum.initial(), 0.0, 10.0, options);
  CHECK(plain.statistics.rhs_evaluations == result.statistics.rhs_evaluations);
  CHECK(plain.x == result.x);
}

TEST_CASE("BDF: events located on the interpolating polynomial", "[integrators][bdf]") {
  const nldyn::test::FrictionlessPendulum pendulum{2.0};
  const auto angle = [](double, const Eigen::Vector2d& x) { return x(0); };
  const auto result = nldyn::integrate(
      nldyn::Bdf{}, pendulum, pendulum.initial(), 0.0, 100.0, tolerances(1e-10, 1e-10),
      nldyn::events(nldyn::terminal_event(angle, nldyn::EventDirection::falling)));
  REQUIRE(result.status == nldyn::IntegrationStatus::stopped_by_event);
  REQUIRE(result.events.size() == 1);
  // The first zero of the angle is a quarter period, K(sin(theta0 / 2)).
  const double quarter = std::comp_ellint_1(std::sin(1.0));
  CHECK(std::abs(result.events[0].t - quarter) < 1e-8);
  CHECK(std::abs(result.x(0)) < 1e-8);
}

TEST_CASE("BDF: backward in time, and on dynamic-size states", "[integrators][bdf]") {
  const nldyn::test::FrictionlessPendulum pendulum{2.0};
  const auto options = tolerances(1e-9, 1e-9);
  const auto backward =
      nldyn::integrate(nldyn::Bdf{}, pendulum, pendulum.exact(5.0), 5.0, 0.0, options);
  REQUIRE(backward.ok());
  CHECK((backward.x - pendulum.initial()).cwiseAbs().maxCoeff() < 1e-6);

  const nldyn::test::Robertson rober;
  const auto dynamic_rober = [&](double t, const Eigen::VectorXd& y) -> Eigen::VectorXd {
    return rober(t, Vector3(y));
  };
  const auto fixed =
      nldyn::integrate(nldyn::Bdf{}, nldyn::autonomous(nldyn::test::RobertsonPlain{}),
                       Vector3(1, 0, 0), 0.0, 40.0, tolerances(1e-7, 1e-11));
  const auto dynamic =
      nldyn::integrate(nldyn::Bdf{}, nldyn::autonomous(dynamic_rober),
                       Eigen::VectorXd(Vector3(1, 0, 0)), 0.0, 40.0, tolerances(1e-7, 1e-11));
  REQUIRE(fixed.ok());
  REQUIRE(dynamic.ok());
  // The same arithmetic in either storage: the same steps and, to rounding, the same result.
  CHECK(dynamic.statistics.accepted_steps == fixed.statistics.accepted_steps);
  CHECK((dynamic.x - fixed.x).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("BDF: invalid options throw, naming the value", "[integrators][bdf]") {
  const nldyn::test::Robertson rober;
  auto message = [&](const nldyn::IntegrateOptions<double>& options) {
    try {
      (void)nldyn::integrate(nldyn::Bdf{}, rober, Vector3(1, 0, 0), 0.0, 1.0, options);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto options = tolerances(-1e-6, 1e-9);
  CHECK(message(options).find("rtol") != std::string::npos);
  options = tolerances(1e-6, 1e-9);
  options.control.safety = 1.5;
  CHECK(message(options).find("safety") != std::string::npos);
  options = tolerances(1e-6, 1e-9);
  options.jacobian_differences.factor = 2.0;
  CHECK(message(options).find("jacobian_differences.factor") != std::string::npos);
}

namespace {
struct LinearRotation {
  DampedRotation problem;
  Vector2 operator()(double /*t*/, const Vector2& y) const { return problem.matrix() * y; }
  Eigen::Matrix2d jacobian(double /*t*/, const Vector2& /*y*/) const { return problem.matrix(); }
};

/// The observed order of the global error against the number of steps between two
/// tolerances, for the BDF capped at order K.
template <int K>
double observed_order() {
  const LinearRotation system;
  const Vector2 x0 = system.problem.exact(0.0);
  double log_error[2], log_steps[2];
  const double rtols[2] = {1e-5, 1e-8};
  for (int i = 0; i < 2; ++i) {
    const auto result = nldyn::integrate(nldyn::VariableOrderBdf<nldyn::tableaus::Bdf, K>{}, system,
                                         x0, 0.0, 2.0, tolerances(rtols[i], rtols[i]));
    REQUIRE(result.ok());
    log_error[i] = std::log((result.x - system.problem.exact(2.0)).norm());
    log_steps[i] = std::log(static_cast<double>(result.statistics.accepted_steps));
  }
  return -(log_error[1] - log_error[0]) / (log_steps[1] - log_steps[0]);
}
}  // namespace

TEST_CASE("BDF: capped at order k, the global error falls as steps^-k", "[integrators][bdf]") {
  const double orders[3] = {observed_order<1>(), observed_order<2>(), observed_order<3>()};
  for (int k = 1; k <= 3; ++k) {
    INFO("order cap " << k << ": observed " << orders[k - 1]);
    CHECK(std::abs(orders[k - 1] - k) < 0.25);  // measured within 0.12
  }
}
