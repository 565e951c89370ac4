// SPDX-License-Identifier: MIT
// Step Jacobians per lane against the scalar discretised model: every lane's x+, A = dx+/dx,
// B = dx+/du and P = dx+/dp equal DiscretizedModel::step_and_jacobians on that system (the
// same tangent arithmetic on doubles), for every smooth model, the explicit tableaus and
// semi-implicit Euler, any N, substeps, masks and failures.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "nldyn/batch.hpp"
#include "nldyn/discrete/discretized_model.hpp"
#include "support/batch_random_models.hpp"
#include "support/catch.hpp"

namespace {

using nldyn::batch::BatchMatrices;
using nldyn::batch::BatchModel;
using nldyn::batch::BatchStates;
using nldyn::batch::LaneStatus;
using nldyn::test::Draw;
using nldyn::test::kStepJacobianUlpBound;
using nldyn::test::ulps;
constexpr int W = nldyn::simd_width<double>;

struct Worst {
  double x = 0, jacobians = 0;
};

// N random systems, states and inputs: the batch step with Jacobians against the scalar
// discretised model, lane by lane (with P when `parameters`).
template <class Method, class Model>
Worst compare(int n, int substeps, double dt, std::uint64_t seed, bool parameters) {
  using Scalar = typename nldyn::batch::detail::TangentMethod<Method>::type;
  constexpr int nx = Model::state_dim;
  constexpr int nu = Model::input_dim;
  Draw d{std::mt19937_64(seed)};
  std::vector<Model> models;
  for (int i = 0; i < n; ++i) {
    models.push_back(random_model(d, static_cast<const Model*>(nullptr)));
  }
  const BatchModel<Model> batch(models);
  BatchStates<nx> x(n);
  BatchStates<nu> u(n);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < nx; ++c) x(i, c) = d.uniform(-1.5, 1.5);
    for (int c = 0; c < nu; ++c) u(i, c) = d.uniform(-1, 1);
  }
  const BatchStates<nx> x0 = x;
  BatchMatrices<nx, nx> a(n);
  BatchMatrices<nx, nu> b(n);
  BatchMatrices<nx, Model::parameter_dim> p(n);
  std::vector<LaneStatus> status;
  const int failed = parameters ? nldyn::batch::step_and_jacobians<Method>(
                                      batch, x, u, dt, a, b, p, status, nullptr, substeps)
                                : nldyn::batch::step_and_jacobians<Method>(
                                      batch, x, u, dt, a, b, status, nullptr, substeps);
  REQUIRE(failed == 0);
  Worst worst;
  for (int i = 0; i < n; ++i) {
    REQUIRE(status[static_cast<std::size_t>(i)] == LaneStatus::ok);
    const nldyn::DiscretizedModel<Scalar, Model> plant(models[static_cast<std::size_t>(i)], dt,
                                                       substeps);
    const auto reference = plant.step_and_jacobians(x0.get(i), u.get(i), nldyn::parameter_jacobian);
    REQUIRE(reference.ok());
    const auto scale = nldyn::test::parameter_term_scale(models[static_cast<std::size_t>(i)],
                                                         x0.get(i), reference.x, u.get(i), dt);
    for (int r = 0; r < nx; ++r) {
      worst.x = std::max(worst.x, ulps(x(i, r), reference.x(r)));
      for (int c = 0; c < nx; ++c) {
        worst.jacobians = std::max(worst.jacobians, ulps(a.entry(r, c)[i], reference.A(r, c)));
      }
      for (int c = 0; c < nu; ++c) {
        worst.jacobians = std::max(worst.jacobians, ulps(b.entry(r, c)[i], reference.B(r, c)));
      }
      for (int c = 0; parameters && c < Model::parameter_dim; ++c) {
        worst.jacobians =
            std::max(worst.jacobians, ulps(p.entry(r, c)[i], reference.P(r, c), scale(c)));
      }
    }
  }
  return worst;
}

template <class Model>
void check_model() {
  for (const int n : {1, std::max(W - 1, 1), W, 3 * W + 1, 1000}) {
    CAPTURE(n);
    const auto seed = static_cast<std::uint64_t>(n);
    for (const Worst w :
         {compare<nldyn::tableaus::Euler, Model>(n, 1, 0.02, seed, false),
          compare<nldyn::tableaus::ClassicRungeKutta4, Model>(n, 1, 0.02, seed + 1, true),
          compare<nldyn::tableaus::Ralston3, Model>(n, 3, 0.03, seed + 2, false),
          compare<nldyn::SemiImplicitEuler, Model>(n, 2, 0.02, seed + 3, true)}) {
      CHECK(w.x <= kStepJacobianUlpBound);
      CHECK(w.jacobians <= kStepJacobianUlpBound);
    }
  }
}

}  // namespace

TEST_CASE("batch step Jacobians: every lane equals the scalar discretised model",
          "[batch][jacobians]") {
  check_model<nldyn::Pendulum<double>>();
  check_model<nldyn::CartPole<double>>();
  check_model<nldyn::CartPoleReduced<double>>();
  check_model<nldyn::Duffing<double>>();
  check_model<nldyn::test::HardeningViscous>();
  check_model<nldyn::test::SofteningRegularized>();
  check_model<nldyn::test::LinearStribeck>();
}

