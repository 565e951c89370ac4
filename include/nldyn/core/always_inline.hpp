// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// `NLDYN_ALWAYS_INLINE`: for the functions every stage of every step calls, the model's f
/// and the closed system's call.
///
/// A compiler inlines within a budget per function and per unit. A program that instantiates
/// many methods (as an application does) exhausts g++'s budget inside the larger step loops,
/// and g++ then calls the model's f out of line at every stage, with its result through
/// memory and its parameters reloaded on each call. The library's models, their input laws
/// and the closed system carry this attribute, so that f is inlined into the stage
/// evaluation whatever else the unit instantiates; a user's model can do the same:
///
/// ```cpp
/// NLDYN_ALWAYS_INLINE State f(const State& x, const Input& u) const { ... }
/// ```

#if defined(__GNUC__) || defined(__clang__)
#define NLDYN_ALWAYS_INLINE __attribute__((always_inline)) inline
#elif defined(_MSC_VER)
#define NLDYN_ALWAYS_INLINE __forceinline
#else
#define NLDYN_ALWAYS_INLINE inline
#endif
