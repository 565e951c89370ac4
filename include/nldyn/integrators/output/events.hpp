// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Events: zero crossings of user functions g(t, x) located during integration.
///
///     auto ground = nldyn::reset_event(
///         [](double, const State& x) { return x(0); },             // height
///         nldyn::EventDirection::falling,
///         [](double, State& x) { x(1) = -0.8 * x(1); });          // bounce
///     auto result = nldyn::integrate(method, system, x0, t0, t1, options,
///                                    nldyn::events(ground, nldyn::terminal_event(g2)));
///
/// A crossing is a change of sign of g between the ends of an accepted step (or g reaching
/// exactly zero at a step's end). It is located on the method's dense output by the Illinois
/// method (M. Dowell, P. Jarratt, "A modified regula falsi method for computing the root of
/// an equation", BIT 11 (1971) 168-174), a bracketing root finder, to a time tolerance of a
/// few ulps of t. Conventions, each tested:
///   - g exactly zero at the start, or at the point where a reset left it, is no crossing:
///     the next crossing needs g to leave zero (its sign is read on the dense output just
///     after the start) and come back (so a reset at g = 0 does not re-trigger at once);
///   - g landing exactly on zero at a step's end is decided by the next step: a crossing if
///     the sign then differs (reported at the time it reached zero), a touch otherwise;
///   - two crossings of the same g inside one step cancel out and are not seen (limit the
///     step with options.max_step when g can oscillate faster than the solution);
///   - g touching zero without changing sign is no crossing;
///   - several crossings in one step are handled in time order; a terminal event or a
///     reset ends the step at its time, and later crossings in that step are not reported
///     (after a reset, they are found again if they still occur);
///   - events that cross at the same instant are handled together: each is recorded (in
///     index order), then the run stops if one of them reached its stop_after, and otherwise
///     their resets act in index order, each on the state the previous one left;
///   - a crossing exactly at the final time is reported.
/// Actions: record only; stop (`terminal_event`, optionally after n occurrences); or call
/// back with (t, x) to change the state, or a mode the system reads, and continue (a
/// callback returning bool stops the integration by returning false).

#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

namespace nldyn {

enum class EventDirection {
  rising,   ///< g goes from negative to positive
  falling,  ///< g goes from positive to negative
  both,
};

/// The action that does nothing: for events that are only recorded or stop the run.
struct NoEventCallback {
  template <class Scalar, class State>
  constexpr void operator()(const Scalar& /*t*/, State& /*x*/) const {}
};

/// An event function g(t, x) with its direction and action.
template <class Function, class Callback = NoEventCallback>
struct Event {
  Function g;
  EventDirection direction = EventDirection::both;
  /// Stop the integration at the `stop_after`-th occurrence (0: never stop).
  int stop_after = 0;
  Callback callback{};
  static constexpr bool resets = !std::is_same_v<Callback, NoEventCallback>;
};

/// An event that is recorded in the result's `events` and changes nothing.
template <class Function>
Event<Function> record_event(Function g, EventDirection direction = EventDirection::both) {
  return {std::move(g), direction, 0, {}};
}

/// An event that stops the integration at its `occurrences`-th crossing (default: the first).
template <class Function>
Event<Function> terminal_event(Function g, EventDirection direction = EventDirection::both,
                               int occurrences = 1) {
  return {std::move(g), direction, occurrences < 1 ? 1 : occurrences, {}};
}

/// An event whose callback(t, x) may change the state x (and any mode the system reads)
/// at the crossing; the integration restarts from there.
template <class Function, class Callback>
Event<Function, Callback> reset_event(Function g, EventDirection direction, Callback callback) {
  return {std::move(g), direction, 0, std::move(callback)};
}

/// Events passed to `integrate`, in the order their indices refer to.
template <class... Events>
struct EventSet {
  std::tuple<Events...> events;
  static constexpr std::size_t size = sizeof...(Events);
};

template <class... Events>
EventSet<std::decay_t<Events>...> events(Events&&... e) {
  return {std::tuple<std::decay_t<Events>...>(std::forward<Events>(e)...)};
}

namespace detail {
template <class T>
struct IsEventSet : std::false_type {};
template <class... Events>
struct IsEventSet<EventSet<Events...>> : std::true_type {};
}  // namespace detail

template <class T>
inline constexpr bool is_event_set_v = detail::IsEventSet<std::decay_t<T>>::value;

}  // namespace nldyn
