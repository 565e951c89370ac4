// SPDX-License-Identifier: MIT
// The batch layer against the scalar path: every lane of BatchStepper equals the scalar
// stepper of nldyn (ExplicitRungeKutta<Tableau>::advance, SemiImplicitEuler's kernel, and
// nldyn::integrate) on the same system, for every smooth model, any N, masks, per-lane
// parameters and the tail.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "nldyn/batch.hpp"
#include "nldyn/discrete/discretized_model.hpp"
#include "nldyn/integrators/integrate.hpp"
#include "nldyn/integrators/tableaus/fixed_step.hpp"
#include "nldyn/models/cart_pole.hpp"
#include "nldyn/models/cart_pole_reduced.hpp"
#include "nldyn/models/duffing.hpp"
#include "nldyn/models/mass_spring.hpp"
#include "nldyn/models/pendulum.hpp"
#include "nldyn/models/regularized_friction.hpp"
#include "nldyn/models/spring_laws.hpp"
#include "nldyn/models/stribeck_friction.hpp"
#include "nldyn/models/viscous_friction.hpp"
#include "support/batch_random_models.hpp"
#include "support/catch.hpp"

namespace {

using nldyn::batch::BatchModel;
using nldyn::batch::BatchStates;
using nldyn::batch::BatchStepper;
using nldyn::batch::LaneStatus;
using nldyn::test::Draw;
using nldyn::test::HardeningViscous;
using nldyn::test::kLaneUlpBound;
using nldyn::test::kOneStepUlpBound;
using nldyn::test::LinearStribeck;
using nldyn::test::scalar_steps;
using nldyn::test::SofteningRegularized;
using nldyn::test::ulps;
constexpr int W = nldyn::simd_width<double>;

// The packs' sin and cos against glibc's scalar ones, relative ulps of glibc's value: libmvec
// is documented within 4 ulp of the exact value and glibc's within 1; measured 3 on [-4, 4]
// and up to 4 (cos near 1e6) with libmvec, 1 and 2 with xsimd.
constexpr double kSinCosUlpBound = 5;

struct Comparison {
  double worst = 0;  // ulps()
};

// N random systems with random states and inputs: batch against scalar, lane by lane.
template <class Method, class Model>
Comparison compare(int n, int steps, double h, std::uint64_t seed) {
  Draw d{std::mt19937_64(seed)};
  std::vector<Model> models;
  for (int i = 0; i < n; ++i) models.push_back(random_model(d, static_cast<const Model*>(nullptr)));
  BatchModel<Model> batch(models);
  BatchStates<Model::state_dim> x(n);
  BatchStates<Model::input_dim> u(n);
  std::vector<typename Model::State> x0(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < Model::state_dim; ++c) x(i, c) = d.uniform(-1.5, 1.5);
    for (int c = 0; c < Model::input_dim; ++c) u(i, c) = d.uniform(-1, 1);
    x0[static_cast<std::size_t>(i)] = x.get(i);
  }
  std::vector<LaneStatus> status;
  const int failed = BatchStepper<Method>::step(batch, x, u, h, steps, status);
  REQUIRE(failed == 0);
  Comparison result;
  for (int i = 0; i < n; ++i) {
    REQUIRE(status[static_cast<std::size_t>(i)] == LaneStatus::ok);
    const auto reference = scalar_steps<Method>(
        models[static_cast<std::size_t>(i)], x0[static_cast<std::size_t>(i)], u.get(i), h, steps);
    for (int c = 0; c < Model::state_dim; ++c) {
      REQUIRE(std::isfinite(x(i, c)));
      result.worst = std::max(result.worst, ulps(x(i, c), reference(c)));
    }
  }
  return result;
}

