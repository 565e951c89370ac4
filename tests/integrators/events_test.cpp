// SPDX-License-Identifier: MIT
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/output/events.hpp>
#include <nldyn/models/pendulum.hpp>
#include <nldyn/systems/closed_system.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "support/catch.hpp"
#include "support/reference_systems.hpp"

namespace {

using Vector2 = Eigen::Vector2d;
using Vector1 = Eigen::Matrix<double, 1, 1>;
constexpr double kPi = 3.141592653589793;

nldyn::IntegrateOptions<double> tolerance(double tol) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = tol;
  options.atol = tol;
  return options;
}

auto angle = [](double, const Vector2& x) { return x(0); };

}  // namespace

TEMPLATE_TEST_CASE("Events: the pendulum's quarter period matches K(k)", "[integrators][events]",
                   nldyn::DormandPrince853, nldyn::Verner76, nldyn::Verner98) {
  // The zero is located on each method's own interpolant (orders 7 and 8).
  const auto system = nldyn::unforced(nldyn::Pendulum<>{});
  for (double theta0 : {0.2, 1.0, 2.0, 2.8, 3.1}) {
    INFO(TestType::name << ", theta0 = " << theta0);
    const auto result = nldyn::integrate(
        TestType{}, system, Vector2(theta0, 0.0), 0.0, 100.0, tolerance(1e-12),
        nldyn::events(nldyn::terminal_event(angle, nldyn::EventDirection::falling)));
    REQUIRE(result.status == nldyn::IntegrationStatus::stopped_by_event);
    REQUIRE(result.events.size() == 1);
    const double quarter = std::comp_ellint_1(std::sin(theta0 / 2));  // 4K(k) / 4
    CHECK_THAT(result.events[0].t, WithinRel(quarter, 1e-10));
    CHECK(result.t == result.events[0].t);
    CHECK(std::abs(result.x(0)) <= 1e-12);  // located on theta = 0
    CHECK_FALSE(result.events[0].rising);
  }
}

TEMPLATE_TEST_CASE("Events: a right-hand side that breaks down leaves no NaN event",
                   "[integrators][events]", nldyn::DormandPrince853, nldyn::Verner76,
                   nldyn::Verner98) {
  // The root search needs the stages only the interpolant uses. Where F breaks down at one of
  // them, the search runs on cubic Hermite interpolation between the step's ends.
  using Breaking = nldyn::test::BreakingDown<nldyn::test::FrictionlessPendulum>;
  const nldyn::test::FrictionlessPendulum pendulum{2.5};
  const double quarter = std::comp_ellint_1(std::sin(2.5 / 2));  // zeros at (2n + 1) K(k)
  long clean_calls = 0;
  const auto clean = nldyn::integrate(
      TestType{}, Breaking{pendulum, std::numeric_limits<long>::max(), &clean_calls},
      pendulum.initial(), 0.0, 12.0, tolerance(1e-10), nldyn::events(nldyn::record_event(angle)));
  REQUIRE(clean.ok());
  REQUIRE(clean.events.size() == 2);
  for (long m = 1; m <= clean_calls; ++m) {
    INFO(TestType::name << ", F breaks down at call " << m);
    long calls = 0;
    const auto r =
        nldyn::integrate(TestType{}, Breaking{pendulum, m, &calls}, pendulum.initial(), 0.0, 12.0,
                         tolerance(1e-10), nldyn::events(nldyn::record_event(angle)));
    REQUIRE(r.status == nldyn::IntegrationStatus::non_finite_state);
    for (std::size_t i = 0; i < r.events.size(); ++i) {
      REQUIRE(r.events[i].x.allFinite());
      CHECK(r.events[i].t <= r.t);
      CHECK_THAT(r.events[i].t, WithinAbs((2.0 * static_cast<double>(i) + 1.0) * quarter, 1e-3));
      CHECK(std::abs(r.events[i].x(0)) <= 1e-3);
    }
  }
}

