// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The body of the integration entry points: the method chosen by name, the system's
/// capability chosen at run time among the few the method can use, and the events as a
/// fixed number of slots. Included by the per-dimension translation units only.

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "erased_system.hpp"
#include "method_list.hpp"
#include "nldyn/integrators/integrate.hpp"
#include "run_integration.hpp"

namespace nldyn::python::detail {

/// g(t, x) of a Python event; an empty slot is the constant 1, which never crosses zero.
template <class State>
struct PythonEventFunction {
  const pybind11::object* g = nullptr;
  double operator()(double t, const State& x) const {
    if (g == nullptr) return 1.0;
    return pybind11::cast<double>((*g)(t, x));
  }
};

/// reset(t, x) of a Python event: x becomes what it returns (an array of x's size), or the run
/// stops at the event when it returns None. Events without a reset keep x and go on.
template <class State>
struct PythonResetCallback {
  const pybind11::object* reset = nullptr;
  bool operator()(double t, State& x) const {
    if (reset == nullptr || !*reset) return true;
    const pybind11::object value = (*reset)(t, x);
    if (value.is_none()) return false;
    const auto array = pybind11::array_t<double, pybind11::array::forcecast>::ensure(value);
    if (!array || array.ndim() != 1 || array.shape(0) != static_cast<pybind11::ssize_t>(x.size())) {
      throw std::invalid_argument(
          "nldyn.integrate: an event's reset(t, x) must return None or a 1-d array of " +
          std::to_string(x.size()) + " floats (the new state)");
    }
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = array.at(i);
    return true;
  }
};

template <class State>
using PythonEvent = Event<PythonEventFunction<State>>;
template <class State>
using PythonResetEvent = Event<PythonEventFunction<State>, PythonResetCallback<State>>;

/// The events in kMaxEvents slots. With `Resets`, every slot is a reset event (the loop then
/// ends the step at every located event and restarts from it, also for the events that keep
/// x); without, the events are recorded or stop the run.
template <class State, bool Resets, std::size_t... I>
auto make_event_set(const std::vector<EventSpec>& specs, std::index_sequence<I...>) {
  auto slot = [&](std::size_t i) {
    std::conditional_t<Resets, PythonResetEvent<State>, PythonEvent<State>> event{};
    if (i < specs.size()) {
      event.g.g = &specs[i].g;
      event.direction = specs[i].direction;
      event.stop_after = specs[i].stop_after;
      if constexpr (Resets) event.callback.reset = &specs[i].reset;
    }
    return event;
  };
  return nldyn::events(slot(I)...);
}

template <class Method, int N, Capability C, class Structure>
RunResult run_with(const SystemInterface<N>& interface, const RunRequest& request) {
  using State = Vector<N>;
  const ErasedSystem<N, C, Structure> system(interface);
  const State x0 = request.x0;
  if (request.events.empty()) {
    return to_run_result(
        nldyn::integrate(Method{}, system, x0, request.t0, request.t1, request.options));
  }
  const bool resets = std::any_of(request.events.begin(), request.events.end(),
                                  [](const EventSpec& e) { return bool(e.reset); });
  if (resets) {
    auto event_set =
        make_event_set<State, true>(request.events, std::make_index_sequence<kMaxEvents>{});
    return to_run_result(
        nldyn::integrate(Method{}, system, x0, request.t0, request.t1, request.options, event_set));
  }
  auto event_set =
      make_event_set<State, false>(request.events, std::make_index_sequence<kMaxEvents>{});
  return to_run_result(
      nldyn::integrate(Method{}, system, x0, request.t0, request.t1, request.options, event_set));
}

template <int N, class Structure>
RunResult run_integration(const SystemInterface<N>& system, const RunRequest& request) {
  if (request.events.size() > kMaxEvents) {
    throw std::invalid_argument("nldyn.integrate: " + std::to_string(request.events.size()) +
                                " events given; at most " + std::to_string(kMaxEvents) +
                                " are supported");
  }
  if (request.x0.size() != system.dimension()) {
    throw std::invalid_argument("nldyn.integrate: x0 has " + std::to_string(request.x0.size()) +
                                " components; the system has " +
                                std::to_string(system.dimension()));
  }
  return visit_method(request.method, [&](auto method) -> RunResult {
    using Method = decltype(method);
    if constexpr (is_structure_preserving_v<Method> && std::is_same_v<Structure, NoStructure>) {
      throw std::invalid_argument("nldyn.integrate: method " + request.method +
                                  " needs a mechanical model (positions and velocities); a "
                                  "Python right-hand side has none");
    } else if constexpr (uses_time_derivative_v<Method>) {
      switch (system.capability()) {
        case Capability::time_derivative:
          return run_with<Method, N, Capability::time_derivative, Structure>(system, request);
        case Capability::jacobian:
          return run_with<Method, N, Capability::jacobian, Structure>(system, request);
        case Capability::none:
          break;
      }
      return run_with<Method, N, Capability::none, Structure>(system, request);
    } else if constexpr (uses_jacobian_v<Method>) {
      if (system.capability() == Capability::none) {
        return run_with<Method, N, Capability::none, Structure>(system, request);
      }
      return run_with<Method, N, Capability::jacobian, Structure>(system, request);
    } else {
      return run_with<Method, N, Capability::none, Structure>(system, request);
    }
  });
}

}  // namespace nldyn::python::detail