template <class Model>
void check_model() {
  for (const int n : {1, std::max(W - 1, 1), W, 3 * W + 1, 1000}) {
    CAPTURE(n);
    CHECK(
        compare<nldyn::tableaus::Euler, Model>(n, 50, 0.01, 1u + static_cast<unsigned>(n)).worst <=
        kLaneUlpBound);
    CHECK(compare<nldyn::tableaus::ClassicRungeKutta4, Model>(n, 50, 0.01, 2u).worst <=
          kLaneUlpBound);
    CHECK(compare<nldyn::tableaus::Ralston3, Model>(n, 20, 0.01, 3u).worst <= kLaneUlpBound);
    CHECK(compare<nldyn::SemiImplicitEuler, Model>(n, 50, 0.01, 4u).worst <= kLaneUlpBound);
  }
}

}  // namespace

TEST_CASE("every lane equals the scalar stepper: pendulum") {
  check_model<nldyn::Pendulum<double>>();
}
TEST_CASE("every lane equals the scalar stepper: cart-pole") {
  check_model<nldyn::CartPole<double>>();
}
TEST_CASE("every lane equals the scalar stepper: reduced cart-pole") {
  check_model<nldyn::CartPoleReduced<double>>();
}
TEST_CASE("every lane equals the scalar stepper: Duffing") {
  check_model<nldyn::Duffing<double>>();
}
TEST_CASE("every lane equals the scalar stepper: mass-spring laws") {
  check_model<HardeningViscous>();
  check_model<SofteningRegularized>();
  check_model<LinearStribeck>();
}

TEST_CASE("worst lane-against-scalar distance (the basis of kLaneUlpBound)") {
  double worst = 0;
  for (std::uint64_t seed = 10; seed < 14; ++seed) {
    worst = std::max(worst, compare<nldyn::tableaus::ClassicRungeKutta4, nldyn::CartPole<double>>(
                                500, 50, 0.02, seed)
                                .worst);
    worst = std::max(worst, compare<nldyn::tableaus::ClassicRungeKutta4, nldyn::Pendulum<double>>(
                                500, 50, 0.05, seed)
                                .worst);
    worst =
        std::max(worst, compare<nldyn::tableaus::Euler, LinearStribeck>(500, 50, 0.01, seed).worst);
  }
  double worst_one_step = 0;
  for (std::uint64_t seed = 20; seed < 24; ++seed) {
    worst_one_step = std::max(
        worst_one_step,
        compare<nldyn::tableaus::ClassicRungeKutta4, nldyn::CartPole<double>>(1000, 1, 0.02, seed)
            .worst);
    worst_one_step = std::max(
        worst_one_step,
        compare<nldyn::tableaus::ClassicRungeKutta4, nldyn::Pendulum<double>>(1000, 1, 0.05, seed)
            .worst);
    worst_one_step = std::max(
        worst_one_step, compare<nldyn::tableaus::Euler, LinearStribeck>(1000, 1, 0.01, seed).worst);
    worst_one_step =
        std::max(worst_one_step,
                 compare<nldyn::tableaus::Euler, SofteningRegularized>(1000, 1, 0.01, seed).worst);
  }
  WARN("lane width " << W << ": worst distance " << worst << " ulps after 50 steps, "
                     << worst_one_step << " ulps after one step");
  CHECK(worst <= kLaneUlpBound);
  CHECK(worst_one_step <= kOneStepUlpBound);
}

TEST_CASE("one batch step equals nldyn::integrate's fixed step on each lane") {
  const int n = 3 * W + 1;
  Draw d{std::mt19937_64(7)};
  std::vector<nldyn::CartPole<double>> models;
  for (int i = 0; i < n; ++i)
    models.push_back(random_model(d, static_cast<const nldyn::CartPole<double>*>(nullptr)));
  BatchModel<nldyn::CartPole<double>> batch(models);
  BatchStates<4> x(n);
  BatchStates<1> u(n);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 4; ++c) x(i, c) = d.uniform(-1, 1);
  }
  const BatchStates<4> x0 = x;
  std::vector<LaneStatus> status;
  BatchStepper<nldyn::tableaus::ClassicRungeKutta4>::step(batch, x, u, 0.02, 1, status);
  for (int i = 0; i < n; ++i) {
    const auto& model = models[static_cast<std::size_t>(i)];
    auto system = [&](double /*t*/, const Eigen::Vector4d& y) {
      return model.f(y, Eigen::Matrix<double, 1, 1>::Zero());
    };
    nldyn::IntegrateOptions<double> options;
    options.dt = 0.02;
    const auto result =
        nldyn::integrate(nldyn::RungeKutta4{}, system, x0.get(i), 0.0, 0.02, options);
    REQUIRE(result.ok());
    for (int c = 0; c < 4; ++c) CHECK(ulps(x(i, c), result.x(c)) <= kLaneUlpBound);
  }
}