TEMPLATE_TEST_CASE(
    "Events: implicit, structure-preserving and Rosenbrock methods locate the "
    "quarter period",
    "[integrators][events]", nldyn::BackwardEuler, nldyn::ImplicitMidpoint, nldyn::Trapezoidal,
    nldyn::SemiImplicitEuler, nldyn::SymplecticEuler, nldyn::StormerVerlet, nldyn::Rodas4) {
  // The fixed-step methods locate theta = 0 on cubic Hermite interpolation; the event time
  // then carries the method's global error, of order p in dt: halving dt divides it by 2^p.
  // Rodas4 locates it on its own interpolant, within its tolerance.
  using Method = TestType;
  INFO(Method::name);
  const auto system = nldyn::unforced(nldyn::Pendulum<>{});
  const double theta0 = 2.0;
  const double quarter = std::comp_ellint_1(std::sin(theta0 / 2));
  auto event_time_error = [&](double dt) {
    auto options = tolerance(1e-11);
    options.dt = dt;
    const auto result = nldyn::integrate(
        Method{}, system, Vector2(theta0, 0.0), 0.0, 10.0, options,
        nldyn::events(nldyn::terminal_event(angle, nldyn::EventDirection::falling)));
    REQUIRE(result.status == nldyn::IntegrationStatus::stopped_by_event);
    REQUIRE(result.events.size() == 1);
    CHECK(result.t == result.events[0].t);
    CHECK(std::abs(result.x(0)) <= 1e-12);  // located on theta = 0 of the interpolant
    return std::abs(result.events[0].t - quarter);
  };
  if constexpr (nldyn::is_adaptive_v<Method>) {
    CHECK(event_time_error(0.0) <= 1e-8);
  } else {
    const double dt = 2e-3;
    const double coarse = event_time_error(dt);
    const double fine = event_time_error(dt / 2);
    INFO("errors " << coarse << ", " << fine);
    CHECK(coarse <= 2 * std::pow(dt, Method::order));
    CHECK_THAT(std::log2(coarse / fine), WithinAbs(Method::order, 0.2));
  }
}

TEST_CASE("Events: a linear oscillator crosses zero every pi", "[integrators][events]") {
  const nldyn::test::LinearOscillator oscillator{1.0};
  // x1 = cos t: zeros at pi/2 + n pi.
  for (const bool adaptive : {true, false}) {
    INFO((adaptive ? "Dormand-Prince 5(4)" : "RK4 with Hermite"));
    auto options = tolerance(1e-11);
    options.dt = adaptive ? 0.0 : 1e-3;
    const auto crossings = nldyn::events(nldyn::record_event(angle));
    const auto result = adaptive ? nldyn::integrate(nldyn::DormandPrince54{}, oscillator,
                                                    Vector2(1, 0), 0.0, 20.0, options, crossings)
                                 : nldyn::integrate(nldyn::RungeKutta4{}, oscillator, Vector2(1, 0),
                                                    0.0, 20.0, options, crossings);
    REQUIRE(result.status == nldyn::IntegrationStatus::success);
    REQUIRE(result.events.size() == 6);  // pi/2 + n pi < 20 for n = 0..5
    for (std::size_t n = 0; n < result.events.size(); ++n) {
      // DP5 at 1e-11 and RK4 at dt = 1e-3 (error ~ t dt^4 / 120) are accurate to ~1e-10.
      CHECK_THAT(result.events[n].t, WithinAbs(kPi / 2 + static_cast<double>(n) * kPi, 1e-9));
      CHECK(result.events[n].rising == (n % 2 == 1));
    }
  }
}

TEMPLATE_TEST_CASE("Events: a bouncing ball bounces at the closed-form times",
                   "[integrators][events]", nldyn::DormandPrince54, nldyn::Rodas4,
                   nldyn::Trapezoidal, nldyn::ImplicitMidpoint) {
  // Height y, velocity v: y'' = -g. Dropped from h0 at rest, it lands at sqrt(2 h0 / g); each
  // bounce reverses v with restitution e, so flights last 2 e^n v1 / g with v1 = g t1. Each
  // method integrates this motion exactly, the trapezoidal and implicit midpoint rules too
  // (v is linear in t), and its interpolant reproduces it (cubic Hermite for the fixed-step
  // ones), so only the root search stands between the events and the closed form.
  INFO(TestType::name);
  const double g = 9.81;
  const double e = 0.8;
  const double h0 = 2.0;
  auto ball = [g](double, const Vector2& x) { return Vector2(x(1), -g); };
  auto ground = nldyn::reset_event([](double, const Vector2& x) { return x(0); },
                                   nldyn::EventDirection::falling,
                                   [e](double, Vector2& x) { x(1) = -e * x(1); });
  auto options = tolerance(1e-12);
  if constexpr (!nldyn::is_adaptive_v<TestType>) {
    options.dt = 0.01;
  }
  const auto result =
      nldyn::integrate(TestType{}, ball, Vector2(h0, 0), 0.0, 5.0, options, nldyn::events(ground));
  REQUIRE(result.ok());
  const double t1 = std::sqrt(2 * h0 / g);
  std::vector<double> expected{t1};
  double flight = 2 * e * g * t1 / g;
  while (expected.back() + flight < 5.0) {
    expected.push_back(expected.back() + flight);
    flight *= e;
  }
  // Every bounce once: no immediate re-trigger after the reset at y = 0.
  REQUIRE(result.events.size() == expected.size());
  for (std::size_t n = 0; n < expected.size(); ++n) {
    CHECK_THAT(result.events[n].t, WithinAbs(expected[n], 1e-9));  // polynomial motion: exact
  }
}

