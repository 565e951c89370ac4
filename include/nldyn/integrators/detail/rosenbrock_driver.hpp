// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The adaptive loop for Rosenbrock methods (rosenbrock.hpp). Its semantics are those of the
/// explicit adaptive loop (adaptive_driver.hpp): the same error norm and PI controller, the
/// same handling of non-finite and out-of-domain trial steps (rejected and retried ten times
/// smaller, reported at the last good point when the step can shrink no further), the same
/// statuses, t_eval and events through the method's dense output, and the observer. In
/// addition it evaluates dF/dx and dF/dt once per accepted step (kept across rejections) and
/// factorises W = I / (h gamma) - J once per attempted step.

#include <cmath>
#include <cstdint>
#include <limits>

#include "nldyn/integrators/detail/integration_support.hpp"
#include "nldyn/integrators/detail/system_derivatives.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/observer.hpp"
#include "nldyn/integrators/step_size_control.hpp"

namespace nldyn::detail {

template <class Method, class System, class State, class Observer, class Events>
IntegrationResult<State> integrate_rosenbrock(
    System& system, const State& x0, const typename State::Scalar& t0,
    const typename State::Scalar& t1, const IntegrateOptions<typename State::Scalar>& options,
    Observer& observer, Events& event_set) {
  using Scalar = typename State::Scalar;
  using std::abs;
  using std::min;

  const ErrorTolerances<State> tolerances(options, x0.size());
  PIController<Scalar> controller(options.control, Method::controller_order,
                                  Method::controller_defaults);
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

  State f0 = system(t0, x0);
  ++stats.rhs_evaluations;
  if (!all_finite(f0)) return fail(IntegrationStatus::non_finite_state, t0);

  const Scalar span = abs(Scalar(t1 - t0));
  const Scalar max_step = min(options.max_step, span);
  Scalar h;  // magnitude; the signed step is direction * h
  if (options.dt > Scalar(0)) {
    h = min(options.dt, max_step);
  } else {
    h = initial_step_size(system, t0, x0, f0, direction, Method::controller_order, max_step,
                          tolerances);
    ++stats.rhs_evaluations;
  }

  typename Method::template Stages<State> u;
  typename Method::template Jacobian<State> jacobian(x0.size(), x0.size());
  typename Method::template Jacobian<State> w(x0.size(), x0.size());
  typename Method::template Factorization<State> lu(x0.size());
  State dfdt(x0.size());
  State x = x0;
  State x_new(x0.size());
  State f_new(x0.size());
  bool derivatives_current = false;  // dF/dx and dF/dt belong to (result.t, x)
  Rejection last_rejection = Rejection::none;

  while (true) {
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

    if (!derivatives_current) {
      system_jacobian(system, t, x, f0, jacobian, stats);
      system_time_derivative(system, t, x, f0, dfdt, stats);
      derivatives_current = true;
    }
    Method::template factorize<State>(signed_h, jacobian, lu, w);
    ++stats.lu_factorizations;
    Method::advance(system, t, x, f0, dfdt, signed_h, lu, u, x_new);
    stats.rhs_evaluations += Method::stage_evaluations;

    bool finite = all_finite(x_new);
    const Scalar err = finite ? Method::error_norm(u, x, x_new, tolerances) : Scalar(0);
    // err <= 1 is false for NaN, and err >= 0, so it also says that err is finite.
    bool accepted = finite && err <= Scalar(1) && inside_domain(system, x_new);
    // F at the new point starts the next step (Rosenbrock methods are not FSAL). Where it is
    // not finite the integration could not go on from x_new: the step is rejected like one
    // whose result is not finite. One rejection call site, as in the explicit adaptive loop.
    if (accepted && !trial.last) {
      f_new = system(t_new, x_new);
      ++stats.rhs_evaluations;
      finite = accepted = all_finite(f_new);
    }
    if (!accepted) {
      last_rejection = reject_trial_step(system, x_new, finite, err, step, controller, stats, h);
      continue;
    }
    last_rejection = Rejection::none;

    ++stats.accepted_steps;
    auto state_at = [&](const Scalar& ts) -> State {
      if (ts == t_new) return x_new;
      return Method::dense_output(Scalar((ts - t) / signed_h), x, x_new, u);
    };
    const StepEnd end =
        complete_step(result, options, output_times, events, observer, t, t_new, x_new, state_at);
    if (end == StepEnd::finished) return result;
    copy_state(x, result.x);
    derivatives_current = false;
    h = min(controller.after_accept(step, err), max_step);
    if (end == StepEnd::restarted) {
      // The state changed at an event (possibly within the last step): F afresh there.
      f0 = system(result.t, x);
      ++stats.rhs_evaluations;
      if (!all_finite(f0)) return fail(IntegrationStatus::non_finite_state, result.t);
      continue;
    }
    if (trial.last) break;
    f0 = f_new;
  }
  result.failure_time = result.t;
  finish_events(result, events);
  return result;
}

}  // namespace nldyn::detail
