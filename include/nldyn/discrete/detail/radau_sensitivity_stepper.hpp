// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The stepper of a forward-sensitivity run with Radau IIA 5 (forward_sensitivities.hpp). The
/// step's stage increments Z solve the collocation system Z_i = h sum_j a_ij f(x + Z_j, u; p);
/// at the converged Z the implicit-function theorem gives their tangents dZ from
///
///     dZ_i - h sum_j a_ij J_j dZ_j = h sum_j a_ij (J_j T + [0 | f_u | f_p]_j),
///
/// J_j = df/dx at the stage Y_j = x + Z_j (the exact stage Jacobians, not Newton's reused J),
/// one LU of the 3n x 3n matrix per step; T+ = T + dZ_3, the method being stiffly accurate.
/// This is the derivative of the collocation solution (Newton's iterate agrees with it to the
/// Newton tolerance). Samples take the derivative of the collocation polynomial. The tangent's
/// error estimate, when it enters the error test, is RADAU5's (8.19) applied to the tangent:
/// (gamma/h I - J)^-1 (J(x) T + [0 | f_u | f_p](x) + sum_i dd_i/h dZ_i).

#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/LU>

#include "nldyn/discrete/detail/tangent_record.hpp"
#include "nldyn/discrete/tangent.hpp"
#include "nldyn/integrators/steppers/radau_iia.hpp"

namespace nldyn::detail {

template <class Model, TangentColumns Columns>
class RadauSensitivityStepper {
  using State = typename Model::State;
  using Base = RadauIIA5::Stepper<State>;
  using Layout = TangentLayout<Model, Columns>;
  using Point = StageLinearization<Model, Columns>;
  using Real = real_scalar_t<typename Model::Scalar>;
  static constexpr int n = Layout::n;
  static constexpr int stacked = n == Eigen::Dynamic ? Eigen::Dynamic : 3 * n;
  using StageMatrix = Eigen::Matrix<typename Model::Scalar, stacked, stacked>;
  using StageTangents = Eigen::Matrix<typename Model::Scalar, stacked, Layout::columns>;

 public:
  using Scalar = typename Model::Scalar;
  using Tangent = typename Layout::Matrix;
  static constexpr bool adaptive = Base::adaptive;
  static constexpr bool owns_step_size = Base::owns_step_size;
  static constexpr int controller_order = Base::controller_order;
  static constexpr ControllerDefaults controller_defaults = Base::controller_defaults;

  RadauSensitivityStepper(const IntegrateOptions<Scalar>& options, const State& x0,
                          const Model& model, const typename Model::Input& u, const Scalar& t0,
                          bool include_in_error_test)
      : base_(options, x0),
        model_(model),
        u_(u),
        record_(options, x0, t0, include_in_error_test),
        lu_(3 * n) {}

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

  Scalar error(const Scalar& h, const State& x, const State& x_new) const {
    const Scalar state_error = base_.error(h, x, x_new);
    if (!record_.include_in_error_test()) return state_error;
    return record_.error(state_error, error_estimate_);
  }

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

  Scalar step_after_accept(const Scalar& step, const Scalar& err) {
    return base_.step_after_accept(step, err);
  }
  Scalar step_after_reject(const Scalar& step, const Scalar& err, bool solved) {
    return base_.step_after_reject(step, err, solved);
  }

  /// Commits the accepted step's tangent, and the tangents at the samples inside it from the
  /// derivative of the collocation polynomial.
  void accept_step() {
    bool polynomial_ready = false;
    record_.accept(t_, h_, [&](const Scalar& theta) {
      if (!polynomial_ready) {
        Base::collocation_differences(stage_tangent(0), stage_tangent(1), stage_tangent(2), cont1_,
                                      cont2_, cont3_);
        polynomial_ready = true;
      }
      Tangent tangent = record_.trial() + Base::collocation_polynomial(Scalar(theta - Scalar(1)),
                                                                       cont1_, cont2_, cont3_);
      return tangent;
    });
    base_.accept_step();
  }

  const TangentRecord<Model, Columns>& record() const { return record_; }

 private:
  Tangent stage_tangent(int i) const { return stage_tangents_.template middleRows<n>(i * n); }

  // dZ by the implicit-function theorem at the converged stages (the file's comment), T+ and,
  // for the error test, the tangent's error estimate. Three f_and_jacobians (four with the
  // error test) and one LU of the stage matrix.
  void differentiate(const State& x, IntegrationStatistics& stats) {
    differentiated_ = true;
    const Tangent& tangent = record_.tangent();
    std::array<Tangent, 3> rates;
    for (int j = 0; j < 3; ++j) {
      const State stage = x + base_.stage_increment(j);
      const Point point = Point::at(model_, stage, u_);
      point.rate(tangent, rates[static_cast<std::size_t>(j)]);
      for (int i = 0; i < 3; ++i) {
        const Real a = static_cast<Real>(RadauIIA5::tableau_type::a[i][j]);
        stage_matrix_.template block<n, n>(i * n, j * n) = (-h_ * a) * point.jacobian_x();
      }
    }
    stats.jacobian_evaluations += 3;
    stage_matrix_.diagonal().array() += Scalar(1);
    for (int i = 0; i < 3; ++i) {
      Tangent sum = Tangent::Zero();
      for (int j = 0; j < 3; ++j) {
        sum += (h_ * static_cast<Real>(RadauIIA5::tableau_type::a[i][j])) *
               rates[static_cast<std::size_t>(j)];
      }
      stage_rhs_.template middleRows<n>(i * n) = sum;
    }
    lu_.compute(stage_matrix_);
    ++stats.lu_factorizations;
    stage_tangents_ = lu_.solve(stage_rhs_);
    record_.trial() = tangent + stage_tangent(2);
    if (record_.include_in_error_test()) {
      Tangent rhs;
      Point::at(model_, x, u_).rate(tangent, rhs);
      ++stats.jacobian_evaluations;
      for (int i = 0; i < 3; ++i) {
        rhs += (static_cast<Real>(RadauIIA5::tableau_type::dd[i]) / h_) * stage_tangent(i);
      }
      error_estimate_ = base_.error_factorization().solve(rhs);
    }
  }

  Base base_;
  const Model& model_;
  typename Model::Input u_;
  TangentRecord<Model, Columns> record_;
  StageMatrix stage_matrix_;
  StageTangents stage_rhs_;
  StageTangents stage_tangents_;
  Eigen::PartialPivLU<StageMatrix> lu_;
  Tangent cont1_, cont2_, cont3_;
  Tangent error_estimate_ = Tangent::Zero();
  Scalar t_{};
  Scalar h_{};
  bool differentiated_ = false;
};

}  // namespace nldyn::detail
