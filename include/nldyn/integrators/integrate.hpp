// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// `integrate`: the one entry point that advances any system dx/dt = F(t, x) from t0 to t1
/// with any nldyn method, forward or backward in time.
///
///     auto system = nldyn::unforced(nldyn::Pendulum<>{});
///     nldyn::IntegrateOptions<> options;
///     options.dt = 1e-3;
///     auto result = nldyn::integrate(nldyn::RungeKutta4{}, system, x0, 0.0, 10.0, options);
///     if (!result.ok()) { /* result.status, result.t, result.x say what happened where */ }
///
/// `system` is any callable F(t, x) returning the state's type: an nldyn model closed with an
/// input (core/closed_system.hpp) or a user's own ODE. Misuse (dt <= 0, non-finite t0, t1 or
/// x0, bad t_eval) throws std::invalid_argument; numerical failure is a status in the result.

#include <type_traits>
#include <utility>

#include "nldyn/integrators/detail/step_loop.hpp"
#include "nldyn/integrators/detail/validation.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/output/events.hpp"
#include "nldyn/integrators/output/observer.hpp"
#include "nldyn/integrators/steppers/bdf.hpp"
#include "nldyn/integrators/steppers/explicit_runge_kutta.hpp"
#include "nldyn/integrators/steppers/implicit_fixed_step.hpp"
#include "nldyn/integrators/steppers/radau_iia.hpp"
#include "nldyn/integrators/steppers/rosenbrock.hpp"
#include "nldyn/integrators/steppers/stiffness_switching.hpp"
#include "nldyn/integrators/steppers/structure_preserving.hpp"
#include "nldyn/integrators/steppers/tr_bdf2.hpp"

namespace nldyn {

namespace detail {
// `integrate`'s optional trailing arguments: an observer and/or an EventSet, in any order.
template <class... Extras>
constexpr bool valid_extras() {
  constexpr std::size_t event_sets = (std::size_t{0} + ... + (is_event_set_v<Extras> ? 1 : 0));
  constexpr std::size_t observers = sizeof...(Extras) - event_sets;
  return event_sets <= 1 && observers <= 1;
}

template <bool WantEventSet, class First, class... Rest>
auto& select_first(First& first, Rest&... rest) {
  if constexpr (is_event_set_v<First> == WantEventSet) {
    return first;
  } else {
    return select_first<WantEventSet>(rest...);
  }
}
template <class... Extras>
auto& select_observer(NoObserver& none, Extras&... extras) {
  if constexpr ((... || !is_event_set_v<Extras>)) {
    return select_first<false>(extras...);
  } else {
    return none;
  }
}

template <class... Extras>
auto& select_events(EventSet<>& none, Extras&... extras) {
  if constexpr ((... || is_event_set_v<Extras>)) {
    return select_first<true>(extras...);
  } else {
    return none;
  }
}

}  // namespace detail

/// Integrates `system` from (t0, x0) to t1 with `method`. Methods with an error estimate
/// adapt their step to options.rtol / options.atol; the others take fixed steps of
/// options.dt. Optional trailing arguments, in any order: an observer(t, x), called at the
/// initial point and after every accepted step, and an `nldyn::events(...)` set
/// (events.hpp). `result.ok()` is false only for numerical failures.
template <class Method, class System, class State, class... Extras>
IntegrationResult<State> integrate(const Method& /*method*/, System&& system, const State& x0,
                                   const typename State::Scalar& t0,
                                   const typename State::Scalar& t1,
                                   const IntegrateOptions<typename State::Scalar>& options,
                                   Extras&&... extras) {
  static_assert(detail::valid_extras<Extras...>(),
                "integrate takes at most one observer and one nldyn::events(...) set after the "
                "options");
  detail::require_plain_state<State>();
  detail::validate_interval(t0, t1, x0);
  detail::validate_t_eval(options, t0, t1);
  NoObserver no_observer;
  EventSet<> no_events;
  auto& observer = detail::select_observer(no_observer, extras...);
  auto& events = detail::select_events(no_events, extras...);
  return detail::step_loop<Method>(system, x0, t0, t1, options, observer, events);
}

}  // namespace nldyn