namespace {
// The bouncing ball in a box of height 3 (its domain -1 <= y <= 3, so that a step may cross
// the floor at y = 0 before the event puts the ball back): a reset can throw it out.
struct BoxedBall {
  Vector2 operator()(double, const Vector2& x) const { return Vector2(x(1), -9.81); }
  bool in_domain(const Vector2& x) const { return x(0) >= -1.0 && x(0) <= 3.0; }
};
}  // namespace

TEMPLATE_TEST_CASE("Events: a reset that leaves the domain ends the run at the event",
                   "[integrators][events][domain]", nldyn::DormandPrince54, nldyn::RungeKutta4,
                   nldyn::Rodas4) {
  // From y = 2 at rest the ball lands at t = sqrt(4 / 9.81); the reset puts it at y = 5,
  // outside the box: the run ends there with domain_left and the state before the reset.
  auto out_of_the_box =
      nldyn::reset_event([](double, const Vector2& x) { return x(0); },
                         nldyn::EventDirection::falling, [](double, Vector2& x) { x(0) = 5.0; });
  auto options = tolerance(1e-12);
  options.record_steps = true;
  if constexpr (!nldyn::is_adaptive_v<TestType>) options.dt = 0.01;
  const auto result = nldyn::integrate(TestType{}, BoxedBall{}, Vector2(2.0, 0.0), 0.0, 5.0,
                                       options, nldyn::events(out_of_the_box));
  const double landing = std::sqrt(4 / 9.81);
  CHECK(result.status == nldyn::IntegrationStatus::domain_left);
  CHECK_THAT(result.t, WithinAbs(landing, 1e-9));
  CHECK_THAT(result.failure_time, WithinAbs(landing, 1e-9));
  CHECK_THAT(result.x(0), WithinAbs(0.0, 1e-9));              // on the floor, not at y = 5
  CHECK_THAT(result.x(1), WithinRel(-9.81 * landing, 1e-9));  // falling, before the reset
  REQUIRE(result.events.size() == 1);
  CHECK(result.trajectory.states.back() == result.x);
  // Resets that stay inside go on: the same ball bounced back up to y = 1.
  auto inside = nldyn::reset_event([](double, const Vector2& x) { return x(0); },
                                   nldyn::EventDirection::falling,
                                   [](double, Vector2& x) { x = Vector2(1.0, 0.0); });
  const auto bounded = nldyn::integrate(TestType{}, BoxedBall{}, Vector2(2.0, 0.0), 0.0, 2.0,
                                        options, nldyn::events(inside));
  CHECK(bounded.ok());
  CHECK(bounded.events.size() >= 2);
}

TEST_CASE("Events: a reset at the final time that leaves the domain keeps the state before it",
          "[integrators][events][domain]") {
  // g = t - 1 reaches zero exactly at t1 = 1: the event occurs at the end of the run, and its
  // reset would leave the box.
  auto at_one =
      nldyn::reset_event([](double t, const Vector2&) { return t - 1.0; },
                         nldyn::EventDirection::rising, [](double, Vector2& x) { x(0) = 5.0; });
  // Thrown up from y = 0.5 at 4.905 m/s: back at y = 0.5 at t = 1, never above 1.8.
  const auto result = nldyn::integrate(nldyn::DormandPrince54{}, BoxedBall{}, Vector2(0.5, 4.905),
                                       0.0, 1.0, tolerance(1e-12), nldyn::events(at_one));
  REQUIRE(result.events.size() == 1);
  CHECK(result.status == nldyn::IntegrationStatus::domain_left);
  CHECK(result.failure_time == 1.0);
  CHECK_THAT(result.x(0), WithinRel(0.5, 1e-9));  // the flight's end, not y = 5
}