TEST_CASE("inactive systems and failed systems do not change; the tail is not touched") {
  const int n = 2 * W + 1;
  nldyn::Pendulum<double> pendulum;
  BatchModel<nldyn::Pendulum<double>> batch(pendulum, n);
  BatchStates<2> x(n, 0.5);
  BatchStates<1> u(n, 0.0);
  std::vector<unsigned char> active(static_cast<std::size_t>(n), 1);
  active[1] = 0;
  active[static_cast<std::size_t>(n - 1)] = 0;  // the tail's only system
  std::vector<LaneStatus> status;
  REQUIRE(BatchStepper<nldyn::tableaus::Euler>::step(batch, x, u, 0.1, 3, status, &active) == 0);
  const auto moved = scalar_steps<nldyn::tableaus::Euler>(
      pendulum, Eigen::Vector2d(0.5, 0.5), Eigen::Matrix<double, 1, 1>::Zero(), 0.1, 3);
  for (int i = 0; i < n; ++i) {
    const bool on = active[static_cast<std::size_t>(i)] != 0;
    for (int c = 0; c < 2; ++c) {
      if (on) CHECK(ulps(x(i, c), moved(c)) <= kOneStepUlpBound);  // sin's ulps, carried on
      if (!on) CHECK(x(i, c) == 0.5);
    }
  }
  // A system whose input is infinite fails on its first step: reported, state kept.
  u(2, 0) = std::numeric_limits<double>::infinity();
  const BatchStates<2> before = x;
  REQUIRE(BatchStepper<nldyn::tableaus::Euler>::step(batch, x, u, 0.1, 2, status, &active) == 1);
  CHECK(status[2] == LaneStatus::non_finite);
  CHECK(x(2, 0) == before(2, 0));
  CHECK(x(2, 1) == before(2, 1));
  for (int i = 0; i < n; ++i) {
    if (i != 2) CHECK(status[static_cast<std::size_t>(i)] == LaneStatus::ok);
  }
  // A failed system stays put on later calls.
  u(2, 0) = 0;
  REQUIRE(BatchStepper<nldyn::tableaus::Euler>::step(batch, x, u, 0.1, 1, status, &active) == 0);
  CHECK(x(2, 1) == before(2, 1));
}

TEST_CASE("a step that overflows mid-run keeps the last finite state of that lane only") {
  // x' = y, y' = -a sin x + c u with u = 1e307 and h = 10: y overflows on the second step.
  const int n = W + 1;
  std::vector<nldyn::Pendulum<double>> models(static_cast<std::size_t>(n));
  BatchModel<nldyn::Pendulum<double>> batch(models);
  BatchStates<2> x(n, 0.0);
  BatchStates<1> u(n, 0.0);
  u(0, 0) = 1e307;
  std::vector<LaneStatus> status;
  CHECK(BatchStepper<nldyn::tableaus::Euler>::step(batch, x, u, 10.0, 5, status) == 1);
  CHECK(status[0] == LaneStatus::non_finite);
  const auto first = scalar_steps<nldyn::tableaus::Euler>(
      models[0], Eigen::Vector2d::Zero(), Eigen::Matrix<double, 1, 1>(1e307), 10.0, 1);
  CHECK(x(0, 0) == first(0));
  CHECK(x(0, 1) == first(1));
  for (int i = 1; i < n; ++i) CHECK(status[static_cast<std::size_t>(i)] == LaneStatus::ok);
}

