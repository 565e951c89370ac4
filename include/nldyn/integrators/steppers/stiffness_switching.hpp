// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// `StiffnessSwitching<NonStiff, Stiff>`: a composite that starts with an explicit method with
/// Hairer's stiffness test (Dormand-Prince 5(4), control/stiffness_detection.hpp) and hands the
/// run over to a stiff method (the BDF by default) at the accepted step where the test reports
/// the problem stiff.
///
///     auto result = nldyn::integrate(nldyn::StiffnessSwitching<>{}, system, x0, t0, t1, options);
///     // result.probably_stiff_at: where the stiff method took over, if it did
///
/// Until the switch the run is the non-stiff method's, step for step (its steps, its PI
/// controller, its dense output), so a problem that never turns stiff costs nothing extra; a
/// Jacobian is first evaluated by the stiff method, at the switch. The stiff method starts
/// there afresh (order 1 for the BDF) from the step size the explicit controller proposed,
/// which the stability bound limited. The switch is one way: a later non-stiff phase stays with
/// the stiff method (LSODA would switch back). An event reset restarts the method in use.

#include <Eigen/Core>

#include "nldyn/integrators/control/step_size_control.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/stepper.hpp"
#include "nldyn/integrators/steppers/bdf.hpp"
#include "nldyn/integrators/steppers/explicit_runge_kutta.hpp"

namespace nldyn {

/// NonStiff must be adaptive with a stiffness test (DormandPrince54); Stiff any adaptive
/// method (Bdf, Ndf, RadauIIA5, Rodas5P, ...). A stateless value type.
template <class NonStiff = DormandPrince54, class Stiff = Bdf>
class StiffnessSwitching {
 public:
  static_assert(NonStiff::has_error_estimate && Stiff::has_error_estimate,
                "nldyn::StiffnessSwitching: both methods must be adaptive");
  static constexpr bool has_error_estimate = true;
  static constexpr bool has_dense_output = true;
  static constexpr const char* name = "stiffness switching";

  template <class State>
  class Stepper {
   public:
    using Scalar = typename State::Scalar;
    using Explicit = stepper_t<NonStiff, State>;
    using Implicit = stepper_t<Stiff, State>;
    static_assert(detail::HasStiffnessTest<Explicit, State>::value,
                  "nldyn::StiffnessSwitching: the non-stiff method needs a stiffness test");
    static constexpr bool adaptive = true;
    static constexpr bool owns_step_size = true;
    static constexpr bool checks_trial_end =
        detail::ChecksTrialEnd<Explicit>::value || detail::ChecksTrialEnd<Implicit>::value;
    /// The run starts with the non-stiff method: its order sets the initial step.
    static constexpr int controller_order = Explicit::controller_order;
    static constexpr ControllerDefaults controller_defaults = Explicit::controller_defaults;

    /// Validates the options for both methods (std::invalid_argument).
    Stepper(const IntegrateOptions<Scalar>& options, const State& x0)
        : explicit_(options, x0),
          implicit_(options, x0),
          controller_(options.control, Explicit::controller_order, Explicit::controller_defaults),
          implicit_controller_(options.control, Implicit::controller_order,
                               Implicit::controller_defaults) {}

    const ErrorTolerances<State>& tolerances() const { return explicit_.tolerances(); }
    const State& start_derivative() const {
      return stiff_ ? implicit_.start_derivative() : explicit_.start_derivative();
    }

    /// Starts the method in use at (t, x) (the initial point or an event reset).
    template <class System>
    bool start(System& system, const Scalar& t, const State& x, bool interpolate,
               IntegrationStatistics& stats) {
      interpolate_ = interpolate;
      return stiff_ ? implicit_.start(system, t, x, interpolate, stats)
                    : explicit_.start(system, t, x, interpolate, stats);
    }

