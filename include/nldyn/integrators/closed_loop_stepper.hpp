// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// `ClosedLoopStepper`: one fixed step x+ = Phi_dt(x, u) at a time, with the input held over
/// the step, for loops that choose u from the state they see: reinforcement-learning
/// environments, model-predictive control, hardware in the loop.
///
///     nldyn::ClosedLoopStepper<nldyn::RungeKutta4, nldyn::CartPole<>> env(cart_pole, 0.02);
///     auto next = env.step(x, u);          // next.x, next.status
///
/// The options are validated once, when the stepper is built; the stepper keeps the method's
/// workspace (Newton's Jacobian and LU for the implicit methods), so a step allocates nothing.
/// A step whose result is not finite, leaves the model's domain or whose Newton solve fails
/// returns the state it started from with that status.

#include <cmath>
#include <utility>

#include "nldyn/core/errors.hpp"
#include "nldyn/integrators/detail/codegen.hpp"
#include "nldyn/integrators/detail/domain.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/stepper.hpp"
#include "nldyn/systems/closed_system.hpp"

namespace nldyn {

/// The outcome of one step: the new state, or the old one with the reason it was refused.
template <class State>
struct StepOutcome {
  State x;
  IntegrationStatus status = IntegrationStatus::success;
  bool ok() const { return status == IntegrationStatus::success; }
};

/// Advances `Model` by fixed steps of a fixed-step `Method` under a held input.
template <class Method, class Model>
class ClosedLoopStepper {
 public:
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  using System = ClosedSystem<Model, ConstantInput<Input>>;
  using Stepper = stepper_t<Method, State>;
  static_assert(!Stepper::adaptive,
                "ClosedLoopStepper takes a fixed-step method (RungeKutta4, BackwardEuler, "
                "SemiImplicitEuler, ...); an adaptive one would need integrate()");

  /// Throws std::invalid_argument unless dt is finite and > 0 (and for the implicit methods
  /// unless `options`' tolerances and Newton control are valid); options.dt is ignored.
  ClosedLoopStepper(Model model, const Scalar& dt, IntegrateOptions<Scalar> options = {})
      : system_(std::move(model), ConstantInput<Input>{Input::Zero()}),
        dt_(dt),
        stepper_(checked(options, dt), State::Zero()) {}

  const Model& model() const { return system_.model(); }
  const Scalar& dt() const { return dt_; }
  /// Work done by every step so far (evaluations, Newton iterations, ...).
  const IntegrationStatistics& statistics() const { return statistics_; }

  /// x+ after one step of dt from x with u held.
  NLDYN_ALWAYS_INLINE StepOutcome<State> step(const State& x, const Input& u) {
    system_.input_law().u = u;
    const System& system = system_;
    StepOutcome<State> outcome{x, IntegrationStatus::success};
    if (!stepper_.start(system, Scalar(0), x, false, statistics_)) {
      outcome.status = IntegrationStatus::non_finite_state;
      return outcome;
    }
    State x_new;
    if (!stepper_.attempt(system, Scalar(0), x, dt_, x_new, statistics_)) {
      outcome.status = IntegrationStatus::solver_failure;
    } else if (!detail::finite_state(x_new)) {
      outcome.status = IntegrationStatus::non_finite_state;
    } else if (!detail::inside_domain(system, x_new)) {
      outcome.status = IntegrationStatus::domain_left;
    } else {
      detail::copy_state(outcome.x, x_new);
      ++statistics_.accepted_steps;
    }
    return outcome;
  }

 private:
  static const IntegrateOptions<Scalar>& checked(IntegrateOptions<Scalar>& options,
                                                 const Scalar& dt) {
    detail::require_positive("nldyn::ClosedLoopStepper: dt (step size)", dt);
    options.dt = dt;
    return options;
  }

  System system_;  // the model with the input of the current step
  Scalar dt_;
  Stepper stepper_;
  IntegrationStatistics statistics_;
};

}  // namespace nldyn
