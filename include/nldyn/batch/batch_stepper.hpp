// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Fixed-step stepping of N systems at once, W lanes per SIMD pack: any explicit Runge-Kutta
/// tableau of nldyn (through the scalar engine's own stage loop,
/// `ExplicitRungeKutta<Tableau>::advance`, on packs) or `SemiImplicitEuler` (its scalar
/// kernel, on packs). Each lane computes what the scalar method computes on its system, with
/// the packs' sin/cos (libmvec's or xsimd's, nldyn/batch/simd_scalar.hpp) in place of glibc's
/// scalar ones. On a ThreadPool, tasks of whole chunks run on its threads; every chunk is
/// computed as on the calling thread, so the result is the same bit for bit whatever the
/// thread count.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "nldyn/batch/batch_model.hpp"
#include "nldyn/batch/batch_states.hpp"
#include "nldyn/batch/batch_tasks.hpp"
#include "nldyn/batch/lane_chunk.hpp"
#include "nldyn/batch/lane_status.hpp"
#include "nldyn/core/errors.hpp"
#include "nldyn/core/model_traits.hpp"
#include "nldyn/ensemble/thread_pool.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/steppers/explicit_runge_kutta.hpp"
#include "nldyn/integrators/steppers/structure_preserving.hpp"

namespace nldyn::batch {

namespace detail {
// One step of `Method` for the pack state x of one chunk, input u held.
template <class Method, class PackModel, class State, class Input>
EIGEN_ALWAYS_INLINE void step_chunk(const PackModel& model, const State& x, const Input& u,
                                    const typename State::Scalar& h, State& x_new) {
  using Pack = typename State::Scalar;
  auto system = [&](const Pack& /*t*/, const State& y) -> State { return model.f(y, u); };
  const Pack t(0);  // the models are autonomous: time enters through the inputs only
  if constexpr (std::is_same_v<Method, SemiImplicitEuler>) {
    IntegrationStatistics statistics;
    const State f = model.f(x, u);
    SemiImplicitEuler::Kernel<State>::template advance<PackModel>(system, t, x, f, h, x_new,
                                                                  statistics);
  } else {
    using Stepper = ExplicitRungeKutta<Method>;
    typename Stepper::template Stages<State> k;
    k[0] = model.f(x, u);
    Stepper::advance(system, t, x, h, k, x_new);
  }
}
/// The argument checks of a batch step, done once before any work: dt finite and > 0,
/// steps >= 1 (`steps_name` says what they count), and x, u, status (N entries, or none:
/// then it is resized to N once every check has passed) and active of N entries; `where`
/// names the function in the messages. Callers make any further check before this one.
inline void validate_batch_step(const char* where, const char* steps_name, int n, int states,
                                int inputs, double dt, int steps, std::vector<LaneStatus>& status,
                                const std::vector<unsigned char>* active) {
  using nldyn::detail::require;
  require(dt > 0 && is_finite(dt), std::string(where) + "dt", dt, "finite and > 0");
  require(steps >= 1, std::string(where) + steps_name, static_cast<double>(steps), ">= 1");
  require(states == n, std::string(where) + "the number of states", static_cast<double>(states),
          "the number of systems of the model");
  require(inputs == n, std::string(where) + "the number of inputs", static_cast<double>(inputs),
          "the number of systems of the model");
  require(status.empty() || status.size() == static_cast<std::size_t>(n),
          std::string(where) + "the number of statuses", static_cast<double>(status.size()),
          "the number of systems of the model (or 0)");
  if (active != nullptr) {
    require(active->size() == static_cast<std::size_t>(n),
            std::string(where) + "the number of active flags", static_cast<double>(active->size()),
            "the number of systems of the model");
  }
  // Only once every check has passed: a refused call changes nothing.
  if (status.empty()) status.assign(static_cast<std::size_t>(n), LaneStatus::ok);
}

}  // namespace detail

/// Fixed steps of `Method` (an explicit tableau of nldyn/integrators/tableaus, such as
/// `tableaus::Euler` or `tableaus::ClassicRungeKutta4`, or `SemiImplicitEuler`) for every
/// system of a batch.
template <class Method>
class BatchStepper {
 public:
  /// Advances every active system `steps` steps of size dt with its input held:
  /// x_i <- Phi_dt^steps(x_i; u_i, p_i). A system is stepped when its `active` entry is
  /// nonzero (all are when `active` is null) and its status is `ok`; the others do not
  /// change. A step that would give a non-finite state leaves the system at its last finite
  /// state and sets its status to `non_finite`; for a model with a domain (`in_domain`, such
  /// as a softening spring's), a step that would give a finite state outside it leaves the
  /// system at its last state inside and sets `domain_left`, at the step where `integrate`
  /// with the same fixed step and a DiscretizedModel stop with `domain_left`. `status` is
  /// resized to N when empty. Returns the number of systems that failed in this call.
  ///
  /// Throws std::invalid_argument unless dt is finite and > 0, steps >= 1, and `x`, `u`,
  /// `status` and `active` hold N entries; a call that throws changes nothing.
  template <class Model>
  static int step(const BatchModel<Model>& model, BatchStates<Model::state_dim>& x,
                  const BatchStates<Model::input_dim>& u, double dt, int steps,
                  std::vector<LaneStatus>& status,
                  const std::vector<unsigned char>* active = nullptr) {
    detail::validate_batch_step("nldyn::batch::BatchStepper::step: ", "steps", model.size(),
                                x.size(), u.size(), dt, steps, status, active);
    return advance_chunks(model, x, u, dt, steps, status, active, 0, model.chunks());
  }

