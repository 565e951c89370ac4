// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// `Bdf` and `Ndf`: variable-order (1 to 5), variable-step backward differentiation formulas for
/// stiff systems, in the quasi-constant step-size form of Shampine and Reichelt (MATLAB's
/// ode15s, SciPy's BDF), with the Jacobian and its LU kept across steps.
///
///     auto rober = nldyn::autonomous(nldyn::with_jacobian(f, jacobian));
///     auto result = nldyn::integrate(nldyn::Bdf{}, rober, y0, 0.0, 1e11, options);
///
/// The solution's history is kept as backward differences at a constant step h
/// (steppers/detail/backward_differences.hpp); a step of the order-k formula (tableaus/bdf.hpp)
/// solves d - (h / alpha_k) F(t + h, x_pred + d) + psi = 0 for the correction d by the
/// simplified Newton iteration with the LU of I - c J, c = h / alpha_k. J = dF/dx (the
/// system's, else differences, detail/system_derivatives.hpp) is evaluated at the start and
/// again only when Newton fails to converge with an older J (SciPy's rule); the LU is kept while
/// c is unchanged, which is for at least k + 1 steps. At least every other solve with a kept J
/// measures Newton's contraction in a second iteration, so that a J that no longer fits fails
/// Newton instead of passing off tiny increments as converged. The local error estimate is
/// error_constant_k ||d||, Shampine and Reichelt's truncation error of the formula: the local
/// error of x_new itself is error_constant_k / (alpha_k + error_constant_k) d, so the estimate
/// is conservative by the factor alpha_k + error_constant_k, 1.5 to 2.45. After k + 1 steps of
/// equal size at order k the stepper chooses among the orders k - 1, k, k + 1 the one that allows
/// the largest next step, estimating their errors from nabla^k and nabla^(k+2); h changes by at
/// most the control's max_factor and the differences are rescaled to it by (R U)^T. The stepper
/// proposes its steps itself (stepper.hpp, `owns_step_size`). Dense output is the interpolating
/// polynomial of the last step, of the step's order. The linear algebra is in place for fixed-size
/// states: the loop does not allocate.
///
/// L. F. Shampine, M. W. Reichelt, "The MATLAB ODE Suite", SIAM J. Sci. Comput. 18 (1997) 1-22.

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/LU>

#include "nldyn/core/scalar_traits.hpp"
#include "nldyn/integrators/control/step_size_control.hpp"
#include "nldyn/integrators/detail/system_derivatives.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/stepper.hpp"
#include "nldyn/integrators/steppers/detail/backward_differences.hpp"
#include "nldyn/integrators/steppers/detail/lu_solve.hpp"
#include "nldyn/integrators/tableaus/bdf.hpp"

namespace nldyn {

/// The variable-order formulas of `Formula` (tableaus::Bdf or tableaus::Ndf) of orders 1 to
/// MaxOrder. A stateless value type; the integrate function owns the storage.
template <class Formula, int MaxOrder = Formula::max_order>
class VariableOrderBdf {
 public:
  static_assert(MaxOrder >= 1 && MaxOrder <= Formula::max_order,
                "nldyn::VariableOrderBdf: the largest order must be in 1..5");
  using tableau_type = Formula;
  static constexpr int max_order = MaxOrder;
  static constexpr int order = MaxOrder;
  static constexpr bool has_error_estimate = true;
  static constexpr bool has_dense_output = true;
  static constexpr bool fsal = false;
  static constexpr const char* name = Formula::name;
  /// Steps start at order 1 (local error h^2): used for the initial step.
  static constexpr int controller_order = 1;
  /// Used only for the validation of options.control: the stepper proposes its steps itself,
  /// with options.control's safety, min_factor and max_factor.
  static constexpr ControllerDefaults controller_defaults{0.0, 1.0, 1.0};
  /// Newton iterations per step before it fails (SciPy's BDF: 4).
  static constexpr int max_newton_iterations = 4;

  template <class State>
  class Stepper {
   public:
    using Scalar = typename State::Scalar;
    using Real = real_scalar_t<Scalar>;
    using Jacobian = detail::JacobianMatrix<State>;
    using Differences = detail::BackwardDifferences<Formula, MaxOrder, State>;
    static constexpr bool adaptive = true;
    static constexpr bool owns_step_size = true;
    static constexpr int controller_order = VariableOrderBdf::controller_order;
    static constexpr ControllerDefaults controller_defaults = VariableOrderBdf::controller_defaults;

