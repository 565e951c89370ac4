// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// `RadauIIA5`: the three-stage Radau IIA collocation method of order 5 for stiff systems,
/// as in Hairer and Wanner's code RADAU5 (HW II, section IV.8), adaptive, L-stable, with
/// collocation dense output.
///
///     auto rober = nldyn::autonomous(nldyn::with_jacobian(f, jacobian));
///     auto result = nldyn::integrate(nldyn::RadauIIA5{}, rober, y0, 0.0, 1e11, options);
///
/// Each step solves the stage system by the simplified Newton iteration with the real/complex
/// transformation of tableaus/radau_iia5.hpp: one real LU of gamma/h I - J and one complex LU
/// of (alpha + i beta)/h I - J per factorisation (counted together as one in
/// statistics.lu_factorizations, as RADAU5 counts them). J = dF/dx (the system's, else
/// differences, detail/system_derivatives.hpp) is kept across steps while Newton converges fast
/// (contraction theta <= 0.001; with a kept J every solve measures it in a second iteration),
/// and the LU is kept with it while the proposed step changes by less than a factor in
/// [1, 1.2]. Newton starts from the previous step's collocation
/// polynomial. The step size comes from Gustafsson's predictive controller with RADAU5's
/// Newton-dependent safety factor; the stepper proposes it itself (stepper.hpp,
/// `owns_step_size`). The linear algebra is in place for fixed-size states: the loop does not
/// allocate.

#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/Core>
#include <Eigen/LU>

#include "nldyn/core/scalar_traits.hpp"
#include "nldyn/integrators/control/step_size_control.hpp"
#include "nldyn/integrators/detail/system_derivatives.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/stepper.hpp"
#include "nldyn/integrators/steppers/detail/lu_solve.hpp"
#include "nldyn/integrators/tableaus/radau_iia5.hpp"

namespace nldyn {

/// Radau IIA of order 5 (RADAU5). A stateless value type; the integrate function owns the
/// storage.
class RadauIIA5 {
 public:
  using tableau_type = tableaus::RadauIIA5;
  static constexpr int stages = 3;
  static constexpr int order = 5;
  static constexpr bool has_error_estimate = true;
  static constexpr bool has_dense_output = true;
  static constexpr bool fsal = false;
  static constexpr int dense_output_order = 3;
  static constexpr const char* name = tableau_type::name;
  /// The error estimate is of order 3: local error h^4.
  static constexpr int controller_order = tableau_type::error_order;
  /// Used only for the initial step and the validation of options.control: the stepper
  /// proposes its steps itself.
  static constexpr ControllerDefaults controller_defaults{0.0, 1.0, 1.0};
  /// Newton iterations per step before the step is retried smaller (RADAU5's NIT).
  static constexpr int max_newton_iterations = 7;

  template <class State>
  class Stepper {
   public:
    using Scalar = typename State::Scalar;
    using Real = real_scalar_t<Scalar>;
    using Complex = std::complex<Scalar>;
    using ComplexState = Eigen::Matrix<Complex, State::RowsAtCompileTime, 1, Eigen::ColMajor,
                                       State::MaxRowsAtCompileTime, 1>;
    using Jacobian = detail::JacobianMatrix<State>;
    using ComplexMatrix =
        Eigen::Matrix<Complex, State::RowsAtCompileTime, State::RowsAtCompileTime, Eigen::ColMajor,
                      State::MaxRowsAtCompileTime, State::MaxRowsAtCompileTime>;
    static constexpr bool adaptive = true;
    static constexpr bool owns_step_size = true;
    static constexpr int controller_order = RadauIIA5::controller_order;
    static constexpr ControllerDefaults controller_defaults = RadauIIA5::controller_defaults;

