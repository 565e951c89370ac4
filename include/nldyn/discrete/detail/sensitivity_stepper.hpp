// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The stepper of a forward-sensitivity run (forward_sensitivities.hpp): an explicit
/// Runge-Kutta stepper whose steps also carry the tangent T = [dx/dx0 | dx/du | dx/dp].
/// The loop sees the state only, so the accepted steps are those of the same run without
/// sensitivities (unless their error is asked to enter the error test); each trial also
/// differentiates its stages (tangents/explicit_runge_kutta.hpp), and an accepted step
/// commits T+ and the tangents at the `t_eval` samples inside it, from the derivative of
/// the method's own interpolant.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "nldyn/discrete/detail/tangent_record.hpp"
#include "nldyn/discrete/tangent.hpp"
#include "nldyn/discrete/tangents/explicit_runge_kutta.hpp"
#include "nldyn/integrators/control/step_size_control.hpp"
#include "nldyn/integrators/output/hermite_interpolation.hpp"
#include "nldyn/integrators/steppers/explicit_runge_kutta.hpp"

namespace nldyn::detail {

template <class Tableau, class Model, TangentColumns Columns>
class SensitivityStepper {
  using Method = ExplicitRungeKutta<Tableau>;
  using State = typename Model::State;
  using Base = typename Method::template Stepper<State>;
  using Layout = TangentLayout<Model, Columns>;
  using Point = StageLinearization<Model, Columns>;

 public:
  using Scalar = typename Model::Scalar;
  using Tangent = typename Layout::Matrix;
  static constexpr bool adaptive = Base::adaptive;
  static constexpr int controller_order = Base::controller_order;
  static constexpr ControllerDefaults controller_defaults = Base::controller_defaults;

  /// `include_in_error_test`: the tangent's embedded error enters the step's error norm
  /// (TangentRecord::error).
  SensitivityStepper(const IntegrateOptions<Scalar>& options, const State& x0, const Model& model,
                     const typename Model::Input& u, const Scalar& t0, bool include_in_error_test)
      : base_(options, x0), model_(model), u_(u), record_(options, x0, t0, include_in_error_test) {}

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
    const bool solved = base_.attempt(system, t, x, h, x_new, stats);
    differentiate_stages(x, h, stats);
    dense_stages_ready_ = false;
    t_ = t;
    h_ = h;
    x_ = x;
    return solved;
  }

  /// The state's error norm, joined by the tangent's embedded error h sum_j e_j K_j when it
  /// enters the error test.
  Scalar error(const Scalar& h, const State& x, const State& x_new) const {
    const Scalar state_error = base_.error(h, x, x_new);
    if (!record_.include_in_error_test()) return state_error;
    using Real = real_scalar_t<Scalar>;
    Tangent estimate = Tangent::Zero();
    static_for<0, Tableau::stages>([&](auto stage) {
      constexpr int j = decltype(stage)::value;
      if constexpr (Tableau::e[j] != 0) {
        estimate += (h * static_cast<Real>(Tableau::e[j])) * stage_tangents_[j];
      }
    });
    return record_.error(state_error, estimate);
  }

  /// Refuses a step whose tangent is not finite, as the loop refuses a non-finite state.
  template <class System>
  bool complete(System& system, const Scalar& t, const State& x, const Scalar& h,
                const Scalar& t_new, const State& x_new, bool last, bool interpolate,
                IntegrationStatistics& stats) {
    if (!record_.trial_finite()) return false;
    // The end rate of the tangent's Hermite interpolant, for tableaus without their own.
    if constexpr (!has_dense_output_v<Tableau>) {
      if (interpolate) {
        Point::at(model_, x_new, u_).rate(record_.trial(), end_rate_);
        ++stats.jacobian_evaluations;
      }
    }
    return base_.complete(system, t, x, h, t_new, x_new, last, interpolate, stats);
  }

  template <class System>
  State dense_output(System& system, const Scalar& theta, const Scalar& t, const State& x,
                     const Scalar& h, const State& x_new, IntegrationStatistics& stats) {
    return base_.dense_output(system, theta, t, x, h, x_new, stats);
  }

  /// Commits the accepted step's tangent, and the tangents at the samples inside it.
  void accept_step() {
    record_.accept(t_, h_, [&](const Scalar& theta) { return dense_tangent(theta); });
    base_.accept_step();
  }

  const TangentRecord<Model, Columns>& record() const { return record_; }

 private:
  // K_i for the trial's stages and T+ (tangents/explicit_runge_kutta.hpp's recurrence on the
  // stages the base stepper computed).
  void differentiate_stages(const State& x, const Scalar& h, IntegrationStatistics& stats) {
    const auto& k = base_.stage_values();
    State argument;
    Tangent argument_tangent;
    static_for<0, Tableau::stages>([&](auto stage) {
      constexpr int i = decltype(stage)::value;
      combine_stages<StageRow<Tableau, i>>(argument, &x, h, k);
      combine_tangents<StageRow<Tableau, i>>(argument_tangent, record_.tangent(), h,
                                             stage_tangents_);
      Point::at(model_, argument, u_).rate(argument_tangent, stage_tangents_[i]);
    });
    stats.jacobian_evaluations += Tableau::stages;
    combine_tangents<SolutionWeights<Tableau>>(record_.trial(), record_.tangent(), h,
                                               stage_tangents_);
  }

  // T(t + theta h): the derivative of the method's interpolant, or cubic Hermite on the
  // tangent's end values and rates for tableaus without one.
  Tangent dense_tangent(const Scalar& theta) {
    if constexpr (has_dense_output_v<Tableau>) {
      differentiate_dense_stages();
      Tangent sum = Tangent::Zero();
      static_for<0, Method::total_stages>([&](auto stage) {
        constexpr int j = decltype(stage)::value;
        if constexpr (!dense_row_is_zero<Tableau>(j)) {
          sum += Method::template dense_weight<j>(theta) * stage_tangents_[j];
        }
      });
      return record_.tangent() + h_ * sum;
    } else {
      return hermite_interpolate<Tangent>(theta, h_, record_.tangent(), record_.trial(),
                                          stage_tangents_[0], end_rate_);
    }
  }

  // The tangents of the interpolant-only stages (DOP853's, Verner's), whose values the base
  // stepper evaluated when the loop sampled inside this step.
  void differentiate_dense_stages() {
    if constexpr (Method::total_stages > Tableau::stages) {
      if (dense_stages_ready_) return;
      const auto& k = base_.stage_values();
      State argument;
      Tangent argument_tangent;
      static_for<Tableau::stages, Method::total_stages>([&](auto stage) {
        constexpr int i = decltype(stage)::value;
        combine_stages<ExtraStageRow<Tableau, i>>(argument, &x_, h_, k);
        combine_tangents<ExtraStageRow<Tableau, i>>(argument_tangent, record_.tangent(), h_,
                                                    stage_tangents_);
        Point::at(model_, argument, u_).rate(argument_tangent, stage_tangents_[i]);
      });
      dense_stages_ready_ = true;
    }
  }

  Base base_;
  const Model& model_;
  typename Model::Input u_;
  TangentRecord<Model, Columns> record_;
  Tangent end_rate_ = Tangent::Zero();
  std::array<Tangent, Method::total_stages> stage_tangents_{};
  Scalar t_{};
  Scalar h_{};
  State x_;
  bool dense_stages_ready_ = false;
};

}  // namespace nldyn::detail