TEST_CASE("Events: g exactly zero at the start is not an event", "[integrators][events]") {
  // x1 = sin t starts at 0: the first crossing is at pi, not at 0.
  const auto result =
      nldyn::integrate(nldyn::DormandPrince54{}, nldyn::test::LinearOscillator{}, Vector2(0, 1),
                       0.0, 4.0, tolerance(1e-10), nldyn::events(nldyn::record_event(angle)));
  REQUIRE(result.events.size() == 1);
  CHECK_THAT(result.events[0].t, WithinAbs(kPi, 1e-8));
}

TEST_CASE("Events: two events in one step are both found, in time order", "[integrators][events]") {
  nldyn::IntegrateOptions<double> options;
  options.dt = 1.0;  // one step holds both crossings
  auto late = [](double t, const Vector1&) { return t - 0.6; };
  auto early = [](double t, const Vector1&) { return t - 0.3; };
  auto decay = [](double, const Vector1& x) -> Vector1 { return -x; };
  SECTION("record both") {
    const auto r = nldyn::integrate(
        nldyn::RungeKutta4{}, decay, Vector1::Constant(1.0).eval(), 0.0, 2.0, options,
        nldyn::events(nldyn::record_event(late), nldyn::record_event(early)));
    REQUIRE(r.events.size() == 2);
    CHECK(r.events[0].index == 1);  // `early`, although listed second
    CHECK_THAT(r.events[0].t, WithinAbs(0.3, 1e-15));
    CHECK(r.events[1].index == 0);
    CHECK_THAT(r.events[1].t, WithinAbs(0.6, 1e-15));
  }
  SECTION("a terminal first event hides the second") {
    const auto r = nldyn::integrate(
        nldyn::RungeKutta4{}, decay, Vector1::Constant(1.0).eval(), 0.0, 2.0, options,
        nldyn::events(nldyn::record_event(late), nldyn::terminal_event(early)));
    REQUIRE(r.events.size() == 1);
    CHECK(r.status == nldyn::IntegrationStatus::stopped_by_event);
    CHECK_THAT(r.t, WithinAbs(0.3, 1e-15));
    // The state at the event comes from the dense output: Hermite of one RK4 step of 1.
    CHECK_THAT(r.x(0), WithinRel(std::exp(-0.3), 1e-2));
  }
}

TEST_CASE("Events: an event at the final time is reported", "[integrators][events]") {
  auto decay = [](double, const Vector1& x) -> Vector1 { return -x; };
  auto at_two = [](double t, const Vector1&) { return t - 2.0; };
  nldyn::IntegrateOptions<double> options;
  options.dt = 0.25;  // the grid lands exactly on t = 2
  const auto fixed =
      nldyn::integrate(nldyn::RungeKutta4{}, decay, Vector1::Constant(1.0).eval(), 0.0, 2.0,
                       options, nldyn::events(nldyn::record_event(at_two)));
  REQUIRE(fixed.events.size() == 1);
  CHECK(fixed.events[0].t == 2.0);
  CHECK(fixed.status == nldyn::IntegrationStatus::success);
  const auto adaptive =
      nldyn::integrate(nldyn::DormandPrince54{}, decay, Vector1::Constant(1.0).eval(), 0.0, 2.0,
                       tolerance(1e-8), nldyn::events(nldyn::terminal_event(at_two)));
  REQUIRE(adaptive.events.size() == 1);
  CHECK(adaptive.events[0].t == 2.0);
  CHECK(adaptive.status == nldyn::IntegrationStatus::stopped_by_event);
}

TEST_CASE(
    "Events: one that reaches zero and stays there counts at the time it reached zero, in order",
    "[integrators][events]") {
  // g falls to zero at t = 1 (a grid point) and stays there to t1: the event is decided only at
  // the end, but it dates from t = 1, before the crossing at t = 2.5 recorded meanwhile.
  auto decay = [](double, const Vector1& x) -> Vector1 { return -x; };
  auto settles = [](double t, const Vector1&) { return t < 1.0 ? 1.0 - t : 0.0; };
  auto crosses = [](double t, const Vector1&) { return t - 2.5; };
  nldyn::IntegrateOptions<double> options;
  options.dt = 0.125;
  for (const bool backward : {false, true}) {
    INFO((backward ? "backward" : "forward"));
    const double sign = backward ? -1.0 : 1.0;
    auto g0 = [&](double t, const Vector1& x) { return settles(sign * t, x); };
    auto g1 = [&](double t, const Vector1& x) { return crosses(sign * t, x); };
    const auto r = nldyn::integrate(
        nldyn::RungeKutta4{}, decay, Vector1::Constant(1.0).eval(), 0.0, sign * 4.0, options,
        nldyn::events(nldyn::record_event(g0), nldyn::record_event(g1)));
    REQUIRE(r.events.size() == 2);
    CHECK(r.events[0].index == 0);
    CHECK(r.events[0].t == sign * 1.0);
    CHECK(r.events[1].index == 1);
    CHECK(r.events[1].t == sign * 2.5);
  }
}

