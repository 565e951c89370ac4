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
#include <pybind11/pybind11.h>

#include "erased_system.hpp"
#include "method_list.hpp"
#include "nldyn/integrators/integrate.hpp"
#include "python_events.hpp"
#include "run_integration.hpp"

namespace nldyn::python::detail {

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
  require_event_count(request.events, "nldyn.integrate");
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
