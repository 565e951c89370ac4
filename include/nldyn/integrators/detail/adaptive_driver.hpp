// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The adaptive loop for embedded explicit Runge-Kutta pairs: error-controlled steps with
/// the PI controller, FSAL reuse, dense output at requested times, and failure reporting.
///
/// A step whose result or whose end derivative F(t_new, x_new) is not finite, or that leaves
/// the model's domain, is rejected and retried with a step ten times smaller, since a
/// too-large step is the usual cause. When the step size can shrink no further the
/// integration ends with `non_finite_state` or `domain_left` at the last good point: a state
/// inside the domain with a finite derivative, from which the integration could go on, and
/// up to which every sample is recorded (so the failure is located to the time resolution).
/// It ends with `step_size_underflow` when the error test itself cannot be met.
///
/// The interpolants of DOP853 and the Verner pairs also use stages evaluated only for dense
/// output, at points inside a step. A step that holds a t_eval sample evaluates them before
/// it is accepted, and is rejected like a non-finite one when F is not finite at one of
/// them. Otherwise they are evaluated only if an event's root search needs them; should F
/// be non-finite there, that search runs on cubic Hermite interpolation between the step's
/// ends instead, so that no event state is NaN.

#include <cmath>
#include <cstdint>
#include <limits>

#include "nldyn/integrators/detail/integration_support.hpp"
#include "nldyn/integrators/hermite_interpolation.hpp"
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

  typename Method::template Stages<State> k;
  k[0] = system(t0, x0);
  ++stats.rhs_evaluations;
  if (!all_finite(k[0])) return fail(IntegrationStatus::non_finite_state, t0);

  const Scalar span = abs(Scalar(t1 - t0));
  const Scalar max_step = min(options.max_step, span);
  Scalar h;  // magnitude; the signed step is direction * h
  if (options.dt > Scalar(0)) {
    h = min(options.dt, max_step);
  } else {
    h = initial_step_size(system, t0, x0, k[0], direction, Method::controller_order, max_step,
                          tolerances);
    ++stats.rhs_evaluations;
  }

  State x = x0;
  State x_new;
  State f_new;
  Rejection last_rejection = Rejection::none;

  while (result.t != t1) {
    if (stats.accepted_steps + stats.rejected_steps >= options.max_steps) {
      return fail(IntegrationStatus::step_limit_reached, result.t);
    }
    const Scalar t = result.t;
    if (step_size_underflows(t, h)) {
      return fail(underflow_status(last_rejection), t + direction * h);
    }
    const TrialStep<Scalar> trial = plan_trial_step(t, t1, h, direction);
    const Scalar step = trial.step;
    const Scalar signed_h = trial.signed_h;
    const Scalar t_new = trial.t_new;

    Method::advance(system, t, x, signed_h, k, x_new);
    stats.rhs_evaluations += Method::stages - 1;

    bool finite = all_finite(x_new);
    const Scalar err = finite ? Method::error_norm(signed_h, k, x, x_new, tolerances) : Scalar(0);
    // err <= 1 is false for NaN, and err >= 0, so it also says that err is finite.
    bool accepted = finite && err <= Scalar(1) && inside_domain(system, x_new);
    bool stages_complete = false;
    bool dense_stages_finite = true;
    if (accepted) {
      // F at the new point: the FSAL stage, or one more evaluation. Where it is not finite
      // the integration could not go on from x_new, and no interpolant of the step could be
      // evaluated: the step is rejected like one whose result is not finite. (Most FSAL
      // pairs already reject it through the error estimate, which weights the last stage.)
      if constexpr (Method::fsal) {
        copy_state(f_new, k[Method::stages - 1]);
      } else {
        f_new = system(t_new, x_new);
        ++stats.rhs_evaluations;
      }
      finite = accepted = all_finite(f_new);
      // The interpolant-only stages, when a sample inside the step needs them (see above).
      if constexpr (Method::total_stages > Method::stages) {
        if (accepted && output_times.pending_before(t_new)) {
          stats.rhs_evaluations += Method::complete_dense_stages(system, t, x, signed_h, k);
          stages_complete = true;
          finite = accepted = Method::dense_stages_finite(k);
        }
      }
    }
    // One call site for every kind of rejection: a second one made g++ keep less of the loop
    // in registers (about 60 more instructions per Verner 9(8) step, callgrind).
    if (!accepted) {
      last_rejection = reject_trial_step(system, x_new, finite, err, step, controller, stats, h);
      continue;
    }
    last_rejection = Rejection::none;
    ++stats.accepted_steps;
    if (stiffness.after_accept(signed_h, x, x_new, k) && !result.probably_stiff_at) {
      result.probably_stiff_at = t_new;
    }
    // Dense output of this step; DOP853's extra stages are evaluated only if it is used.
    auto state_at = [&](const Scalar& ts) -> State {
      if (ts == t_new) return x_new;
      const Scalar theta = (ts - t) / signed_h;
      if (!stages_complete) {
        stats.rhs_evaluations += Method::complete_dense_stages(system, t, x, signed_h, k);
        dense_stages_finite = Method::dense_stages_finite(k);
        stages_complete = true;
      }
      if (!dense_stages_finite)
        return hermite_interpolate<State>(theta, signed_h, x, x_new, k[0], f_new);
      return Method::dense_output(theta, signed_h, x, x_new, k, f_new);
    };
    const StepEnd end =
        complete_step(result, options, output_times, events, observer, t, t_new, x_new, state_at);
    if (end == StepEnd::finished) return result;
    h = min(controller.after_accept(step, err), max_step);
    copy_state(x, result.x);
    if (end == StepEnd::restarted) {
      // The state changed at an event: F must be evaluated afresh there.
      k[0] = system(result.t, x);
      ++stats.rhs_evaluations;
      if (!all_finite(k[0])) return fail(IntegrationStatus::non_finite_state, result.t);
      continue;
    }
    copy_state(k[0], f_new);
  }
  result.failure_time = result.t;
  finish_events(result, events);
  return result;
}

}  // namespace nldyn::detail