    /// Throws std::invalid_argument for invalid tolerances, step-size control or difference
    /// increments.
    Stepper(const IntegrateOptions<Scalar>& options, const State& x0)
        : tolerances_(options, x0.size()),
          increments_(options, x0.size()),
          control_(options.control),
          jacobian_(x0.size(), x0.size()),
          real_matrix_(x0.size(), x0.size()),
          complex_matrix_(x0.size(), x0.size()),
          real_lu_(x0.size()),
          complex_lu_(x0.size()),
          f0_(State::Zero(x0.size())) {
      using std::max;
      using std::min;
      using std::sqrt;
      PIController<Scalar>::validate(control_);
      for (State* v : {&f_end_, &z1_, &z2_, &z3_, &w1_, &w2_, &w3_, &f1_, &f2_, &f3_, &cont1_,
                       &cont2_, &cont3_, &r2_, &r3_, &argument_, &estimate_, &scale_}) {
        *v = State::Zero(x0.size());
      }
      complex_rhs_ = ComplexState::Zero(x0.size());
      complex_solution_ = ComplexState::Zero(x0.size());
      // RADAU5's Newton tolerance, relative to the weighted norm: max(10 eps / rtol,
      // min(0.03, sqrt(rtol))).
      const Scalar eps = Scalar(std::numeric_limits<Real>::epsilon());
      newton_tolerance_ = max(Scalar(10 * eps / options.rtol),
                              min(Scalar(Real(0.03)), Scalar(sqrt(Scalar(options.rtol)))));
    }

    const ErrorTolerances<State>& tolerances() const { return tolerances_; }
    const State& start_derivative() const { return f0_; }

    /// F(t, x); the next attempt evaluates J there and starts Newton from zero increments.
    template <class System>
    bool start(System& system, const Scalar& t, const State& x, bool /*interpolate*/,
               IntegrationStatistics& stats) {
      f0_ = system(t, x);
      ++stats.rhs_evaluations;
      need_jacobian_ = true;
      fresh_jacobian_ = false;
      factored_ = false;
      have_polynomial_ = false;
      first_ = true;
      attempted_ = false;
      accepted_before_ = false;
      return all_finite(f0_);
    }

    /// The collocation step (t, x) -> t + h into x_new = x + Z_3, and its error estimate. False
    /// when Newton diverged, converged too slowly or met a non-finite F; the stepper then
    /// proposes the retry's size.
    template <class System>
    bool attempt(System& system, const Scalar& t, const State& x, const Scalar& h, State& x_new,
                 IntegrationStatistics& stats) {
      if (attempted_) {
        // The previous attempt from this point was rejected (by us or by the loop).
        retry_ = true;
        if (!fresh_jacobian_) need_jacobian_ = true;
      }
      attempted_ = true;
      if (need_jacobian_) {
        detail::system_jacobian(system, t, x, f0_, h, increments_, jacobian_, stats);
        // A non-finite J could make the Newton increments zero, a false convergence: the
        // attempt fails instead, and the next one evaluates J afresh.
        if (!detail::finite_state(jacobian_)) return false;
        need_jacobian_ = false;
        fresh_jacobian_ = true;
        factored_ = false;
      }
      if (!factored_ || h != factored_h_) {
        factorize(h);
        ++stats.lu_factorizations;
      }
      const bool solved = solve_stages(system, t, x, h, stats);
      if (!solved) {
        error_ = Scalar(std::numeric_limits<Real>::infinity());
        return false;
      }
      x_new = x + z3_;
      estimate_error(system, t, x, h, x_new, stats);
      return true;
    }

    Scalar error(const Scalar& /*h*/, const State& /*x*/, const State& /*x_new*/) const {
      return error_;
    }

    /// The step size after an accepted step of size `step` with error norm err: RADAU5's
    /// h / max(1/max_factor, min(1/min_factor, err^(1/4) / fac)) with the Newton-dependent
    /// safety fac, and Gustafsson's predictive factor (HW II, IV.8, (8.25)); kept unchanged, so
    /// that the LU can be reused, when J is kept and the change would be a factor in [1, 1.2].
    Scalar step_after_accept(const Scalar& step, const Scalar& err) {
      using std::max;
      using std::min;
      using std::pow;
      Scalar quot = quotient(err);
      if (accepted_before_) {
        Scalar gustafsson = (accepted_step_ / step) *
                            pow(Scalar(err * err / accepted_error_), Scalar(Real(0.25))) /
                            control_.safety;
        gustafsson = clamp_quotient(gustafsson);
        quot = max(quot, gustafsson);
      }
      accepted_before_ = true;
      accepted_step_ = step;
      accepted_error_ = max(Scalar(Real(1e-2)), err);
      Scalar next = step / quot;
      if (retry_) next = min(next, step);
      const Scalar ratio = next / step;
      if (contraction_ <= kKeepJacobian && ratio >= Scalar(1) && ratio <= Scalar(Real(1.2))) {
        next = step;
      }
      return next;
    }

