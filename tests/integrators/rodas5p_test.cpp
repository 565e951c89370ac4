// SPDX-License-Identifier: MIT
// Rodas5P (tableaus/rodas5p.hpp): its coefficients against the Rosenbrock order conditions, its
// convergence orders (solution, error estimate, dense output), L-stability, and agreement with
// the Bari test set's reference solutions.
#include <nldyn/integrators/integrate.hpp>

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "support/catch.hpp"
#include "support/reference_systems.hpp"
#include "support/rosenbrock_standard_form.hpp"
#include "support/stiff_systems.hpp"

namespace {

using Tableau = nldyn::tableaus::Rodas5P;
using Method = nldyn::Rodas5P;
constexpr int kStages = Tableau::stages;

using StandardForm = nldyn::test::RosenbrockStandardForm<Tableau>;

// One step of Rodas5P through its public stage interface: x_new and the stages.
template <class System, class State>
State rodas5p_step(const System& system, double t, const State& x, double h,
                   typename Method::Stages<State>& u) {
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
  State x_new;
  Method::advance(system, t, x, f0, dfdt, h, lu, u, x_new);
  return x_new;
}

struct LinearTest {
  double lambda;
  static constexpr bool is_autonomous = true;
  Eigen::Matrix<double, 1, 1> operator()(double, const Eigen::Matrix<double, 1, 1>& x) const {
    return Eigen::Matrix<double, 1, 1>(lambda * x(0));
  }
  Eigen::Matrix<double, 1, 1> jacobian(double, const Eigen::Matrix<double, 1, 1>&) const {
    return Eigen::Matrix<double, 1, 1>(lambda);
  }
};

}  // namespace

TEST_CASE("Rodas5P: coefficients satisfy the order conditions", "[integrators][rosenbrock]") {
  const StandardForm s;
  // 16-17 published digits; inverting Gamma (entries up to ~100) loses about two.
  const long double tolerance = 1e-13L;
  for (int i = 0; i < kStages; ++i) {
    INFO("stage " << i);
    CHECK(std::abs(s.alpha.row(i).sum() - Tableau::nodes[i]) < tolerance);
    CHECK(std::abs(s.gamma.row(i).sum() - Tableau::gamma_sums[i]) < tolerance);
    CHECK(std::abs(s.gamma(i, i) - Tableau::gamma) < tolerance);
  }
  const auto main = s.order_condition_residuals(s.b);
  const auto embedded = s.order_condition_residuals(s.b_embedded);
  for (std::size_t q = 0; q < main.size(); ++q) {
    INFO("order condition " << q);
    CHECK(std::abs(main[q]) < tolerance);
    CHECK(std::abs(embedded[q]) < tolerance);  // the embedded solution has order 4
  }
  // Stiffly accurate: b is the last row of alpha + Gamma.
  CHECK(((s.alpha.row(kStages - 1) + s.gamma.row(kStages - 1)).transpose() - s.b)
            .cwiseAbs()
            .maxCoeff() < tolerance);
}

TEST_CASE("Rodas5P: L-stable on the linear test equation", "[integrators][rosenbrock]") {
  using Vector1 = Eigen::Matrix<double, 1, 1>;
  Method::Stages<Vector1> u;
  for (double z : {-0.5, -2.0, -10.0, -100.0, -1e4}) {
    INFO("z = " << z);
    CHECK(std::abs(rodas5p_step(LinearTest{z}, 0.0, Vector1(1.0), 1.0, u)(0)) <= 1.0);
  }
  CHECK(std::abs(rodas5p_step(LinearTest{-1e12}, 0.0, Vector1(1.0), 1.0, u)(0)) < 1e-9);
}

TEST_CASE("Rodas5P: order 5, estimate of order 4, dense output of order 4",
          "[integrators][rosenbrock]") {
  const nldyn::test::FrictionlessPendulum pendulum{2.0};
  // Global error of fixed steps over [0, 4]: order 5.
  double previous = 0;
  for (int n : {20, 40, 80, 160}) {
    Method::Stages<Eigen::Vector2d> u;
    Eigen::Vector2d x = pendulum.initial();
    const double h = 4.0 / n;
    for (int i = 0; i < n; ++i) x = rodas5p_step(pendulum, i * h, x, h, u);
    const double error = (x - pendulum.exact(4.0)).cwiseAbs().maxCoeff();
    if (previous > 0) {
      const double order = std::log2(previous / error);
      INFO("n = " << n << ", observed order " << order);
      CHECK(std::abs(order - 5.0) < 0.3);
    }
    previous = error;
  }
  // One step from a point of the exact solution: the estimate U_8 is the local error of the
  // order-4 embedded solution, ~h^5; the interpolant at theta = 1/2 has local error ~h^5.
  const Eigen::Vector2d x0 = pendulum.exact(0.4);
  double previous_estimate = 0;
  double previous_dense = 0;
  for (double h : {0.16, 0.08, 0.04}) {
    Method::Stages<Eigen::Vector2d> u;
    const Eigen::Vector2d x_new = rodas5p_step(pendulum, 0.4, x0, h, u);
    const double estimate = u[kStages - 1].cwiseAbs().maxCoeff();
    const double dense = (Method::dense_output(0.5, x0, x_new, u) - pendulum.exact(0.4 + 0.5 * h))
                             .cwiseAbs()
                             .maxCoeff();
    if (previous_estimate > 0) {
      INFO("h = " << h << ": estimate order " << std::log2(previous_estimate / estimate)
                  << ", dense order " << std::log2(previous_dense / dense));
      CHECK(std::abs(std::log2(previous_estimate / estimate) - 5.0) < 0.3);
      CHECK(std::log2(previous_dense / dense) > 4.6);
    }
    previous_estimate = estimate;
    previous_dense = dense;
  }
}

TEMPLATE_TEST_CASE("Rodas5P: the test set's reference solutions", "[integrators][rosenbrock]",
                   nldyn::test::Hires, nldyn::test::Orego, nldyn::test::VanDerPol,
                   nldyn::test::RobertsonTestSet) {
  const TestType problem{};
  for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
    nldyn::IntegrateOptions<double> options;
    options.rtol = rtol;
    options.atol = rtol * TestType::atol_per_rtol;
    const auto result = nldyn::integrate(nldyn::Rodas5P{}, problem, TestType::initial(), 0.0,
                                         TestType::t_end, options);
    REQUIRE(result.ok());
    const double digits =
        nldyn::test::mescd(result.x, TestType::reference(), options.rtol, options.atol);
    const auto& s = result.statistics;
    INFO("rtol " << rtol << ": mescd " << digits << ", steps " << s.accepted_steps << " (+"
                 << s.rejected_steps << "), F " << s.rhs_evaluations);
    // One LU per attempt, and one Jacobian at the start and at each accepted step's end (the
    // end check; no trial fails it here).
    CHECK(s.lu_factorizations == s.accepted_steps + s.rejected_steps);
    CHECK(s.jacobian_evaluations == s.accepted_steps + 1);
    CHECK(digits >= -std::log10(rtol) - 0.5);
  }
}
