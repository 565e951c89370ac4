// SPDX-License-Identifier: MIT
// Guards the integrators' step sequences across refactoring. For every method family on
// reference problems, a run's work counts (accepted and rejected steps, F and Jacobian
// evaluations, LU factorisations, Newton iterations, finite-difference Jacobians) must equal
// the recorded integers exactly, and its final state, event and switch times and dense-output
// samples must agree with the recorded values to 1e-13 relative. The values were recorded
// from the implementation as of commit 9e66ba5; they pin what the code did then, not what is
// right: the other tests check correctness against independent references. A case without a
// recorded entry fails and prints the entry to add.
#include <nldyn/core/signals.hpp>
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/output/events.hpp>
#include <nldyn/integrators/switched_integration.hpp>
#include <nldyn/models/cart_pole.hpp>
#include <nldyn/models/duffing.hpp>
#include <nldyn/models/mass_spring.hpp>
#include <nldyn/models/pendulum.hpp>
#include <nldyn/systems/closed_system.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "support/catch.hpp"
#include "support/stiff_systems.hpp"

namespace {

constexpr double kPi = 3.141592653589793;

/// What a case recorded: the work counts, the final state, and its other values (event or
/// switch times, samples), in the order the case lists them.
struct Recorded {
  /// accepted, rejected, rhs, jacobian, LU, Newton, finite-difference Jacobian counts.
  std::array<std::int64_t, 7> counts;
  std::vector<double> x;
  std::vector<double> values;
};

const std::map<std::string, Recorded>& recorded();

std::array<std::int64_t, 7> counts_of(const nldyn::IntegrationStatistics& s) {
  return {s.accepted_steps,
          s.rejected_steps,
          s.rhs_evaluations,
          s.jacobian_evaluations,
          s.lu_factorizations,
          s.newton_iterations,
          s.finite_difference_jacobians};
}

std::string numbers(const std::vector<double>& values) {
  std::string text = "{";
  char buffer[32];
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%s%.17g", i == 0 ? "" : ", ", values[i]);
    text += buffer;
  }
  return text + "}";
}

/// The table entry for a run, as `recorded()` spells it.
std::string entry(const std::string& name, const std::array<std::int64_t, 7>& counts,
                  const std::vector<double>& x, const std::vector<double>& values) {
  std::string text = "{\"" + name + "\", {{";
  for (std::size_t i = 0; i < counts.size(); ++i) {
    text += (i == 0 ? "" : ", ") + std::to_string(counts[i]);
  }
  return text + "}, " + numbers(x) + ", " + numbers(values) + "}},";
}

/// |actual - expected| <= 1e-13 |expected| for each value (exactly equal when expected is 0).
void check_values(const char* what, const std::vector<double>& actual,
                  const std::vector<double>& expected) {
  INFO(what);
  REQUIRE(actual.size() == expected.size());
  for (std::size_t i = 0; i < actual.size(); ++i) {
    INFO("index " << i << ": " << numbers({actual[i]}) << " recorded " << numbers({expected[i]}));
    CHECK(std::abs(actual[i] - expected[i]) <= 1e-13 * std::abs(expected[i]));
  }
}

template <class State>
std::vector<double> components(const State& x) {
  return std::vector<double>(x.data(), x.data() + x.size());
}

/// Checks a run against the recorded entry `name`: status, counts, final state, values.
template <class Result>
void check_run(const std::string& name, const Result& result,
               const std::vector<double>& values = {},
               nldyn::IntegrationStatus status = nldyn::IntegrationStatus::success) {
  INFO(name);
  INFO(nldyn::to_string(result.status) << " at t = " << result.t);
  REQUIRE(result.status == status);
  const auto counts = counts_of(result.statistics);
  const auto x = components(result.x);
  const auto found = recorded().find(name);
  if (found == recorded().end()) {
    FAIL_CHECK("no recorded entry; add\n" << entry(name, counts, x, values));
    return;
  }
  const Recorded& expected = found->second;
  INFO("now " << entry(name, counts, x, values));
  CHECK(counts[0] == expected.counts[0]);  // accepted steps
  CHECK(counts[1] == expected.counts[1]);  // rejected steps
  CHECK(counts[2] == expected.counts[2]);  // rhs evaluations
  CHECK(counts[3] == expected.counts[3]);  // jacobian evaluations
  CHECK(counts[4] == expected.counts[4]);  // LU factorisations
  CHECK(counts[5] == expected.counts[5]);  // Newton iterations
  CHECK(counts[6] == expected.counts[6]);  // finite-difference jacobians
  check_values("final state", x, expected.x);
  check_values("values", values, expected.values);
}

nldyn::IntegrateOptions<double> fixed(double dt) {
  nldyn::IntegrateOptions<double> options;
  options.dt = dt;
  return options;
}

nldyn::IntegrateOptions<double> tolerances(double rtol, double atol) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = rtol;
  options.atol = atol;
  return options;
}

std::string tolerance_name(double rtol, double atol) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "rtol %g atol %g", rtol, atol);
  return buffer;
}