    /// The retry size after a rejected step: 0.1 h on the first step, else RADAU5's factor
    /// for the error; for a failed Newton solve the factor chosen when it failed.
    Scalar step_after_reject(const Scalar& step, const Scalar& err, bool solved) {
      if (!solved) return newton_failure_factor_ * step;
      if (first_) return Scalar(Real(0.1)) * step;
      return step / quotient(err);
    }

    /// F at the new point (the next step's error estimate needs it) and the collocation
    /// polynomial of the step, for dense output and the next Newton start.
    template <class System>
    bool complete(System& system, const Scalar& /*t*/, const State& /*x*/, const Scalar& /*h*/,
                  const Scalar& t_new, const State& x_new, bool last, bool /*interpolate*/,
                  IntegrationStatistics& stats) {
      collocation_differences(z1_, z2_, z3_, cont1_, cont2_, cont3_);
      if (last) return true;
      f_end_ = system(t_new, x_new);
      ++stats.rhs_evaluations;
      if (all_finite(f_end_)) return true;
      have_polynomial_ = false;  // the step is rejected: its polynomial starts nothing
      return false;
    }

    /// x(t + theta h) from the step's collocation polynomial.
    template <class System>
    State dense_output(System& /*system*/, const Scalar& theta, const Scalar& /*t*/,
                       const State& /*x*/, const Scalar& /*h*/, const State& x_new,
                       IntegrationStatistics& /*stats*/) const {
      return x_new + polynomial(Scalar(theta - Scalar(1)));
    }

    /// The step stands: F at its end starts the next one, whose Newton iteration starts from
    /// this step's polynomial; J is re-evaluated there unless Newton converged fast.
    void accept_step() {
      f0_ = f_end_;
      previous_h_ = last_h_;
      have_polynomial_ = true;
      need_jacobian_ = contraction_ > kKeepJacobian;
      fresh_jacobian_ = false;
      first_ = false;
      retry_ = false;
      attempted_ = false;
    }

    /// The divided differences of the collocation polynomial through (c_i - 1, Z_i - Z_3) in
    /// the variable s = (t - t_new) / h (RADAU5's CONT), of the stage increments Z_i of states
    /// or of their tangents (forward sensitivities).
    template <class Z>
    static void collocation_differences(const Z& z1, const Z& z2, const Z& z3, Z& cont1, Z& cont2,
                                        Z& cont3) {
      constexpr Real c1 = static_cast<Real>(tableau_type::c1);
      constexpr Real c2 = static_cast<Real>(tableau_type::c2);
      constexpr Real c2m1 = static_cast<Real>(tableau_type::c2m1);
      constexpr Real c1m1 = static_cast<Real>(tableau_type::c1m1);
      constexpr Real c1mc2 = static_cast<Real>(tableau_type::c1mc2);
      cont1 = (z2 - z3) / c2m1;
      cont2 = ((z1 - z2) / c1mc2 - cont1) / c1m1;
      cont3 = cont2 - ((z1 - z2) / c1mc2 - z1 / c1) / c2;
    }

    /// p(s) - p(0) for the collocation polynomial with divided differences cont1..3.
    template <class Z>
    static Z collocation_polynomial(const Scalar& s, const Z& cont1, const Z& cont2,
                                    const Z& cont3) {
      constexpr Real c2m1 = static_cast<Real>(tableau_type::c2m1);
      constexpr Real c1m1 = static_cast<Real>(tableau_type::c1m1);
      Z result = s * (cont1 + (s - c2m1) * (cont2 + (s - c1m1) * cont3));
      return result;
    }

    /// The stage increments Z_i = Y_i - x (i = 0, 1, 2) of the last attempt.
    const State& stage_increment(int i) const { return i == 0 ? z1_ : (i == 1 ? z2_ : z3_); }
    /// The LU of gamma/h I - J that the error estimate solves with.
    const Eigen::PartialPivLU<Jacobian>& error_factorization() const { return real_lu_; }

   private:
    static constexpr Real kKeepJacobian = Real(1e-3);  // RADAU5's THET

    /// p(s) - x_new for the last completed step's collocation polynomial p.
    State polynomial(const Scalar& s) const {
      return collocation_polynomial(s, cont1_, cont2_, cont3_);
    }