    /// Throws std::invalid_argument for invalid tolerances, step-size control or difference
    /// increments.
    Stepper(const IntegrateOptions<Scalar>& options, const State& x0)
        : tolerances_(options, x0.size()),
          increments_(options, x0.size()),
          control_(options.control),
          jacobian_(x0.size(), x0.size()),
          matrix_(x0.size(), x0.size()),
          lu_(x0.size()),
          differences_(x0.size()) {
      PIController<Scalar>::validate(control_);
      for (State* v : {&f_, &predicted_, &history_, &correction_, &increment_, &residual_,
                       &argument_, &scale_}) {
        *v = State::Zero(x0.size());
      }
    }

    const ErrorTolerances<State>& tolerances() const { return tolerances_; }
    const State& start_derivative() const { return f_; }

    /// The order 1 at (t, x): D_0 = x, D_1 = F(t, x) for a unit step (rescaled to the first
    /// step when it is attempted); J is evaluated there at the first attempt.
    template <class System>
    bool start(System& system, const Scalar& t, const State& x, bool /*interpolate*/,
               IntegrationStatistics& stats) {
      f_ = system(t, x);
      ++stats.rhs_evaluations;
      differences_.initialize(x, f_, Scalar(1));
      h_ = Scalar(1);
      order_ = 1;
      next_order_ = 1;
      equal_steps_ = 0;
      choose_order_ = false;
      start_jacobian_ = true;
      fresh_jacobian_ = false;
      measured_before_ = false;
      factored_ = false;
      eta_ = Scalar(1);
      return all_finite(f_);
    }

    /// The order-k step (t, x) -> t + h into x_new = x_pred + d. False when Newton failed with
    /// a Jacobian evaluated since the last accepted step (the stepper then proposes h / 2) or
    /// met a non-finite F or J.
    template <class System>
    bool attempt(System& system, const Scalar& t, const State& x, const Scalar& h, State& x_new,
                 IntegrationStatistics& stats) {
      using std::abs;
      if (h != h_) {
        differences_.change_step(order_, Scalar(h / h_));
        h_ = h;
        equal_steps_ = 0;
      }
      const Scalar t_new = t + h;
      differences_.predict(order_, predicted_);
      differences_.history(order_, history_);
      for (Eigen::Index j = 0; j < x.size(); ++j) scale_(j) = tolerances_.scale(j, x, predicted_);
      const Scalar c = h / Differences::alpha(order_);
      if (start_jacobian_) {
        // At the start point, where F is known (the finite difference needs it).
        if (!evaluate_jacobian(system, t, x, f_, h, stats)) return false;
        start_jacobian_ = false;
      }
      for (;;) {
        if (!factored_ || c != factored_c_) {
          factorize(c);
          ++stats.lu_factorizations;
        }
        if (solve_corrector(system, t_new, c, stats)) break;
        if (fresh_jacobian_) return false;
        // Newton failed with an older J: J afresh at the predicted point, the same h again.
        if constexpr (!provides_jacobian_v<System, State>) {
          f_ = system(t_new, predicted_);
          ++stats.rhs_evaluations;
          if (!all_finite(f_)) return false;
        }
        if (!evaluate_jacobian(system, t_new, predicted_, f_, h, stats)) return false;
      }
      x_new = predicted_ + correction_;
      error_ = abs(Differences::error_constant(order_)) * tolerances_.norm(correction_, x, x_new);
      return true;
    }

    Scalar error(const Scalar& /*h*/, const State& /*x*/, const State& /*x_new*/) const {
      return error_;
    }