TEST_CASE("Events: touching zero without crossing is not an event", "[integrators][events]") {
  auto decay = [](double, const Vector1& x) -> Vector1 { return -x; };
  auto touch = [](double t, const Vector1&) { return (t - 1.0) * (t - 1.0); };
  nldyn::IntegrateOptions<double> options;
  SECTION("inside a step") {
    options.dt = 0.3;
    const auto r = nldyn::integrate(nldyn::RungeKutta4{}, decay, Vector1::Constant(1.0).eval(), 0.0,
                                    2.0, options, nldyn::events(nldyn::record_event(touch)));
    CHECK(r.events.empty());
  }
  SECTION("exactly at a step's end") {
    options.dt = 0.125;  // t = 1 is a grid point: g = 0 there, positive on both sides
    const auto r = nldyn::integrate(nldyn::RungeKutta4{}, decay, Vector1::Constant(1.0).eval(), 0.0,
                                    2.0, options, nldyn::events(nldyn::record_event(touch)));
    CHECK(r.events.empty());
  }
  SECTION("but a crossing exactly at a step's end is one") {
    options.dt = 0.125;
    auto cross = [](double t, const Vector1&) { return t - 1.0; };
    const auto r = nldyn::integrate(nldyn::RungeKutta4{}, decay, Vector1::Constant(1.0).eval(), 0.0,
                                    2.0, options, nldyn::events(nldyn::record_event(cross)));
    REQUIRE(r.events.size() == 1);
    CHECK(r.events[0].t == 1.0);
    CHECK(r.events[0].rising);
  }
}

TEST_CASE("Events: no immediate re-trigger after a state reset", "[integrators][events]") {
  // The reset leaves g exactly at zero (x1 = 0 stays 0, velocity reversed): without the
  // rule that g must leave zero first, the reset would fire again at once, forever.
  auto oscillator = nldyn::test::LinearOscillator{1.0};
  int calls = 0;
  auto reflect =
      nldyn::reset_event(angle, nldyn::EventDirection::both, [&calls](double, Vector2& x) {
        ++calls;
        x(0) = 0.0;
        x(1) = -x(1);
      });
  const auto r = nldyn::integrate(nldyn::DormandPrince54{}, oscillator, Vector2(1, 0), 0.0, 10.0,
                                  tolerance(1e-10), nldyn::events(reflect));
  REQUIRE(r.ok());
  // Reflected at x1 = 0 the mass stays on x1 >= 0: zeros at pi/2 + n pi, n = 0, 1, 2.
  CHECK(calls == 3);
  REQUIRE(r.events.size() == 3);
  for (std::size_t n = 0; n < 3; ++n) {
    CHECK_THAT(r.events[n].t, WithinAbs(kPi / 2 + static_cast<double>(n) * kPi, 1e-8));
  }
}

TEST_CASE("Events: stop after n occurrences, and backward in time", "[integrators][events]") {
  const nldyn::test::LinearOscillator oscillator;
  const auto r =
      nldyn::integrate(nldyn::Tsitouras54{}, oscillator, Vector2(1, 0), 0.0, 50.0, tolerance(1e-10),
                       nldyn::events(nldyn::terminal_event(angle, nldyn::EventDirection::both, 3)));
  CHECK(r.status == nldyn::IntegrationStatus::stopped_by_event);
  REQUIRE(r.events.size() == 3);
  CHECK_THAT(r.t, WithinAbs(2.5 * kPi, 1e-8));
  const auto back = nldyn::integrate(nldyn::Tsitouras54{}, oscillator, Vector2(1, 0), 0.0, -4.0,
                                     tolerance(1e-10), nldyn::events(nldyn::record_event(angle)));
  REQUIRE(back.events.size() == 1);
  CHECK_THAT(back.events[0].t, WithinAbs(-kPi / 2, 1e-8));
}