    Scalar clamp_quotient(const Scalar& quot) const {
      using std::max;
      using std::min;
      return max(Scalar(Scalar(1) / control_.max_factor),
                 min(Scalar(Scalar(1) / control_.min_factor), quot));
    }

    /// h_old / h_new for the error norm err after `newton_iterations_` iterations (RADAU5:
    /// fac = min(safety, safety (1 + 2 NIT) / (newt + 2 NIT))).
    Scalar quotient(const Scalar& err) const {
      using std::min;
      using std::pow;
      constexpr int nit = max_newton_iterations;
      const Scalar fac = min(control_.safety, Scalar(control_.safety * Real(1 + 2 * nit) /
                                                     Real(newton_iterations_ + 2 * nit)));
      return clamp_quotient(Scalar(pow(err, Scalar(Real(0.25))) / fac));
    }

    /// gamma/h I - J (real) and (alpha + i beta)/h I - J (complex).
    void factorize(const Scalar& h) {
      const Scalar real_shift = static_cast<Real>(tableau_type::gamma) / h;
      const Complex complex_shift(static_cast<Real>(tableau_type::alpha) / h,
                                  static_cast<Real>(tableau_type::beta) / h);
      real_matrix_ = -jacobian_;
      real_matrix_.diagonal().array() += real_shift;
      real_lu_.compute(real_matrix_);
      complex_matrix_ = (-jacobian_).template cast<Complex>();
      complex_matrix_.diagonal().array() += complex_shift;
      complex_lu_.compute(complex_matrix_);
      factored_ = true;
      factored_h_ = h;
    }

    /// The transformed stage values W = T^-1 Z from the stage increments Z.
    void transform_to_w() {
      const auto& ti = tableau_type::t_inverse;
      w1_ = static_cast<Real>(ti[0][0]) * z1_ + static_cast<Real>(ti[0][1]) * z2_ +
            static_cast<Real>(ti[0][2]) * z3_;
      w2_ = static_cast<Real>(ti[1][0]) * z1_ + static_cast<Real>(ti[1][1]) * z2_ +
            static_cast<Real>(ti[1][2]) * z3_;
      w3_ = static_cast<Real>(ti[2][0]) * z1_ + static_cast<Real>(ti[2][1]) * z2_ +
            static_cast<Real>(ti[2][2]) * z3_;
    }

    /// Z = T W.
    void transform_to_z() {
      const auto& tm = tableau_type::t;
      z1_ = static_cast<Real>(tm[0][0]) * w1_ + static_cast<Real>(tm[0][1]) * w2_ +
            static_cast<Real>(tm[0][2]) * w3_;
      z2_ = static_cast<Real>(tm[1][0]) * w1_ + static_cast<Real>(tm[1][1]) * w2_ +
            static_cast<Real>(tm[1][2]) * w3_;
      z3_ = static_cast<Real>(tm[2][0]) * w1_ + w2_;
    }