    /// The differences move to the new point; after k + 1 equal steps at order k the error
    /// norms of the orders k -/+ 1 are estimated for the order choice.
    template <class System>
    bool complete(System& /*system*/, const Scalar& /*t*/, const State& x, const Scalar& /*h*/,
                  const Scalar& /*t_new*/, const State& x_new, bool /*last*/, bool /*interpolate*/,
                  IntegrationStatistics& /*stats*/) {
      using std::abs;
      ++equal_steps_;
      differences_.update(order_, correction_);
      choose_order_ = equal_steps_ >= order_ + 1;
      if (choose_order_) {
        const Scalar infinity = Scalar(std::numeric_limits<Real>::infinity());
        lower_error_ = order_ > 1 ? Scalar(abs(Differences::error_constant(order_ - 1)) *
                                           tolerances_.norm(differences_[order_], x, x_new))
                                  : infinity;
        higher_error_ = order_ < MaxOrder
                            ? Scalar(abs(Differences::error_constant(order_ + 1)) *
                                     tolerances_.norm(differences_[order_ + 2], x, x_new))
                            : infinity;
      }
      return true;
    }

    /// The step after an accepted step of size `step` with error norm err: unchanged until
    /// k + 1 steps were taken at this h and order, then the order among k - 1, k, k + 1 whose
    /// step factor fac err_q^(-1/(q+1)) is largest, fac = safety (2 NIT + 1) / (2 NIT +
    /// newton iterations) (SciPy's BDF), at most max_factor.
    Scalar step_after_accept(const Scalar& step, const Scalar& err) {
      using std::max;
      using std::min;
      using std::pow;
      if (!choose_order_) return step;
      choose_order_ = false;
      const Real tiny = std::numeric_limits<Real>::min();
      const Scalar norms[3] = {lower_error_, err, higher_error_};
      int best = 1;
      Scalar best_factor(0);
      for (int i = 0; i < 3; ++i) {
        const int q = order_ - 1 + i;
        const Scalar factor = pow(max(norms[i], Scalar(tiny)), Scalar(Real(-1) / Real(q + 1)));
        if (factor > best_factor) {  // the first of equals, as SciPy prefers the lower order
          best_factor = factor;
          best = i;
        }
      }
      next_order_ = order_ - 1 + best;
      equal_steps_ = 0;
      return step * min(control_.max_factor, Scalar(safety() * best_factor));
    }

    /// The retry after a rejected step: h / 2 after a failed Newton solve, else the factor
    /// safety err^(-1/(k+1)), at least min_factor, at the same order.
    Scalar step_after_reject(const Scalar& step, const Scalar& err, bool solved) {
      using std::max;
      using std::pow;
      if (!solved) return Scalar(Real(0.5)) * step;
      const Scalar factor = safety() * pow(err, Scalar(Real(-1) / Real(order_ + 1)));
      return step * max(control_.min_factor, factor);
    }

    /// x(t + theta h) from the interpolating polynomial of the completed step.
    template <class System>
    State dense_output(System& /*system*/, const Scalar& theta, const Scalar& /*t*/,
                       const State& /*x*/, const Scalar& /*h*/, const State& /*x_new*/,
                       IntegrationStatistics& /*stats*/) const {
      State out = State::Zero(differences_[0].size());
      differences_.interpolate(order_, Scalar(theta - Scalar(1)), out);
      return out;
    }

    /// The completed step stands; the order chosen after it applies from the next step on.
    void accept_step() {
      order_ = next_order_;
      fresh_jacobian_ = false;
    }

   private:
    static constexpr int kNit = max_newton_iterations;
    /// Newton's tolerance on the error left in d, in the weighted norm of the error test. The
    /// error test weighs d by error_constant_k <= 0.5, so 0.1 leaves the estimate's noise well
    /// below 1; RADAU5 and SciPy use min(0.03, sqrt(rtol)), which costs more iterations at equal
    /// accuracy (BENCHMARKS.md 4b).
    static constexpr Real kNewtonTolerance = Real(0.1);

    Scalar safety() const {
      return control_.safety * Real(2 * kNit + 1) / Real(2 * kNit + newton_iterations_);
    }

    template <class System>
    bool evaluate_jacobian(System& system, const Scalar& t, const State& x, const State& f,
                           const Scalar& h, IntegrationStatistics& stats) {
      detail::system_jacobian(system, t, x, f, h, increments_, jacobian_, stats);
      factored_ = false;
      fresh_jacobian_ = true;
      // A non-finite J could make the increments zero, a false convergence: the step fails.
      return detail::finite_state(jacobian_);
    }

    void factorize(const Scalar& c) {
      matrix_ = -c * jacobian_;
      matrix_.diagonal().array() += Scalar(1);
      lu_.compute(matrix_);
      factored_ = true;
      factored_c_ = c;
    }

