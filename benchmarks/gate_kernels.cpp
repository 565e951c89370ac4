// SPDX-License-Identifier: MIT
// The kernels of the instruction gate (instruction_gate.sh): each runs one integration whose
// number of accepted steps grows with its argument, and prints that number, so that
// callgrind's instruction counts of two run lengths, differenced and divided by the difference
// in accepted steps, give the instructions per accepted step with start-up removed exactly.
// Needs nldyn only (no Google Benchmark, no Boost), so that the gate builds anywhere.
//
//     gate_kernels <kernel> <n>     kernel: one of the names printed by `gate_kernels list`
//
//   rk4_pendulum, rk4_cart_pole   nldyn::RungeKutta4 through nldyn::integrate, n steps of
//                                 dt = 1e-3, on the problems of the fixed-step benchmark
//   rk4_cart_pole_per_dt          (many-methods unit only) the same, one integrate call per
//                                 dt, as closed-loop use steps it
//   rk4_cart_pole_stepper         (many-methods unit only) the same through ClosedLoopStepper
//   dp54_pendulum                 nldyn::DormandPrince54, rtol = atol = 1e-8, on the
//                                 frictionless pendulum from theta0 = 2.5 over n periods
//   rodas4_stiff                  nldyn::Rodas4 on the stiff case of stiff_benchmark.cpp, with
//                                 its tolerances and 40 outputs, solved n times over: a whole
//                                 solve's cost, set-up included, per accepted step
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <nldyn/integrators/closed_loop_stepper.hpp>
#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/steppers/rosenbrock.hpp>
#include <nldyn/models/duffing.hpp>

#include "benchmark_support.hpp"
#if NLDYN_GATE_MANY_METHODS
// Every method on the pendulum and the cart-pole, instantiated beside the kernels (run only
// as the kernel instantiate_everything).
#include "many_methods.hpp"
#endif