// The reference problems.
auto pendulum() { return nldyn::unforced(nldyn::Pendulum<>{}); }
const nldyn::Pendulum<>::State kPendulumX0(2.5, 0.0);  // a large swing, period ~ 9.8
auto cart_pole() { return nldyn::unforced(nldyn::CartPole<>{}); }
const nldyn::CartPole<>::State kCartPoleX0(0.1, 0.0, 0.0, 0.0);  // falls over and swings
// The hardening Duffing oscillator of examples/duffing.cpp, driven at 1.2 rad/s.
auto forced_duffing() {
  return nldyn::with_signal(nldyn::Duffing<>(nldyn::DuffingParameters<double>{1.0, 0.2, 1.0, 1.0}),
                            nldyn::CosineSignal<>{1.0, 1.2});
}
const nldyn::Duffing<>::State kDuffingX0(1.0, 0.0);

}  // namespace

#define NLDYN_FIXED_STEP_METHODS                                                                   \
  nldyn::ExplicitEuler, nldyn::Heun, nldyn::ExplicitMidpoint, nldyn::Ralston3, nldyn::RungeKutta4, \
      nldyn::ThreeEighthsRule

#define NLDYN_ADAPTIVE_METHODS                                                                   \
  nldyn::BogackiShampine32, nldyn::DormandPrince54, nldyn::Tsitouras54, nldyn::DormandPrince853, \
      nldyn::Verner76, nldyn::Verner98

TEMPLATE_TEST_CASE("Step sequence: explicit fixed-step methods", "[integrators][step_sequence]",
                   NLDYN_FIXED_STEP_METHODS) {
  const std::string method = TestType::name;
  check_run(method + "/pendulum dt 1e-2",
            nldyn::integrate(TestType{}, pendulum(), kPendulumX0, 0.0, 10.0, fixed(1e-2)));
  check_run(method + "/cart-pole dt 1e-2",
            nldyn::integrate(TestType{}, cart_pole(), kCartPoleX0, 0.0, 10.0, fixed(1e-2)));
}

TEMPLATE_TEST_CASE("Step sequence: adaptive explicit pairs", "[integrators][step_sequence]",
                   NLDYN_ADAPTIVE_METHODS) {
  const std::string method = TestType::name;
  SECTION("pendulum, cart-pole and forced Duffing at two tolerances") {
    for (double tol : {1e-6, 1e-10}) {
      const std::string suffix = " " + tolerance_name(tol, tol);
      const auto options = tolerances(tol, tol);
      check_run(method + "/pendulum" + suffix,
                nldyn::integrate(TestType{}, pendulum(), kPendulumX0, 0.0, 20.0, options));
      check_run(method + "/cart-pole" + suffix,
                nldyn::integrate(TestType{}, cart_pole(), kCartPoleX0, 0.0, 10.0, options));
      check_run(method + "/forced Duffing" + suffix,
                nldyn::integrate(TestType{}, forced_duffing(), kDuffingX0, 0.0, 30.0, options));
    }
  }

  SECTION("backward in time") {
    check_run(method + "/pendulum backward", nldyn::integrate(TestType{}, pendulum(), kPendulumX0,
                                                              0.0, -20.0, tolerances(1e-8, 1e-8)));
  }
  SECTION("t_eval samples") {
    auto options = tolerances(1e-8, 1e-8);
    options.t_eval = {0.0, 0.5, 3.0, 7.25, 12.0, 19.9, 20.0};
    const auto result = nldyn::integrate(TestType{}, pendulum(), kPendulumX0, 0.0, 20.0, options);
    REQUIRE(result.trajectory.times == options.t_eval);
    std::vector<double> samples;
    for (const auto& x : result.trajectory.states) samples.insert(samples.end(), {x(0), x(1)});
    check_run(method + "/pendulum t_eval", result, samples);
  }
  SECTION("a terminal event") {
    // The first downward passage through the bottom, theta = 0, at about a quarter period.
    const auto result =
        nldyn::integrate(TestType{}, pendulum(), kPendulumX0, 0.0, 20.0, tolerances(1e-8, 1e-8),
                         nldyn::events(nldyn::terminal_event(
                             [](double, const nldyn::Pendulum<>::State& x) { return x(0); },
                             nldyn::EventDirection::falling)));
    REQUIRE(result.events.size() == 1);
    REQUIRE(result.t == result.events[0].t);
    check_run(method + "/pendulum event", result, {result.events[0].t},
              nldyn::IntegrationStatus::stopped_by_event);
  }
  SECTION("options.dt as the initial step") {
    auto options = tolerances(1e-8, 1e-8);
    options.dt = 0.05;
    check_run(method + "/pendulum initial dt 0.05",
              nldyn::integrate(TestType{}, pendulum(), kPendulumX0, 0.0, 20.0, options));
  }
}