    /// The simplified Newton iteration for the correction d (Shampine & Reichelt, section 2.3):
    /// (I - c J) delta = c F(t_new, x_pred + d) - psi - d.
    /// Converged when eta ||delta|| <= the Newton tolerance, eta = theta / (1 - theta) for the
    /// contraction theta (carried over from the last step before the second iteration, as in
    /// RADAU5); failed when theta >= 1, when the error predicted after the remaining iterations
    /// exceeds the tolerance, or on a non-finite F.
    template <class System>
    bool solve_corrector(System& system, const Scalar& t_new, const Scalar& c,
                         IntegrationStatistics& stats) {
      using std::max;
      using std::pow;
      using std::sqrt;
      const Real eps = std::numeric_limits<Real>::epsilon();
      correction_.setZero();
      argument_ = predicted_;
      Scalar eta = pow(max(eta_, Scalar(eps)), Scalar(Real(0.8)));
      Scalar previous_norm(0);
      for (int k = 1; k <= kNit; ++k) {
        f_ = system(t_new, argument_);
        ++stats.rhs_evaluations;
        ++stats.newton_iterations;
        newton_iterations_ = k;
        if (!all_finite(f_)) return false;
        residual_ = c * f_ - history_ - correction_;
        detail::lu_solve(lu_, residual_, increment_);
        Scalar sum(0);
        for (Eigen::Index j = 0; j < increment_.size(); ++j) {
          const Scalar q = increment_(j) / scale_(j);
          sum += q * q;
        }
        const Scalar norm = sqrt(sum / static_cast<Real>(increment_.size()));
        if (!is_finite(norm)) return false;
        if (k > 1) {
          const Scalar theta = norm / previous_norm;
          if (theta >= Scalar(1)) return false;
          eta = theta / (Scalar(1) - theta);
          if (eta * norm * pow(theta, Scalar(Real(kNit - k))) > kNewtonTolerance) return false;
        }
        argument_ += increment_;
        correction_ += increment_;
        // The first iteration's eta is carried over from an earlier solve. With a J kept from
        // an earlier step it cannot tell a converged iteration from one whose matrix no longer
        // fits (stiffness that has fallen since: tiny increments that converge nowhere, and
        // steps that grow on their tiny error estimates), so it decides alone only after a
        // solve that measured its contraction with this J: at least every other solve does.
        const bool measured = k > 1 || fresh_jacobian_;
        if (norm == Scalar(0) ||
            ((measured || measured_before_) && eta * norm <= kNewtonTolerance)) {
          eta_ = eta;
          measured_before_ = measured;
          return true;
        }
        previous_norm = max(norm, Scalar(eps));
      }
      return false;
    }

    ErrorTolerances<State> tolerances_;
    detail::DifferenceIncrements<State> increments_;
    StepSizeControl<Scalar> control_;
    Jacobian jacobian_;
    Jacobian matrix_;  // I - c J
    Eigen::PartialPivLU<Jacobian> lu_;
    Differences differences_;
    State f_;           // F at the start point; then at the last Newton iterate
    State predicted_;   // x_pred
    State history_;     // psi
    State correction_;  // d
    State increment_;
    State residual_;
    State argument_;
    State scale_;  // Newton's norm weights
    Scalar error_{};
    Scalar h_{1};  // the step the differences belong to (signed)
    Scalar factored_c_{1};
    Scalar eta_{1};
    Scalar lower_error_{};
    Scalar higher_error_{};
    int order_ = 1;
    int next_order_ = 1;
    int equal_steps_ = 0;
    int newton_iterations_ = 1;
    bool choose_order_ = false;
    bool start_jacobian_ = true;    // J is due at the start point
    bool fresh_jacobian_ = false;   // J was evaluated since the last accepted step
    bool measured_before_ = false;  // the last converged solve measured its contraction
    bool factored_ = false;         // the LU belongs to J and factored_c_
  };
};

/// The BDFs of orders 1 to 5 (CVODE's and LSODE's formulas).
using Bdf = VariableOrderBdf<tableaus::Bdf>;
/// The NDFs of orders 1 to 4 with the BDF of order 5 (MATLAB's ode15s and SciPy's BDF).
using Ndf = VariableOrderBdf<tableaus::Ndf>;

}  // namespace nldyn
