// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The one step loop behind `integrate`, for every method family (stepper.hpp).
///
/// Time. Fixed-step methods step on the grid t0 + k dt, never accumulated, the last step
/// ending exactly on t1 (fixed_step_count). Adaptive methods take the step the PI controller
/// proposes, stretched to end on t1 when it would leave a sliver (plan_trial_step).
///
/// Failure. A fixed-step run whose trial is not finite, leaves the model's domain, whose
/// Newton solve fails, or whose end derivative is not finite ends at the step's start with
/// that status; `failure_time` is the step's end. An adaptive run rejects such a trial and
/// retries it ten times smaller (a quarter for a failed Newton solve), since a too-large step
/// is the usual cause; when the step can shrink no further it ends at the last good point
/// with `non_finite_state`, `domain_left` or `solver_failure`, and with
/// `step_size_underflow` when the error test itself cannot be met. The last good point is
/// always one the run could go on from, and every sample up to it is recorded.
///
/// Output. Accepted steps pass through complete_step (events, t_eval, record_steps, the
/// observer), which reads the stepper's dense output. A run with none of them takes the
/// unobserved path: the same loop, instantiated without those branches.

#include <cstdint>
#include <type_traits>

#include "nldyn/integrators/detail/codegen.hpp"
#include "nldyn/integrators/detail/integration_support.hpp"
#include "nldyn/integrators/detail/validation.hpp"
#include "nldyn/integrators/output/detail/step_output.hpp"
#include "nldyn/integrators/stepper.hpp"

