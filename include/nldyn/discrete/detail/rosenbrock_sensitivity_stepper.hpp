// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The stepper of a forward-sensitivity run with a Rosenbrock method (forward_sensitivities.hpp).
/// A Rosenbrock step contains J = df/dx at its start, so its derivative contains dJ/dx: the
/// second derivatives of the model, which the model contract does not give. The step's tangent
/// is therefore the forward-mode derivative of the same step on dual numbers (the model cast
/// to them, its analytic Jacobian differentiated with it): the exact derivative of the
/// numerical map, dJ/dx included, for models templated on their scalar. The loop sees the
/// plain stepper only, so the accepted steps are those of the run without sensitivities
/// unless the tangent's error enters the error test; without it, only the accepted trials are
/// differentiated. Samples take the derivative of the method's own dense output.

#include <Eigen/Core>

#include "nldyn/discrete/detail/tangent_record.hpp"
#include "nldyn/discrete/tangent.hpp"
#include "nldyn/discrete/tangents/autodiff_step.hpp"
#include "nldyn/integrators/steppers/rosenbrock.hpp"
#include "nldyn/systems/closed_system.hpp"

namespace nldyn::detail {

template <class Tableau, class Model, TangentColumns Columns>
class RosenbrockSensitivityStepper {
  using Method = Rosenbrock<Tableau>;
  using State = typename Model::State;
  using Base = typename Method::template Stepper<State>;
  using Duals = TangentDuals<Model, Columns>;
  using AD = typename Duals::AD;
  using StateAD = typename Duals::StateAD;
  using SystemAD = ClosedSystem<typename Duals::ModelAD, ConstantInput<typename Duals::InputAD>>;
  using DualStepper = typename Method::template Stepper<StateAD>;

 public:
  using Scalar = typename Model::Scalar;
  using Tangent = typename Duals::Tangent;
  static constexpr bool adaptive = Base::adaptive;
  static constexpr int controller_order = Base::controller_order;
  static constexpr ControllerDefaults controller_defaults = Base::controller_defaults;
  static constexpr bool checks_trial_end = Base::checks_trial_end;

  RosenbrockSensitivityStepper(const IntegrateOptions<Scalar>& options, const State& x0,
                               const Model& model, const typename Model::Input& u, const Scalar& t0,
                               bool include_in_error_test)
      : base_(options, x0),
        record_(options, x0, t0, include_in_error_test),
        options_ad_(Duals::options(options)),
        system_ad_(Duals::model(model), ConstantInput<typename Duals::InputAD>{Duals::input(u)}),
        dual_(options_ad_, seeded(x0)) {}

  const ErrorTolerances<State>& tolerances() const { return base_.tolerances(); }
  const State& start_derivative() const { return base_.start_derivative(); }

  template <class System>
  bool start(System& system, const Scalar& t, const State& x, bool interpolate,
             IntegrationStatistics& stats) {
    return base_.start(system, t, x, interpolate, stats);
  }

  template <class System>
  bool attempt(System& system, const Scalar& t, const State& x, const Scalar& h, State& x_new,
               IntegrationStatistics& stats) {
    t_ = t;
    h_ = h;
    differentiated_ = false;
    const bool solved = base_.attempt(system, t, x, h, x_new, stats);
    if (solved && record_.include_in_error_test()) differentiate(x, stats);
    return solved;
  }

  /// The state's error norm, joined by the tangent's embedded error sum_i e_i dU_i when it
  /// enters the error test.
  Scalar error(const Scalar& h, const State& x, const State& x_new) const {
    const Scalar state_error = base_.error(h, x, x_new);
    if (!record_.include_in_error_test()) return state_error;
    using Real = real_scalar_t<Scalar>;
    StateAD estimate = StateAD::Zero();
    const auto& stages = dual_.stage_values();
    for (std::size_t i = 0; i < static_cast<std::size_t>(Tableau::stages); ++i) {
      if (Tableau::e[i] != 0) estimate += static_cast<Real>(Tableau::e[i]) * stages[i];
    }
    Tangent estimate_tangent;
    Duals::derivatives(estimate, estimate_tangent);
    return record_.error(state_error, estimate_tangent);
  }

  /// The state's end check (rosenbrock.hpp), so that the run takes the steps of integrate.
  template <class System>
  Scalar end_error(System& system, const Scalar& t, const State& x, const Scalar& h,
                   const Scalar& t_new, const State& x_new, IntegrationStatistics& stats) {
    return base_.end_error(system, t, x, h, t_new, x_new, stats);
  }

  /// Differentiates the step if the error test did not, and refuses a non-finite tangent.
  template <class System>
  bool complete(System& system, const Scalar& t, const State& x, const Scalar& h,
                const Scalar& t_new, const State& x_new, bool last, bool interpolate,
                IntegrationStatistics& stats) {
    if (!differentiated_) differentiate(x, stats);
    if (!record_.trial_finite()) return false;
    return base_.complete(system, t, x, h, t_new, x_new, last, interpolate, stats);
  }

  template <class System>
  State dense_output(System& system, const Scalar& theta, const Scalar& t, const State& x,
                     const Scalar& h, const State& x_new, IntegrationStatistics& stats) {
    return base_.dense_output(system, theta, t, x, h, x_new, stats);
  }

  /// Commits the accepted step's tangent, and the tangents at the samples inside it from the
  /// derivative of the dense output.
  void accept_step() {
    record_.accept(t_, h_, [&](const Scalar& theta) {
      const StateAD sample =
          Method::dense_output(AD(theta), x_ad_, x_new_ad_, dual_.stage_values());
      Tangent tangent;
      Duals::derivatives(sample, tangent);
      return tangent;
    });
    base_.accept_step();
  }

  const TangentRecord<Model, Columns>& record() const { return record_; }

 private:
  StateAD seeded(const State& x) const {
    StateAD x_ad;
    Duals::seed(x, record_.tangent(), x_ad);
    return x_ad;
  }

  // T+ from the step on dual numbers seeded with T: its F, J and stages (each dual
  // evaluation of F or J counts as one Jacobian evaluation, its LU as one factorisation). A
  // step the dual run cannot take leaves a NaN tangent, which complete() refuses.
  void differentiate(const State& x, IntegrationStatistics& stats) {
    differentiated_ = true;
    Duals::seed(x, record_.tangent(), x_ad_);
    IntegrationStatistics dual_stats;
    const bool stepped = dual_.start(system_ad_, AD(t_), x_ad_, false, dual_stats) &&
                         dual_.attempt(system_ad_, AD(t_), x_ad_, AD(h_), x_new_ad_, dual_stats);
    stats.jacobian_evaluations += dual_stats.rhs_evaluations + dual_stats.jacobian_evaluations;
    stats.lu_factorizations += dual_stats.lu_factorizations;
    if (stepped) {
      Duals::derivatives(x_new_ad_, record_.trial());
    } else {
      record_.trial().setConstant(std::numeric_limits<Scalar>::quiet_NaN());
    }
  }

  Base base_;
  TangentRecord<Model, Columns> record_;
  IntegrateOptions<AD> options_ad_;
  SystemAD system_ad_;
  DualStepper dual_;
  StateAD x_ad_;
  StateAD x_new_ad_;
  Scalar t_{};
  Scalar h_{};
  bool differentiated_ = false;
};

}  // namespace nldyn::detail
