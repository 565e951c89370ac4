// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The fixed-step loop for the implicit and the structure-preserving methods, whose steps
/// are taken by a stepper object (the method's `Stepper<State>`, holding its workspace) and
/// may fail. Semantics as in fixed_step_driver.hpp: time is t0 + k dt, never accumulated; the
/// last step lands exactly on t1; a non-finite state or one outside the model's domain ends
/// the integration at the last good point; t_eval and events are served by cubic Hermite
/// interpolation between the step's end points. A step whose nonlinear solve fails ends the
/// integration with `solver_failure`: `t` and `x` are the last good point, `failure_time` the end
/// of the failed step.
///
/// A stepper provides
///     Stepper(const IntegrateOptions<Scalar>&, const State& x0);
///     bool step(System&, t, x, f, h, x_new, IntegrationStatistics&);  // false: solve failed
///     template <class System>
///     static constexpr bool uses_start_derivative;  // needs f = F(t, x) at the step start

#include <cstdint>
#include <type_traits>

#include "nldyn/integrators/detail/integration_support.hpp"
#include "nldyn/integrators/hermite_interpolation.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/observer.hpp"

namespace nldyn::detail {

template <class Method, class System, class State, class Observer, class Events>
IntegrationResult<State> integrate_with_stepper(
    System& system, const State& x0, const typename State::Scalar& t0,
    const typename State::Scalar& t1, const IntegrateOptions<typename State::Scalar>& options,
    Observer& observer, Events& event_set) {
  using Scalar = typename State::Scalar;
  using Real = real_scalar_t<Scalar>;
  using Stepper = typename Method::template Stepper<State>;
  require_positive("nldyn::integrate: options.dt (step size of a fixed-step method)", options.dt);
  Stepper stepper(options, x0);

  IntegrationResult<State> result = initial_result(t0, x0);
  auto& stats = result.statistics;
  auto fail = [&](IntegrationStatus status, const Scalar& when) {
    result.status = status;
    result.failure_time = when;
    return result;
  };

  const bool forward = t1 >= t0;
  const Scalar signed_dt = forward ? options.dt : Scalar(-options.dt);
  const std::int64_t steps =
      t1 == t0 ? 0 : fixed_step_count(Scalar(forward ? t1 - t0 : t0 - t1), options.dt);
  constexpr bool has_events = Events::size > 0;
  // t_eval and events use the Hermite interpolant, which needs F at both ends of a step.
  const bool dense = !options.t_eval.empty() || has_events;
  // Whether the stepper reads F(t, x) at each step start, for this system (SymplecticEuler
  // does not when the model offers its Lagrangian form).
  constexpr bool uses_start_derivative =
      Stepper::template uses_start_derivative<std::decay_t<System>>;
  const bool need_derivative = uses_start_derivative || dense;
  OutputTimes<Scalar> output_times(options.t_eval, forward);
  EventLocator<Events, State> events(event_set, forward);
  events.start(t0, x0);
  if (!start_at_initial_point(result, system, options, output_times, observer,
                              static_cast<std::size_t>(steps))) {
    return result;
  }

  State x = x0;
  State x_new = x0;
  State f = State::Zero(x0.size());
  State f_new = f;
  if (need_derivative && steps > 0) {
    f = system(t0, x0);
    ++stats.rhs_evaluations;
    if (!all_finite(f)) return fail(IntegrationStatus::non_finite_state, t0);
  }

  const std::int64_t limit = steps < options.max_steps ? steps : options.max_steps;
  for (std::int64_t step = 0; step < limit; ++step) {
    const Scalar t = result.t;
    const Scalar t_next =
        step + 1 == steps ? t1 : Scalar(t0 + static_cast<Real>(step + 1) * signed_dt);
    if constexpr (has_events) {
      if (t == t_next) continue;  // an event reset landed exactly on this grid point
    }
    const Scalar h = t_next - t;
    if (!stepper.step(system, t, x, f, h, x_new, stats)) {
      return fail(IntegrationStatus::solver_failure, t_next);
    }
    if (!all_finite(x_new)) return fail(IntegrationStatus::non_finite_state, t_next);
    if (!inside_domain(system, x_new)) return fail(IntegrationStatus::domain_left, t_next);
    // F at the new point: the next step's start derivative and the Hermite end slope.
    const bool more = step + 1 < steps;
    if ((uses_start_derivative && more) || dense) {
      f_new = system(t_next, x_new);
      ++stats.rhs_evaluations;
      // As in the explicit fixed-step loop: the run ends at the step's start.
      if (!all_finite(f_new)) return fail(IntegrationStatus::non_finite_state, t_next);
    }
    ++stats.accepted_steps;
    auto state_at = [&](const Scalar& ts) -> State {
      if (ts == t_next) return x_new;
      return hermite_interpolate<State>((ts - t) / h, h, x, x_new, f, f_new);
    };
    const StepEnd end =
        complete_step(result, options, output_times, events, observer, t, t_next, x_new, state_at);
    if (end == StepEnd::finished) return result;
    x = result.x;
    if (end == StepEnd::restarted) {
      // The state changed at an event: F afresh there, then on to the same grid point.
      if (need_derivative) {
        f = system(result.t, x);
        ++stats.rhs_evaluations;
        if (!all_finite(f)) return fail(IntegrationStatus::non_finite_state, result.t);
      }
      --step;
      continue;
    }
    f = f_new;
  }
  if (limit < steps) return fail(IntegrationStatus::step_limit_reached, result.t);
  result.failure_time = result.t;
  finish_events(result, events);
  return result;
}

}  // namespace nldyn::detail
