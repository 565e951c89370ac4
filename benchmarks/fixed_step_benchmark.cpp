// SPDX-License-Identifier: MIT
// Fixed-step RK4, 10^6 steps of dt = 1e-3: the frictionless pendulum from theta0 = 2.5 and the
// cart-pole from theta0 = 0.1 with F = 0. nldyn::RungeKutta4 against a hand-written
// plain-double loop with the same arithmetic, the same loop on Eigen vectors, and
// Boost.Odeint's runge_kutta4 and runge_kutta4_classic on std::array, and nldyn as a closed
// loop steps it (one integrate call per dt, the ClosedLoopStepper). The counter "steps"
// lets the report divide the time per iteration into ns/step; "x0_final" is the final angle,
// so a reader can see that every variant computed the same thing.
#include <array>
#include <cstdint>

#include <benchmark/benchmark.h>

#include <nldyn/integrators/closed_loop_stepper.hpp>

#include "benchmark_support.hpp"

// The many-methods build (nldyn_fixed_step_benchmark_many_methods) times the same cases in a
// unit that also instantiates every method on both models, as an application's unit would.
#if NLDYN_BENCH_MANY_METHODS
#define NLDYN_BENCH_KEEP_ALL_METHODS 1
#include "many_methods.hpp"
#endif