TEST_CASE("per-lane parameters: each lane follows its own system") {
  const int n = W + 1;
  std::vector<nldyn::Pendulum<double>> models;
  for (int i = 0; i < n; ++i) {
    models.emplace_back(nldyn::PendulumParameters<double>{1.0 + i, 0.0, 1.0});
  }
  BatchModel<nldyn::Pendulum<double>> batch(models);
  BatchStates<2> x(n, 0.3);
  BatchStates<1> u(n, 0.0);
  std::vector<LaneStatus> status;
  BatchStepper<nldyn::tableaus::Euler>::step(batch, x, u, 0.1, 1, status);
  // One Euler step: theta' = 0.3 + 0.1 (-a sin 0.3), a = 1 + i.
  for (int i = 0; i < n; ++i) {
    CHECK(std::abs(x(i, 1) - (0.3 - 0.1 * (1.0 + i) * std::sin(0.3))) <= 4e-16);
    CHECK(std::abs(x(i, 0) - (0.3 + 0.1 * 0.3)) <= 1e-16);  // one rounding (FMA) or two
  }
}

TEST_CASE("invalid sizes, steps and dt throw std::invalid_argument naming them") {
  nldyn::Pendulum<double> pendulum;
  CHECK_THROWS_WITH(BatchStates<2>(0), Catch::Contains("number of systems N = 0"));
  CHECK_THROWS_AS(BatchModel<nldyn::Pendulum<double>>(pendulum, 0), std::invalid_argument);
  CHECK_THROWS_AS(BatchModel<nldyn::Pendulum<double>>(std::vector<nldyn::Pendulum<double>>{}),
                  std::invalid_argument);
  BatchModel<nldyn::Pendulum<double>> batch(pendulum, 5);
  BatchStates<2> x(5);
  BatchStates<1> u(5);
  std::vector<LaneStatus> status;
  using Step = BatchStepper<nldyn::tableaus::Euler>;
  CHECK_THROWS_WITH(Step::step(batch, x, u, 0.0, 1, status), Catch::Contains("dt = 0"));
  CHECK_THROWS_WITH(Step::step(batch, x, u, std::nan(""), 1, status), Catch::Contains("dt = nan"));
  CHECK_THROWS_WITH(Step::step(batch, x, u, 0.1, 0, status), Catch::Contains("steps = 0"));
  BatchStates<2> x4(4);
  CHECK_THROWS_WITH(Step::step(batch, x4, u, 0.1, 1, status),
                    Catch::Contains("number of states = 4"));
  std::vector<unsigned char> active(3, 1);
  CHECK_THROWS_WITH(Step::step(batch, x, u, 0.1, 1, status, &active),
                    Catch::Contains("number of active flags = 3"));
  // A refused call changes nothing, not even the empty status vector it would have resized.
  CHECK(status.empty());
  // A pack model validates every lane: the message lists the lanes.
  using Pack = nldyn::SimdScalar<double>;
  CHECK_THROWS_WITH(
      nldyn::Pendulum<Pack>(nldyn::PendulumParameters<Pack>{Pack(-1.0), Pack(0.0), Pack(1.0)}),
      Catch::Contains("a (gravity coefficient) = (-1"));
}

