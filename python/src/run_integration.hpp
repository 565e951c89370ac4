// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The bindings' few integration entry points: one per state dimension (2, 4, dynamic),
/// each taking a method by its C++ name, a type-erased system and the options, and
/// returning a dynamic-size result for Python. Compiled in their own translation units
/// (integrate_2.cpp, integrate_4.cpp, integrate_dynamic.cpp) so that a 2-core build runs
/// them side by side.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include "erased_system.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/output/events.hpp"

namespace nldyn::python {

/// The most events one integration takes (each is a slot of a fixed-size event set).
inline constexpr std::size_t kMaxEvents = 4;

/// An event given from Python: g(t, x) -> float, its direction, after how many
/// occurrences it stops the run (0: never), and optionally reset(t, x) -> the state the run
/// continues from (None: stop there).
struct EventSpec {
  pybind11::object g;
  EventDirection direction = EventDirection::both;
  int stop_after = 0;
  pybind11::object reset;  ///< the null object when the event changes nothing
};

/// Everything of an integration but the system.
struct RunRequest {
  std::string method;
  Eigen::VectorXd x0;
  double t0 = 0;
  double t1 = 0;
  IntegrateOptions<double> options;
  std::vector<EventSpec> events;
};

/// One located event, in dynamic-size form.
struct EventHit {
  std::size_t index = 0;
  double t = 0;
  Eigen::VectorXd x;
  bool rising = false;
};

/// `IntegrationResult` with dynamic sizes: samples as rows of `states`.
struct RunResult {
  IntegrationStatus status = IntegrationStatus::success;
  double t = 0;
  Eigen::VectorXd x;
  double failure_time = 0;
  Eigen::VectorXd times;
  Eigen::MatrixXd states;
  std::vector<EventHit> events;
  IntegrationStatistics statistics;
  std::optional<double> probably_stiff_at;

  bool ok() const {
    return status == IntegrationStatus::success || status == IntegrationStatus::stopped_by_event ||
           status == IntegrationStatus::stopped_by_observer;
  }
};

/// The C++ names of every method `run_integration` accepts, in the README's order.
const std::vector<std::string>& method_names();

/// Integrates `system` as `request` says. Throws std::invalid_argument for an unknown
/// method, a structure-preserving method on a system without mechanical structure, more
/// than kMaxEvents events, and whatever `nldyn::integrate` refuses.
RunResult run_integration_2(const SystemInterface<2>& system, const RunRequest& request);
RunResult run_integration_4(const SystemInterface<4>& system, const RunRequest& request);
RunResult run_integration_dynamic(const SystemInterface<Eigen::Dynamic>& system,
                                  const RunRequest& request);

/// The same conversion for any fixed-size result (also used by the hybrid runs).
template <class State>
RunResult to_run_result(const IntegrationResult<State>& result) {
  RunResult out;
  out.status = result.status;
  out.t = result.t;
  out.x = result.x;
  out.failure_time = result.failure_time;
  const auto n = static_cast<Eigen::Index>(result.trajectory.size());
  const Eigen::Index dim = result.x.size();
  out.times.resize(n);
  out.states.resize(n, dim);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    out.times(i) = result.trajectory.times[k];
    out.states.row(i) = result.trajectory.states[k].transpose();
  }
  for (const auto& event : result.events) {
    out.events.push_back(EventHit{event.index, event.t, event.x, event.rising});
  }
  out.statistics = result.statistics;
  out.probably_stiff_at = result.probably_stiff_at;
  return out;
}

}  // namespace nldyn::python