TEST_CASE("Step sequence: Rodas4 on the stiff problems", "[integrators][step_sequence]") {
  const nldyn::Rodas4 method;
  for (double viscous : {1e2, 1e4}) {
    const auto system = nldyn::unforced(nldyn::test::stiff_mass_spring_model(viscous));
    // The same right-hand side as a plain callable: Rodas4 falls back to finite differences.
    const auto plain = [system](double t, const Eigen::Vector2d& x) -> Eigen::Vector2d {
      return system(t, x);
    };
    const Eigen::Vector2d x0(0.1, 0.0);
    const std::string problem =
        viscous == 1e2 ? "stiff mass-spring c 1e2" : "stiff mass-spring c 1e4";
    for (const auto& tol :
         {std::array<double, 2>{1e-6, 1e-9}, std::array<double, 2>{1e-10, 1e-12}}) {
      const auto options = tolerances(tol[0], tol[1]);
      const std::string suffix = " " + tolerance_name(tol[0], tol[1]);
      check_run("Rodas4/" + problem + suffix,
                nldyn::integrate(method, system, x0, 0.0, 10.0, options));
      check_run("Rodas4/" + problem + " finite differences" + suffix,
                nldyn::integrate(method, plain, x0, 0.0, 10.0, options));
    }
  }
  const Eigen::Vector3d y0(1.0, 0.0, 0.0);
  for (const auto& tol :
       {std::array<double, 2>{1e-6, 1e-10}, std::array<double, 2>{1e-10, 1e-14}}) {
    const auto options = tolerances(tol[0], tol[1]);
    const std::string suffix = " " + tolerance_name(tol[0], tol[1]);
    check_run("Rodas4/Robertson" + suffix,
              nldyn::integrate(method, nldyn::test::Robertson{}, y0, 0.0, 40.0, options));
    check_run("Rodas4/Robertson finite differences" + suffix,
              nldyn::integrate(method, nldyn::test::RobertsonPlain{}, y0, 0.0, 40.0, options));
  }
}

TEMPLATE_TEST_CASE("Step sequence: implicit fixed-step methods on the stiff mass-spring",
                   "[integrators][step_sequence]", nldyn::BackwardEuler, nldyn::ImplicitMidpoint,
                   nldyn::Trapezoidal) {
  const std::string method = TestType::name;
  const auto system = nldyn::unforced(nldyn::test::stiff_mass_spring_model());
  const Eigen::Vector2d x0(0.01, 0.0);  // as implicit_test.cpp: a nearby first-step solution
  check_run(method + "/stiff mass-spring dt 1e-2",
            nldyn::integrate(TestType{}, system, x0, 0.0, 1.0, fixed(1e-2)));
  // 100 times the explicit stability limit, Newton solved to 1e-13.
  auto options = fixed(1.0);
  options.rtol = 1e-13;
  options.atol = 1e-13;
  check_run(method + "/stiff mass-spring dt 1",
            nldyn::integrate(TestType{}, system, x0, 0.0, 10.0, options));
}

TEMPLATE_TEST_CASE("Step sequence: structure-preserving methods", "[integrators][step_sequence]",
                   nldyn::SemiImplicitEuler, nldyn::SymplecticEuler, nldyn::StormerVerlet) {
  const std::string method = TestType::name;
  check_run(method + "/pendulum dt 1e-2",
            nldyn::integrate(TestType{}, pendulum(), kPendulumX0, 0.0, 10.0, fixed(1e-2)));
  check_run(method + "/cart-pole dt 1e-2",
            nldyn::integrate(TestType{}, cart_pole(), kCartPoleX0, 0.0, 10.0, fixed(1e-2)));
}

TEMPLATE_TEST_CASE("Step sequence: stick-slip through integrate_switched",
                   "[integrators][step_sequence][switched]", nldyn::DormandPrince54,
                   nldyn::Rodas4) {
  // As switched_integration_test.cpp: Khalil (A.6) with m = k = 1, mu_s = 0.15, mu_k = 0.1,
  // from y = 5.5 at rest; it turns three times and sticks at the third turning point.
  using Friction = nldyn::StaticCoulombViscousFriction<>;
  using Model = nldyn::MassSpring<nldyn::LinearSpring<>, Friction>;
  const Model model(nldyn::MassSpringParameters<double>{1.0, 9.81}, nldyn::LinearSpring<>(1.0),
                    Friction(0.15, 0.1, 0.0));
  const double t_end = 4 * kPi + 5.0;
  const auto result =
      nldyn::integrate_switched(TestType{}, nldyn::unforced(model), Model::State(5.5, 0.0), 0.0,
                                t_end, tolerances(1e-12, 1e-12));
  CHECK(result.mode == nldyn::FrictionMode::stuck);
  // The number of switches is the number of times recorded.
  std::vector<double> times;
  for (const auto& change : result.switches) times.push_back(change.t);
  check_run(std::string(TestType::name) + "/stick-slip", result, times);
}

