// SPDX-License-Identifier: MIT
// The batch layer and a model's domain: a softening-spring batch driven across |a y| = 1 stops
// each lane with LaneStatus::domain_left at the step where DiscretizedModel (and `integrate`
// with the same fixed step) stop with domain_left, keeping the last state inside; the spring
// with viscous friction has no transcendental function, so the lanes equal the scalar path bit
// for bit (as for the exact models of batch_test.cpp).

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <vector>

#include "nldyn/batch.hpp"
#include "nldyn/discrete/discretized_model.hpp"
#include "nldyn/integrators/integrate.hpp"
#include "nldyn/models/mass_spring.hpp"
#include "nldyn/models/spring_laws.hpp"
#include "nldyn/models/viscous_friction.hpp"
#include "nldyn/systems/closed_system.hpp"
#include "support/catch.hpp"

namespace {

using nldyn::batch::BatchMatrices;
using nldyn::batch::BatchModel;
using nldyn::batch::BatchStates;
using nldyn::batch::BatchStepper;
using nldyn::batch::LaneStatus;
using Model =
    nldyn::MassSpring<nldyn::SofteningSpring<double>, nldyn::LinearViscousFriction<double>>;
using State = Model::State;
using Input = Model::Input;
constexpr int W = nldyn::simd_width<double>;
constexpr int kSystems = 5 * W + 1;  // a partial last chunk
constexpr double kDt = 0.0625;       // a power of two: the time grid k dt is exact

// System i: a in [0.3, 0.75], pushed by u = 1.2 (above the spring's peak force (2/3) k /
// (sqrt(3) a) for a > 0.35, so y runs out of |a y| < 1 at a step that varies with i), except
// every fourth system, unforced and inside its domain for good.
Model model(int i) {
  const double a = 0.3 + 0.45 * static_cast<double>(i) / kSystems;
  return Model({1.0, 9.81}, nldyn::SofteningSpring<double>(1.0, a),
               nldyn::LinearViscousFriction<double>(0.05));
}
Input input(int i) { return Input(i % 4 == 3 ? 0.0 : 1.2); }
State start(int i) { return State(0.1 * static_cast<double>(i % 5), 0.0); }

std::vector<Model> all_models() {
  std::vector<Model> models;
  for (int i = 0; i < kSystems; ++i) models.push_back(model(i));
  return models;
}

// The kSystems systems at their start states, under their inputs.
struct Systems {
  BatchModel<Model> batch{all_models()};
  BatchStates<2> x{kSystems};
  BatchStates<1> u{kSystems};
  Systems() {
    for (int i = 0; i < kSystems; ++i) {
      x.set(i, start(i));
      u.set(i, input(i));
    }
  }
};

bool same_bits(const State& a, const State& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 2) == 0;
}

// The step (1, 2, ...) at which DiscretizedModel<Scalar> ends system i with domain_left within
// `steps`, 0 when it does not; `last` is the last state inside.
template <class Scalar>
int scalar_exit(int i, int steps, State& last) {
  const nldyn::DiscretizedModel<Scalar, Model> plant(model(i), kDt);
  last = start(i);
  for (int k = 1; k <= steps; ++k) {
    const auto step = plant.step(last, input(i));
    if (step.status == nldyn::IntegrationStatus::domain_left) return k;
    REQUIRE(step.status == nldyn::IntegrationStatus::success);
    last = step.x;
  }
  return 0;
}

template <class Method>
void check_step() {
  using Scalar = typename nldyn::batch::detail::TangentMethod<Method>::type;
  Systems systems;
  const BatchModel<Model>& batch = systems.batch;
  BatchStates<2>& x = systems.x;
  const BatchStates<1>& u = systems.u;
  constexpr int steps = 80;
  std::vector<LaneStatus> status;
  // Ten calls of eight steps: a lane that left is not stepped again.
  int failed = 0;
  for (int call = 0; call < 10; ++call) {
    failed += BatchStepper<Method>::step(batch, x, u, kDt, steps / 10, status);
  }
  int left = 0;
  for (int i = 0; i < kSystems; ++i) {
    CAPTURE(i);
    State last;
    const int exit = scalar_exit<Scalar>(i, steps, last);
    const LaneStatus s = status[static_cast<std::size_t>(i)];
    CHECK(s == (exit > 0 ? LaneStatus::domain_left : LaneStatus::ok));
    CHECK(same_bits(x.get(i), last));
    CHECK(model(i).in_domain(x.get(i)));
    left += exit > 0 ? 1 : 0;
    if (i % 4 == 3) CHECK(exit == 0);
    // integrate with the same fixed step: domain_left at the same step, the same last point.
    nldyn::IntegrateOptions<double> options;
    options.dt = kDt;
    const auto result = nldyn::integrate(Scalar{}, nldyn::with_input(model(i), input(i)), start(i),
                                         0.0, steps * kDt, options);
    if (exit > 0) {
      CHECK(result.status == nldyn::IntegrationStatus::domain_left);
      CHECK(result.t == (exit - 1) * kDt);
      CHECK(same_bits(result.x, last));
    } else {
      CHECK(result.ok());
      CHECK(same_bits(result.x, x.get(i)));
    }
  }
  CHECK(failed == left);
  CHECK(left >= kSystems / 2);  // most systems cross |a y| = 1 within the run
  // Reset to ok, a lane that left steps again from its last state inside (and leaves again).
  for (auto& s : status) s = LaneStatus::ok;
  const BatchStates<2> before = x;
  const int again = BatchStepper<Method>::step(batch, x, u, kDt, 1, status);
  int moved = 0;
  for (int i = 0; i < kSystems; ++i) {
    const bool out = status[static_cast<std::size_t>(i)] == LaneStatus::domain_left;
    moved += out ? 0 : 1;
    if (out) CHECK(same_bits(x.get(i), before.get(i)));
  }
  CHECK(again + moved == kSystems);
}

