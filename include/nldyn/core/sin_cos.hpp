// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The sine and cosine of one angle, for the models that need both (the cart-pole's mass
/// matrix and gravity terms). With glibc, `sincos` computes the pair for little more than
/// the cost of one (g++ merges std::sin and std::cos of one argument into it by itself,
/// Clang does not). Other scalar
/// types (AutoDiffScalar, or a platform without sincos) take std::sin and std::cos, found by
/// argument-dependent lookup as everywhere else in the models.

#include <cmath>
#include <type_traits>

#include "nldyn/core/always_inline.hpp"

namespace nldyn {

template <class Scalar>
struct SinCos {
  Scalar sin;
  Scalar cos;
};

/// {sin(angle), cos(angle)}; for double, float and long double with glibc the same values
/// as std::sin and std::cos (glibc's sincos shares their algorithm).
template <class Scalar>
NLDYN_ALWAYS_INLINE SinCos<Scalar> sin_cos(const Scalar& angle) {
#if defined(__GLIBC__) && defined(_GNU_SOURCE)
  if constexpr (std::is_same_v<Scalar, double>) {
    SinCos<double> result;
    ::sincos(angle, &result.sin, &result.cos);
    return result;
  } else if constexpr (std::is_same_v<Scalar, float>) {
    SinCos<float> result;
    ::sincosf(angle, &result.sin, &result.cos);
    return result;
  } else if constexpr (std::is_same_v<Scalar, long double>) {
    SinCos<long double> result;
    ::sincosl(angle, &result.sin, &result.cos);
    return result;
  } else
#endif
  {
    using std::cos;
    using std::sin;
    return SinCos<Scalar>{sin(angle), cos(angle)};
  }
}

}  // namespace nldyn