namespace {
using namespace nldyn::bench;

struct Outcome {
  std::int64_t accepted_steps;
  double x0;  // the final state's first component, printed so that no work is optimised out
};

template <class Result>
Outcome outcome(const Result& result) {
  if (!result.ok()) {
    std::fprintf(stderr, "integration failed: %s at t = %g\n", nldyn::to_string(result.status),
                 static_cast<double>(result.t));
    std::exit(1);
  }
  return {result.statistics.accepted_steps, result.x(0)};
}

NLDYN_BENCH_NOINLINE Outcome dp54_pendulum(std::int64_t periods) {
  const double period = 4.0 * std::comp_ellint_1(std::sin(kPendulumTheta0 / 2.0));
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-8;
  options.atol = 1e-8;
  const nldyn::Pendulum<>::State x0(kPendulumTheta0, 0.0);
  return outcome(nldyn::integrate(nldyn::DormandPrince54{}, pendulum_system(), x0, 0.0,
                                  static_cast<double>(periods) * period, options));
}

// The stiff case of stiff_benchmark.cpp (BM_Stiff_nldyn_rodas4): m y'' + c y' + k (y + a^2 y^3)
// = 0 with m = 1, k = c = 1e4, a = 1 from (1, 0) over [0, 10], rtol 1e-6, atol 1e-10, output
// at 40 log-spaced times in [1e-4, 10].
NLDYN_BENCH_NOINLINE Outcome rodas4_stiff(std::int64_t solves) {
  const auto system = opaque(
      nldyn::unforced(nldyn::Duffing<>(nldyn::DuffingParameters<double>{1.0, 1e4, 1e4, 1.0})));
  const nldyn::Duffing<>::State x0(1.0, 0.0);
  constexpr int kOutputs = 40;
  nldyn::IntegrateOptions<double> options;
  options.rtol = 1e-6;
  options.atol = 1e-10;
  for (int i = 0; i < kOutputs; ++i) {
    options.t_eval.push_back(std::pow(10.0, -4.0 + 5.0 * i / (kOutputs - 1)));
  }
  options.t_eval.back() = 10.0;
  Outcome total{0, 0.0};
  for (std::int64_t solve = 0; solve < solves; ++solve) {
    const Outcome one = outcome(nldyn::integrate(nldyn::Rodas4{}, system, x0, 0.0, 10.0, options));
    total.accepted_steps += one.accepted_steps;
    total.x0 = one.x0;
  }
  return total;
}

#if NLDYN_GATE_MANY_METHODS
// RK4 on the cart-pole as a closed loop steps it, one call per dt with the input given anew
// (zero here, so the trajectory is rk4_cart_pole's): through integrate, and through the
// ClosedLoopStepper.
NLDYN_BENCH_NOINLINE Outcome rk4_cart_pole_per_dt(std::int64_t steps) {
  const nldyn::CartPole<> model = opaque(nldyn::CartPole<>{});
  nldyn::IntegrateOptions<double> options;
  options.dt = kFixedStep;
  nldyn::CartPole<>::State x(kCartPoleTheta0, 0.0, 0.0, 0.0);
  const nldyn::CartPole<>::Input u = nldyn::CartPole<>::Input::Zero();
  for (std::int64_t k = 0; k < steps; ++k) {
    x = nldyn::integrate(nldyn::RungeKutta4{}, nldyn::with_input(model, u), x,
                         static_cast<double>(k) * kFixedStep,
                         static_cast<double>(k + 1) * kFixedStep, options)
            .x;
  }
  return {steps, x(0)};
}

NLDYN_BENCH_NOINLINE Outcome rk4_cart_pole_stepper(std::int64_t steps) {
  nldyn::ClosedLoopStepper<nldyn::RungeKutta4, nldyn::CartPole<>> stepper(
      opaque(nldyn::CartPole<>{}), kFixedStep);
  nldyn::CartPole<>::State x(kCartPoleTheta0, 0.0, 0.0, 0.0);
  const nldyn::CartPole<>::Input u = nldyn::CartPole<>::Input::Zero();
  for (std::int64_t k = 0; k < steps; ++k) x = stepper.step(x, u).x;
  return {steps, x(0)};
}
#endif

Outcome run(const char* kernel, std::int64_t n) {
  if (std::strcmp(kernel, "rk4_pendulum") == 0) {
    const nldyn::Pendulum<>::State x0(kPendulumTheta0, 0.0);
    return outcome(nldyn_fixed<nldyn::RungeKutta4>(pendulum_system(), x0, kFixedStep, n));
  }
  if (std::strcmp(kernel, "rk4_cart_pole") == 0) {
    const nldyn::CartPole<>::State x0(kCartPoleTheta0, 0.0, 0.0, 0.0);
    return outcome(nldyn_fixed<nldyn::RungeKutta4>(cart_pole_system(), x0, kFixedStep, n));
  }
  if (std::strcmp(kernel, "dp54_pendulum") == 0) return dp54_pendulum(n);
  if (std::strcmp(kernel, "rodas4_stiff") == 0) return rodas4_stiff(n);
#if NLDYN_GATE_MANY_METHODS
  if (std::strcmp(kernel, "rk4_cart_pole_per_dt") == 0) return rk4_cart_pole_per_dt(n);
  if (std::strcmp(kernel, "rk4_cart_pole_stepper") == 0) return rk4_cart_pole_stepper(n);
  if (std::strcmp(kernel, "instantiate_everything") == 0) return {0, instantiate_everything()};
#endif
  std::fprintf(stderr, "unknown kernel '%s'\n", kernel);
  std::exit(2);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "list") == 0) {
#if NLDYN_GATE_MANY_METHODS
    std::puts(
        "rk4_pendulum rk4_cart_pole rk4_cart_pole_per_dt rk4_cart_pole_stepper dp54_pendulum "
        "rodas4_stiff");
#else
    std::puts("rk4_pendulum rk4_cart_pole dp54_pendulum rodas4_stiff");
#endif
    return 0;
  }
  if (argc != 3 || std::atoll(argv[2]) < 1) {
    std::fprintf(stderr, "usage: %s <kernel> <n >= 1> | list\n", argv[0]);
    return 2;
  }
  const Outcome result = run(argv[1], std::atoll(argv[2]));
  std::printf("%s %s: accepted steps %lld, final x0 %.17g\n", argv[1], argv[2],
              static_cast<long long>(result.accepted_steps), result.x0);
  return 0;
}