TEST_CASE("README: batches and RL environments") {
  std::vector<nldyn::CartPole<>> systems(10);  // any N, parameters per system
  nldyn::batch::BatchModel<nldyn::CartPole<>> model(systems);
  nldyn::batch::BatchStates<4> x(model.size());
  nldyn::batch::BatchStates<1> u(model.size());
  for (int i = 0; i < model.size(); ++i) x(i, 0) = 0.01 * i;
  std::vector<nldyn::batch::LaneStatus> status;
  auto x_threaded = x;
  nldyn::batch::BatchStepper<nldyn::tableaus::ClassicRungeKutta4>::step(model, x, u, 0.02, 100,
                                                                        status);
  nldyn::ThreadPool pool(2);
  std::vector<nldyn::batch::LaneStatus> status_threaded;
  nldyn::batch::BatchStepper<nldyn::tableaus::ClassicRungeKutta4>::step(pool, model, x_threaded, u,
                                                                        0.02, 100, status_threaded);
  CHECK(status_threaded == status);
  for (int c = 0; c < 4; ++c) {
    for (int i = 0; i < model.size(); ++i) CHECK(x_threaded(i, c) == x(i, c));
  }
  for (int i = 0; i < model.size(); ++i)
    CHECK(status[static_cast<std::size_t>(i)] == LaneStatus::ok);
  // The upright pole falls away from 0 (i > 0) or stays (i = 0, the equilibrium).
  CHECK(x(0, 0) == 0.0);
  CHECK(std::abs(x(5, 0)) > 0.05);
  nldyn::batch::BatchMatrices<4, 4> A(model.size());
  nldyn::batch::BatchMatrices<4, 1> B(model.size());
  const auto x_before = x.get(5);
  nldyn::batch::step_and_jacobians<nldyn::tableaus::ClassicRungeKutta4>(model, x, u, 0.02, A, B,
                                                                        status);
  // Each system's A is that of its own discretised model.
  const nldyn::DiscretizedModel<nldyn::RungeKutta4, nldyn::CartPole<>> plant(systems[5], 0.02);
  CHECK((A.get(5) - plant.step_and_jacobians(x_before, u.get(5)).A).norm() < 1e-12);
}

TEST_CASE("select and all_lanes: identity on bool, lane-wise on packs") {
  CHECK(nldyn::select(true, 1.0, 2.0) == 1.0);
  CHECK(nldyn::select(false, 1.0, 2.0) == 2.0);
  CHECK(nldyn::all_lanes(true));
  CHECK_FALSE(nldyn::all_lanes(false));
  using Pack = nldyn::SimdScalar<double>;
  using Lanes = nldyn::LaneTraits<Pack>;
  alignas(64) double v[Pack::size];
  for (std::size_t i = 0; i < Pack::size; ++i) v[i] = static_cast<double>(i);
  const Pack p = Pack::load_aligned(v);
  const Pack picked = nldyn::select(p > Pack(0.5), Pack(10.0), p);
  CHECK(Lanes::lane(picked, 0) == 0.0);
  for (int i = 1; i < Lanes::size; ++i) CHECK(Lanes::lane(picked, i) == 10.0);
  CHECK(nldyn::all_lanes(p >= Pack(0.0)));
  CHECK_FALSE(nldyn::all_lanes(p > Pack(0.0)));
  CHECK(nldyn::is_finite(p));
  v[Pack::size - 1] = std::numeric_limits<double>::infinity();
  CHECK_FALSE(nldyn::is_finite(Pack::load_aligned(v)));
}

