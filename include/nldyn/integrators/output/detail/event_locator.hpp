// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Finds the events of an EventSet within an accepted step, in time order, on the step's
/// dense output, and applies their actions (events.hpp states the conventions).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>
#include <vector>

#include "nldyn/core/scalar_traits.hpp"
#include "nldyn/integrators/detail/codegen.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/output/events.hpp"

namespace nldyn::detail {

/// The root of g in the bracket [a, b], where g(a) and g(b) have opposite signs or g(b) = 0,
/// by the Illinois method, to a few ulps of t. Returns the point on b's side of the root,
/// where g already has its new sign (or is zero). `a` and `b` may be in either order.
template <class Scalar, class Function>
Scalar illinois_root(Scalar a, Scalar ga, Scalar b, Scalar gb, const Function& g) {
  using std::abs;
  using Real = real_scalar_t<Scalar>;
  if (gb == Scalar(0)) return b;
  const Real eps = std::numeric_limits<Real>::epsilon();
  int retained_side = 0;  // +1: b was kept last time, -1: a was kept
  for (int iteration = 0; iteration < 200; ++iteration) {
    const Scalar width = abs(Scalar(b - a));
    const Scalar scale = abs(a) > abs(b) ? abs(a) : abs(b);
    if (width <= Scalar(4 * eps) * scale + std::numeric_limits<Real>::min()) break;
    Scalar c = (a * gb - b * ga) / (gb - ga);
    // Keep the iterate strictly inside the bracket (regula falsi can land on an end).
    const bool inside = (a < b) ? (c > a && c < b) : (c < a && c > b);
    if (!inside || !is_finite(c)) c = a + (b - a) / Scalar(2);
    const Scalar gc = g(c);
    if (gc == Scalar(0)) return c;
    if ((gc > Scalar(0)) == (gb > Scalar(0))) {
      b = c;
      gb = gc;
      if (retained_side == -1) ga /= Scalar(2);  // a kept twice: halve its value (Illinois)
      retained_side = -1;
    } else {
      a = c;
      ga = gc;
      if (retained_side == +1) gb /= Scalar(2);
      retained_side = +1;
    }
  }
  return b;
}

/// What the events did in one step.
template <class State>
struct EventOutcome {
  /// non_finite: a reset left a non-finite state; `x` is the state before it.
  /// non_finite_crossing: the dense output is not finite at the crossing found at `t` (it
  /// can overflow between two finite step ends); `x` is not used: the run ends at the step's
  /// start, without the step's earlier records.
  enum class Kind { none, stop, reset, non_finite, non_finite_crossing };
  Kind kind = Kind::none;
  typename State::Scalar t{};
  State x;       ///< the state to continue from (after the reset) or to stop at
  State before;  ///< after a reset: the state at the event before it
};

template <class EventSetType, class State>
class EventLocator {
 public:
  using Scalar = typename State::Scalar;
  static constexpr std::size_t count = EventSetType::size;

  EventLocator(EventSetType& events, bool forward) : events_(events), forward_(forward) {}

  /// g at the initial point; g = 0 there counts as "not yet away from zero".
  void start(const Scalar& t, const State& x) {
    static_for<0, static_cast<int>(count)>([&](auto index) {
      constexpr std::size_t i = decltype(index)::value;
      previous_[i] = evaluate<i>(t, x);
    });
  }

