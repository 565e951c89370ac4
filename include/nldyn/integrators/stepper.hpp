// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The stepper concept: how `integrate`'s one step loop (detail/step_loop.hpp) drives every
/// method family. A method `M` names its stepper as `typename M::template Stepper<State>`; the
/// loop owns time, the fixed grid or the step-size controller, rejection and retry, events,
/// t_eval, the observer, statistics and the failure semantics, and the stepper owns its
/// workspace (stages, Jacobian, LU, Newton state) and the arithmetic of one step.
///
///     class Stepper {                     // for states of type State, scalar Scalar
///      public:
///       static constexpr bool adaptive;   // has an error estimate: the loop controls h
///       // adaptive only:
///       static constexpr int controller_order;                  // local error h^(p+1)
///       static constexpr ControllerDefaults controller_defaults;  // step_size_control.hpp
///       const ErrorTolerances<State>& tolerances() const;
///       const State& start_derivative() const;   // F(t, x) after start(), for the first h
///       Scalar error(h, x, x_new) const;         // error norm of the last attempt, <= 1 passes
///
///       Stepper(const IntegrateOptions<Scalar>&, const State& x0);  // validates, sizes
///       // Prepares steps from (t, x), at the initial point and after an event reset:
///       // evaluates what the method needs there. False when F is not finite there.
///       bool start(System&, t, x, bool interpolate, IntegrationStatistics&);
///       // The trial step (t, x) -> t + h into x_new. False when its stage equations could
///       // not be solved (Newton failed); x_new may be non-finite, the loop checks it.
///       bool attempt(System&, t, x, h, State& x_new, IntegrationStatistics&);
///       // After a trial the loop accepts: evaluates what the next step and the step's
///       // interpolant need at x_new. `last`: the step ends the run; `interpolate`: the loop
///       // samples the interpolant inside the step (t_eval; for fixed-step methods also
///       // events). False when something evaluated is not finite: the step is rejected.
///       bool complete(System&, t, x, h, t_new, x_new, bool last, bool interpolate, stats);
///       // x(t + theta h) inside the completed step; may evaluate F (counted).
///       State dense_output(System&, theta, t, x, h, x_new, IntegrationStatistics&);
///       // The completed step stands and the next starts at its end.
///       void accept_step();
///       // Optional: true once, at the accepted step that shows the problem is stiff.
///       bool probably_stiff(h, x, x_new);
///       // Optional, adaptive only: the stepper proposes its step sizes itself, when they
///       // depend on its own state (Radau IIA: the Newton iterations, Gustafsson's predictive
///       // controller, keeping h for LU reuse). Declared by `owns_step_size = true`; the loop
///       // then asks it instead of the PI controller after an accepted step and after a
///       // rejection for the error or a failed solve (`solved` false). Non-finite and
///       // out-of-domain trials are still retried ten times smaller by the loop.
///       static constexpr bool owns_step_size;
///       Scalar step_after_accept(step, err);
///       Scalar step_after_reject(step, err, bool solved);
///       // Optional, adaptive only: a second error norm from what the method evaluates at
///       // the trial's end (Rosenbrock: F and J there), declared by `checks_trial_end =
///       // true`. The loop calls it once error() has passed and x_new is inside the domain:
///       // above 1 it rejects the trial as error() does, with this norm for the controller;
///       // NaN rejects it as non-finite.
///       static constexpr bool checks_trial_end;
///       Scalar end_error(System&, t, x, h, t_new, x_new, IntegrationStatistics&);
///     };
///
/// A new family is a new stepper; nothing in the loop changes. A method of a family is a
/// coefficient table in tableaus/.

#include <type_traits>
#include <utility>

#include "nldyn/integrators/control/step_size_control.hpp"
#include "nldyn/integrators/integrate_options.hpp"

namespace nldyn {

/// The stepper `integrate` runs for `Method` on states of type `State`.
template <class Method, class State>
using stepper_t = typename std::decay_t<Method>::template Stepper<State>;

/// True when `Method` adapts its step to the tolerances (it has an error estimate).
template <class Method>
inline constexpr bool is_adaptive_v = std::decay_t<Method>::has_error_estimate;

namespace detail {
/// Tolerances for steppers that need none (fixed-step explicit methods read no rtol/atol).
template <class State>
struct NoTolerances {
  template <class Options>
  NoTolerances(const Options& /*options*/, Eigen::Index /*size*/) {}
};

/// ErrorTolerances when `Needed`, else an empty stand-in that validates nothing.
template <bool Needed, class State>
using TolerancesIf = std::conditional_t<Needed, ErrorTolerances<State>, NoTolerances<State>>;

/// True when the stepper proposes its own step sizes (`owns_step_size`).
template <class Stepper, class = void>
struct OwnsStepSize : std::false_type {};
template <class Stepper>
struct OwnsStepSize<Stepper, std::void_t<decltype(Stepper::owns_step_size)>>
    : std::bool_constant<Stepper::owns_step_size> {};

/// True when the stepper checks a trial's end after its error test (`checks_trial_end`).
template <class Stepper, class = void>
struct ChecksTrialEnd : std::false_type {};
template <class Stepper>
struct ChecksTrialEnd<Stepper, std::void_t<decltype(Stepper::checks_trial_end)>>
    : std::bool_constant<Stepper::checks_trial_end> {};

template <class Stepper, class State, class = void>
struct HasStiffnessTest : std::false_type {};
template <class Stepper, class State>
struct HasStiffnessTest<Stepper, State,
                        std::void_t<decltype(std::declval<Stepper&>().probably_stiff(
                            std::declval<const typename State::Scalar&>(),
                            std::declval<const State&>(), std::declval<const State&>()))>>
    : std::true_type {};
}  // namespace detail

}  // namespace nldyn