    /// The simplified Newton iteration for Z (HW II, IV.8, (8.9)-(8.17)): with F_i = F(t + c_i
    /// h, x + Z_i) and Lambda = T^-1 A^-1 T, (Lambda/h (x) I - I (x) J) dW = T^-1 F -
    /// (Lambda/h) W splits into gamma/h I - J and, for dW_2 + i dW_3, (alpha + i beta)/h I - J.
    /// Converged when eta ||dW|| <= the Newton tolerance, eta = theta / (1 - theta) carried
    /// over from the previous step; abandoned (false) after max_newton_iterations, when theta
    /// >= 0.99 or when the predicted final error says convergence would come too late.
    template <class System>
    bool solve_stages(System& system, const Scalar& t, const State& x, const Scalar& h,
                      IntegrationStatistics& stats) {
      using std::abs;
      using std::max;
      using std::min;
      using std::pow;
      using std::sqrt;
      constexpr int nit = max_newton_iterations;
      const Real c1 = static_cast<Real>(tableau_type::c1);
      const Real c2 = static_cast<Real>(tableau_type::c2);
      const Real eps = std::numeric_limits<Real>::epsilon();
      last_h_ = h;
      // Starting values: the previous polynomial extrapolated to this step's nodes, else zero.
      if (have_polynomial_ && !first_) {
        const Scalar ratio = h / previous_h_;
        z1_ = polynomial(Scalar(c1 * ratio));
        z2_ = polynomial(Scalar(c2 * ratio));
        z3_ = polynomial(ratio);
        transform_to_w();
      } else {
        z1_.setZero();
        z2_.setZero();
        z3_.setZero();
        w1_.setZero();
        w2_.setZero();
        w3_.setZero();
      }
      for (Eigen::Index j = 0; j < x.size(); ++j) {
        scale_(j) = tolerances_.scale(j, x, x);
      }
      const Scalar gamma_h = static_cast<Real>(tableau_type::gamma) / h;
      const Scalar alpha_h = static_cast<Real>(tableau_type::alpha) / h;
      const Scalar beta_h = static_cast<Real>(tableau_type::beta) / h;
      const auto& ti = tableau_type::t_inverse;
      eta_ = Scalar(pow(max(eta_, Scalar(eps)), Scalar(Real(0.8))));
      contraction_ = Scalar(kKeepJacobian);
      Scalar previous_norm(0);
      Scalar previous_ratio(0);
      newton_iterations_ = 0;
      newton_failure_factor_ = Scalar(Real(0.5));
      for (int k = 1;; ++k) {
        if (k > nit) return false;
        argument_ = x + z1_;
        f1_ = system(t + c1 * h, argument_);
        argument_ = x + z2_;
        f2_ = system(t + c2 * h, argument_);
        argument_ = x + z3_;
        f3_ = system(t + h, argument_);
        stats.rhs_evaluations += 3;
        ++stats.newton_iterations;
        newton_iterations_ = k;
        if (!all_finite(f1_) || !all_finite(f2_) || !all_finite(f3_)) return false;
        // The right-hand sides T^-1 F - (Lambda / h) W, then the two solves in place.
        argument_ = static_cast<Real>(ti[0][0]) * f1_ + static_cast<Real>(ti[0][1]) * f2_ +
                    static_cast<Real>(ti[0][2]) * f3_ - gamma_h * w1_;
        detail::lu_solve(real_lu_, argument_, estimate_);  // dW_1
        r2_ = static_cast<Real>(ti[1][0]) * f1_ + static_cast<Real>(ti[1][1]) * f2_ +
              static_cast<Real>(ti[1][2]) * f3_ - alpha_h * w2_ + beta_h * w3_;
        r3_ = static_cast<Real>(ti[2][0]) * f1_ + static_cast<Real>(ti[2][1]) * f2_ +
              static_cast<Real>(ti[2][2]) * f3_ - beta_h * w2_ - alpha_h * w3_;
        for (Eigen::Index j = 0; j < x.size(); ++j) complex_rhs_(j) = Complex(r2_(j), r3_(j));
        detail::lu_solve(complex_lu_, complex_rhs_, complex_solution_);
        Scalar sum(0);
        for (Eigen::Index j = 0; j < x.size(); ++j) {
          const Scalar d1 = estimate_(j) / scale_(j);
          const Scalar d2 = complex_solution_(j).real() / scale_(j);
          const Scalar d3 = complex_solution_(j).imag() / scale_(j);
          sum += d1 * d1 + d2 * d2 + d3 * d3;
        }
        const Scalar norm = sqrt(sum / static_cast<Real>(3 * x.size()));
        if (!is_finite(norm)) return false;
        if (k > 1 && k < nit) {
          const Scalar ratio = norm / previous_norm;
          contraction_ = k == 2 ? ratio : Scalar(sqrt(Scalar(ratio * previous_ratio)));
          previous_ratio = ratio;
          if (contraction_ >= Scalar(Real(0.99))) return false;
          eta_ = contraction_ / (Scalar(1) - contraction_);
          // The error left after the remaining iterations, relative to the tolerance.
          const Scalar predicted =
              eta_ * norm * pow(contraction_, Scalar(Real(nit - 1 - k))) / newton_tolerance_;
          if (predicted >= Scalar(1)) {
            const Scalar q = max(Scalar(Real(1e-4)), min(Scalar(Real(20)), predicted));
            newton_failure_factor_ =
                Scalar(Real(0.8)) * pow(q, Scalar(Real(-1) / Real(4 + nit - 1 - k)));
            return false;
          }
        }
        previous_norm = max(norm, Scalar(eps));
        w1_ += estimate_;
        for (Eigen::Index j = 0; j < x.size(); ++j) {
          w2_(j) += complex_solution_(j).real();
          w3_(j) += complex_solution_(j).imag();
        }
        transform_to_z();
        // The first iteration's eta is carried over from an earlier solve. With a J kept from
        // an earlier step it cannot tell a converged iteration from one whose matrix no longer
        // fits (stiffness that has fallen since: tiny increments that converge nowhere), so it
        // decides alone only with a J evaluated for this step; otherwise a second iteration
        // measures the contraction, which also decides whether J is evaluated afresh
        // (accept_step). (Every other solve, as the BDF does, is not enough here: one false
        // step lets the controller grow the next step tenfold.)
        const bool measured = k > 1 || fresh_jacobian_;
        if (measured && eta_ * norm <= newton_tolerance_) return true;
      }
    }

