// SPDX-License-Identifier: MIT
#include <nldyn/core/signals.hpp>
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/switched_integration.hpp>
#include <nldyn/models/mass_spring.hpp>
#include <nldyn/systems/closed_system.hpp>

#include <cmath>
#include <utility>
#include <vector>

#include "support/catch.hpp"

namespace {

using Friction = nldyn::StaticCoulombViscousFriction<>;
using Model = nldyn::MassSpring<nldyn::LinearSpring<>, Friction>;
using State = Model::State;
using Mode = nldyn::FrictionMode;
constexpr double kPi = 3.141592653589793;
constexpr double kG = 9.81;

// Khalil (A.6) with m = k = 1, no viscous friction: mu_k = 0.1, mu_s as given.
Model coulomb_model(double mu_s, double mu_k = 0.1, double c = 0.0) {
  return Model(nldyn::MassSpringParameters<double>{1.0, kG}, nldyn::LinearSpring<>(1.0),
               Friction(mu_s, mu_k, c));
}

nldyn::IntegrateOptions<double> tight() {
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-12;
  options.atol = 1e-12;
  return options;
}

// Turning points of Coulomb free vibration (MODELS.md section 2): y_{n+1} = -y_n + 2 d
// sign(y_n), d = mu_k m g / k, every pi sqrt(m/k), until |k y_n| <= mu_s m g.
std::vector<double> turning_points(double y0, double mu_k, double mu_s) {
  const double d = mu_k * kG;
  std::vector<double> points{y0};
  while (std::abs(points.back()) > mu_s * kG) {
    const double y = points.back();
    points.push_back(-y + 2 * d * (y > 0 ? 1.0 : -1.0));
  }
  return points;
}

}  // namespace

TEMPLATE_TEST_CASE("Stick-slip: Coulomb free vibration turns and sticks at the closed-form points",
                   "[integrators][switched][stick_slip]", nldyn::DormandPrince54, nldyn::Rodas4) {
  INFO(TestType::name);
  const double mu_k = 0.1;
  const double mu_s = 0.15;
  const auto model = coulomb_model(mu_s, mu_k);
  for (double y0 : {5.5, -4.0, 3.0, 7.77}) {
    INFO("y0 = " << y0);
    const auto expected = turning_points(y0, mu_k, mu_s);
    const double t_end = kPi * static_cast<double>(expected.size()) + 5.0;
    auto options = tight();
    options.record_steps = true;
    const auto result = nldyn::integrate_switched(TestType{}, nldyn::unforced(model),
                                                  State(y0, 0.0), 0.0, t_end, options);
    REQUIRE(result.ok());
    // One switch per turning point after the start: slips end there; the last one sticks.
    REQUIRE(result.switches.size() == expected.size() - 1);
    for (std::size_t n = 1; n < expected.size(); ++n) {
      const auto& change = result.switches[n - 1];
      CHECK_THAT(change.x(0), WithinAbs(expected[n], 1e-9));
      CHECK_THAT(change.t, WithinAbs(kPi * static_cast<double>(n), 1e-9));
      CHECK(change.x(1) == 0.0);
      const bool sticks = n + 1 == expected.size();
      CHECK((change.to == Mode::stuck) == sticks);
    }
    // Stuck for good: exactly still from the last switch on.
    CHECK(result.mode == Mode::stuck);
    CHECK(result.x == result.switches.back().x);
    for (std::size_t i = 0; i < result.trajectory.size(); ++i) {
      if (result.trajectory.times[i] > result.switches.back().t) {
        CHECK(result.trajectory.states[i] == result.switches.back().x);
      }
    }
  }
}

TEST_CASE("Stick-slip: a last swing may end on the side it started",
          "[integrators][switched][stick_slip]") {
  // From 5.5 with mu_k = 0.1: 5.5, -3.538, 1.576, 0.386 - the last swing starts and ends at
  // positive y, because the amplitude about +d = 0.981 is only 0.595.
  const auto expected = turning_points(5.5, 0.1, 0.15);
  REQUIRE(expected.size() == 4);
  CHECK_THAT(expected[3], WithinAbs(0.386, 1e-12));
  const auto result =
      nldyn::integrate_switched(nldyn::DormandPrince54{}, nldyn::unforced(coulomb_model(0.15)),
                                State(5.5, 0.0), 0.0, 20.0, tight());
  REQUIRE(result.switches.size() == 3);
  CHECK_THAT(result.switches[1].x(0), WithinAbs(1.576, 1e-9));
  CHECK_THAT(result.switches[2].x(0), WithinAbs(0.386, 1e-9));
  CHECK(result.switches[2].from == Mode::slipping_backward);
  CHECK(result.switches[2].to == Mode::stuck);
}

