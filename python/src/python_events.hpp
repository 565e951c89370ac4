// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Events given from Python (EventSpec) as the slots of a fixed-size nldyn::events set: what
/// integrate and integrate_switched hand to the step loop.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "nldyn/integrators/output/events.hpp"
#include "run_integration.hpp"

namespace nldyn::python::detail {

/// g(t, x) of a Python event; an empty slot is the constant 1, which never crosses zero.
/// The Python calls take the GIL: integrate_ensemble runs its members on threads without it.
template <class State>
struct PythonEventFunction {
  const pybind11::object* g = nullptr;
  double operator()(double t, const State& x) const {
    if (g == nullptr) return 1.0;
    const pybind11::gil_scoped_acquire gil;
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
    const pybind11::gil_scoped_acquire gil;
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

/// Throws std::invalid_argument naming `function` when more than kMaxEvents events are given.
inline void require_event_count(const std::vector<EventSpec>& specs, const char* function) {
  if (specs.size() > kMaxEvents) {
    throw std::invalid_argument(std::string(function) + ": " + std::to_string(specs.size()) +
                                " events given; at most " + std::to_string(kMaxEvents) +
                                " are supported");
  }
}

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

}  // namespace nldyn::python::detail