  /// `step` on the threads of `pool`: the same states, statuses and return value, bit for
  /// bit, whatever the pool's size. The arguments are validated on the calling thread before
  /// any work (same exceptions); then tasks of whole chunks (batch_tasks) run on the pool,
  /// each chunk computed exactly as the serial call computes it. A pool of one thread, or a
  /// batch too small for two tasks, is the serial call. Nothing throws once stepping has
  /// begun. The floating-point environment must be the default one on every thread of the
  /// pool (as it is unless the program changes it), as for integrate_ensemble. Not to be
  /// called from a task running on the same pool (ThreadPool runs one loop at a time).
  template <class Model>
  static int step(ThreadPool& pool, const BatchModel<Model>& model,
                  BatchStates<Model::state_dim>& x, const BatchStates<Model::input_dim>& u,
                  double dt, int steps, std::vector<LaneStatus>& status,
                  const std::vector<unsigned char>* active = nullptr) {
    detail::validate_batch_step("nldyn::batch::BatchStepper::step: ", "steps", model.size(),
                                x.size(), u.size(), dt, steps, status, active);
    const int chunks = model.chunks();
    const BatchTasks tasks = batch_tasks(chunks, BatchModel<Model>::lane_width, steps, pool.size());
    if (pool.size() == 1 || tasks.count == 1) {
      return advance_chunks(model, x, u, dt, steps, status, active, 0, chunks);
    }
    // Tasks write disjoint systems; the pool's join orders their sums before the load.
    std::atomic<int> failed{0};
    pool.parallel_for(tasks.count, [&](std::int64_t task, int /*worker*/) {
      const int begin = static_cast<int>(task) * tasks.chunks_per_task;
      const int end = std::min(begin + tasks.chunks_per_task, chunks);
      failed.fetch_add(advance_chunks(model, x, u, dt, steps, status, active, begin, end),
                       std::memory_order_relaxed);
    });
    return failed.load(std::memory_order_relaxed);
  }

 private:
  // Steps the chunks [begin, end) (arguments validated); returns the systems that failed.
  // Both forms of `step` go through here, so a chunk's arithmetic is the same on any thread.
  template <class Model>
  static int advance_chunks(const BatchModel<Model>& model, BatchStates<Model::state_dim>& x,
                            const BatchStates<Model::input_dim>& u, double dt, int steps,
                            std::vector<LaneStatus>& status,
                            const std::vector<unsigned char>* active, int begin, int end) {
    using PackModel = typename BatchModel<Model>::PackModel;
    using Pack = typename BatchModel<Model>::Pack;
    using State = typename PackModel::State;
    using Input = typename PackModel::Input;
    constexpr int width = BatchModel<Model>::lane_width;
    const int n = model.size();
    const Pack h(dt);
    int failed = 0;
    for (int chunk = begin; chunk < end; ++chunk) {
      const int first = chunk * width;
      const int count = std::min(width, n - first);
      auto on = ::nldyn::batch::detail::active_lanes<Pack>(
          active != nullptr ? active->data() + first : nullptr, count);
      on = on & ::nldyn::batch::detail::ok_lanes<Pack>(status.data() + first, count);
      if (!xsimd::any(on)) continue;
      State xs;
      Input us;
      for (int c = 0; c < Model::state_dim; ++c) {
        xs(c) = ::nldyn::batch::detail::load_lanes<Pack>(x.component(c) + first, count);
      }
      for (int c = 0; c < Model::input_dim; ++c) {
        us(c) = ::nldyn::batch::detail::load_lanes<Pack>(u.component(c) + first, count);
      }
      const PackModel& m = model.chunk(chunk);
      typename Pack::batch_bool_type lost(false);
      ::nldyn::batch::detail::DomainLanes<Model, Pack> left(false);
      for (int s = 0; s < steps; ++s) {
        State next;
        detail::step_chunk<Method>(m, xs, us, h, next);
        auto finite = on;
        // Unrolled, so that g++ -O2 keeps the state in registers (BENCHMARKS.md section 9).
#pragma GCC unroll 16
        for (int c = 0; c < Model::state_dim; ++c) {
          finite = finite & ::nldyn::batch::detail::finite_lanes(next(c));
        }
        lost = lost | (on & ~finite);
        if constexpr (has_domain_v<Model>) {
          // As DiscretizedModel checks: a finite state outside the domain ends the lane.
          const auto inside = finite & m.in_domain(next);
          left = left | (finite & ~inside);
          finite = inside;
        }
        on = finite;
#pragma GCC unroll 16
        for (int c = 0; c < Model::state_dim; ++c) xs(c) = xsimd::select(on, next(c), xs(c));
        if (!xsimd::any(on)) break;
      }
      for (int c = 0; c < Model::state_dim; ++c) {
        ::nldyn::batch::detail::store_lanes(xs(c), x.component(c) + first, count);
      }
      if (xsimd::any(lost)) {
        failed += ::nldyn::batch::detail::record_failures<Pack, LaneStatus::non_finite>(
            lost, status.data() + first, count);
      }
      if constexpr (has_domain_v<Model>) {
        if (xsimd::any(left)) {
          failed += ::nldyn::batch::detail::record_failures<Pack, LaneStatus::domain_left>(
              left, status.data() + first, count);
        }
      }
    }
    return failed;
  }
};

}  // namespace nldyn::batch