TEST_CASE("Stick-slip: a force below the static limit never moves a stuck mass; above it does",
          "[integrators][switched][stick_slip]") {
  const double mu_s = 0.3;
  const auto model = coulomb_model(mu_s, 0.2);
  const double limit = mu_s * kG;  // mu_s m g with m = 1
  const State rest(0.0, 0.0);
  const auto held = nldyn::integrate_switched(
      nldyn::DormandPrince54{}, nldyn::with_input(model, 0.99 * limit), rest, 0.0, 100.0, tight());
  REQUIRE(held.ok());
  CHECK(held.switches.empty());
  CHECK(held.mode == Mode::stuck);
  CHECK(held.x == rest);
  for (double sign : {1.0, -1.0}) {
    const auto moved = nldyn::integrate_switched(nldyn::DormandPrince54{},
                                                 nldyn::with_input(model, sign * 1.01 * limit),
                                                 rest, 0.0, 0.5, tight());
    REQUIRE(moved.ok());
    CHECK(moved.mode == (sign > 0 ? Mode::slipping_forward : Mode::slipping_backward));
    CHECK(moved.x(0) * sign > 0);
    CHECK(moved.x(1) * sign > 0);
  }
}

TEST_CASE("Stick-slip: evaluations do not grow while stuck (no chatter)",
          "[integrators][switched][stick_slip]") {
  const auto system = nldyn::unforced(coulomb_model(0.15));
  const auto short_run = nldyn::integrate_switched(nldyn::DormandPrince54{}, system,
                                                   State(5.5, 0.0), 0.0, 20.0, tight());
  const auto long_run = nldyn::integrate_switched(nldyn::DormandPrince54{}, system, State(5.5, 0.0),
                                                  0.0, 20000.0, tight());
  REQUIRE(short_run.mode == Mode::stuck);
  REQUIRE(long_run.mode == Mode::stuck);
  // Stuck from t = 3 pi on, f = 0: steps grow tenfold each, so 1000x longer sticking costs
  // about log10(1000) = 3 more steps of 6 evaluations.
  CHECK(long_run.statistics.rhs_evaluations - short_run.statistics.rhs_evaluations <= 6 * 6);
  CHECK(long_run.x == short_run.x);
}

TEST_CASE("Stick-slip: a sinusoidal force drives a stick-slip cycle",
          "[integrators][switched][stick_slip]") {
  // u = 4 cos(0.5 t) against mu_s m g = 2.943 and mu_k m g = 1.962: the mass sticks near
  // the force's zeros and slips when |u - k y| exceeds the static limit.
  const auto model = coulomb_model(0.3, 0.2, 0.1);
  auto options = tight();
  options.record_steps = true;
  const auto result = nldyn::integrate_switched(
      nldyn::DormandPrince54{}, nldyn::with_signal(model, nldyn::CosineSignal<>{4.0, 0.5}),
      State(0.0, 0.0), 0.0, 60.0, options);
  REQUIRE(result.ok());
  int sticks = 0;
  int breakaways = 0;
  for (const auto& change : result.switches) {
    if (change.to == Mode::stuck) ++sticks;
    if (change.from == Mode::stuck) {
      ++breakaways;
      // Breakaway exactly where the net force reaches the static limit.
      const double u = 4.0 * std::cos(0.5 * change.t);
      CHECK_THAT(std::abs(u - change.x(0)), WithinAbs(0.3 * kG, 1e-9));
    }
  }
  CHECK(sticks >= 8);  // two stick phases per forcing period of 4 pi over 60 s
  CHECK(breakaways >= 8);
  // While stuck, the velocity is exactly zero.
  for (std::size_t i = 0; i < result.trajectory.size(); ++i) {
    if (result.modes[i] == Mode::stuck) CHECK(result.trajectory.states[i](1) == 0.0);
  }
}