namespace {

// |a - b| in units of the spacing of doubles at b (relative ulps, also for b near 0).
double relative_ulps(double a, double b) {
  const double spacing =
      std::nextafter(std::abs(b), std::numeric_limits<double>::infinity()) - std::abs(b);
  return std::abs(a - b) / spacing;
}

struct SinCosDistance {
  double sin = 0;  // relative_ulps() against glibc's scalar sin
  double cos = 0;
};

// The packs' sin and cos, as the models reach them (nldyn::sin_cos and unqualified sin/cos
// found by argument-dependent lookup), against glibc's scalar sin and cos of each lane.
SinCosDistance pack_sin_cos_against_glibc(const std::vector<double>& angles) {
  using Pack = nldyn::SimdScalar<double>;
  using Lanes = nldyn::LaneTraits<Pack>;
  SinCosDistance worst;
  for (std::size_t i = 0; i + Pack::size <= angles.size(); i += Pack::size) {
    const Pack x = Pack::load_unaligned(&angles[i]);
    const auto pair = nldyn::sin_cos(x);
    using std::cos;
    using std::sin;
    const Pack s = sin(x), c = cos(x);
    for (int lane = 0; lane < Lanes::size; ++lane) {
      const double angle = angles[i + static_cast<std::size_t>(lane)];
      REQUIRE(Lanes::lane(pair.sin, lane) == Lanes::lane(s, lane));
      REQUIRE(Lanes::lane(pair.cos, lane) == Lanes::lane(c, lane));
      worst.sin = std::max(worst.sin, relative_ulps(Lanes::lane(s, lane), std::sin(angle)));
      worst.cos = std::max(worst.cos, relative_ulps(Lanes::lane(c, lane), std::cos(angle)));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("the packs' sin and cos against glibc's: small and large angles, non-finite ones") {
  std::vector<double> small;
  for (int k = -400000; k <= 400000; ++k) small.push_back(k * 1e-5);  // [-4, 4]
  const SinCosDistance on_small = pack_sin_cos_against_glibc(small);
  WARN("lane width " << W << ", angles in [-4, 4]: sin " << on_small.sin << " ulps, cos "
                     << on_small.cos << " ulps from glibc's");
  CHECK(on_small.sin <= kSinCosUlpBound);
  CHECK(on_small.cos <= kSinCosUlpBound);
  for (const double magnitude : {1e3, 1e6, 1e15}) {
    Draw d{std::mt19937_64(static_cast<std::uint64_t>(magnitude))};
    std::vector<double> large;
    for (int k = 0; k < 100000; ++k) large.push_back(d.uniform(-10, 10) * magnitude);
    const SinCosDistance on_large = pack_sin_cos_against_glibc(large);
    WARN("lane width " << W << ", angles up to 10 x " << magnitude << ": sin " << on_large.sin
                       << " ulps, cos " << on_large.cos << " ulps from glibc's");
    CHECK(on_large.sin <= kSinCosUlpBound);
    CHECK(on_large.cos <= kSinCosUlpBound);
  }
  // Non-finite angles give NaN in every lane (the stepper's failure detection relies on it).
  using Pack = nldyn::SimdScalar<double>;
  using Lanes = nldyn::LaneTraits<Pack>;
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    CAPTURE(bad);
    const auto pair = nldyn::sin_cos(Pack(bad));
    for (int lane = 0; lane < Lanes::size; ++lane) {
      CHECK(std::isnan(Lanes::lane(pair.sin, lane)));
      CHECK(std::isnan(Lanes::lane(pair.cos, lane)));
    }
  }
}

TEST_CASE("the packs' exp and tanh of huge and non-finite arguments (pack_exp.hpp)") {
  // xsimd's own exp converts these arguments' multiple of log 2 to an integer, undefined
  // behaviour that the asan preset's UBSan reports; nldyn's overload gives the limits itself.
  using Pack = nldyn::SimdScalar<double>;
  using Lanes = nldyn::LaneTraits<Pack>;
  const double inf = std::numeric_limits<double>::infinity();
  for (const double x : {1e300, -1e300, 7e18, -7e18, inf, -inf, 746.5, -746.5, 700.0, -700.0}) {
    CAPTURE(x);
    using std::exp;
    using std::tanh;
    const Pack e = exp(Pack(x));
    const Pack t = tanh(Pack(x));
    const double reference = std::exp(x);
    for (int lane = 0; lane < Lanes::size; ++lane) {
      if (std::isfinite(reference) && reference > 0) {
        CHECK(ulps(Lanes::lane(e, lane), reference) <= kOneStepUlpBound);
      } else {
        CHECK(Lanes::lane(e, lane) == reference);  // 0 or inf
      }
      CHECK(Lanes::lane(t, lane) == std::tanh(x));
    }
  }
  const Pack e = exp(Pack(std::numeric_limits<double>::quiet_NaN()));
  const Pack t = tanh(Pack(std::numeric_limits<double>::quiet_NaN()));
  for (int lane = 0; lane < Lanes::size; ++lane) {
    CHECK(std::isnan(Lanes::lane(e, lane)));
    CHECK(std::isnan(Lanes::lane(t, lane)));
  }
}
