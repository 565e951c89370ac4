// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The fixed-step loop for explicit Runge-Kutta methods. Time is t0 + k dt, never
/// accumulated, and the last step lands exactly on t1. F at each new state is computed once
/// and serves both as the next step's first stage and as the derivative for cubic Hermite
/// dense output at requested times. A step whose result or whose end derivative is not
/// finite ends the run at its start, the last point from which the run could go on.

#include <cstdint>
#include <type_traits>

#include "nldyn/integrators/detail/integration_support.hpp"
#include "nldyn/integrators/explicit_runge_kutta.hpp"
#include "nldyn/integrators/hermite_interpolation.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/observer.hpp"

namespace nldyn::detail {

// all_finite with one branch instead of one per component: (v - v) is 0 for finite v and NaN
// otherwise, so the sum over the components is 0 exactly when all of them are finite.
template <class State>
bool finite_state(const State& x) {
  using Real = real_scalar_t<typename State::Scalar>;
  Real probe(0);
  for (Eigen::Index i = 0; i < x.size(); ++i) probe += value_of(x.coeff(i)) - value_of(x.coeff(i));
  return probe == Real(0);
}

template <class Method, class System, class State, class Observer, class Events>
IntegrationResult<State> integrate_fixed_step(
    System& system, const State& x0, const typename State::Scalar& t0,
    const typename State::Scalar& t1, const IntegrateOptions<typename State::Scalar>& options,
    Observer& observer, Events& event_set) {
  using Scalar = typename State::Scalar;
  using Real = real_scalar_t<Scalar>;
  require_positive("nldyn::integrate: options.dt (step size of a fixed-step method)", options.dt);

  IntegrationResult<State> result = initial_result(t0, x0);
  auto& stats = result.statistics;

  const bool forward = t1 >= t0;
  const Scalar signed_dt = forward ? options.dt : Scalar(-options.dt);
  const std::int64_t steps =
      t1 == t0 ? 0 : fixed_step_count(Scalar(forward ? t1 - t0 : t0 - t1), options.dt);
  const bool dense = !options.t_eval.empty();
  OutputTimes<Scalar> output_times(options.t_eval, forward);
  EventLocator<Events, State> events(event_set, forward);
  events.start(t0, x0);
  constexpr bool has_events = Events::size > 0;

  auto fail = [&](IntegrationStatus status, const Scalar& when) {
    result.status = status;
    result.failure_time = when;
    return result;
  };

  if (!start_at_initial_point(result, system, options, output_times, observer,
                              static_cast<std::size_t>(steps))) {
    return result;
  }

  const State f0 = system(t0, x0);
  ++stats.rhs_evaluations;
  if (!all_finite(f0)) return fail(IntegrationStatus::non_finite_state, t0);

  const std::int64_t limit = steps < options.max_steps ? steps : options.max_steps;
  // Steps after which F at the new point is needed: all but the last, unless dense output
  // or events need the last step's end derivative too.
  const std::int64_t steps_needing_derivative = dense || has_events ? steps : steps - 1;

  // The loop, in two instantiations. `unobserved` is the run without dense output,
  // recording, events or observer, the common case of a simulation or an RL environment:
  // none of their branches, and F at the new point goes straight into the next step's first
  // stage. With the branches in the loop it took 12-15% longer per RK4 step on the pendulum
  // and the cart-pole (BENCHMARKS.md); the results are the same bit for bit.
  //
  // Each instantiation keeps the time, the state, the stages and the work counts in its own
  // locals and stores them in `result` once, when it ends (`finish`, through which every
  // exit goes). Locals that the other instantiation hands to the dense output or the
  // observer would count as escaped in both, and be kept in memory; stores to the result
  // on every step cost as much as a small model's stage arithmetic.
  auto run = [&](auto unobserved_tag) NLDYN_DETAIL_INLINE_LAMBDA {
    constexpr bool unobserved = decltype(unobserved_tag)::value;
    typename Method::template Stages<State> k;
    copy_state(k[0], f0);
    State x = x0;
    State x_new;
    State f_next;  // F at the new point; k[0] holds the step start's until the step is done
    State& f_new = unobserved ? k[0] : f_next;
    Scalar t = t0;
    std::int64_t accepted = 0;
    std::int64_t evaluations = stats.rhs_evaluations;
    auto finish = [&](IntegrationStatus status, const Scalar& when) {
      stats.accepted_steps = accepted;
      stats.rhs_evaluations = evaluations;
      result.t = t;
      result.x = x;
      result.status = status;
      result.failure_time = when;
    };

    for (std::int64_t step = 0; step < limit; ++step) {
      const Scalar t_next =
          step + 1 == steps ? t1 : Scalar(t0 + static_cast<Real>(step + 1) * signed_dt);
      if constexpr (has_events) {
        if (t == t_next) continue;  // an event reset landed exactly on this grid point
      }
      const Scalar h = t_next - t;
      Method::advance(system, t, x, h, k, x_new);
      evaluations += Method::stages - 1;
      if (!finite_state(x_new) || !inside_domain(system, x_new)) {
        finish(all_finite(x_new) ? IntegrationStatus::domain_left
                                 : IntegrationStatus::non_finite_state,
               t_next);
        return;
      }

      // F at the new point: the next step's first stage (free for FSAL tableaus) and the end
      // derivative of the Hermite interpolant. The last step needs it only for dense output
      // and events.
      const bool need_derivative = step < steps_needing_derivative;
      if (need_derivative) {
        if constexpr (Method::fsal) {
          copy_state(f_new, k[Method::stages - 1]);
        } else {
          copy_state(f_new, system(t_next, x_new));
          ++evaluations;
        }
        if (!finite_state(f_new)) {
          // The run could not go on from x_new, nor interpolate the step: it ends at the
          // step's start, as the adaptive loop ends at its last good point.
          finish(IntegrationStatus::non_finite_state, t_next);
          return;
        }
      }
      ++accepted;

      if constexpr (has_events) {
        auto state_at = [&](const Scalar& ts) -> State {
          if (ts == t_next) return x_new;
          return hermite_interpolate<State>((ts - t) / h, h, x, x_new, k[0], f_new);
        };
        const auto outcome = events.process(t, t_next, x_new, state_at, result.events);
        if (outcome.kind != EventOutcome<State>::Kind::none) {
          if (dense) output_times.record_within(outcome.t, result.trajectory, state_at);
          t = outcome.t;
          copy_state(x, outcome.x);
          if (options.record_steps) result.trajectory.push_back(t, x);
          if (outcome.kind == EventOutcome<State>::Kind::stop) {
            finish(IntegrationStatus::stopped_by_event, t);
            return;
          }
          if (!notify(observer, t, x)) {
            finish(IntegrationStatus::stopped_by_observer, t);
            return;
          }
          // The state changed at the event: F afresh there, then on to the same grid point.
          copy_state(k[0], system(t, x));
          ++evaluations;
          if (!finite_state(k[0])) {
            finish(IntegrationStatus::non_finite_state, t);
            return;
          }
          --step;
          continue;
        }
      }

      if constexpr (!unobserved) {
        if (dense) {
          output_times.record_within(t_next, result.trajectory, [&](const Scalar& ts) {
            return hermite_interpolate<State>((ts - t) / h, h, x, x_new, k[0], f_new);
          });
        }
      }
      copy_state(x, x_new);
      t = t_next;
      if constexpr (!unobserved) {
        if (options.record_steps) result.trajectory.push_back(t_next, x);
        if (!notify(observer, t_next, x)) {
          finish(IntegrationStatus::stopped_by_observer, t_next);
          return;
        }
        if (need_derivative) copy_state(k[0], f_new);
      }
    }
    if (limit < steps) {
      finish(IntegrationStatus::step_limit_reached, t);
      return;
    }
    finish(IntegrationStatus::success, t);
    finish_events(result, events);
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

}  // namespace nldyn::detail
