// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Exact simulation of switched (hybrid) models such as stick-slip friction: the model's mode
/// is explicit, each smooth piece f(x, u, mode) is integrated on its own, and the switches
/// are located as events on the dense output.
///
///     using Model = nldyn::MassSpring<nldyn::LinearSpring<>,
///                                     nldyn::StaticCoulombViscousFriction<>>;
///     const auto forced = nldyn::with_signal(model, nldyn::CosineSignal<>{2.0, 0.5});
///     auto result = nldyn::integrate_switched(nldyn::DormandPrince54{}, forced, x0, 0.0,
///                                             50.0, options);
///     // result.modes[i] is the mode of result.trajectory sample i; result.switches lists
///     // every switch (time, state, from, to).
///
/// The algorithm, for a model satisfying core/switched_model.hpp: start in
/// `mode_at(x0, u)`; integrate f(x, u(t, x), mode) with the guard `mode_guard(x, u, mode)`
/// as a terminal falling event; at its zero, a slip that ended has x2 set to exactly 0 (the
/// velocity's zero, located to a few ulps of t) and continues in `mode_at(x, u)`: stuck when
/// the static friction holds the net force, else slipping back; a stuck phase that ended
/// continues in `breakaway_mode(x, u)`, slipping in the direction of the net force. While
/// stuck f is identically zero, so the state stays exactly still and an adaptive method
/// needs only a handful of growing steps, however long the mass sticks.

#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "nldyn/core/closed_system.hpp"
#include "nldyn/core/switched_model.hpp"
#include "nldyn/integrators/events.hpp"
#include "nldyn/integrators/integrate.hpp"

namespace nldyn {

/// A switch between two modes of a switched model.
template <class Model>
struct ModeSwitch {
  typename Model::Scalar t{};
  typename Model::State x;  ///< the state where the switch happened (x2 = 0 after a slip)
  typename Model::Mode from;
  typename Model::Mode to;
};

/// What `integrate_switched` returns: an IntegrationResult plus the modes.
template <class Model>
struct SwitchedIntegrationResult : IntegrationResult<typename Model::State> {
  using Mode = typename Model::Mode;
  /// The mode at the end (at `t`).
  Mode mode{};
  /// modes[i] is the mode in which trajectory sample i was computed. With `record_steps` a
  /// switch appears as two samples at the same time: the last of the old mode and the first
  /// of the new (where a slip that ended has x2 = 0 exactly).
  std::vector<Mode> modes;
  std::vector<ModeSwitch<Model>> switches;
};

/// Integrates the switched model inside `system` (a ClosedSystem, e.g. from `unforced`,
/// `with_input` or `with_signal`) from (t0, x0) to t1 with `method`, switching modes exactly.
/// Options as for `integrate`; `t_eval` samples and `record_steps` are collected across the
/// pieces, each tagged with its mode; at most `options.max_steps` steps in all. Under a
/// time-varying input, stuck phases take steps of at most (t1 - t0) / 1000 so that the
/// breakaway is not stepped over (a constant input sticks in a few steps). A Zeno state
/// (switches that no longer advance time) ends with `step_size_underflow`.
template <class Method, class Model, class InputLaw>
SwitchedIntegrationResult<Model> integrate_switched(
    const Method& method, const ClosedSystem<Model, InputLaw>& system,
    const typename Model::State& x0, const typename Model::Scalar& t0,
    const typename Model::Scalar& t1, const IntegrateOptions<typename Model::Scalar>& options) {
  static_assert(is_switched_model_v<Model>,
                "integrate_switched needs a switched model (core/switched_model.hpp), e.g. a "
                "MassSpring with dry friction");
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Mode = typename Model::Mode;
  const Model& model = system.model();
  detail::validate_interval(t0, t1, x0);
  detail::validate_t_eval(options, t0, t1);

  SwitchedIntegrationResult<Model> result;
  result.t = t0;
  result.x = x0;
  result.failure_time = t0;
  result.mode = model.mode_at(x0, system.input(t0, x0));
  const bool forward = t1 >= t0;

  IntegrateOptions<Scalar> piece_options = options;
  std::size_t next_sample = 0;  // the first t_eval entry not yet recorded
  int zero_length_pieces = 0;
  while (true) {
    const Mode mode = result.mode;
    const Scalar piece_start = result.t;
    auto piece = [&](const Scalar& t, const State& x) -> State {
      return model.f(x, system.input(t, x), mode);
    };
    auto guard = terminal_event(
        [&](const Scalar& t, const State& x) {
          return model.mode_guard(x, system.input(t, x), mode);
        },
        EventDirection::falling);
    piece_options.t_eval.assign(options.t_eval.begin() + static_cast<std::ptrdiff_t>(next_sample),
                                options.t_eval.end());
    // While stuck f = 0 and the step size grows without bound; under a time-varying input
    // the guard then changes within a step unseen by the error control, so the stuck phase
    // is sampled at least every (t1 - t0) / 1000 (or options.max_step when smaller).
    if constexpr (!ClosedSystem<Model, InputLaw>::is_autonomous) {
      using std::abs;
      using std::min;
      piece_options.max_step = mode == Mode::stuck
                                   ? min(options.max_step, Scalar(abs(Scalar(t1 - t0)) / 1000))
                                   : options.max_step;
    }
    piece_options.max_steps =
        options.max_steps - result.statistics.accepted_steps - result.statistics.rejected_steps;
    if (piece_options.max_steps <= 0) {
      result.status = IntegrationStatus::step_limit_reached;
      result.failure_time = result.t;
      return result;
    }

    const auto part =
        integrate(method, piece, result.x, result.t, t1, piece_options, events(guard));

    auto& stats = result.statistics;
    stats.accepted_steps += part.statistics.accepted_steps;
    stats.rejected_steps += part.statistics.rejected_steps;
    stats.rhs_evaluations += part.statistics.rhs_evaluations;
    for (std::size_t i = 0; i < part.trajectory.size(); ++i) {
      result.trajectory.push_back(part.trajectory.times[i], part.trajectory.states[i]);
      result.modes.push_back(mode);
    }
    while (
        next_sample < options.t_eval.size() &&
        (forward ? options.t_eval[next_sample] <= part.t : options.t_eval[next_sample] >= part.t)) {
      ++next_sample;
    }
    result.t = part.t;
    result.x = part.x;
    if (part.status != IntegrationStatus::stopped_by_event) {
      result.status = part.status;
      result.failure_time = part.failure_time;
      return result;
    }

    // The guard reached zero: a slip ended (velocity zero; the model decides whether the mass
    // sticks or slips back) or a stuck mass broke away. The breakaway is decided by the event
    // itself: at the located zero the margin is zero to rounding, and mode_at could answer
    // stuck again, after which the guard, starting at zero and falling, would not fire.
    State x = part.x;
    if (mode != Mode::stuck) x(1) = Scalar(0);
    const auto u_switch = system.input(result.t, x);
    const Mode next =
        mode == Mode::stuck ? model.breakaway_mode(x, u_switch) : model.mode_at(x, u_switch);
    zero_length_pieces = part.t == piece_start ? zero_length_pieces + 1 : 0;
    if (zero_length_pieces > 8) {
      result.status = IntegrationStatus::step_size_underflow;
      result.failure_time = result.t;
      return result;
    }
    result.switches.push_back(ModeSwitch<Model>{result.t, x, mode, next});
    result.x = x;
    result.mode = next;
    if (result.t == t1) return result;
  }
}

}  // namespace nldyn
