// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// What the step loop (integrators/detail/step_loop.hpp) shows of a run: the initial point
/// and every accepted step pass through here to the events, the samples at requested times
/// (t_eval), the recorded trajectory and the observer.

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "nldyn/integrators/detail/codegen.hpp"
#include "nldyn/integrators/detail/domain.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/output/detail/event_locator.hpp"
#include "nldyn/integrators/output/events.hpp"
#include "nldyn/integrators/output/observer.hpp"

namespace nldyn::detail {

/// Emits the requested output times that fall in the step just taken, using the step's
/// interpolant. Keeps its position across steps.
template <class Scalar>
class OutputTimes {
 public:
  OutputTimes(const std::vector<Scalar>& times, bool forward) : times_(times), forward_(forward) {}

  bool pending() const { return next_ < times_.size(); }

  /// Whether a requested time not yet recorded lies before t_end, inside the step that ends
  /// there: one that needs the step's interpolant rather than its end point.
  bool pending_before(const Scalar& t_end) const {
    return pending() && reached(times_[next_], t_end) && times_[next_] != t_end;
  }

  /// Records every requested time t with t in [t_start, t_end] (in the direction of
  /// integration) not yet recorded, as interpolate(t). An interpolant can overflow between two
  /// finite step ends (a huge step of a fast-growing solution): the first non-finite sample
  /// is not recorded, stays pending, and the call returns false.
  template <class State, class Interpolant>
  bool record_within(const Scalar& t_end, Trajectory<State>& trajectory,
                     const Interpolant& interpolate) {
    while (next_ < times_.size() && reached(times_[next_], t_end)) {
      State sample = interpolate(times_[next_]);
      if (!finite_state(sample)) return false;
      trajectory.push_back(times_[next_], std::move(sample));
      ++next_;
    }
    return true;
  }

  /// The first requested time not yet recorded (only while pending()).
  const Scalar& next_time() const { return times_[next_]; }

 private:
  bool reached(const Scalar& t, const Scalar& t_end) const {
    return forward_ ? t <= t_end : t >= t_end;
  }

