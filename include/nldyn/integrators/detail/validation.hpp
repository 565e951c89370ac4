// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The argument checks of `integrate` and `integrate_switched`: misuse throws
/// std::invalid_argument naming the argument, its value and the rule.

#include <cmath>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#include "nldyn/core/errors.hpp"
#include "nldyn/core/scalar_traits.hpp"
#include "nldyn/integrators/detail/codegen.hpp"
#include "nldyn/integrators/integrate_options.hpp"

namespace nldyn::detail {

template <class State>
void require_plain_state() {
  static_assert(std::is_base_of_v<Eigen::PlainObjectBase<State>, State>,
                "integrate needs the initial state as a plain Eigen vector (e.g. "
                "Eigen::Vector2d or Model::State), not an expression: call .eval()");
  static_assert(State::ColsAtCompileTime == 1, "the state must be an Eigen column vector");
}

/// The slow path of validate_interval: names the first non-finite argument.
template <class State>
NLDYN_DETAIL_COLD void reject_interval(const typename State::Scalar& t0,
                                       const typename State::Scalar& t1, const State& x0) {
  require_finite("nldyn::integrate: t0 (initial time)", t0);
  require_finite("nldyn::integrate: t1 (final time)", t1);
  for (Eigen::Index i = 0; i < x0.size(); ++i) {
    require_finite(
        [i] { return "nldyn::integrate: x0(" + std::to_string(i) + ") (initial state)"; }, x0(i));
  }
}

/// t0, t1 and x0 are finite: one test inline per call, the messages out of line.
template <class State>
NLDYN_DETAIL_ALWAYS_INLINE void validate_interval(const typename State::Scalar& t0,
                                                  const typename State::Scalar& t1,
                                                  const State& x0) {
  if (NLDYN_DETAIL_UNLIKELY(!(is_finite(t0) && is_finite(t1) && finite_state(x0)))) {
    reject_interval(t0, t1, x0);
  }
}

/// The checks of a non-empty t_eval (validate_t_eval).
template <class Scalar>
void validate_t_eval_times(const IntegrateOptions<Scalar>& options, const Scalar& t0,
                           const Scalar& t1) {
  const auto lo = value_of(t0 < t1 ? t0 : t1);
  const auto hi = value_of(t0 < t1 ? t1 : t0);
  const bool forward = t1 >= t0;
  for (std::size_t i = 0; i < options.t_eval.size(); ++i) {
    auto what = [i] { return "nldyn::integrate: options.t_eval[" + std::to_string(i) + "]"; };
    const auto t = value_of(options.t_eval[i]);
    require(is_finite(t) && t >= lo && t <= hi, what, options.t_eval[i],
            "finite and within [t0, t1]");
    if (i > 0) {
      const auto previous = value_of(options.t_eval[i - 1]);
      require(forward ? t >= previous : t <= previous, what, options.t_eval[i],
              "monotone in the direction of integration");
    }
  }
}

/// Checks that t_eval lies in [t0, t1] and is monotone in the direction of integration; an
/// empty t_eval (closed-loop use, one call per dt) costs one test.
template <class Scalar>
NLDYN_DETAIL_ALWAYS_INLINE void validate_t_eval(const IntegrateOptions<Scalar>& options,
                                                const Scalar& t0, const Scalar& t1) {
  if (!options.t_eval.empty()) validate_t_eval_times(options, t0, t1);
}

/// The step limit, which every method reads: max_steps > 0.
template <class Scalar>
void validate_step_limit(const IntegrateOptions<Scalar>& options) {
  require(options.max_steps > 0, "nldyn::integrate: options.max_steps",
          static_cast<double>(options.max_steps), "> 0");
}

/// The options only adaptive methods read: the initial step, the largest step and the step
/// limit. (Tolerances and controller gains are checked where they are used.)
template <class Scalar>
void validate_adaptive_options(const IntegrateOptions<Scalar>& options) {
  require(is_finite(options.dt) && options.dt >= 0, "nldyn::integrate: options.dt (initial step)",
          options.dt, "finite and >= 0 (0 chooses it automatically)");
  require(!is_nan(options.max_step) && value_of(options.max_step) > 0,
          "nldyn::integrate: options.max_step", options.max_step, "> 0");
  validate_step_limit(options);
}

/// Newton's iteration of the implicit steppers: max_iterations > 0, tolerance in (0, 1].
template <class Scalar>
void validate_newton_control(const NewtonControl<Scalar>& control) {
  require(control.max_iterations > 0, "nldyn::integrate: options.newton.max_iterations",
          static_cast<double>(control.max_iterations), "> 0");
  require(is_finite(control.tolerance) && control.tolerance > Scalar(0) &&
              control.tolerance <= Scalar(1),
          "nldyn::integrate: options.newton.tolerance", control.tolerance, "in (0, 1]");
}

}  // namespace nldyn::detail
