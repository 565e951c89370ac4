// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// `integrate_ensemble`: N independent integrations with one method, on a thread pool. A
/// user callable builds member i's problem from its index, so grids of initial states or of
/// parameters (domain randomisation) take a few lines:
///
///     const nldyn::Duffing<> model;
///     auto build = [&](std::int64_t i) {
///       const double x0 = -2.0 + 4.0 * static_cast<double>(i) / 999.0;
///       return nldyn::ensemble_problem(nldyn::unforced(model), nldyn::Duffing<>::State(x0, 0.0));
///     };
///     nldyn::IntegrateOptions<> options;
///     auto ends = nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, 1000, build, 0.0,
///                                                 10.0, options);
///
/// Promises.
/// - Member i's result is, bit for bit, what `nldyn::integrate(method, system, x0, t0, t1,
///   options, events)` returns for member i's problem, whatever the thread count and chunk
///   size: every member runs the serial engine with a stepper of its own, results are stored
///   by index, and the work split only decides which thread computes a member. (The
///   floating-point environment must be the default one on every thread, as it is unless the
///   program changes it.)
/// - A member whose integration fails numerically is recorded with its status, failure time
///   and last good point; the others go on.
/// - When user code throws for a member, the members before it still run, and the ensemble
///   throws EnsembleMemberError for the lowest-indexed member that threw, the original
///   nested: the same member whatever the schedule. The pool stays usable. A member's
///   std::invalid_argument (a bad x0, t0, t1 or option) arrives as
///   EnsembleMemberInvalidArgument, a std::invalid_argument; anything else as
///   EnsembleMemberRuntimeError, a std::runtime_error.
/// - The final-state form allocates nothing per member for fixed-size states, no t_eval, no
///   record_steps and no located events: one allocation for the results, plus the threads
///   when no pool is passed.
///
/// Why a fresh stepper per member instead of one per worker: steppers carry history from step
/// to step (Radau's predictive step-size controller and Newton rate, a Rosenbrock method's
/// "derivatives current" flag, stiffness detection counters). Reused across members that
/// history would depend on which member a worker ran before, which the schedule decides;
/// starting each member afresh is what keeps the results independent of the thread count.
/// For fixed-size states building a stepper allocates nothing and costs a few stores.
///
/// Work distribution: members are grouped in chunks of consecutive indices claimed from one
/// atomic counter (dynamic: adaptive members differ widely in cost). A chunk spans at least
/// two cache lines of results, so two threads write the same line at most at a chunk
/// boundary, once per chunk.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "nldyn/ensemble/ensemble_member_error.hpp"
#include "nldyn/ensemble/ensemble_options.hpp"
#include "nldyn/ensemble/ensemble_problem.hpp"
#include "nldyn/ensemble/final_outcome.hpp"
#include "nldyn/ensemble/thread_pool.hpp"
#include "nldyn/integrators/integrate.hpp"
#include "nldyn/integrators/output/events.hpp"

namespace nldyn {

/// The chunk size used when EnsembleOptions::chunk_size is 0: the fewest members whose
/// results fill two cache lines (128 bytes), at least one.
inline std::int64_t ensemble_chunk_size(std::size_t result_bytes) {
  constexpr std::size_t two_lines = 128;
  const std::size_t bytes = result_bytes == 0 ? 1 : result_bytes;
  return static_cast<std::int64_t>((two_lines + bytes - 1) / bytes);
}

namespace detail {

/// The member problem type `build(i)` returns.
template <class Build>
using ensemble_problem_t = std::decay_t<std::invoke_result_t<const Build&, std::int64_t>>;

inline void validate_ensemble(std::int64_t members, const EnsembleOptions& ensemble) {
  if (members < 0) {
    throw std::invalid_argument("nldyn::integrate_ensemble: members = " + std::to_string(members) +
                                " is invalid: it must be >= 0");
  }
  resolve_thread_count(ensemble.threads);
  if (ensemble.chunk_size < 0) {
    throw std::invalid_argument(
        "nldyn::integrate_ensemble: chunk_size = " + std::to_string(ensemble.chunk_size) +
        " is invalid: it must be >= 0 (0: chosen by the ensemble)");
  }
  require_non_negative("nldyn::integrate_ensemble: progress_interval (seconds)",
                       ensemble.progress_interval);
}

/// Calls progress(done, total) from one thread at a time, with `done` increasing, at most
/// once per interval while the ensemble runs.
class ProgressReporter {
 public:
  ProgressReporter(const EnsembleOptions& ensemble, std::int64_t total)
      : callback_(ensemble.progress),
        interval_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(ensemble.progress_interval))),
        total_(total),
        last_time_(Clock::now()) {}

