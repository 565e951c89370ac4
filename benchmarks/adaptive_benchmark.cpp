// SPDX-License-Identifier: MIT
// Adaptive work-precision: the frictionless pendulum from theta0 = 2.5 at rest over
// t in [0, 1000] (about 100 periods) with rtol = atol = 10^-3, 10^-3.25, ..., 10^-13 (quarter
// decades; the benchmark argument is 4 * decades), for every nldyn adaptive method and for
// Boost.Odeint's controlled runge_kutta_dopri5 and
// runge_kutta_fehlberg78. Counters: right-hand-side evaluations, accepted and rejected steps,
// and the achieved error at t = 1000 (max over both components) against the exact solution
//     theta(t) = 2 asin(k sn(K - t, k)),  theta'(t) = -2 k cn(K - t, k),  k = sin(theta0 / 2),
// with K = K(k) the complete elliptic integral of the first kind (Boost.Math's jacobi_sn/cn).
#include <array>
#include <cmath>
#include <cstdint>

#include <benchmark/benchmark.h>

#include "adaptive_support.hpp"
#include "benchmark_support.hpp"

// The many-methods build (nldyn_adaptive_benchmark_many_methods) times the same cases in a
// unit that also instantiates every method on the pendulum and the cart-pole.
#if NLDYN_BENCH_MANY_METHODS
#define NLDYN_BENCH_KEEP_ALL_METHODS 1
#include "many_methods.hpp"
#endif

#if NLDYN_BENCH_HAVE_ODEINT
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>
#endif

namespace {
constexpr double kT1 = nldyn::bench::kAdaptiveT1;

const std::array<double, 2> kExactFinal = nldyn::bench::exact_pendulum(kT1);

double tolerance_of(const benchmark::State& state) {
  return std::pow(10.0, -static_cast<double>(state.range(0)) / 4.0);
}

void report(benchmark::State& state, double tolerance, double theta, double omega, std::int64_t rhs,
            std::int64_t accepted, std::int64_t rejected) {
  state.counters["tolerance"] = tolerance;
  state.counters["error"] =
      std::max(std::abs(theta - kExactFinal[0]), std::abs(omega - kExactFinal[1]));
  state.counters["rhs_evaluations"] = static_cast<double>(rhs);
  state.counters["accepted_steps"] = static_cast<double>(accepted);
  state.counters["rejected_steps"] = static_cast<double>(rejected);
}

// ---- nldyn ---------------------------------------------------------------------------------

template <class Method>
void BM_Adaptive_nldyn(benchmark::State& state) {
  const double tolerance = tolerance_of(state);
  const auto system = nldyn::bench::pendulum_system();
  const nldyn::Pendulum<>::State x0(nldyn::bench::kPendulumTheta0, 0.0);
  nldyn::IntegrateOptions<double> options;
  options.rtol = tolerance;
  options.atol = tolerance;
  nldyn::IntegrationResult<nldyn::Pendulum<>::State> result;
  for (auto _ : state) {
    result = nldyn::integrate(Method{}, system, x0, 0.0, kT1, options);
    benchmark::DoNotOptimize(result.x);
  }
  if (!result.ok()) state.SkipWithError(nldyn::to_string(result.status));
  const auto& s = result.statistics;
  report(state, tolerance, result.x(0), result.x(1), s.rhs_evaluations, s.accepted_steps,
         s.rejected_steps);
}

// Quarter decades: the time each library needs for an error level is read off the fastest
// run that reaches it, and at 100 periods the error is mostly phase, not monotone in the
// tolerance. With half decades, a run that missed a level by 36% left one that cost 19% more
// as the best for it (BENCHMARKS.md).
#define NLDYN_TOLERANCES DenseRange(12, 52, 1)->Unit(benchmark::kMicrosecond)
BENCHMARK_TEMPLATE(BM_Adaptive_nldyn, nldyn::BogackiShampine32)->NLDYN_TOLERANCES;
BENCHMARK_TEMPLATE(BM_Adaptive_nldyn, nldyn::DormandPrince54)->NLDYN_TOLERANCES;
BENCHMARK_TEMPLATE(BM_Adaptive_nldyn, nldyn::Tsitouras54)->NLDYN_TOLERANCES;
BENCHMARK_TEMPLATE(BM_Adaptive_nldyn, nldyn::DormandPrince853)->NLDYN_TOLERANCES;
BENCHMARK_TEMPLATE(BM_Adaptive_nldyn, nldyn::Verner76)->NLDYN_TOLERANCES;
BENCHMARK_TEMPLATE(BM_Adaptive_nldyn, nldyn::Verner98)->NLDYN_TOLERANCES;

// ---- Boost.Odeint --------------------------------------------------------------------------

#if NLDYN_BENCH_HAVE_ODEINT
using OdeintState = std::array<double, 2>;

// odeint's default controller and initial step 0.01.
template <class ErrorStepper>
void BM_Adaptive_odeint(benchmark::State& state) {
  namespace odeint = boost::numeric::odeint;
  const double tolerance = tolerance_of(state);
  std::int64_t evaluations = 0;
  nldyn::bench::OdeintSteps steps;
  OdeintState x{};
  for (auto _ : state) {
    evaluations = 0;
    auto stepper = odeint::make_controlled<ErrorStepper>(tolerance, tolerance);
    const nldyn::bench::CountingPendulum system{&evaluations, nldyn::bench::plain_pendulum()};
    x = nldyn::bench::pendulum_x0();
    steps = nldyn::bench::odeint_adaptive_loop(stepper, system, x, kT1, 0.01);
    benchmark::DoNotOptimize(x);
  }
  report(state, tolerance, x[0], x[1], evaluations, steps.accepted, steps.rejected);
}

using OdeintDopri5 = boost::numeric::odeint::runge_kutta_dopri5<OdeintState>;
using OdeintFehlberg78 = boost::numeric::odeint::runge_kutta_fehlberg78<OdeintState>;
BENCHMARK_TEMPLATE(BM_Adaptive_odeint, OdeintDopri5)->NLDYN_TOLERANCES;
BENCHMARK_TEMPLATE(BM_Adaptive_odeint, OdeintFehlberg78)->NLDYN_TOLERANCES;
#endif

}  // namespace

BENCHMARK_MAIN();