  const std::vector<Scalar>& times_;
  bool forward_;
  std::size_t next_ = 0;
};

/// Records the initial point as a step and as a requested sample at t0.
template <class State>
void record_initial_point(IntegrationResult<State>& result,
                          const IntegrateOptions<typename State::Scalar>& options,
                          OutputTimes<typename State::Scalar>& output_times,
                          std::size_t expected_steps) {
  using Scalar = typename State::Scalar;
  const Scalar t0 = result.t;
  const State x0 = result.x;
  // At most max_steps steps are taken, whatever the span asks for (up to 2^53 fixed steps).
  const auto step_limit = static_cast<std::size_t>(options.max_steps > 0 ? options.max_steps : 0);
  if (options.record_steps) result.trajectory.reserve(std::min(expected_steps, step_limit) + 1);
  if (!options.t_eval.empty()) {
    result.trajectory.reserve(result.trajectory.size() + options.t_eval.size());
  }
  if (options.record_steps) result.trajectory.push_back(t0, x0);
  if (output_times.pending()) {
    output_times.record_within(t0, result.trajectory, [&](const Scalar&) { return x0; });
  }
}

/// What every driver does at the initial point: check the model's domain, record it (as a
/// step and as a requested sample at t0), and show it to the observer. Returns false when
/// the integration ends there, with the status set. `expected_steps` sizes the recording.
/// Inline, with the recording out of line: a closed loop calls integrate once per dt, with
/// nothing to record.
template <class System, class State, class Observer>
NLDYN_DETAIL_ALWAYS_INLINE bool start_at_initial_point(
    IntegrationResult<State>& result, const System& system,
    const IntegrateOptions<typename State::Scalar>& options,
    OutputTimes<typename State::Scalar>& output_times, Observer& observer,
    std::size_t expected_steps) {
  if (!inside_domain(system, result.x)) {
    result.status = IntegrationStatus::domain_left;
    return false;
  }
  if (options.record_steps || output_times.pending()) {
    record_initial_point(result, options, output_times, expected_steps);
  }
  if (!notify(observer, result.t, result.x)) {
    result.status = IntegrationStatus::stopped_by_observer;
    return false;
  }
  return true;
}

/// How an accepted step ended, once events, samples and the observer have seen it.
enum class StepEnd {
  proceed,    ///< the step stands; continue from its end
  finished,   ///< a terminal event or the observer stopped the integration (status set)
  restarted,  ///< an event reset the state inside the step; continue from result.t, result.x
};

/// A requested sample inside the step came out non-finite: the run ends at the step's start
/// (result.t, result.x, the last point known finite), failing at the sample's time.
template <class State>
StepEnd non_finite_sample(IntegrationResult<State>& result,
                          const OutputTimes<typename State::Scalar>& output_times) {
  result.status = IntegrationStatus::non_finite_state;
  result.failure_time = output_times.next_time();
  return StepEnd::finished;
}

/// Everything after a step (t, x) -> (t_new, x_new) has been accepted, shared by every
/// driver: locate events on the dense output `state_at`, record t_eval samples up to the
/// step's end (or the event that ends it), record the step, and notify the observer. A reset
/// whose state `in_domain` refuses ends the run at the event with `domain_left` and the
/// state before the reset, as a non-finite reset ends it with `non_finite_state`.
template <class State, class Events, class Observer, class StateAt, class InDomain>
StepEnd complete_step(IntegrationResult<State>& result,
                      const IntegrateOptions<typename State::Scalar>& options,
                      OutputTimes<typename State::Scalar>& output_times,
                      EventLocator<Events, State>& events, Observer& observer,
                      const typename State::Scalar& t, const typename State::Scalar& t_new,
                      const State& x_new, const StateAt& state_at, const InDomain& in_domain) {
  using Outcome = EventOutcome<State>;
  if constexpr (Events::size > 0) {
    const std::size_t events_before = result.events.size();
    const Outcome outcome = events.process(t, t_new, x_new, state_at, result.events);
    // The step's records lie after the last point known finite, should the run end there.
    auto drop_step_records = [&] {
      result.events.erase(result.events.begin() + static_cast<std::ptrdiff_t>(events_before),
                          result.events.end());
    };
    if (outcome.kind == Outcome::Kind::non_finite_crossing) {
      drop_step_records();
      result.status = IntegrationStatus::non_finite_state;
      result.failure_time = outcome.t;
      return StepEnd::finished;
    }
    if (outcome.kind != Outcome::Kind::none) {
      if (!output_times.record_within(outcome.t, result.trajectory, state_at)) {
        drop_step_records();
        return non_finite_sample(result, output_times);
      }
      result.t = outcome.t;
      if (outcome.kind == Outcome::Kind::reset && !in_domain(outcome.x)) {
        result.x = outcome.before;
        if (options.record_steps) result.trajectory.push_back(outcome.t, outcome.before);
        result.status = IntegrationStatus::domain_left;
        result.failure_time = outcome.t;
        return StepEnd::finished;
      }
      result.x = outcome.x;
      if (options.record_steps) result.trajectory.push_back(outcome.t, outcome.x);
      if (outcome.kind == Outcome::Kind::stop || outcome.kind == Outcome::Kind::non_finite) {
        result.status = outcome.kind == Outcome::Kind::stop ? IntegrationStatus::stopped_by_event
                                                            : IntegrationStatus::non_finite_state;
        result.failure_time = outcome.t;
        return StepEnd::finished;
      }
      if (!notify(observer, outcome.t, outcome.x)) {
        result.status = IntegrationStatus::stopped_by_observer;
        result.failure_time = outcome.t;
        return StepEnd::finished;
      }
      return StepEnd::restarted;
    }
  } else {
    (void)events;
  }
  if (output_times.pending() && !output_times.record_within(t_new, result.trajectory, state_at)) {
    return non_finite_sample(result, output_times);
  }
  result.t = t_new;
  copy_state(result.x, x_new);
  if (options.record_steps) result.trajectory.push_back(t_new, x_new);
  if (!notify(observer, t_new, x_new)) {
    result.status = IntegrationStatus::stopped_by_observer;
    result.failure_time = t_new;
    return StepEnd::finished;
  }
  return StepEnd::proceed;
}

/// At t1: events still pending at zero occur now (a terminal one sets the status, a reset
/// one changes the final state, unless it leaves `in_domain`: then the status is
/// `domain_left` and the state the one before the reset).
template <class State, class Events, class InDomain>
void finish_events(IntegrationResult<State>& result, EventLocator<Events, State>& events,
                   const InDomain& in_domain) {
  if constexpr (Events::size > 0) {
    using Outcome = EventOutcome<State>;
    const Outcome outcome = events.finish(result.events);
    if (outcome.kind == Outcome::Kind::stop) result.status = IntegrationStatus::stopped_by_event;
    if (outcome.kind == Outcome::Kind::non_finite) {
      result.status = IntegrationStatus::non_finite_state;
      result.failure_time = outcome.t;
    }
    if (outcome.kind == Outcome::Kind::reset) {
      if (in_domain(outcome.x)) {
        result.x = outcome.x;
      } else {
        result.status = IntegrationStatus::domain_left;
        result.failure_time = outcome.t;
      }
    }
  } else {
    (void)result;
    (void)events;
    (void)in_domain;
  }
}

}  // namespace nldyn::detail