  /// A worker finished `count` members.
  void add(std::int64_t count) {
    if (!callback_) return;  // no shared counter to update: one less contended cache line
    const std::int64_t done = done_.fetch_add(count, std::memory_order_relaxed) + count;
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;  // another thread is reporting
    const Clock::time_point now = Clock::now();
    if (now - last_time_ < interval_ || done <= last_done_ || done >= total_) return;
    last_time_ = now;
    last_done_ = done;
    callback_(done, total_);
  }
  /// The final call, done == total, from the calling thread after the workers finished.
  void finish() {
    if (callback_) callback_(total_, total_);
  }

 private:
  using Clock = std::chrono::steady_clock;
  const std::function<void(std::int64_t, std::int64_t)>& callback_;
  Clock::duration interval_;
  std::int64_t total_;
  std::atomic<std::int64_t> done_{0};
  std::mutex mutex_;  // guards the fields below and the callback
  Clock::time_point last_time_;
  std::int64_t last_done_ = 0;
};

/// Member i's integration, the one every ensemble layer runs (threads here, MPI ranks in
/// nldyn/parallel/): `integrate` of `build(i)` with the member's own options or the shared
/// ones, and a fresh copy of the event set (event callbacks may keep state).
template <class Method, class Build, class Scalar, class... Events>
auto integrate_member(const Method& method, const Build& build, std::int64_t i, const Scalar& t0,
                      const Scalar& t1, const IntegrateOptions<Scalar>& options,
                      const Events&... events) {
  auto problem = build(i);
  const IntegrateOptions<Scalar>& member_options = problem.options ? *problem.options : options;
  return integrate(method, problem.system, problem.x0, t0, t1, member_options, Events(events)...);
}

/// Runs every member through `integrate` and `store(i, result)` on the pool.
template <class Result, class Method, class Build, class Scalar, class Store, class... Events>
std::vector<Result> run_ensemble(ThreadPool& pool, const Method& method, std::int64_t members,
                                 const Build& build, const Scalar& t0, const Scalar& t1,
                                 const IntegrateOptions<Scalar>& options,
                                 const EnsembleOptions& ensemble, Store store,
                                 const Events&... events) {
  validate_ensemble(members, ensemble);
  std::vector<Result> results(static_cast<std::size_t>(members));
  if (members == 0) {
    ProgressReporter(ensemble, 0).finish();
    return results;
  }
  const std::int64_t chunk =
      ensemble.chunk_size > 0 ? ensemble.chunk_size : ensemble_chunk_size(sizeof(Result));
  const std::int64_t chunks = (members - 1) / chunk + 1;
  ProgressReporter progress(ensemble, members);

  // The lowest member whose user code threw; members above it are skipped, those below run.
  std::atomic<std::int64_t> first_error{members};
  std::mutex error_mutex;
  std::exception_ptr error;

  pool.parallel_for(chunks, [&](std::int64_t c, int /*worker*/) {
    const std::int64_t begin = c * chunk;
    const std::int64_t end = std::min(begin + chunk, members);
    for (std::int64_t i = begin; i < end; ++i) {
      if (i > first_error.load(std::memory_order_relaxed)) break;
      try {
        store(results[static_cast<std::size_t>(i)],
              integrate_member(method, build, i, t0, t1, options, events...));
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (i < first_error.load(std::memory_order_relaxed)) {
          first_error.store(i, std::memory_order_relaxed);
          error = std::current_exception();
        }
        break;
      }
    }
    progress.add(end - begin);
  });

  if (error) {
    const std::int64_t member = first_error.load();
    try {
      std::rethrow_exception(error);
    } catch (const std::invalid_argument& e) {
      std::throw_with_nested(EnsembleMemberInvalidArgument(member, e.what()));
    } catch (const std::exception& e) {
      std::throw_with_nested(EnsembleMemberRuntimeError(member, e.what()));
    } catch (...) {
      std::throw_with_nested(
          EnsembleMemberRuntimeError(member, "an exception not derived from std::exception"));
    }
  }
  progress.finish();
  return results;
}

}  // namespace detail