TEST_CASE("Stick-slip: no breakaway is missed, whichever side of the zero the event lands",
          "[integrators][switched][stick_slip]") {
  // The stuck guard's zero is located to rounding, so the margin there is +-1 ulp-ish and
  // mode_at alone may answer "stuck" again; the guard, then starting at zero and falling,
  // would never fire, and the mass would stay stuck for a whole forcing period. Many
  // tolerances and amplitudes put the located zero on both sides.
  const auto model = coulomb_model(0.3, 0.2, 0.1);
  const double static_limit = 0.3 * kG;
  int runs = 0;
  for (const double amplitude : {3.5, 4.0, 5.0}) {
    for (const double tolerance : {1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12}) {
      nldyn::IntegrateOptions<double> options;
      options.rtol = tolerance;
      options.atol = tolerance;
      options.record_steps = true;
      const nldyn::CosineSignal<> force{amplitude, 0.5};
      const auto result =
          nldyn::integrate_switched(nldyn::DormandPrince54{}, nldyn::with_signal(model, force),
                                    State(0.0, 0.0), 0.0, 100.0, options);
      REQUIRE(result.ok());
      ++runs;
      INFO("amplitude " << amplitude << ", tolerance " << tolerance);
      for (const auto& change : result.switches) {
        // A stuck phase ends only by breaking away.
        if (change.from == Mode::stuck) CHECK(change.to != Mode::stuck);
      }
      for (std::size_t i = 0; i < result.trajectory.size(); ++i) {
        if (result.modes[i] != Mode::stuck) continue;
        const double t = result.trajectory.times[i];
        const double net = force(t) - result.trajectory.states[i](0);
        INFO("stuck at t = " << t);
        CHECK(std::abs(net) <= static_limit + 1e-9);
      }
    }
  }
  CHECK(runs == 21);
}

TEST_CASE("Stick-slip: Rodas4 runs every mode on the model's analytic Jacobians",
          "[integrators][switched][stick_slip]") {
  const auto model = coulomb_model(0.15);
  const auto result = nldyn::integrate_switched(nldyn::Rodas4{}, nldyn::unforced(model),
                                                State(5.5, 0.0), 0.0, 20.0, tight());
  REQUIRE(result.ok());
  REQUIRE(result.switches.size() == 3);
  const auto& stats = result.statistics;
  CHECK(stats.finite_difference_jacobians == 0);
  // One Jacobian at each piece's start and at each accepted step's end (the end check), and
  // one LU per attempt, summed over the four pieces.
  CHECK(stats.jacobian_evaluations == stats.accepted_steps + 4);
  CHECK(stats.lu_factorizations == stats.accepted_steps + stats.rejected_steps);
  // Rodas4: six stages, F at each step's start and five more per attempt, plus F at the
  // switch points (one per piece start).
  CHECK(stats.rhs_evaluations <= 6 * (stats.accepted_steps + stats.rejected_steps) + 8);
}

