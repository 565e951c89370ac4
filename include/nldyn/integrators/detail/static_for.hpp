// SPDX-License-Identifier: MIT
#pragma once

#include <type_traits>
#include <utility>

namespace nldyn::detail {

// The unrolled loops of the Runge-Kutta engine must disappear into their caller: Clang does
// not inline a recursion this deep on its own and then calls every stage out of line (1.6x
// slower RK4 on the pendulum, BENCHMARKS.md).
// The bodies passed to it need the same: a lambda that evaluates a model as large as the
// cart-pole's was kept out of line by Clang 14 (one call per stage, RK4 cart-pole 1.18x the
// plain loop), so they are declared with NLDYN_DETAIL_INLINE_LAMBDA after the parameters.
#if defined(__GNUC__) || defined(__clang__)
#define NLDYN_DETAIL_ALWAYS_INLINE __attribute__((always_inline)) inline
#define NLDYN_DETAIL_INLINE_LAMBDA __attribute__((always_inline))
#else
#define NLDYN_DETAIL_ALWAYS_INLINE inline
#define NLDYN_DETAIL_INLINE_LAMBDA
#endif

/// Calls f(std::integral_constant<int, i>{}) for i = Begin, ..., End - 1, unrolled at compile
/// time so that each call sees its index as a constant expression.
template <int Begin, int End, class Function>
NLDYN_DETAIL_ALWAYS_INLINE constexpr void static_for(Function&& f) {
  if constexpr (Begin < End) {
    f(std::integral_constant<int, Begin>{});
    static_for<Begin + 1, End>(std::forward<Function>(f));
  }
}

}  // namespace nldyn::detail