/// Integrates `members` problems `build(i)`, i in [0, members), from t0 to t1 with `method`
/// and the shared `options` (or a member's own), on `pool`; `events`, when given, is an
/// `nldyn::events(...)` set copied for each member. Returns every member's full
/// IntegrationResult (trajectory, t_eval samples, events) by index. `build` is called from
/// several threads at once with distinct indices and must not modify shared state; so are the
/// systems it returns. Throws std::invalid_argument for members < 0 or bad ensemble options,
/// EnsembleMemberError (EnsembleMemberInvalidArgument or EnsembleMemberRuntimeError) when a
/// member's user code or its `integrate` threw.
template <class Method, class Build, class Scalar, class... Events>
auto integrate_ensemble(ThreadPool& pool, const Method& method, std::int64_t members,
                        const Build& build, const Scalar& t0, const Scalar& t1,
                        const IntegrateOptions<Scalar>& options,
                        const EnsembleOptions& ensemble = {}, const Events&... events) {
  static_assert(sizeof...(Events) <= 1 && (... && is_event_set_v<Events>),
                "integrate_ensemble takes at most one nldyn::events(...) set after the options");
  using State = decltype(detail::ensemble_problem_t<Build>::x0);
  using Result = IntegrationResult<State>;
  return detail::run_ensemble<Result>(
      pool, method, members, build, t0, t1, options, ensemble,
      [](Result& slot, Result&& result) { slot = std::move(result); }, events...);
}

/// `integrate_ensemble` on a pool of `ensemble.threads` threads started for this call.
template <class Method, class Build, class Scalar, class... Events>
auto integrate_ensemble(const Method& method, std::int64_t members, const Build& build,
                        const Scalar& t0, const Scalar& t1, const IntegrateOptions<Scalar>& options,
                        const EnsembleOptions& ensemble = {}, const Events&... events) {
  detail::validate_ensemble(members, ensemble);
  ThreadPool pool(ensemble.threads);
  return integrate_ensemble(pool, method, members, build, t0, t1, options, ensemble, events...);
}

/// Like `integrate_ensemble`, but keeps only each member's end (FinalOutcome: status, time,
/// state, failure time, work counts): no trajectory, no events, no allocation per member.
template <class Method, class Build, class Scalar, class... Events>
auto integrate_ensemble_final(ThreadPool& pool, const Method& method, std::int64_t members,
                              const Build& build, const Scalar& t0, const Scalar& t1,
                              const IntegrateOptions<Scalar>& options,
                              const EnsembleOptions& ensemble = {}, const Events&... events) {
  static_assert(sizeof...(Events) <= 1 && (... && is_event_set_v<Events>),
                "integrate_ensemble_final takes at most one nldyn::events(...) set after the "
                "options");
  using State = decltype(detail::ensemble_problem_t<Build>::x0);
  using Result = FinalOutcome<State>;
  return detail::run_ensemble<Result>(
      pool, method, members, build, t0, t1, options, ensemble,
      [](Result& slot, const IntegrationResult<State>& result) { slot = final_outcome(result); },
      events...);
}

/// `integrate_ensemble_final` on a pool of `ensemble.threads` threads started for this call.
template <class Method, class Build, class Scalar, class... Events>
auto integrate_ensemble_final(const Method& method, std::int64_t members, const Build& build,
                              const Scalar& t0, const Scalar& t1,
                              const IntegrateOptions<Scalar>& options,
                              const EnsembleOptions& ensemble = {}, const Events&... events) {
  detail::validate_ensemble(members, ensemble);
  ThreadPool pool(ensemble.threads);
  return integrate_ensemble_final(pool, method, members, build, t0, t1, options, ensemble,
                                  events...);
}

}  // namespace nldyn