TEST_CASE("Stick-slip: user events and an observer run across the switches",
          "[integrators][switched][stick_slip]") {
  // The mass crosses y = 0 on its first two swings (5.5 -> -3.538 -> 1.576 -> 0.386). Slipping
  // backward, friction pushes forward: y = d + (5.5 - d) cos t, d = mu_k g / k; slipping
  // forward from the turning point y1 at t = pi: y = -d + (y1 + d) cos(t - pi).
  const double d = 0.1 * 9.81;
  const auto turns = turning_points(5.5, 0.1, 0.15);
  const double first = std::acos(-d / (5.5 - d));
  const double second = kPi + std::acos(d / (turns[1] + d));
  auto crossing = nldyn::record_event([](double, const State& x) { return x(0); });
  std::vector<double> seen;
  auto observer = [&](double t, const State&) { seen.push_back(t); };
  const auto result = nldyn::integrate_switched(
      nldyn::DormandPrince54{}, nldyn::unforced(coulomb_model(0.15)), State(5.5, 0.0), 0.0, 20.0,
      tight(), observer, nldyn::events(crossing));
  REQUIRE(result.ok());
  REQUIRE(result.switches.size() == 3);
  // The guard's zeros are switches, not user events: only the two crossings are listed.
  REQUIRE(result.events.size() == 2);
  CHECK(result.events[0].index == 0);
  CHECK_THAT(result.events[0].t, WithinAbs(first, 1e-8));
  CHECK_THAT(result.events[1].t, WithinAbs(second, 1e-8));
  // The observer sees time move forward, each switch point once.
  for (std::size_t i = 1; i < seen.size(); ++i) CHECK(seen[i] > seen[i - 1]);
  CHECK(seen.front() == 0.0);
  CHECK(seen.back() == 20.0);

  // A terminal user event ends the hybrid run where it occurs.
  auto stop_at_crossing = nldyn::terminal_event([](double, const State& x) { return x(0); });
  const auto stopped = nldyn::integrate_switched(
      nldyn::DormandPrince54{}, nldyn::unforced(coulomb_model(0.15)), State(5.5, 0.0), 0.0, 20.0,
      tight(), nldyn::events(stop_at_crossing));
  CHECK(stopped.status == nldyn::IntegrationStatus::stopped_by_event);
  CHECK_THAT(stopped.t, WithinAbs(first, 1e-8));
  CHECK(stopped.switches.empty());

  // Counted across pieces: a terminal event at its second occurrence stops after the switch.
  auto second_crossing = nldyn::terminal_event([](double, const State& x) { return x(0); },
                                               nldyn::EventDirection::both, 2);
  const auto twice = nldyn::integrate_switched(
      nldyn::DormandPrince54{}, nldyn::unforced(coulomb_model(0.15)), State(5.5, 0.0), 0.0, 20.0,
      tight(), nldyn::events(second_crossing));
  CHECK(twice.status == nldyn::IntegrationStatus::stopped_by_event);
  CHECK_THAT(twice.t, WithinAbs(second, 1e-8));
  CHECK(twice.switches.size() == 1);
}

namespace {
// A switched model with only the members the contract asks for: the mass-spring's modes,
// forwarded, without f_and_jacobians(x, u, mode) or switching_function.
class MinimalSwitched : public nldyn::ModelTypes<double, 2, 1> {
 public:
  using Mode = nldyn::FrictionMode;
  explicit MinimalSwitched(Model model) : model_(std::move(model)) {}
  State f(const State& x, const Input& u) const { return model_.f(x, u); }
  StateJacobian jacobian_x(const State& x, const Input& u) const { return model_.jacobian_x(x, u); }
  InputJacobian jacobian_u(const State& x, const Input& u) const { return model_.jacobian_u(x, u); }
  Evaluation f_and_jacobians(const State& x, const Input& u) const {
    return model_.f_and_jacobians(x, u);
  }
  State f(const State& x, const Input& u, Mode m) const { return model_.f(x, u, m); }
  StateJacobian jacobian_x(const State& x, const Input& u, Mode m) const {
    return model_.jacobian_x(x, u, m);
  }
  InputJacobian jacobian_u(const State& x, const Input& u, Mode m) const {
    return model_.jacobian_u(x, u, m);
  }
  Mode mode_at(const State& x, const Input& u) const { return model_.mode_at(x, u); }
  double mode_guard(const State& x, const Input& u, Mode m) const {
    return model_.mode_guard(x, u, m);
  }
  Mode breakaway_mode(const State& x, const Input& u) const { return model_.breakaway_mode(x, u); }

 private:
  Model model_;
};
}  // namespace

TEST_CASE("Stick-slip: a switched model needs only what integrate_switched uses",
          "[integrators][switched][stick_slip]") {
  STATIC_REQUIRE(nldyn::is_switched_model_v<MinimalSwitched>);
  const MinimalSwitched minimal(coulomb_model(0.15));
  const auto expected = turning_points(5.5, 0.1, 0.15);
  const auto result = nldyn::integrate_switched(nldyn::Rodas4{}, nldyn::unforced(minimal),
                                                State(5.5, 0.0), 0.0, 20.0, tight());
  REQUIRE(result.ok());
  REQUIRE(result.switches.size() == expected.size() - 1);
  for (std::size_t n = 1; n < expected.size(); ++n) {
    CHECK_THAT(result.switches[n - 1].x(0), WithinAbs(expected[n], 1e-9));
  }
  CHECK(result.statistics.finite_difference_jacobians == 0);
}