    /// RADAU5's error estimate (HW II, IV.8, (8.19)), refined by one more solve with F at the
    /// estimated point (8.20) on the first step and after a rejection when it exceeds 1.
    template <class System>
    void estimate_error(System& system, const Scalar& t, const State& x, const Scalar& h,
                        const State& x_new, IntegrationStatistics& stats) {
      using std::max;
      const Scalar d1 = static_cast<Real>(tableau_type::dd[0]) / h;
      const Scalar d2 = static_cast<Real>(tableau_type::dd[1]) / h;
      const Scalar d3 = static_cast<Real>(tableau_type::dd[2]) / h;
      f1_ = d1 * z1_ + d2 * z2_ + d3 * z3_;  // sum_i dd_i / h Z_i
      argument_ = f0_ + f1_;
      detail::lu_solve(real_lu_, argument_, estimate_);
      error_ = max(tolerances_.norm(estimate_, x, x_new), Scalar(Real(1e-10)));
      if (error_ >= Scalar(1) && (first_ || retry_)) {
        argument_ = x + estimate_;
        f2_ = system(t, argument_);
        ++stats.rhs_evaluations;
        argument_ = f2_ + f1_;
        detail::lu_solve(real_lu_, argument_, estimate_);
        error_ = max(tolerances_.norm(estimate_, x, x_new), Scalar(Real(1e-10)));
      }
    }

    ErrorTolerances<State> tolerances_;
    detail::DifferenceIncrements<State> increments_;
    StepSizeControl<Scalar> control_;
    Jacobian jacobian_;
    Jacobian real_matrix_;
    ComplexMatrix complex_matrix_;
    Eigen::PartialPivLU<Jacobian> real_lu_;
    Eigen::PartialPivLU<ComplexMatrix> complex_lu_;
    State f0_;                     // F at the step's start
    State f_end_;                  // F at its end
    State z1_, z2_, z3_;           // stage increments Y_i - x
    State w1_, w2_, w3_;           // T^-1 Z
    State f1_, f2_, f3_;           // F at the stages; workspace of the error estimate
    State cont1_, cont2_, cont3_;  // the collocation polynomial's divided differences
    State r2_, r3_;                // the right-hand sides of the complex system
    State argument_;
    State estimate_;
    State scale_;  // Newton's norm weights at the step start
    ComplexState complex_rhs_;
    ComplexState complex_solution_;
    Scalar newton_tolerance_{};
    Scalar error_{};
    Scalar eta_{1};          // Newton's theta / (1 - theta), kept across steps
    Scalar contraction_{0};  // the last step's Newton contraction theta
    Scalar newton_failure_factor_{0.5};
    Scalar factored_h_{0};
    Scalar last_h_{0};         // the step of the last attempt
    Scalar previous_h_{0};     // the last accepted step, whose polynomial is kept
    Scalar accepted_step_{0};  // Gustafsson's h_(n-1) and err_(n-1)
    Scalar accepted_error_{1};
    int newton_iterations_ = 0;
    bool need_jacobian_ = true;    // J must be evaluated at the next attempt's start
    bool fresh_jacobian_ = false;  // J belongs to the current step's start
    bool factored_ = false;        // the LUs belong to J and factored_h_
    bool have_polynomial_ = false;
    bool first_ = true;       // no step accepted since the start
    bool retry_ = false;      // the current attempt retries a rejected one
    bool attempted_ = false;  // an attempt was made from the current point
    bool accepted_before_ = false;
  };
};

}  // namespace nldyn