namespace {

// Recorded at commit 9e66ba5 with g++ 12.2, Debug, x86-64 without -march (clang 14 Debug and
// g++ -O3 give the same counts and values):
// name, {accepted, rejected, rhs, jacobian, LU, Newton, finite-difference jacobians},
// final state, values.
const std::map<std::string, Recorded>& recorded() {
  static const std::map<std::string, Recorded> table = {
      {"explicit Euler/pendulum dt 1e-2",
       {{1000, 0, 1000, 0, 0, 0, 0}, {2.4965598047446895, 0.35085659418523896}, {}}},
      {"explicit Euler/cart-pole dt 1e-2",
       {{1000, 0, 1000, 0, 0, 0, 0},
        {51.264003211434343, 5.741096923065748, -0.032976363218287987, -0.14754846675115019},
        {}}},
      {"Heun (RK2)/pendulum dt 1e-2",
       {{1000, 0, 2000, 0, 0, 0, 0}, {2.4685237588742415, 0.19612716966500218}, {}}},
      {"Heun (RK2)/cart-pole dt 1e-2",
       {{1000, 0, 2000, 0, 0, 0, 0},
        {2.5788332348071004, 7.5462830188465198, -0.01975993404753993, 0.2899804230161111},
        {}}},
      {"explicit midpoint/pendulum dt 1e-2",
       {{1000, 0, 2000, 0, 0, 0, 0}, {2.468531694033866, 0.19609961966996522}, {}}},
      {"explicit midpoint/cart-pole dt 1e-2",
       {{1000, 0, 2000, 0, 0, 0, 0},
        {2.6407156709586146, 7.6264533633800466, -0.01733128725781613, 0.30410926502884483},
        {}}},
      {"Ralston 3/pendulum dt 1e-2",
       {{1000, 0, 3000, 0, 0, 0, 0}, {2.4685318104930576, 0.19609217301499993}, {}}},
      {"Ralston 3/cart-pole dt 1e-2",
       {{1000, 0, 3000, 0, 0, 0, 0},
        {2.869860183084731, 7.8437394091899018, -0.0076724385618737396, 0.3434512189837885},
        {}}},
      {"classic Runge-Kutta 4/pendulum dt 1e-2",
       {{1000, 0, 4000, 0, 0, 0, 0}, {2.4685320485392888, 0.19609288961889298}, {}}},
      {"classic Runge-Kutta 4/cart-pole dt 1e-2",
       {{1000, 0, 4000, 0, 0, 0, 0},
        {2.8225304577653327, 7.8087152327273275, -0.0097201381648723065, 0.33702773103523492},
        {}}},
      {"3/8 rule/pendulum dt 1e-2",
       {{1000, 0, 4000, 0, 0, 0, 0}, {2.4685320485204536, 0.19609288964390334}, {}}},
      {"3/8 rule/cart-pole dt 1e-2",
       {{1000, 0, 4000, 0, 0, 0, 0},
        {2.8225467479690636, 7.8087281880775317, -0.0097194307721497498, 0.33703009887592167},
        {}}},
      {"Bogacki-Shampine 3(2)/pendulum rtol 1e-06 atol 1e-06",
       {{464, 1, 1397, 0, 0, 0, 0}, {2.3715471185174182, 0.40807184537382646}, {}}},
      {"Bogacki-Shampine 3(2)/cart-pole rtol 1e-06 atol 1e-06",
       {{896, 5, 2705, 0, 0, 0, 0},
        {2.8390954938310258, 7.8215866581488616, -0.0090102043640872334, 0.33938405935414206},
        {}}},
      {"Bogacki-Shampine 3(2)/forced Duffing rtol 1e-06 atol 1e-06",
       {{1184, 20, 3614, 0, 0, 0, 0}, {-0.50860084944275463, 1.2934003148233733}, {}}},
      {"Bogacki-Shampine 3(2)/pendulum rtol 1e-10 atol 1e-10",
       {{10008, 0, 30026, 0, 0, 0, 0}, {2.3715422214565933, 0.40808835828889539}, {}}},
      {"Bogacki-Shampine 3(2)/cart-pole rtol 1e-10 atol 1e-10",
       {{19380, 0, 58142, 0, 0, 0, 0},
        {2.82249350202683, 7.8086857142818058, -0.0097217233992345237, 0.33702231094176693},
        {}}},
      {"Bogacki-Shampine 3(2)/forced Duffing rtol 1e-10 atol 1e-10",
       {{25554, 3, 76673, 0, 0, 0, 0}, {-0.50859329098730421, 1.293409635135216}, {}}},
      {"Bogacki-Shampine 3(2)/pendulum backward",
       {{2160, 0, 6482, 0, 0, 0, 0}, {2.3715422630292724, -0.40808820226603215}, {}}},
      {"Bogacki-Shampine 3(2)/pendulum t_eval",
       {{2160, 0, 6482, 0, 0, 0, 0},
        {2.3715422630292724, 0.40808820226603215},
        {2.5, 0, 2.4239485380468433, -0.30914897783411988, -0.77324100308687505, -1.741720020359526,
         -0.89872276404755547, 1.6874558258828107, 1.5179391793067385, -1.3068865035177757,
         2.3272021943682351, 0.47923216477969305, 2.3715422630292724, 0.40808820226603215}}},
      {"Bogacki-Shampine 3(2)/pendulum event",
       {{275, 0, 827, 0, 0, 0, 0},
        {-1.9081958235744878e-16, -1.8979692337246681},
        {2.5807907592453101}}},
      {"Bogacki-Shampine 3(2)/pendulum initial dt 0.05",
       {{2154, 2, 6469, 0, 0, 0, 0}, {2.3715422641216044, 0.40808820372780991}, {}}},
      {"Dormand-Prince 5(4)/pendulum rtol 1e-06 atol 1e-06",
       {{74, 5, 476, 0, 0, 0, 0}, {2.371554202173606, 0.40805538081265424}, {}}},
      {"Dormand-Prince 5(4)/cart-pole rtol 1e-06 atol 1e-06",
       {{142, 7, 896, 0, 0, 0, 0},
        {2.8247018660181156, 7.8104411320905269, -0.0096202824091889908, 0.33734322126904892},
        {}}},
      {"Dormand-Prince 5(4)/forced Duffing rtol 1e-06 atol 1e-06",
       {{208, 21, 1376, 0, 0, 0, 0}, {-0.50859362149414933, 1.2934098290094478}, {}}},
      {"Dormand-Prince 5(4)/pendulum rtol 1e-10 atol 1e-10",
       {{450, 0, 2702, 0, 0, 0, 0}, {2.3715422219147966, 0.40808835722528269}, {}}},
      {"Dormand-Prince 5(4)/cart-pole rtol 1e-10 atol 1e-10",
       {{873, 0, 5240, 0, 0, 0, 0},
        {2.8224917808328032, 7.8086843428002419, -0.0097217970376554195, 0.33702206008587643},
        {}}},
      {"Dormand-Prince 5(4)/forced Duffing rtol 1e-10 atol 1e-10",
       {{1297, 0, 7784, 0, 0, 0, 0}, {-0.50859329031170719, 1.2934096360205549}, {}}},
      {"Dormand-Prince 5(4)/pendulum backward",
       {{179, 0, 1076, 0, 0, 0, 0}, {2.3715423201063954, -0.40808807428031785}, {}}},
      {"Dormand-Prince 5(4)/pendulum t_eval",
       {{179, 0, 1076, 0, 0, 0, 0},
        {2.3715423201063954, 0.40808807428031785},
        {2.5, 0, 2.423948527668323, -0.30914898254993589, -0.77324108967090321, -1.7417199873241931,
         -0.89872263567090116, 1.6874559048649256, 1.5179389980749329, -1.3068866077101835,
         2.327202268948088, 0.47923203144255383, 2.3715423201063954, 0.40808807428031785}}},
      {"Dormand-Prince 5(4)/pendulum event",
       {{26, 0, 158, 0, 0, 0, 0},
        {-5.2041704279304213e-16, -1.8979692357225595},
        {2.5807907110345103}}},
      {"Dormand-Prince 5(4)/pendulum initial dt 0.05",
       {{178, 0, 1069, 0, 0, 0, 0}, {2.3715423250162457, 0.4080880622360612}, {}}},
      {"Tsitouras 5(4)/pendulum rtol 1e-06 atol 1e-06",
       {{69, 7, 458, 0, 0, 0, 0}, {2.3715440197377538, 0.40808434796157617}, {}}},
      {"Tsitouras 5(4)/cart-pole rtol 1e-06 atol 1e-06",
       {{137, 9, 878, 0, 0, 0, 0},
        {2.8201810982587459, 7.8068374535733378, -0.009820531922329484, 0.33668401328234132},
        {}}},
      {"Tsitouras 5(4)/forced Duffing rtol 1e-06 atol 1e-06",
       {{190, 14, 1226, 0, 0, 0, 0}, {-0.50859331001828956, 1.2934095465935189}, {}}},
      {"Tsitouras 5(4)/pendulum rtol 1e-10 atol 1e-10",
       {{423, 0, 2540, 0, 0, 0, 0}, {2.3715422212694373, 0.40808835916915903}, {}}},
      {"Tsitouras 5(4)/cart-pole rtol 1e-10 atol 1e-10",
       {{858, 0, 5150, 0, 0, 0, 0},
        {2.8224916538838247, 7.8086842416348947, -0.0097218024524398424, 0.33702204160064209},
        {}}},
      {"Tsitouras 5(4)/forced Duffing rtol 1e-10 atol 1e-10",
       {{1198, 1, 7196, 0, 0, 0, 0}, {-0.50859329029150335, 1.293409636036065}, {}}},
      {"Tsitouras 5(4)/pendulum backward",
       {{168, 0, 1010, 0, 0, 0, 0}, {2.371542250085902, -0.40808827856778984}, {}}},
      {"Tsitouras 5(4)/pendulum t_eval",
       {{168, 0, 1010, 0, 0, 0, 0},
        {2.371542250085902, 0.40808827856778984},
        {2.5, 0, 2.423948528577796, -0.30914898109045574, -0.77324108733169539, -1.7417200009982738,
         -0.89872271784271862, 1.6874558870558649, 1.5179391947327732, -1.3068864890822089,
         2.3272021820491751, 0.47923223392087466, 2.371542250085902, 0.40808827856778984}}},
      {"Tsitouras 5(4)/pendulum event",
       {{24, 0, 146, 0, 0, 0, 0},
        {-4.6906922790412864e-15, -1.897969241867042},
        {2.5807907146185283}}},
      {"Tsitouras 5(4)/pendulum initial dt 0.05",
       {{170, 0, 1021, 0, 0, 0, 0}, {2.3715422564524564, 0.4080882637468552}, {}}},
      {"Dormand-Prince 8(5,3) (DOP853)/pendulum rtol 1e-06 atol 1e-06",
       {{30, 5, 422, 0, 0, 0, 0}, {2.3715446696621596, 0.4080849877358777}, {}}},
      {"Dormand-Prince 8(5,3) (DOP853)/cart-pole rtol 1e-06 atol 1e-06",
       {{58, 14, 866, 0, 0, 0, 0},
        {2.8157202817958624, 7.8032392869233114, -0.010007074513149958, 0.33602658018080589},
        {}}},
      {"Dormand-Prince 8(5,3) (DOP853)/forced Duffing rtol 1e-06 atol 1e-06",
       {{81, 11, 1106, 0, 0, 0, 0}, {-0.50859350274202564, 1.2934094136393479}, {}}},
      {"Dormand-Prince 8(5,3) (DOP853)/pendulum rtol 1e-10 atol 1e-10",
       {{91, 6, 1166, 0, 0, 0, 0}, {2.3715422214612301, 0.40808835848393143}, {}}},
      {"Dormand-Prince 8(5,3) (DOP853)/cart-pole rtol 1e-10 atol 1e-10",
       {{176, 22, 2378, 0, 0, 0, 0},
        {2.8224917101735931, 7.8086842864861321, -0.0097218000656433146, 0.33702204980246153},
        {}}},
      {"Dormand-Prince 8(5,3) (DOP853)/forced Duffing rtol 1e-10 atol 1e-10",
       {{237, 4, 2894, 0, 0, 0, 0}, {-0.50859329027853273, 1.2934096360510239}, {}}},
      {"Dormand-Prince 8(5,3) (DOP853)/pendulum backward",
       {{53, 4, 686, 0, 0, 0, 0}, {2.3715422903998702, -0.40808816812097415}, {}}},
      {"Dormand-Prince 8(5,3) (DOP853)/pendulum t_eval",
       {{53, 4, 701, 0, 0, 0, 0},
        {2.3715422903998702, 0.40808816812097415},
        {2.5, 0, 2.4239485286861551, -0.30914898113212202, -0.77324108198296537, -1.741720003161018,
         -0.89872270050550318, 1.6874558543007518, 1.5179390834968234, -1.3068865488456787,
         2.3272022177820917, 0.47923213568256068, 2.3715422903998702, 0.40808816812097415}}},
      {"Dormand-Prince 8(5,3) (DOP853)/pendulum event",
       {{9, 1, 125, 0, 0, 0, 0},
        {-8.3266726846886741e-17, -1.89796923678151},
        {2.5807907170742772}}},
      {"Dormand-Prince 8(5,3) (DOP853)/pendulum initial dt 0.05",
       {{53, 3, 673, 0, 0, 0, 0}, {2.3715423222550087, 0.4080880799284628}, {}}},
      {"Verner 7(6)/pendulum rtol 1e-06 atol 1e-06",
       {{45, 4, 492, 0, 0, 0, 0}, {2.3715435668873361, 0.40808494005320634}, {}}},
      {"Verner 7(6)/cart-pole rtol 1e-06 atol 1e-06",
       {{77, 8, 852, 0, 0, 0, 0},
        {2.8280881493239809, 7.8131048327073858, -0.0094829516633091523, 0.33783018221941302},
        {}}},
      {"Verner 7(6)/forced Duffing rtol 1e-06 atol 1e-06",
       {{110, 9, 1192, 0, 0, 0, 0}, {-0.50859333302860932, 1.293409676188245}, {}}},
      {"Verner 7(6)/pendulum rtol 1e-10 atol 1e-10",
       {{159, 1, 1602, 0, 0, 0, 0}, {2.3715422210875308, 0.40808835969169616}, {}}},
      {"Verner 7(6)/cart-pole rtol 1e-10 atol 1e-10",
       {{286, 0, 2862, 0, 0, 0, 0},
        {2.8224917242377989, 7.8086842976926354, -0.0097217994077842297, 0.33702205186295747},
        {}}},
      {"Verner 7(6)/forced Duffing rtol 1e-10 atol 1e-10",
       {{405, 5, 4102, 0, 0, 0, 0}, {-0.50859329026307198, 1.293409636049452}, {}}},
      {"Verner 7(6)/pendulum backward",
       {{84, 4, 882, 0, 0, 0, 0}, {2.3715422242224213, -0.40808835054109738}, {}}},
      {"Verner 7(6)/pendulum t_eval",
       {{84, 4, 907, 0, 0, 0, 0},
        {2.3715422242224213, 0.40808835054109738},
        {2.5, 0, 2.4239485285827733, -0.30914898122633139, -0.77324108333814756,
         -1.7417200040302794, -0.89872275195973583, 1.6874558240141246, 1.5179392469560127,
         -1.3068864416236057, 2.3272021448010602, 0.47923231437231495, 2.3715422242224213,
         0.40808835054109738}}},
      {"Verner 7(6)/pendulum event",
       {{12, 0, 127, 0, 0, 0, 0},
        {-1.8318679906315083e-15, -1.8979692386257272},
        {2.5807907163695942}}},
      {"Verner 7(6)/pendulum initial dt 0.05",
       {{84, 5, 891, 0, 0, 0, 0}, {2.3715422243609674, 0.40808835009001082}, {}}},
      {"Verner 9(8)/pendulum rtol 1e-06 atol 1e-06",
       {{28, 0, 450, 0, 0, 0, 0}, {2.3715414003493747, 0.40809462184575346}, {}}},
      {"Verner 9(8)/cart-pole rtol 1e-06 atol 1e-06",
       {{55, 5, 962, 0, 0, 0, 0},
        {2.8215362451452006, 7.8079230046840058, -0.0097626682995793097, 0.33688244953177815},
        {}}},
      {"Verner 9(8)/forced Duffing rtol 1e-06 atol 1e-06",
       {{71, 4, 1202, 0, 0, 0, 0}, {-0.50859323696337388, 1.2934096095650056}, {}}},
      {"Verner 9(8)/pendulum rtol 1e-10 atol 1e-10",
       {{71, 0, 1138, 0, 0, 0, 0}, {2.3715422209550687, 0.40808836008960692}, {}}},
      {"Verner 9(8)/cart-pole rtol 1e-10 atol 1e-10",
       {{142, 6, 2370, 0, 0, 0, 0},
        {2.8224916643388176, 7.8086842499493923, -0.009721802021866453, 0.33702204312621564},
        {}}},
      {"Verner 9(8)/forced Duffing rtol 1e-10 atol 1e-10",
       {{184, 6, 3042, 0, 0, 0, 0}, {-0.50859329026210343, 1.2934096360445593}, {}}},
      {"Verner 9(8)/pendulum backward",
       {{44, 0, 706, 0, 0, 0, 0}, {2.3715422051760653, -0.4080883977963814}, {}}},
      {"Verner 9(8)/pendulum t_eval",
       {{44, 0, 726, 0, 0, 0, 0},
        {2.3715422051760653, 0.4080883977963814},
        {2.5, 0, 2.4239485285848801, -0.30914898122880247, -0.77324108357156796,
         -1.7417200046741603, -0.89872276902154058, 1.6874558203384649, 1.5179392956851436,
         -1.3068864090281562, 2.3272021209555223, 0.47923236313327905, 2.3715422051760653,
         0.4080883977963814}}},
      {"Verner 9(8)/pendulum event",
       {{8, 0, 134, 0, 0, 0, 0},
        {-9.9920072216264089e-16, -1.8979692422270555},
        {2.5807907166239334}}},
      {"Verner 9(8)/pendulum initial dt 0.05",
       {{45, 0, 721, 0, 0, 0, 0}, {2.3715422216175099, 0.4080883590863949}, {}}},
      // Re-recorded after the Rosenbrock end check (RELIABILITY.md 27): one F and one J more
      // per run, those at the last step's end (per piece for the stick-slip run); with finite
      // differences each J is now differenced at the step's end with the step just taken, which
      // moves the final states of those runs in their ninth digit.
      {"Rodas4/stiff mass-spring c 1e2 rtol 1e-06 atol 1e-09",
       {{264, 9, 1631, 265, 273, 0, 0}, {2.112910836595858e-18, -1.4246431619081775e-17}, {}}},
      {"Rodas4/stiff mass-spring c 1e2 finite differences rtol 1e-06 atol 1e-09",
       {{268, 14, 2486, 269, 282, 0, 269}, {2.1117446702117594e-18, -1.4374191322979177e-17}, {}}},
      {"Rodas4/stiff mass-spring c 1e2 rtol 1e-10 atol 1e-12",
       {{2056, 12, 12398, 2057, 2068, 0, 0},
        {2.7807695415108739e-20, -4.5611475195216899e-18},
        {}}},
      {"Rodas4/stiff mass-spring c 1e2 finite differences rtol 1e-10 atol 1e-12",
       {{2105, 48, 19189, 2106, 2153, 0, 2106},
        {2.4957390455423241e-20, -4.4160535306158161e-18},
        {}}},
      {"Rodas4/stiff mass-spring c 1e4 rtol 1e-06 atol 1e-09",
       {{148, 0, 890, 149, 148, 0, 0}, {3.2071077714980178e-06, -3.20742854973339e-06}, {}}},
      {"Rodas4/stiff mass-spring c 1e4 finite differences rtol 1e-06 atol 1e-09",
       {{150, 5, 1379, 151, 155, 0, 151}, {3.2071043407306708e-06, -3.2074251186119015e-06}, {}}},
      {"Rodas4/stiff mass-spring c 1e4 rtol 1e-10 atol 1e-12",
       {{10260, 2, 61572, 10261, 10262, 0, 0},
        {3.2070378504451051e-06, -3.2073586216867342e-06},
        {}}},
      {"Rodas4/stiff mass-spring c 1e4 finite differences rtol 1e-10 atol 1e-12",
       {{10281, 8, 92573, 10282, 10289, 0, 10282},
        {3.2070378482541095e-06, -3.2073586195001398e-06},
        {}}},
      {"Rodas4/Robertson rtol 1e-06 atol 1e-10",
       {{84, 2, 516, 85, 86, 0, 0},
        {0.71582704565099464, 9.1855338559669517e-06, 0.28416376881515026},
        {}}},
      {"Rodas4/Robertson finite differences rtol 1e-06 atol 1e-10",
       {{84, 2, 855, 85, 86, 0, 85},
        {0.71582704570038924, 9.1855338565545164e-06, 0.28416376876575405},
        {}}},
      {"Rodas4/Robertson rtol 1e-10 atol 1e-14",
       {{3036, 2, 18228, 3037, 3038, 0, 0},
        {0.71582706871900226, 9.1855347630356071e-06, 0.28416374574623454},
        {}}},
      {"Rodas4/Robertson finite differences rtol 1e-10 atol 1e-14",
       {{3035, 2, 30365, 3036, 3037, 0, 3036},
        {0.71582706871904667, 9.185534762960001e-06, 0.2841637457461873},
        {}}},
      {"backward Euler/stiff mass-spring dt 1e-2",
       {{100, 0, 145, 145, 145, 145, 0}, {-5.2002583199787036e-29, -1.388310160982845e-24}, {}}},
      {"backward Euler/stiff mass-spring dt 1",
       {{10, 0, 20, 20, 20, 20, 0}, {-9.9471890485975609e-23, 9.0021294936924088e-21}, {}}},
      {"implicit midpoint/stiff mass-spring dt 1e-2",
       {{100, 0, 157, 157, 157, 157, 0}, {-4.3035383513196052e-21, 3.5944655474217121e-19}, {}}},
      {"implicit midpoint/stiff mass-spring dt 1",
       {{10, 0, 39, 39, 39, 39, 0}, {0.0060963906644474868, 0.32099901653370039}, {}}},
      {"trapezoidal rule/stiff mass-spring dt 1e-2",
       {{100, 0, 262, 162, 162, 162, 0}, {-4.3063964414182257e-21, 3.6045414556912867e-19}, {}}},
      {"trapezoidal rule/stiff mass-spring dt 1",
       {{10, 0, 50, 40, 40, 40, 0}, {0.0061554938933068397, 0.32252610580159813}, {}}},
      {"semi-implicit Euler/pendulum dt 1e-2",
       {{1000, 0, 1000, 0, 0, 0, 0}, {2.4695060613954487, 0.19611176590398438}, {}}},
      {"semi-implicit Euler/cart-pole dt 1e-2",
       {{1000, 0, 1000, 0, 0, 0, 0},
        {5.972717365649177, 1.0219929924315143, -0.088746041148689891, -0.066238171579493854},
        {}}},
      {"symplectic Euler/pendulum dt 1e-2",
       {{1000, 0, 2000, 0, 0, 0, 0}, {2.4695060613954487, 0.19611176590398438}, {}}},
      {"symplectic Euler/cart-pole dt 1e-2",
       {{1000, 0, 5823, 0, 0, 0, 0},
        {2.8569249000775425, 7.8180214641198358, -0.010507078752945889, 0.3410629679088244},
        {}}},
      {"Stormer-Verlet/pendulum dt 1e-2",
       {{1000, 0, 3000, 0, 0, 0, 0}, {2.4685338117470899, 0.19608920875102578}, {}}},
      {"Stormer-Verlet/cart-pole dt 1e-2",
       {{1000, 0, 6377, 0, 0, 0, 0},
        {2.8207025737595028, 7.8060230018693932, -0.0097923377063615421, 0.33657555303677472},
        {}}},
      {"Dormand-Prince 5(4)/stick-slip",
       {{673, 0, 4046, 0, 0, 0, 0},
        {0.38600000000339207, 0},
        {3.1415926535897669, 6.2831853071794139, 9.4247779607687576}}},
      // Re-recorded when each mode became a closed system with the model's analytic
      // Jacobians (until then Rodas4 differenced F, and the pieces' Jacobian and LU counts
      // were not summed): 2436 -> 2435 steps; turning points within 4e-13 of k pi either way.
      {"Rodas4/stick-slip",
       {{2435, 0, 14618, 2439, 2435, 0, 0},
        {0.38599999999938284, 0},
        {3.1415926535901617, 6.2831853071803883, 9.4247779607712427}}},
  };
  return table;
}

}  // namespace