  /// Looks for crossings in the step (t_start, t_end]; `state_at(t)` is the dense output.
  /// A g that lands exactly on zero at a step's end is held pending: the next step decides
  /// whether it crossed (reported at the time it reached zero) or only touched zero. A
  /// crossing whose dense-output state is not finite ends the step with non_finite_crossing.
  template <class StateAt>
  EventOutcome<State> process(const Scalar& t_start, const Scalar& t_end, const State& x_end,
                              const StateAt& state_at, std::vector<EventRecord<State>>& records) {
    std::array<Scalar, count> current{};
    std::array<Scalar, count> when{};
    std::array<State, count> where;
    where.fill(x_end);  // read only where crossed[i]; filled so that no compiler doubts it
    std::array<bool, count> crossed{};
    static_for<0, static_cast<int>(count)>([&](auto index) {
      constexpr std::size_t i = decltype(index)::value;
      current[i] = evaluate<i>(t_end, x_end);
      const auto direction = std::get<i>(events_.events).direction;
      if (pending_[i]) {
        if (current[i] == Scalar(0)) return;  // still at zero: undecided
        pending_[i] = false;
        if (crosses(direction, previous_[i], current[i])) {
          crossed[i] = true;
          when[i] = pending_time_[i];
          where[i] = pending_state_[i];
        }
        return;
      }
      auto g_of_t = [&](const Scalar& t) { return evaluate<i>(t, state_at(t)); };
      Scalar t_before = t_start;
      if (previous_[i] == Scalar(0)) {
        // g starts this step at zero (initial point, or where a reset left it): its sign
        // just after the start, on the dense output, is the one a crossing must leave.
        // This finds a ball's next bounce even when one step spans the whole flight.
        t_before = t_start + Scalar(1e-6) * (t_end - t_start);
        previous_[i] = g_of_t(t_before);
        if (previous_[i] == Scalar(0)) return;  // still at zero: not yet away from it
      }
      if (current[i] == Scalar(0)) {
        pending_[i] = true;
        pending_time_[i] = t_end;
        pending_state_[i] = x_end;
        return;
      }
      if (crosses(direction, previous_[i], current[i])) {
        crossed[i] = true;
        when[i] = illinois_root(t_before, previous_[i], t_end, current[i], g_of_t);
        where[i] = state_at(when[i]);
      }
    });

    // Handle the crossings in time order (count is small: selection by repeated minimum),
    // the events that cross at the same instant together (act_at_instant).
    std::array<bool, count> handled{};
    for (std::size_t round = 0; round < count; ++round) {
      std::size_t first = count;
      for (std::size_t i = 0; i < count; ++i) {
        if (crossed[i] && !handled[i] && (first == count || earlier(when[i], when[first])))
          first = i;
      }
      if (first == count) break;
      if (!all_finite(where[first])) {
        EventOutcome<State> outcome;
        outcome.kind = EventOutcome<State>::Kind::non_finite_crossing;
        outcome.t = when[first];
        outcome.x = x_end;  // not used: the run ends at the step's start
        outcome.before = x_end;
        return outcome;
      }
      std::array<bool, count> now{};
      for (std::size_t i = 0; i < count; ++i) {
        now[i] = crossed[i] && !handled[i] && when[i] == when[first];
        handled[i] = handled[i] || now[i];
      }
      EventOutcome<State> outcome = act_at_instant(now, when[first], where[first], records);
      if (outcome.kind != EventOutcome<State>::Kind::none) {
        if (outcome.kind == EventOutcome<State>::Kind::reset) restart(now, outcome.t, outcome.x);
        return outcome;
      }
    }
    // A pending event keeps the sign it had before reaching zero, to compare with later.
    for (std::size_t i = 0; i < count; ++i) {
      if (!pending_[i]) previous_[i] = current[i];
    }
    return {};
  }

  /// At the end of the integration, an event still pending at zero (g reached zero exactly
  /// at or before t1 and stayed there) counts as an occurrence, at the time g reached zero.
  EventOutcome<State> finish(std::vector<EventRecord<State>>& records) {
    std::array<bool, count> due{};
    static_for<0, static_cast<int>(count)>([&](auto index) {
      constexpr std::size_t i = decltype(index)::value;
      if (!pending_[i]) return;
      pending_[i] = false;
      const auto direction = std::get<i>(events_.events).direction;
      const bool rising = previous_[i] < Scalar(0);
      due[i] = !(direction == EventDirection::rising && !rising) &&
               !(direction == EventDirection::falling && rising);
    });
    // In time order, the events of one instant together, as in process().
    for (;;) {
      std::size_t first = count;
      for (std::size_t i = 0; i < count; ++i) {
        if (due[i] && (first == count || earlier(pending_time_[i], pending_time_[first])))
          first = i;
      }
      if (first == count) return {};
      std::array<bool, count> now{};
      for (std::size_t i = 0; i < count; ++i) {
        now[i] = due[i] && pending_time_[i] == pending_time_[first];
        due[i] = due[i] && !now[i];
      }
      const auto recorded = static_cast<std::ptrdiff_t>(records.size());
      const EventOutcome<State> outcome =
          act_at_instant(now, pending_time_[first], pending_state_[first], records);
      // These occurrences date from when g reached zero, which may precede events recorded
      // since: they go where their time puts them, so that the records stay in time order.
      const auto later =
          std::upper_bound(records.begin(), records.begin() + recorded, pending_time_[first],
                           [this](const Scalar& t, const EventRecord<State>& record) {
                             return earlier(t, record.t);
                           });
      std::rotate(later, records.begin() + recorded, records.end());
      if (outcome.kind != EventOutcome<State>::Kind::none) return outcome;
    }
  }

