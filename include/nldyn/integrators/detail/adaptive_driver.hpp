// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The adaptive loop for embedded explicit Runge-Kutta pairs: error-controlled steps with
/// the PI controller, FSAL reuse, dense output at requested times, and failure reporting.
///
/// A step whose result is not finite, or that leaves the model's domain, is rejected and
/// retried with a step ten times smaller, since a too-large step is the usual cause. When
/// the step size can shrink no further the integration ends with `non_finite_state` or
/// `domain_left` at the last good point (so the failure is located to the time resolution),
/// and with `step_size_underflow` when the error test itself cannot be met.

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "nldyn/integrators/detail/integration_support.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/observer.hpp"
#include "nldyn/integrators/step_size_control.hpp"
#include "nldyn/integrators/stiffness_detection.hpp"

namespace nldyn::detail {

template <class Method, class System, class State, class Observer, class Events>
IntegrationResult<State> integrate_adaptive(System& system, const State& x0,
                                            const typename State::Scalar& t0,
                                            const typename State::Scalar& t1,
                                            const IntegrateOptions<typename State::Scalar>& options,
                                            Observer& observer, Events& event_set) {
  using Scalar = typename State::Scalar;
  using std::abs;
  using std::min;

  const ErrorTolerances<State> tolerances(options, x0.size());
  PIController<Scalar> controller(options.control, Method::controller_order,
                                  Method::controller_defaults);
  // Hairer's stiffness test (Dormand-Prince 5(4) only; a no-op for other methods).
  StiffnessDetection<Method, Scalar> stiffness;
  validate_adaptive_options(options);

  IntegrationResult<State> result = initial_result(t0, x0);
  auto& stats = result.statistics;
  auto fail = [&](IntegrationStatus status, const Scalar& when) {
    result.status = status;
    result.failure_time = when;
    return result;
  };

  const bool forward = t1 >= t0;
  const Scalar direction = forward ? Scalar(1) : Scalar(-1);
  OutputTimes<Scalar> output_times(options.t_eval, forward);
  EventLocator<Events, State> events(event_set, forward);
  events.start(t0, x0);

  if (!start_at_initial_point(result, system, options, output_times, observer, 0)) return result;
  if (t1 == t0) return result;

  const State f0 = system(t0, x0);
  ++stats.rhs_evaluations;
  if (!all_finite(f0)) return fail(IntegrationStatus::non_finite_state, t0);

  const Scalar span = abs(Scalar(t1 - t0));
  const Scalar max_step = min(options.max_step, span);
  Scalar h0;  // magnitude; the signed step is direction * h
  if (options.dt > Scalar(0)) {
    h0 = min(options.dt, max_step);
  } else {
    h0 = initial_step_size(system, t0, x0, f0, direction, Method::controller_order, max_step,
                           tolerances);
    ++stats.rhs_evaluations;
  }

  // The loop, in two instantiations, as in the fixed-step driver. `unobserved` is the run
  // without t_eval, recording, events or observer: no dense output to prepare and nothing
  // to hand each step to, so the time, the state, the stages and the counts stay in the
  // loop's own locals (shared with the dense output and the observer, they counted as
  // escaped and were kept in memory). `finish` stores them in `result`; every exit goes
  // through it. The results are the same bit for bit (adaptive_test.cpp).
  auto run = [&](auto unobserved_tag) NLDYN_DETAIL_INLINE_LAMBDA {
    constexpr bool unobserved = decltype(unobserved_tag)::value;
    typename Method::template Stages<State> k;
    copy_state(k[0], f0);
    State x = x0;
    State x_new;
    State f_new;
    Scalar t = t0;
    Scalar h = h0;
    IntegrationStatistics counts = stats;
    Rejection last_rejection = Rejection::none;
    auto finish = [&](IntegrationStatus status, const Scalar& when) {
      stats = counts;
      result.t = t;
      result.x = x;
      result.status = status;
      result.failure_time = when;
    };

    while (t != t1) {
      if (counts.accepted_steps + counts.rejected_steps >= options.max_steps) {
        finish(IntegrationStatus::step_limit_reached, t);
        return;
      }
      if (step_size_underflows(t, h)) {
        finish(underflow_status(last_rejection), t + direction * h);
        return;
      }
      const TrialStep<Scalar> trial = plan_trial_step(t, t1, h, direction);
      const Scalar step = trial.step;
      const Scalar signed_h = trial.signed_h;
      const Scalar t_new = trial.t_new;

      Method::advance(system, t, x, signed_h, k, x_new);
      counts.rhs_evaluations += Method::stages - 1;

      const bool finite = all_finite(x_new);
      const Scalar err = finite ? Method::error_norm(signed_h, k, x, x_new, tolerances) : Scalar(0);
      last_rejection = judge_trial_step(system, x_new, finite, err, step, controller, counts, h);
      if (last_rejection != Rejection::none) continue;

      // Accepted. F at the new point: the FSAL stage, or one more evaluation.
      if constexpr (Method::fsal) {
        copy_state(f_new, k[Method::stages - 1]);
      } else {
        f_new = system(t_new, x_new);
        ++counts.rhs_evaluations;
      }
      ++counts.accepted_steps;
      if (stiffness.after_accept(signed_h, x, x_new, k) && !result.probably_stiff_at) {
        result.probably_stiff_at = t_new;
      }
      h = min(controller.after_accept(step, err), max_step);
      if constexpr (unobserved) {
        t = t_new;
        copy_state(x, x_new);
      } else {
        // Dense output of this step; DOP853's extra stages are evaluated only if it is used.
        bool stages_complete = false;
        auto state_at = [&](const Scalar& ts) -> State {
          if (ts == t_new) return x_new;
          if (!stages_complete) {
            counts.rhs_evaluations += Method::complete_dense_stages(system, t, x, signed_h, k);
            stages_complete = true;
          }
          return Method::dense_output(Scalar((ts - t) / signed_h), signed_h, x, x_new, k, f_new);
        };
        const StepEnd end = complete_step(result, options, output_times, events, observer, t, t_new,
                                          x_new, state_at);
        t = result.t;
        copy_state(x, result.x);
        if (end == StepEnd::finished) {  // result's status and failure time are set
          stats = counts;
          return;
        }
        if (end == StepEnd::restarted) {
          // The state changed at an event: F must be evaluated afresh there.
          k[0] = system(t, x);
          ++counts.rhs_evaluations;
          if (!all_finite(k[0])) {
            finish(IntegrationStatus::non_finite_state, t);
            return;
          }
          continue;
        }
      }
      if (!all_finite(f_new)) {
        finish(IntegrationStatus::non_finite_state, t_new);
        return;
      }
      copy_state(k[0], f_new);
    }
    finish(IntegrationStatus::success, t);
    finish_events(result, events);
  };

  if constexpr (Events::size == 0 && std::is_same_v<std::remove_cv_t<Observer>, NoObserver>) {
    if (options.t_eval.empty() && !options.record_steps) {
      run(std::true_type{});
      return result;
    }
  }
  run(std::false_type{});
  return result;
}

}  // namespace nldyn::detail