namespace {
using nldyn::bench::kFixedStep;
using nldyn::bench::kFixedSteps;

void report(benchmark::State& state, double final_angle) {
  state.counters["steps"] = static_cast<double>(kFixedSteps);
  state.counters["x0_final"] = final_angle;
}

// ---- nldyn ---------------------------------------------------------------------------------

void BM_Rk4Pendulum_nldyn(benchmark::State& state) {
  const auto system = nldyn::bench::pendulum_system();
  const nldyn::Pendulum<>::State x0(nldyn::bench::kPendulumTheta0, 0.0);
  double angle = 0.0;
  for (auto _ : state) {
    auto result =
        nldyn::bench::nldyn_fixed<nldyn::RungeKutta4>(system, x0, kFixedStep, kFixedSteps);
    benchmark::DoNotOptimize(result.x);
    angle = result.x(0);
  }
  report(state, angle);
}
BENCHMARK(BM_Rk4Pendulum_nldyn)->Unit(benchmark::kMillisecond);

void BM_Rk4CartPole_nldyn(benchmark::State& state) {
  const auto system = nldyn::bench::cart_pole_system();
  const nldyn::CartPole<>::State x0(nldyn::bench::kCartPoleTheta0, 0.0, 0.0, 0.0);
  double angle = 0.0;
  for (auto _ : state) {
    auto result =
        nldyn::bench::nldyn_fixed<nldyn::RungeKutta4>(system, x0, kFixedStep, kFixedSteps);
    benchmark::DoNotOptimize(result.x);
    angle = result.x(0);
  }
  report(state, angle);
}
BENCHMARK(BM_Rk4CartPole_nldyn)->Unit(benchmark::kMillisecond);

// The same runs as a closed loop steps them: one call per dt with the input chosen anew
// each step (here the same zero input, so the trajectory is the one above): one integrate
// call per dt, and the ClosedLoopStepper. The state is a local of the loop, as in a user's
// loop: Eigen's fixed-size vectors are passed by hidden reference, so a by-value parameter
// assigned in the loop would stay in memory (BENCHMARKS.md, section 1).
template <class Model>
NLDYN_BENCH_NOINLINE typename Model::State per_dt_integrate(const Model& model,
                                                            const typename Model::State& x0) {
  typename Model::State x = x0;
  nldyn::IntegrateOptions<double> options;
  options.dt = kFixedStep;
  const typename Model::Input u = Model::Input::Zero();
  for (std::int64_t k = 0; k < kFixedSteps; ++k) {
    const auto system = nldyn::with_input(model, u);
    x = nldyn::integrate(nldyn::RungeKutta4{}, system, x, static_cast<double>(k) * kFixedStep,
                         static_cast<double>(k + 1) * kFixedStep, options)
            .x;
  }
  return x;
}

template <class Model>
NLDYN_BENCH_NOINLINE typename Model::State stepping_object(const Model& model,
                                                           const typename Model::State& x0) {
  typename Model::State x = x0;
  nldyn::ClosedLoopStepper<nldyn::RungeKutta4, Model> stepper(model, kFixedStep);
  const typename Model::Input u = Model::Input::Zero();
  for (std::int64_t k = 0; k < kFixedSteps; ++k) x = stepper.step(x, u).x;
  return x;
}

template <class Model, class Run>
void run_closed_loop(benchmark::State& state, const typename Model::State& x0, Run run) {
  const Model model = nldyn::bench::opaque(Model{});
  double angle = 0.0;
  for (auto _ : state) {
    auto x = run(model, x0);
    benchmark::DoNotOptimize(x);
    angle = x(0);
  }
  report(state, angle);
}

void BM_Rk4Pendulum_nldyn_per_dt(benchmark::State& state) {
  run_closed_loop<nldyn::Pendulum<>>(state, {nldyn::bench::kPendulumTheta0, 0.0},
                                     per_dt_integrate<nldyn::Pendulum<>>);
}
BENCHMARK(BM_Rk4Pendulum_nldyn_per_dt)->Unit(benchmark::kMillisecond);

void BM_Rk4Pendulum_nldyn_stepper(benchmark::State& state) {
  run_closed_loop<nldyn::Pendulum<>>(state, {nldyn::bench::kPendulumTheta0, 0.0},
                                     stepping_object<nldyn::Pendulum<>>);
}
BENCHMARK(BM_Rk4Pendulum_nldyn_stepper)->Unit(benchmark::kMillisecond);

void BM_Rk4CartPole_nldyn_per_dt(benchmark::State& state) {
  run_closed_loop<nldyn::CartPole<>>(state, {nldyn::bench::kCartPoleTheta0, 0.0, 0.0, 0.0},
                                     per_dt_integrate<nldyn::CartPole<>>);
}
BENCHMARK(BM_Rk4CartPole_nldyn_per_dt)->Unit(benchmark::kMillisecond);

void BM_Rk4CartPole_nldyn_stepper(benchmark::State& state) {
  run_closed_loop<nldyn::CartPole<>>(state, {nldyn::bench::kCartPoleTheta0, 0.0, 0.0, 0.0},
                                     stepping_object<nldyn::CartPole<>>);
}
BENCHMARK(BM_Rk4CartPole_nldyn_stepper)->Unit(benchmark::kMillisecond);

// ---- plain loops ---------------------------------------------------------------------------

// `plain`: the loop of benchmark_support.hpp compiled in this unit, with this unit's flags
// (the compilers may vectorise it); `plain_scalar`: the same loop compiled without
// auto-vectorisation in plain_scalar_rk4.cpp.
template <class Rhs, std::size_t N, class Run>
void run_plain(benchmark::State& state, const Rhs& rhs, const std::array<double, N>& x0, Run run) {
  double angle = 0.0;
  for (auto _ : state) {
    auto x = run(rhs, x0, kFixedStep, kFixedSteps);
    benchmark::DoNotOptimize(x);
    angle = x[0];
  }
  report(state, angle);
}

template <class Rhs, std::size_t N>
std::array<double, N> plain_in_this_unit(const Rhs& rhs, const std::array<double, N>& x0, double h,
                                         std::int64_t steps) {
  return nldyn::bench::plain_rk4(rhs, x0, h, steps);
}

template <class Rhs, std::size_t N>
std::array<double, N> plain_scalar(const Rhs& rhs, const std::array<double, N>& x0, double h,
                                   std::int64_t steps) {
  return nldyn::bench::plain_scalar_rk4(rhs, x0, h, steps);
}

void BM_Rk4Pendulum_plain(benchmark::State& state) {
  run_plain(state, nldyn::bench::plain_pendulum(), nldyn::bench::pendulum_x0(),
            plain_in_this_unit<nldyn::bench::PlainPendulum, 2>);
}
BENCHMARK(BM_Rk4Pendulum_plain)->Unit(benchmark::kMillisecond);

void BM_Rk4Pendulum_plain_scalar(benchmark::State& state) {
  run_plain(state, nldyn::bench::plain_pendulum(), nldyn::bench::pendulum_x0(),
            plain_scalar<nldyn::bench::PlainPendulum, 2>);
}
BENCHMARK(BM_Rk4Pendulum_plain_scalar)->Unit(benchmark::kMillisecond);

void BM_Rk4CartPole_plain(benchmark::State& state) {
  run_plain(state, nldyn::bench::plain_cart_pole(), nldyn::bench::cart_pole_x0(),
            plain_in_this_unit<nldyn::bench::PlainCartPole, 4>);
}
BENCHMARK(BM_Rk4CartPole_plain)->Unit(benchmark::kMillisecond);

void BM_Rk4CartPole_plain_scalar(benchmark::State& state) {
  run_plain(state, nldyn::bench::plain_cart_pole(), nldyn::bench::cart_pole_x0(),
            plain_scalar<nldyn::bench::PlainCartPole, 4>);
}
BENCHMARK(BM_Rk4CartPole_plain_scalar)->Unit(benchmark::kMillisecond);

template <class Rhs, int N>
void run_eigen(benchmark::State& state, const Rhs& rhs, const Eigen::Matrix<double, N, 1>& x0) {
  double angle = 0.0;
  for (auto _ : state) {
    auto x = nldyn::bench::eigen_rk4<Rhs, N>(rhs, x0, kFixedStep, kFixedSteps);
    benchmark::DoNotOptimize(x);
    angle = x(0);
  }
  report(state, angle);
}

void BM_Rk4Pendulum_eigenloop(benchmark::State& state) {
  run_eigen<nldyn::bench::PlainPendulum, 2>(state, nldyn::bench::plain_pendulum(),
                                            Eigen::Vector2d(nldyn::bench::kPendulumTheta0, 0.0));
}
BENCHMARK(BM_Rk4Pendulum_eigenloop)->Unit(benchmark::kMillisecond);

void BM_Rk4CartPole_eigenloop(benchmark::State& state) {
  run_eigen<nldyn::bench::PlainCartPole, 4>(
      state, nldyn::bench::plain_cart_pole(),
      Eigen::Vector4d(nldyn::bench::kCartPoleTheta0, 0.0, 0.0, 0.0));
}
BENCHMARK(BM_Rk4CartPole_eigenloop)->Unit(benchmark::kMillisecond);

// ---- Boost.Odeint --------------------------------------------------------------------------

#if NLDYN_BENCH_HAVE_ODEINT
template <template <class> class Stepper, class Rhs, std::size_t N>
void run_odeint(benchmark::State& state, const Rhs& rhs, const std::array<double, N>& x0) {
  double angle = 0.0;
  for (auto _ : state) {
    auto x = nldyn::bench::odeint_fixed<Stepper<std::array<double, N>>>(rhs, x0, kFixedStep,
                                                                        kFixedSteps);
    benchmark::DoNotOptimize(x);
    angle = x[0];
  }
  report(state, angle);
}

template <class State>
using OdeintRk4 = boost::numeric::odeint::runge_kutta4<State>;
template <class State>
using OdeintRk4Classic = boost::numeric::odeint::runge_kutta4_classic<State>;

void BM_Rk4Pendulum_odeint_rk4(benchmark::State& state) {
  run_odeint<OdeintRk4>(state, nldyn::bench::plain_pendulum(), nldyn::bench::pendulum_x0());
}
BENCHMARK(BM_Rk4Pendulum_odeint_rk4)->Unit(benchmark::kMillisecond);

void BM_Rk4Pendulum_odeint_rk4classic(benchmark::State& state) {
  run_odeint<OdeintRk4Classic>(state, nldyn::bench::plain_pendulum(), nldyn::bench::pendulum_x0());
}
BENCHMARK(BM_Rk4Pendulum_odeint_rk4classic)->Unit(benchmark::kMillisecond);

void BM_Rk4CartPole_odeint_rk4(benchmark::State& state) {
  run_odeint<OdeintRk4>(state, nldyn::bench::plain_cart_pole(), nldyn::bench::cart_pole_x0());
}
BENCHMARK(BM_Rk4CartPole_odeint_rk4)->Unit(benchmark::kMillisecond);

void BM_Rk4CartPole_odeint_rk4classic(benchmark::State& state) {
  run_odeint<OdeintRk4Classic>(state, nldyn::bench::plain_cart_pole(),
                               nldyn::bench::cart_pole_x0());
}
BENCHMARK(BM_Rk4CartPole_odeint_rk4classic)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

BENCHMARK_MAIN();