    /// The trial step of the method in use; the first after the stiffness report starts the
    /// stiff method at (t, x).
    template <class System>
    bool attempt(System& system, const Scalar& t, const State& x, const Scalar& h, State& x_new,
                 IntegrationStatistics& stats) {
      if (switch_pending_) {
        if (!implicit_.start(system, t, x, interpolate_, stats)) return false;
        switch_pending_ = false;
        stiff_ = true;
      }
      return stiff_ ? implicit_.attempt(system, t, x, h, x_new, stats)
                    : explicit_.attempt(system, t, x, h, x_new, stats);
    }

    Scalar error(const Scalar& h, const State& x, const State& x_new) const {
      return stiff_ ? implicit_.error(h, x, x_new) : explicit_.error(h, x, x_new);
    }

    /// The end check of the method in use, where it has one (stepper.hpp); else 0.
    template <class System>
    Scalar end_error(System& system, const Scalar& t, const State& x, const Scalar& h,
                     const Scalar& t_new, const State& x_new, IntegrationStatistics& stats) {
      if (stiff_) {
        if constexpr (detail::ChecksTrialEnd<Implicit>::value) {
          return implicit_.end_error(system, t, x, h, t_new, x_new, stats);
        }
      } else {
        if constexpr (detail::ChecksTrialEnd<Explicit>::value) {
          return explicit_.end_error(system, t, x, h, t_new, x_new, stats);
        }
      }
      return Scalar(0);
    }

    template <class System>
    bool complete(System& system, const Scalar& t, const State& x, const Scalar& h,
                  const Scalar& t_new, const State& x_new, bool last, bool interpolate,
                  IntegrationStatistics& stats) {
      return stiff_ ? implicit_.complete(system, t, x, h, t_new, x_new, last, interpolate, stats)
                    : explicit_.complete(system, t, x, h, t_new, x_new, last, interpolate, stats);
    }

    template <class System>
    State dense_output(System& system, const Scalar& theta, const Scalar& t, const State& x,
                       const Scalar& h, const State& x_new, IntegrationStatistics& stats) {
      return stiff_ ? implicit_.dense_output(system, theta, t, x, h, x_new, stats)
                    : explicit_.dense_output(system, theta, t, x, h, x_new, stats);
    }

    /// The non-stiff phase: the non-stiff method's PI controller; then the stiff method's own
    /// proposal (its controller or, where it owns its steps, the stepper itself).
    Scalar step_after_accept(const Scalar& step, const Scalar& err) {
      if (!stiff_) return controller_.after_accept(step, err);
      if constexpr (detail::OwnsStepSize<Implicit>::value) {
        return implicit_.step_after_accept(step, err);
      } else {
        return implicit_controller_.after_accept(step, err);
      }
    }

    Scalar step_after_reject(const Scalar& step, const Scalar& err, bool solved) {
      if (!stiff_) return controller_.after_reject(step, err);
      if constexpr (detail::OwnsStepSize<Implicit>::value) {
        return implicit_.step_after_reject(step, err, solved);
      } else {
        return solved ? implicit_controller_.after_reject(step, err) : Scalar(0.25) * step;
      }
    }

    /// True once, at the accepted step where the non-stiff method's test reports stiffness:
    /// the next step is the stiff method's.
    bool probably_stiff(const Scalar& h, const State& x, const State& x_new) {
      if (stiff_ || switch_pending_) return false;
      switch_pending_ = explicit_.probably_stiff(h, x, x_new);
      return switch_pending_;
    }

    void accept_step() {
      if (stiff_) {
        implicit_.accept_step();
      } else {
        explicit_.accept_step();
      }
    }

    /// True once the stiff method has taken over.
    bool switched() const { return stiff_; }

   private:
    Explicit explicit_;
    Implicit implicit_;
    PIController<Scalar> controller_;
    PIController<Scalar> implicit_controller_;  // for a stiff method without its own
    bool stiff_ = false;
    bool switch_pending_ = false;
    bool interpolate_ = false;
  };
};

}  // namespace nldyn