TEST_CASE("batch step Jacobians: worst lane-against-scalar distance (kStepJacobianUlpBound)",
          "[batch][jacobians]") {
  Worst worst;
  for (std::uint64_t seed = 100; seed < 104; ++seed) {
    for (const Worst w : {compare<nldyn::tableaus::ClassicRungeKutta4, nldyn::CartPole<double>>(
                              1000, 3, 0.02, seed, true),
                          compare<nldyn::tableaus::ClassicRungeKutta4, nldyn::Pendulum<double>>(
                              1000, 3, 0.05, seed, true),
                          compare<nldyn::SemiImplicitEuler, nldyn::test::LinearStribeck>(
                              1000, 3, 0.02, seed, true)}) {
      worst.x = std::max(worst.x, w.x);
      worst.jacobians = std::max(worst.jacobians, w.jacobians);
    }
  }
  WARN("worst distance: x+ " << worst.x << " ulps, Jacobians " << worst.jacobians << " ulps");
  CHECK(worst.x <= kStepJacobianUlpBound);
  CHECK(worst.jacobians <= kStepJacobianUlpBound);
}

TEST_CASE("batch step Jacobians: inactive and failed systems keep x, A and B; one lane fails",
          "[batch][jacobians]") {
  using Model = nldyn::Pendulum<double>;
  const int n = 3 * W + 1;
  const BatchModel<Model> batch(std::vector<Model>(static_cast<std::size_t>(n), Model()));
  BatchStates<2> x(n, 0.3);
  BatchStates<1> u(n, 0.1);
  const double huge = 1.79e308;  // x1 + h x2 overflows: this system's step fails
  x(1, 0) = huge;
  x(1, 1) = huge;
  BatchMatrices<2, 2> a(n, -7.0);
  BatchMatrices<2, 1> b(n, -9.0);
  std::vector<unsigned char> active(static_cast<std::size_t>(n), 1);
  active[2] = 0;
  std::vector<LaneStatus> status(static_cast<std::size_t>(n), LaneStatus::ok);
  status[static_cast<std::size_t>(n - 1)] = LaneStatus::non_finite;  // failed before
  const int failed = nldyn::batch::step_and_jacobians<nldyn::tableaus::ClassicRungeKutta4>(
      batch, x, u, 0.05, a, b, status, &active);
  CHECK(failed == 1);
  CHECK(status[1] == LaneStatus::non_finite);
  for (const int kept : {1, 2, n - 1}) {
    CAPTURE(kept);
    CHECK(x(kept, 0) == (kept == 1 ? huge : 0.3));
    CHECK(x(kept, 1) == (kept == 1 ? huge : 0.3));
    CHECK(a.get(kept) == Eigen::Matrix2d::Constant(-7.0));
    CHECK(b.get(kept) == Eigen::Vector2d::Constant(-9.0));
  }
  const nldyn::DiscretizedModel<nldyn::RungeKutta4, Model> plant(Model(), 0.05);
  const auto reference = plant.step_and_jacobians(Model::State(0.3, 0.3), Model::Input(0.1));
  for (const int stepped : {0, 3, n - 2}) {
    CAPTURE(stepped);
    CHECK(status[static_cast<std::size_t>(stepped)] == LaneStatus::ok);
    for (int r = 0; r < 2; ++r) {
      CHECK(ulps(x(stepped, r), reference.x(r)) <= kStepJacobianUlpBound);
      for (int c = 0; c < 2; ++c) {
        CHECK(ulps(a.get(stepped)(r, c), reference.A(r, c)) <= kStepJacobianUlpBound);
      }
      CHECK(ulps(b.get(stepped)(r, 0), reference.B(r, 0)) <= kStepJacobianUlpBound);
    }
  }
}

TEST_CASE("batch step Jacobians: invalid dt, substeps and sizes throw std::invalid_argument",
          "[batch][jacobians]") {
  using Model = nldyn::Pendulum<double>;
  const BatchModel<Model> batch(std::vector<Model>(5, Model()));
  BatchStates<2> x(5);
  BatchStates<1> u(5);
  BatchMatrices<2, 2> a(5);
  BatchMatrices<2, 1> b(5);
  BatchMatrices<2, 2> a_short(4);
  BatchMatrices<2, 3> p_short(3);
  std::vector<LaneStatus> status;
  using RK4 = nldyn::tableaus::ClassicRungeKutta4;
  CHECK_THROWS_AS(nldyn::batch::step_and_jacobians<RK4>(batch, x, u, 0.0, a, b, status),
                  std::invalid_argument);
  CHECK_THROWS_AS(nldyn::batch::step_and_jacobians<RK4>(batch, x, u, std::nan(""), a, b, status),
                  std::invalid_argument);
  CHECK_THROWS_AS(nldyn::batch::step_and_jacobians<RK4>(batch, x, u, 0.1, a, b, status, nullptr, 0),
                  std::invalid_argument);
  CHECK_THROWS_WITH(nldyn::batch::step_and_jacobians<RK4>(batch, x, u, 0.1, a_short, b, status),
                    Catch::Contains("the number of A matrices = 4"));
  CHECK_THROWS_AS(nldyn::batch::step_and_jacobians<RK4>(batch, x, u, 0.1, a, b, p_short, status),
                  std::invalid_argument);
  // A refused call changes nothing, not even the empty status vector it would have resized.
  CHECK(status.empty());
}
