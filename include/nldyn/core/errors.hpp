// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Parameter and argument validation. Every check throws `std::invalid_argument` with a
/// message that names where the value came from, the value itself and the rule it broke, e.g.
/// "nldyn::Pendulum: parameter b (friction coefficient) = -0.5 is invalid: it must be >= 0".

#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "nldyn/core/scalar_traits.hpp"

namespace nldyn::detail {

/// The shortest decimal form that reads back as the same value (so -1e-09 prints as such,
/// not as -1.0000000000000001e-09).
template <class Real>
std::string format_real(const Real& v) {
  std::string text;
  for (int digits = 6; digits <= std::numeric_limits<Real>::max_digits10; ++digits) {
    std::ostringstream out;
    out.precision(digits);
    out << v;
    text = out.str();
    std::istringstream in(text);
    Real back{};
    if ((in >> back) && back == v) break;
  }
  return text;
}

/// The value as `format_real` writes it; a lane pack as the list of its lanes.
template <class Scalar>
std::string format_value(const Scalar& value) {
  if constexpr (LaneTraits<Scalar>::is_pack) {
    // Every lane, as (v0, v1, ...): the message names the value of the lane that failed.
    std::string text = "(";
    for (int lane = 0; lane < LaneTraits<Scalar>::size; ++lane) {
      text += (lane == 0 ? "" : ", ") + format_value(LaneTraits<Scalar>::lane(value, lane));
    }
    return text + ")";
  } else {
    return format_real(value_of(value));
  }
}

/// The name of the checked value: a string, or a callable that builds it. A callable is only
/// called when the check fails, so a passing check allocates nothing (integrate validates
/// its arguments on every call, and real-time users call it every control period).
template <class Name>
std::string describe(const Name& what) {
  if constexpr (std::is_invocable_v<const Name&>) {
    return what();
  } else {
    return std::string(what);
  }
}

/// A function that only runs when a check fails (it builds the message and throws): out of
/// line and laid out away from the caller, so that a passing check costs one test.
#if defined(__GNUC__) || defined(__clang__)
#define NLDYN_DETAIL_COLD __attribute__((noinline, cold))
#else
#define NLDYN_DETAIL_COLD
#endif

/// Throws std::invalid_argument for `what` = `value` breaking `rule`.
template <class Name, class Scalar>
[[noreturn]] NLDYN_DETAIL_COLD void throw_invalid(const Name& what, const Scalar& value,
                                                  const char* rule) {
  throw std::invalid_argument(describe(what) + " = " + format_value(value) +
                              " is invalid: it must be " + rule);
}

/// Throws unless `ok`; `what` is e.g. "nldyn::Pendulum: parameter b (friction coefficient)".
template <class Name, class Scalar>
inline void require(bool ok, const Name& what, const Scalar& value, const char* rule) {
  if (!ok) throw_invalid(what, value, rule);
}

template <class Name, class Scalar>
void require_finite(const Name& what, const Scalar& value) {
  require(is_finite(value), what, value, "finite");
}

template <class Name, class Scalar>
void require_positive(const Name& what, const Scalar& value) {
  using Values = decltype(values_of(value));
  require(is_finite(value) && all_lanes(values_of(value) > Values(0)), what, value,
          "finite and > 0");
}

template <class Name, class Scalar>
void require_non_negative(const Name& what, const Scalar& value) {
  using Values = decltype(values_of(value));
  require(is_finite(value) && all_lanes(values_of(value) >= Values(0)), what, value,
          "finite and >= 0");
}

/// "nldyn::<model>: parameter <name> (<meaning>)", the prefix of every parameter message.
inline std::string parameter_name(const char* model, const char* name, const char* meaning) {
  return std::string("nldyn::") + model + ": parameter " + name + " (" + meaning + ")";
}

}  // namespace nldyn::detail