 private:
  template <std::size_t I>
  Scalar evaluate(const Scalar& t, const State& x) const {
    return Scalar(std::get<I>(events_.events).g(t, x));
  }

  static bool crosses(EventDirection direction, const Scalar& before, const Scalar& after) {
    if (before == Scalar(0)) return false;  // not yet away from zero
    const bool rising = before < Scalar(0) && after >= Scalar(0);
    const bool falling = before > Scalar(0) && after <= Scalar(0);
    switch (direction) {
      case EventDirection::rising:
        return rising;
      case EventDirection::falling:
        return falling;
      case EventDirection::both:
        return rising || falling;
    }
    return false;
  }

  bool earlier(const Scalar& a, const Scalar& b) const { return forward_ ? a < b : a > b; }

  // Records event I at (t, x); true when this occurrence is the one it stops the run at.
  template <std::size_t I>
  bool record(const Scalar& t, const State& x, bool rising,
              std::vector<EventRecord<State>>& records) {
    const auto& event = std::get<I>(events_.events);
    records.push_back(EventRecord<State>{I, t, x, rising});
    ++occurrences_[I];
    return event.stop_after > 0 && occurrences_[I] >= event.stop_after;
  }

  // The events marked in `now` cross at (t, x): each is recorded, in index order; then the
  // run stops there if one of them reached its stop_after, and otherwise their resets act on
  // the state in index order, each on the state the one before left. Handling them at once
  // keeps an event from being lost when another one, crossing at the same instant, ends
  // the step (RELIABILITY.md 28).
  EventOutcome<State> act_at_instant(const std::array<bool, count>& now, const Scalar& t,
                                     const State& x, std::vector<EventRecord<State>>& records) {
    EventOutcome<State> outcome;
    outcome.t = t;
    outcome.x = x;
    outcome.before = x;
    bool stops = false;
    static_for<0, static_cast<int>(count)>([&](auto index) {
      constexpr std::size_t i = decltype(index)::value;
      if (now[i] && record<i>(t, x, previous_[i] < Scalar(0), records)) stops = true;
    });
    if (stops) {
      outcome.kind = EventOutcome<State>::Kind::stop;
      return outcome;
    }
    static_for<0, static_cast<int>(count)>([&](auto index) {
      constexpr std::size_t i = decltype(index)::value;
      auto& event = std::get<i>(events_.events);
      if constexpr (std::decay_t<decltype(event)>::resets) {
        if (!now[i] || outcome.kind == EventOutcome<State>::Kind::stop) return;
        using Result = decltype(event.callback(t, outcome.x));
        bool keep_going = true;
        if constexpr (std::is_same_v<Result, void>) {
          event.callback(t, outcome.x);
        } else {
          keep_going = static_cast<bool>(event.callback(t, outcome.x));
        }
        outcome.kind =
            keep_going ? EventOutcome<State>::Kind::reset : EventOutcome<State>::Kind::stop;
      }
    });
    if (outcome.kind != EventOutcome<State>::Kind::none && !all_finite(outcome.x)) {
      // Never continue from, or end at, a state with NaN or inf: the run ends at the event
      // with the state before the reset.
      outcome.x = x;
      outcome.kind = EventOutcome<State>::Kind::non_finite;
    }
    return outcome;
  }

  // After a reset by the events marked in `sources`, g is re-evaluated at the new state;
  // those events start "at zero" so that they cannot re-trigger before leaving zero.
  void restart(const std::array<bool, count>& sources, const Scalar& t, const State& x) {
    pending_.fill(false);
    static_for<0, static_cast<int>(count)>([&](auto index) {
      constexpr std::size_t i = decltype(index)::value;
      previous_[i] = sources[i] ? Scalar(0) : evaluate<i>(t, x);
    });
  }

  EventSetType& events_;
  bool forward_;
  std::array<Scalar, count> previous_{};
  std::array<int, count> occurrences_{};
  std::array<bool, count> pending_{};
  std::array<Scalar, count> pending_time_{};
  std::array<State, count> pending_state_;
};

}  // namespace nldyn::detail
