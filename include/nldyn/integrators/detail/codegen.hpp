// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The code-generation devices of the integrators, in one place, each with its reason. They
/// change no result, only the machine code of the hot loops; BENCHMARKS.md has the figures.
///
/// - NLDYN_DETAIL_ALWAYS_INLINE, NLDYN_DETAIL_INLINE_LAMBDA: the unrolled stage loops and
///   their bodies must disappear into the caller, or Clang calls every stage out of line.
/// - keep_scalar: keeps a stage component out of the SLP vectoriser, which would pack a small
///   state into one SIMD register and make every component wait for the slowest (a sin).
/// - copy_state: per-component copies of small states, so that a copy is never one SIMD load
///   of values just stored one by one (no store forwarding).
/// - finite_state: the finiteness test with one branch per state instead of one per entry.
/// - locals: the step loop keeps t, x and the work counts in locals and stores them in the
///   result when it ends; values that escape to the result or the output are kept in memory.
/// - rejection: the rejection of an adaptive trial is out of line and has one call site; a
///   second call site cost g++ registers in the loop.
/// - NLDYN_DETAIL_UNLIKELY: a failure test inside a step (a non-finite pivot) is laid out off
///   the hot path.
/// - per-call checks (closed-loop use calls integrate once per dt): the argument checks are
///   one inline test each, with their messages built in NLDYN_DETAIL_COLD functions
///   (core/errors.hpp).
/// - NLDYN_ALWAYS_INLINE on the models' f and the closed system (core/always_inline.hpp):
///   the model's f is inlined into every stage whatever else the unit instantiates.
/// - NLDYN_ALWAYS_INLINE on ClosedLoopStepper::step: called out of line, the step returns its
///   outcome through memory, written component by component, and the caller's copy of the
///   state is one SIMD load of it (no store forwarding); inlined, the outcome stays in
///   registers.

#include <type_traits>

#include <Eigen/Core>

#include "nldyn/core/always_inline.hpp"
#include "nldyn/core/scalar_traits.hpp"

#define NLDYN_DETAIL_ALWAYS_INLINE NLDYN_ALWAYS_INLINE
#if defined(__GNUC__) || defined(__clang__)
#define NLDYN_DETAIL_INLINE_LAMBDA __attribute__((always_inline))
#define NLDYN_DETAIL_UNLIKELY(condition) __builtin_expect(static_cast<bool>(condition), 0)
#else
#define NLDYN_DETAIL_INLINE_LAMBDA
#define NLDYN_DETAIL_UNLIKELY(condition) static_cast<bool>(condition)
#endif

namespace nldyn::detail {

/// Calls f(std::integral_constant<int, i>{}) for i = Begin, ..., End - 1, unrolled at compile
/// time so that each call sees its index as a constant expression.
template <int Begin, int End, class Function>
NLDYN_DETAIL_ALWAYS_INLINE constexpr void static_for(Function&& f) {
  if constexpr (Begin < End) {
    f(std::integral_constant<int, Begin>{});
    static_for<Begin + 1, End>(std::forward<Function>(f));
  }
}

/// Small fixed-size states are combined and copied component by component.
template <class State>
inline constexpr bool combine_per_component =
    State::SizeAtCompileTime != Eigen::Dynamic&& State::SizeAtCompileTime <= 16;

/// Emits no instruction; the value must live in a floating-point register ("x" on x86, "w"
/// on Arm; a constraint that allows memory makes Clang store and reload it).
template <class Scalar>
EIGEN_ALWAYS_INLINE void keep_scalar(Scalar& value) {
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__SSE2__) || defined(__aarch64__))
  if constexpr (std::is_same_v<Scalar, double> || std::is_same_v<Scalar, float>) {
#if defined(__SSE2__)
    __asm__("" : "+x"(value));
#else
    __asm__("" : "+w"(value));
#endif
    return;
  }
#endif
  (void)value;
}

/// out = in.
template <class State>
EIGEN_ALWAYS_INLINE void copy_state(State& out, const State& in) {
  if constexpr (combine_per_component<State>) {
    static_for<0, State::SizeAtCompileTime>([&](auto component) NLDYN_DETAIL_INLINE_LAMBDA {
      constexpr Eigen::Index n = decltype(component)::value;
      out.coeffRef(n) = in.coeff(n);
    });
  } else {
    out = in;
  }
}

/// all_finite(x): (v - v) is 0 for finite v and NaN otherwise, so the sum over the
/// components is 0 exactly when all of them are finite. Under -ffinite-math-only the compiler
/// may fold v - v to 0 and NaN == 0 to true, so there the test reads the representation
/// (scalar_traits.hpp, NLDYN_FINITE_MATH_ONLY).
template <class State>
bool finite_state(const State& x) {
#if NLDYN_FINITE_MATH_ONLY
  return all_finite(x);
#else
  using Real = real_scalar_t<typename State::Scalar>;
  Real probe(0);
  for (Eigen::Index i = 0; i < x.size(); ++i) probe += value_of(x.coeff(i)) - value_of(x.coeff(i));
  return probe == Real(0);
#endif
}

}  // namespace nldyn::detail
