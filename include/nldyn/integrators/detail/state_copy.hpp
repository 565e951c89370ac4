// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Copies of small fixed-size states component by component. Stage values are written one
/// component at a time (explicit_runge_kutta.hpp); a whole-vector copy of such a state reads
/// it back as one SIMD load, which cannot be forwarded from the two scalar stores and waits
/// for them to reach the cache, on every step (BENCHMARKS.md). Copying per component keeps
/// the values in scalar registers, which is also what keeps the components of the next stage
/// independent of each other.

#include <Eigen/Core>

#include "nldyn/integrators/detail/static_for.hpp"

namespace nldyn::detail {

// Small fixed-size states are combined component by component in scalar code.
template <class State>
inline constexpr bool combine_per_component =
    State::SizeAtCompileTime != Eigen::Dynamic&& State::SizeAtCompileTime <= 16;

/// out = in; for small fixed-size states component by component, so that the copy stays in
/// scalar registers instead of packing the state into one SIMD register (which would make
/// every component wait for the slowest, e.g. the sin of one stage; see BENCHMARKS.md).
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

}  // namespace nldyn::detail