namespace nldyn::detail {

/// The PI controller for adaptive steppers; nothing for fixed-step ones.
struct FixedGrid {};
template <class Stepper, class Scalar>
auto make_controller(const IntegrateOptions<Scalar>& options) {
  if constexpr (Stepper::adaptive) {
    return PIController<Scalar>(options.control, Stepper::controller_order,
                                Stepper::controller_defaults);
  } else {
    (void)options;
    return FixedGrid{};
  }
}

/// The loop with a stepper the caller built from (options, x0) and reads afterwards (the
/// forward-sensitivity stepper keeps its tangents there).
template <class Stepper, class System, class State, class Observer, class Events>
IntegrationResult<State> step_loop_with(Stepper& stepper, System& system, const State& x0,
                                        const typename State::Scalar& t0,
                                        const typename State::Scalar& t1,
                                        const IntegrateOptions<typename State::Scalar>& options,
                                        Observer& observer, Events& event_set) {
  using Scalar = typename State::Scalar;
  using Real = real_scalar_t<Scalar>;
  constexpr bool adaptive = Stepper::adaptive;
  constexpr bool has_events = Events::size > 0;
  using std::abs;
  using std::min;

  if constexpr (!adaptive) {
    require_positive("nldyn::integrate: options.dt (step size of a fixed-step method)", options.dt);
    validate_step_limit(options);
  }
  auto controller = make_controller<Stepper>(options);
  if constexpr (adaptive) validate_adaptive_options(options);

  IntegrationResult<State> result = initial_result(t0, x0);
  const bool forward = t1 >= t0;
  const Scalar direction = forward ? Scalar(1) : Scalar(-1);
  const Scalar signed_dt = forward ? options.dt : Scalar(-options.dt);
  const std::int64_t steps = adaptive || t1 == t0 ? 0 : fixed_step_count(t0, t1, options.dt);
  OutputTimes<Scalar> output_times(options.t_eval, forward);
  EventLocator<Events, State> events(event_set, forward);
  events.start(t0, x0);
  const bool dense = has_events || !options.t_eval.empty();

  if (!start_at_initial_point(result, system, options, output_times, observer,
                              static_cast<std::size_t>(steps))) {
    return result;
  }
  if (t1 == t0) return result;
  if (!stepper.start(system, t0, x0, dense, result.statistics)) {
    result.status = IntegrationStatus::non_finite_state;
    return result;
  }
  Scalar h(0);  // adaptive: the proposed step's magnitude; the signed step is direction * h
  const Scalar max_step = min(options.max_step, Scalar(abs(Scalar(t1 - t0))));
  if constexpr (adaptive) {
    if (options.dt > Scalar(0)) {
      h = min(options.dt, max_step);
    } else {
      h = initial_step_size(system, t0, x0, stepper.start_derivative(), direction,
                            Stepper::controller_order, max_step, stepper.tolerances());
      ++result.statistics.rhs_evaluations;
    }
  }

  // The loop keeps time, state and work counts in its own locals and stores them in `result`
  // once, when it ends (codegen.hpp, "locals").
  auto run = [&](auto unobserved_tag) NLDYN_DETAIL_INLINE_LAMBDA {
    constexpr bool unobserved = decltype(unobserved_tag)::value;
    IntegrationStatistics work = result.statistics;
    Scalar t = t0;
    State x = x0;
    State x_new = x0;
    std::int64_t grid_index = 0;  // fixed step: index of the grid point the last step ended on
    Rejection last_rejection = Rejection::none;
    auto finish = [&](IntegrationStatus status, const Scalar& when) {
      result.statistics = work;
      result.t = t;
      result.x = x;
      result.status = status;
      result.failure_time = when;
    };
    // Where an event's reset may continue from.
    auto in_domain = [&](const State& state) { return inside_domain(system, state); };

    while (t != t1) {
      Scalar t_new;
      Scalar signed_h;
      bool last;
      Scalar step(0);  // adaptive: the trial's magnitude
      if constexpr (adaptive) {
        if (work.accepted_steps + work.rejected_steps >= options.max_steps) {
          return finish(IntegrationStatus::step_limit_reached, t);
        }
        if (step_size_underflows(t, h)) {
          return finish(underflow_status(last_rejection), t + direction * h);
        }
        const TrialStep<Scalar> trial = plan_trial_step(t, t1, h, direction);
        step = trial.step;
        signed_h = trial.signed_h;
        t_new = trial.t_new;
        last = trial.last;
      } else {
        // Steps taken, not grid points: the partial steps after event resets count too, so
        // that resets which keep re-triggering cannot run on unbounded.
        if (work.accepted_steps >= options.max_steps) {
          return finish(IntegrationStatus::step_limit_reached, t);
        }
        last = grid_index + 1 == steps;
        t_new = last ? t1 : Scalar(t0 + static_cast<Real>(grid_index + 1) * signed_dt);
        ++grid_index;
        if constexpr (has_events) {
          if (t == t_new) continue;  // an event reset landed exactly on this grid point
        }
        signed_h = t_new - t;
      }

      const bool solved = stepper.attempt(system, t, x, signed_h, x_new, work);
      bool finite = solved && finite_state(x_new);
      if constexpr (adaptive) {
        Scalar err = finite ? stepper.error(signed_h, x, x_new) : Scalar(0);
        // err <= 1 is false for NaN, and err >= 0, so it also says that err is finite.
        bool accepted = finite && err <= Scalar(1) && inside_domain(system, x_new);
        if constexpr (ChecksTrialEnd<Stepper>::value) {
          if (accepted) {
            const Scalar end_err = stepper.end_error(system, t, x, signed_h, t_new, x_new, work);
            if (!(end_err <= Scalar(1))) {
              accepted = false;
              if (is_finite(end_err)) {
                err = end_err;
              } else {
                finite = false;
              }
            }
          }
        }
        if (accepted) {
          finite = accepted = stepper.complete(system, t, x, signed_h, t_new, x_new, last,
                                               output_times.pending_before(t_new), work);
        }
        if (!accepted) {
          last_rejection =
              reject_trial_step(system, x_new, solved, finite, err, step, controller, work, h);
          if constexpr (OwnsStepSize<Stepper>::value) {
            if (last_rejection == Rejection::error_too_large ||
                last_rejection == Rejection::solver_failure) {
              h = stepper.step_after_reject(step, err, solved);
            }
          }
          continue;
        }
        last_rejection = Rejection::none;
        ++work.accepted_steps;
        if constexpr (OwnsStepSize<Stepper>::value) {
          h = min(stepper.step_after_accept(step, err), max_step);
        } else {
          h = min(controller.after_accept(step, err), max_step);
        }
        if constexpr (HasStiffnessTest<Stepper, State>::value) {
          if (stepper.probably_stiff(signed_h, x, x_new) && !result.probably_stiff_at) {
            result.probably_stiff_at = t_new;
          }
        }
      } else {
        if (!solved) return finish(IntegrationStatus::solver_failure, t_new);
        if (!finite) return finish(IntegrationStatus::non_finite_state, t_new);
        if (!inside_domain(system, x_new)) return finish(IntegrationStatus::domain_left, t_new);
        if (!stepper.complete(system, t, x, signed_h, t_new, x_new, last, dense, work)) {
          return finish(IntegrationStatus::non_finite_state, t_new);
        }
        ++work.accepted_steps;
      }

      if constexpr (unobserved) {
        t = t_new;
        copy_state(x, x_new);
      } else {
        auto state_at = [&](const Scalar& ts) -> State {
          if (ts == t_new) return x_new;
          return stepper.dense_output(system, Scalar((ts - t) / signed_h), t, x, signed_h, x_new,
                                      work);
        };
        const StepEnd end = complete_step(result, options, output_times, events, observer, t, t_new,
                                          x_new, state_at, in_domain);
        t = result.t;
        copy_state(x, result.x);
        if (end == StepEnd::finished) return finish(result.status, result.failure_time);
        if (end == StepEnd::restarted) {
          // The state changed at an event: the stepper starts afresh there.
          if (!stepper.start(system, t, x, dense, work)) {
            return finish(IntegrationStatus::non_finite_state, t);
          }
          if constexpr (!adaptive) --grid_index;  // then on to the same grid point
          continue;
        }
      }
      stepper.accept_step();
    }
    finish(IntegrationStatus::success, t);
    finish_events(result, events, in_domain);
  };

  if constexpr (!has_events && std::is_same_v<std::remove_cv_t<Observer>, NoObserver>) {
    if (!dense && !options.record_steps) {
      run(std::true_type{});
      return result;
    }
  }
  run(std::false_type{});
  return result;
}

template <class Method, class System, class State, class Observer, class Events>
IntegrationResult<State> step_loop(System& system, const State& x0,
                                   const typename State::Scalar& t0,
                                   const typename State::Scalar& t1,
                                   const IntegrateOptions<typename State::Scalar>& options,
                                   Observer& observer, Events& event_set) {
  stepper_t<Method, State> stepper(options, x0);
  return step_loop_with(stepper, system, x0, t0, t1, options, observer, event_set);
}

}  // namespace nldyn::detail
