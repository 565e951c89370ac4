// SPDX-License-Identifier: MIT
#pragma once

// The "many methods" unit of a user's application (issue 24): a unit that, besides the code
// it times, instantiates every method of nldyn on the pendulum and the cart-pole, so that
// g++'s unit-wide inlining budget is spent as it would be in an application that uses
// several methods. Nothing runs unless the unit calls instantiate_everything(). A unit that
// never calls it (the benchmarks) defines NLDYN_BENCH_KEEP_ALL_METHODS before including this
// header, and the function is emitted anyway (attribute `used`). The instruction gate calls
// it (kernel instantiate_everything) and does without the attribute, which changes g++'s
// inlining in the rest of the unit (BENCHMARKS.md, section 3). The gate's many-methods
// kernels (gate_kernels.cpp) and the many-methods builds of the fixed-step and adaptive
// benchmarks share this list.

#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/steppers/rosenbrock.hpp>

#include "benchmark_support.hpp"

#if defined(__GNUC__) && NLDYN_BENCH_KEEP_ALL_METHODS
#define NLDYN_BENCH_KEEP_ALL_METHODS_ATTRIBUTE __attribute__((used))
#else
#define NLDYN_BENCH_KEEP_ALL_METHODS_ATTRIBUTE
#endif

namespace nldyn::bench {
// Local to the including unit, as if written in it (the list stood in gate_kernels.cpp's
// unnamed namespace before it was shared).
namespace {

/// One integration over [0, 1] with `Method` (fixed step dt, or adaptive when dt = 0).
template <class Method, class System, class State>
double instantiate(const System& system, const State& x0, double dt) {
  IntegrateOptions<double> options;
  options.dt = dt;
  return integrate(Method{}, system, x0, 0.0, 1.0, options).x(0);
}

/// Every method of nldyn on `system`: the explicit fixed-step and adaptive Runge-Kutta
/// methods, the Rosenbrock, TR-BDF2 and implicit fixed-step methods, and the
/// structure-preserving ones.
template <class System, class State>
double instantiate_all_methods(const System& s, const State& x0) {
  return instantiate<ExplicitEuler>(s, x0, 0.1) + instantiate<Heun>(s, x0, 0.1) +
         instantiate<ExplicitMidpoint>(s, x0, 0.1) + instantiate<Ralston3>(s, x0, 0.1) +
         instantiate<ThreeEighthsRule>(s, x0, 0.1) + instantiate<RungeKutta4>(s, x0, 0.1) +
         instantiate<DormandPrince54>(s, x0, 0) + instantiate<BogackiShampine32>(s, x0, 0) +
         instantiate<Tsitouras54>(s, x0, 0) + instantiate<DormandPrince853>(s, x0, 0) +
         instantiate<Verner76>(s, x0, 0) + instantiate<Verner98>(s, x0, 0) +
         instantiate<Rodas4>(s, x0, 0) + instantiate<TrBdf2>(s, x0, 0) +
         instantiate<BackwardEuler>(s, x0, 0.1) + instantiate<Trapezoidal>(s, x0, 0.1) +
         instantiate<ImplicitMidpoint>(s, x0, 0.1) + instantiate<SemiImplicitEuler>(s, x0, 0.1) +
         instantiate<SymplecticEuler>(s, x0, 0.1) + instantiate<StormerVerlet>(s, x0, 0.1);
}

/// Every method on the pendulum and on the cart-pole, as the benchmarks build them.
NLDYN_BENCH_NOINLINE NLDYN_BENCH_KEEP_ALL_METHODS_ATTRIBUTE double instantiate_everything() {
  return instantiate_all_methods(pendulum_system(), Pendulum<>::State(1.0, 0.0)) +
         instantiate_all_methods(cart_pole_system(), CartPole<>::State(0.1, 0, 0, 0));
}

}  // namespace
}  // namespace nldyn::bench