TEST_CASE("Events: events that cross at the same instant as a reset are all handled",
          "[integrators][events]") {
  // The bouncing ball of the closed-form test, with two more events on the same height g = y:
  // a recording one and one that stops the run at the third impact. Before this case, the
  // reset ended the step at the first of the tied events and the others were never seen.
  const double g = 9.81;
  const double e = 0.8;
  const double h0 = 2.0;
  auto ball = [g](double, const Vector2& x) { return Vector2(x(1), -g); };
  auto height = [](double, const Vector2& x) { return x(0); };
  auto bounce = [e](double, Vector2& x) { x(1) = -e * x(1); };
  const double t1 = std::sqrt(2 * h0 / g);
  const double third_impact = t1 + 2 * e * t1 + 2 * e * e * t1;
  const double v1 = -g * t1;  // the speed at the first impact, before the bounce

  SECTION("recorded and terminal events beside the reset") {
    const auto result = nldyn::integrate(
        nldyn::DormandPrince54{}, ball, Vector2(h0, 0), 0.0, 10.0, tolerance(1e-12),
        nldyn::events(nldyn::reset_event(height, nldyn::EventDirection::falling, bounce),
                      nldyn::record_event(height, nldyn::EventDirection::falling),
                      nldyn::terminal_event(height, nldyn::EventDirection::falling, 3)));
    CHECK(result.status == nldyn::IntegrationStatus::stopped_by_event);
    CHECK_THAT(result.t, WithinAbs(third_impact, 1e-9));
    // Three impacts, each recorded by all three events in index order at one time; the run
    // stops at the third with the state before the bounce (v < 0).
    REQUIRE(result.events.size() == 9);
    for (std::size_t n = 0; n < 9; ++n) {
      CHECK(result.events[n].index == n % 3);
      CHECK(result.events[n].t == result.events[n - n % 3].t);
      CHECK(!result.events[n].rising);
    }
    CHECK_THAT(result.events[0].x(1), WithinRel(v1, 1e-9));
    CHECK(result.x(1) < 0);
    CHECK_THAT(result.x(1), WithinRel(e * e * v1, 1e-8));
  }
  SECTION("two resets at one instant act in index order") {
    // The second reset halves what the first left: v -> -e v / 2 at each impact, so the
    // flights, 2 |v| / g, are e t1 and then e^2 t1 / 2: the third impact at t1 (1 + e + e^2 / 2)
    // (with only the first reset it would be at t1 (1 + 2 e + 2 e^2)).
    const auto result = nldyn::integrate(
        nldyn::DormandPrince54{}, ball, Vector2(h0, 0), 0.0, 10.0, tolerance(1e-12),
        nldyn::events(nldyn::reset_event(height, nldyn::EventDirection::falling, bounce),
                      nldyn::reset_event(height, nldyn::EventDirection::falling,
                                         [](double, Vector2& x) { x(1) *= 0.5; }),
                      nldyn::terminal_event(height, nldyn::EventDirection::falling, 3)));
    CHECK(result.status == nldyn::IntegrationStatus::stopped_by_event);
    CHECK_THAT(result.t, WithinAbs(t1 * (1 + e + e * e / 2), 1e-9));
    CHECK(result.events.size() == 9);
  }
}

TEST_CASE("Events: events tied at the final time are all reported", "[integrators][events]") {
  // g = t - 2 reaches zero exactly at t1 = 2 (the RK4 grid lands on it), where the run ends:
  // the terminal event comes first in index order and the recording one after it is still
  // recorded, at the same time. Before, the stop left the second unreported.
  auto decay = [](double, const Vector1& x) -> Vector1 { return -x; };
  auto at_two = [](double t, const Vector1&) { return t - 2.0; };
  nldyn::IntegrateOptions<double> options;
  options.dt = 0.25;
  const auto result = nldyn::integrate(
      nldyn::RungeKutta4{}, decay, Vector1::Constant(1.0).eval(), 0.0, 2.0, options,
      nldyn::events(nldyn::terminal_event(at_two), nldyn::record_event(at_two)));
  CHECK(result.status == nldyn::IntegrationStatus::stopped_by_event);
  REQUIRE(result.events.size() == 2);
  CHECK(result.events[0].index == 0);
  CHECK(result.events[1].index == 1);
  CHECK(result.events[0].t == 2.0);
  CHECK(result.events[1].t == 2.0);
}