TEST_CASE("a softening-spring batch leaves its domain at the step the scalar path does",
          "[batch][domain]") {
  SECTION("Euler") { check_step<nldyn::tableaus::Euler>(); }
  SECTION("RK4") { check_step<nldyn::tableaus::ClassicRungeKutta4>(); }
  SECTION("semi-implicit Euler") { check_step<nldyn::SemiImplicitEuler>(); }
}

TEST_CASE("the same on a thread pool, bit for bit", "[batch][domain][threads]") {
  constexpr int n = 400;
  std::vector<Model> models;
  BatchStates<2> x(n);
  BatchStates<1> u(n);
  for (int i = 0; i < n; ++i) {
    models.push_back(model(i % kSystems));
    x.set(i, start(i));
    u.set(i, input(i));
  }
  const BatchModel<Model> batch(models);
  BatchStates<2> serial_x = x;
  std::vector<LaneStatus> serial_status;
  const int serial = BatchStepper<nldyn::tableaus::ClassicRungeKutta4>::step(
      batch, serial_x, u, kDt, 60, serial_status);
  CHECK(std::count(serial_status.begin(), serial_status.end(), LaneStatus::domain_left) > 0);
  nldyn::ThreadPool pool(3);
  std::vector<LaneStatus> status;
  CHECK(BatchStepper<nldyn::tableaus::ClassicRungeKutta4>::step(pool, batch, x, u, kDt, 60,
                                                                status) == serial);
  CHECK(status == serial_status);
  for (int i = 0; i < n; ++i) CHECK(same_bits(x.get(i), serial_x.get(i)));
}

template <class Method>
void check_jacobians(int substeps) {
  using Scalar = typename nldyn::batch::detail::TangentMethod<Method>::type;
  Systems systems;
  const BatchModel<Model>& batch = systems.batch;
  BatchStates<2>& x = systems.x;
  const BatchStates<1>& u = systems.u;
  BatchMatrices<2, 2> a(kSystems, -7.0);
  BatchMatrices<2, 1> b(kSystems, -9.0);
  BatchMatrices<2, Model::parameter_dim> p(kSystems, -5.0);
  std::vector<LaneStatus> status;
  int left = 0;
  for (int call = 0; call < 80; ++call) {
    const BatchStates<2> x0 = x;
    const auto a0 = a;
    const auto b0 = b;
    const auto p0 = p;
    const std::vector<LaneStatus> status0 =
        status.empty() ? std::vector<LaneStatus>(kSystems, LaneStatus::ok) : status;
    const int failed = nldyn::batch::step_and_jacobians<Method>(batch, x, u, kDt, a, b, p, status,
                                                                nullptr, substeps);
    int newly = 0;
    for (int i = 0; i < kSystems; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (status0[k] != LaneStatus::ok) {
        CHECK(status[k] == status0[k]);
        CHECK(same_bits(x.get(i), x0.get(i)));
        continue;
      }
      CAPTURE(i, call);
      const nldyn::DiscretizedModel<Scalar, Model> plant(model(i), kDt, substeps);
      const auto reference =
          plant.step_and_jacobians(x0.get(i), input(i), nldyn::parameter_jacobian);
      REQUIRE((reference.ok() || reference.status == nldyn::IntegrationStatus::domain_left));
      if (reference.ok()) {
        CHECK(status[k] == LaneStatus::ok);
        CHECK(same_bits(x.get(i), reference.x));
        CHECK((a.get(i) == reference.A && b.get(i) == reference.B && p.get(i) == reference.P));
      } else {
        ++newly;
        CHECK(status[k] == LaneStatus::domain_left);
        CHECK(same_bits(x.get(i), x0.get(i)));
        CHECK((a.get(i) == a0.get(i) && b.get(i) == b0.get(i) && p.get(i) == p0.get(i)));
      }
    }
    CHECK(failed == newly);
    left += newly;
  }
  CHECK(left >= kSystems / 2);
}

TEST_CASE("batch step Jacobians leave the domain where DiscretizedModel does",
          "[batch][jacobians][domain]") {
  for (const int substeps : {1, 3}) {
    CAPTURE(substeps);
    check_jacobians<nldyn::tableaus::ClassicRungeKutta4>(substeps);
    check_jacobians<nldyn::tableaus::Heun>(substeps);
    check_jacobians<nldyn::SemiImplicitEuler>(substeps);
  }
}

}  // namespace
