// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// `TrBdf2`: the adaptive, L-stable one-step method TR-BDF2 of order 2 (Bank et al. 1985) as
/// implemented by Hosea and Shampine (1996) in MATLAB's ode23tb; coefficients and sources in
/// tableaus/tr_bdf2.hpp.
///
///     auto result = nldyn::integrate(nldyn::TrBdf2{}, system, x0, 0.0, 10.0, options);
///
/// A step (t, x) -> t + h solves two implicit stages for the increments Z_i = z_i - x,
///     Z_2 = d k_1 + d h F(t + gamma h, x + Z_2)               (trapezoidal rule to t + gamma h)
///     Z_3 = w k_1 + w k_2 + d h F(t + h, x + Z_3)             (BDF2 to t + h), x_new = x + Z_3,
/// with k_i = h F_i the stage slopes, k_1 = h F(t, x), k_i = (Z_i - base_i) / d recovered from
/// the stage values. Both stages are solved by simplified Newton with the one iteration matrix
/// W = I - d h J, J = dF/dx(t, x) from the system's `jacobian` (else the finite difference
/// of detail/system_derivatives.hpp): J once per step start, kept across rejected attempts; W
/// refactorised only when h changes. Newton stops as in Hairer-Wanner IV.8: with the
/// increments' weighted RMS norm (rtol, atol) and theta_k = ||D_k|| / ||D_(k-1)||, converged
/// when eta_k ||D_k|| <= options.newton.tolerance, eta_k = theta_k / (1 - theta_k), and eta_0
/// = max(eta_old, eps)^0.8 from the previous solve (HW IV.8, RADAU5); failed when theta_k >= 1,
/// when eta_k theta_k^(k_max - 1 - k) ||D_k||, the error left after the remaining
/// iterations, exceeds the tolerance, or after
/// options.newton.max_iterations. A failed solve makes `attempt` return false; the loop
/// retries a quarter of the step.
///
/// The first iteration decides alone (with eta_0) only while ||W||_inf <= 2. J is F's
/// Jacobian at the step's start, and the stages lie up to h later: where the stiffness falls
/// within the step (Robertson's long steps, a stiffness that ends), the true Jacobian at the
/// stage is far less stiff than J, W^-1 shrinks the residual by up to ||W||, and a tiny first
/// increment is a false convergence, not a small error. Since ||W^-1 r|| >= ||r|| / ||W||, a
/// mild W cannot hide a residual; a stiff one must show its contraction in a second iteration.
///
/// The error estimate is Hosea and Shampine's, W^-1 h sum_i e_i F_i (local error h^3), and
/// the dense output the cubic Hermite interpolant with F at both ends. The filtered estimate
/// stays bounded as h |lambda| grows but does not vanish: for a stiff mode it tends to ~1.6
/// times the start's deviation from the slow manifold (TR's R(inf) = -1 in stage 2), so a
/// step that starts off the manifold may be rejected down to h |lambda| ~ 1. For fixed-size
/// states the step loop does not allocate (Eigen's PartialPivLU works in place).

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <Eigen/LU>

#include "nldyn/core/errors.hpp"
#include "nldyn/core/scalar_traits.hpp"
#include "nldyn/integrators/control/step_size_control.hpp"
#include "nldyn/integrators/detail/system_derivatives.hpp"
#include "nldyn/integrators/detail/validation.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/output/hermite_interpolation.hpp"
#include "nldyn/integrators/stepper.hpp"
#include "nldyn/integrators/steppers/detail/lu_solve.hpp"
#include "nldyn/integrators/tableaus/tr_bdf2.hpp"

namespace nldyn {

/// TR-BDF2 (Hosea-Shampine): L-stable, stiffly accurate, order 2 with an error estimate of
/// order 3, cubic Hermite dense output. For stiff problems at loose tolerances (rtol 1e-2 to
/// 1e-5), and where F is expensive and a Jacobian cheap.
class TrBdf2 {
 public:
  using tableau_type = tableaus::TrBdf2;
  static constexpr int stages = tableau_type::stages;
  static constexpr int order = tableau_type::order;
  static constexpr bool has_error_estimate = true;
  static constexpr bool has_dense_output = true;
  static constexpr bool fsal = false;
  static constexpr int dense_output_order = 2;  // cubic Hermite on an order-2 solution
  static constexpr const char* name = tableau_type::name;
  /// The estimate is of the local error h^(error_order + 1) of x_new.
  static constexpr int controller_order = tableau_type::error_order;
  /// As for Rodas4: PI gain 0.04, no holding of h (every step costs an LU factorisation).
  static constexpr ControllerDefaults controller_defaults{0.04, 1.0, 1.0};

  /// The stepper of integrate's loop (stepper.hpp).
  template <class State>
  class Stepper {
   public:
    using Scalar = typename State::Scalar;
    using Jacobian = detail::JacobianMatrix<State>;
    static constexpr bool adaptive = true;
    static constexpr int controller_order = TrBdf2::controller_order;
    static constexpr ControllerDefaults controller_defaults = TrBdf2::controller_defaults;

    /// Throws std::invalid_argument for invalid tolerances or Newton control.
    Stepper(const IntegrateOptions<Scalar>& options, const State& x0)
        : tolerances_(options, x0.size()),
          increments_(options, x0.size()),
          control_(options.newton),
          jacobian_(x0.size(), x0.size()),
          w_(x0.size(), x0.size()),
          lu_(x0.size()),
          f0_(State::Zero(x0.size())),
          f_end_(f0_),
          k1_(f0_),
          k2_(f0_),
          k3_(f0_) {
      detail::validate_newton_control(control_);
    }

    const ErrorTolerances<State>& tolerances() const { return tolerances_; }
    const State& start_derivative() const { return f0_; }

    /// F(t, x); the Jacobian is evaluated at the first attempt from here.
    template <class System>
    bool start(System& system, const Scalar& t, const State& x, bool /*interpolate*/,
               IntegrationStatistics& stats) {
      f0_ = system(t, x);
      ++stats.rhs_evaluations;
      jacobian_current_ = false;
      eta_ = Scalar(1);
      return all_finite(f0_);
    }

    /// The two stages and x_new = x + Z_3; false when a Newton solve failed.
    template <class System>
    bool attempt(System& system, const Scalar& t, const State& x, const Scalar& h, State& x_new,
                 IntegrationStatistics& stats) {
      using Real = real_scalar_t<Scalar>;
      constexpr Real d = static_cast<Real>(tableau_type::d);
      constexpr Real w = static_cast<Real>(tableau_type::w);
      constexpr Real gamma = static_cast<Real>(tableau_type::gamma);
      if (!jacobian_current_) {
        detail::system_jacobian(system, t, x, f0_, h, increments_, jacobian_, stats);
        // An inf in J gives W = I - d h J inf factors and Newton increments of zero, a false
        // convergence: the attempt fails instead, and the next one evaluates J afresh.
        if (!detail::finite_state(jacobian_)) return false;
        jacobian_current_ = true;
        factored_ = false;
      }
      if (!factored_ || h != factored_h_) {
        w_ = (-d * h) * jacobian_;
        w_.diagonal().array() += Scalar(1);
        lu_.compute(w_);
        ++stats.lu_factorizations;
        factored_ = true;
        factored_h_ = h;
        mild_ = w_.cwiseAbs().rowwise().sum().maxCoeff() <= real_scalar_t<Scalar>(2);
      }
      const Scalar dh = d * h;
      k1_ = h * f0_;
      // Trapezoidal stage; predictor: the Euler step to t + gamma h.
      base_ = d * k1_;
      z_ = gamma * k1_;
      if (!solve_stage(system, t + gamma * h, x, dh, stats)) return fail();
      k2_ = (z_ - base_) / d;
      // BDF2 stage; predictor: F extrapolated linearly from F_1, F_2 to t + h.
      base_ = w * (k1_ + k2_);
      z_ = base_ + d * (k1_ + (k2_ - k1_) / gamma);
      if (!solve_stage(system, t + h, x, dh, stats)) return fail();
      k3_ = (z_ - base_) / d;
      x_new = x + z_;
      return true;
    }

    /// The weighted RMS norm of W^-1 sum_i e_i k_i (Hosea-Shampine's filtered estimate).
    Scalar error(const Scalar& /*h*/, const State& x, const State& x_new) const {
      using Real = real_scalar_t<Scalar>;
      const State estimate = static_cast<Real>(tableau_type::e[0]) * k1_ +
                             static_cast<Real>(tableau_type::e[1]) * k2_ +
                             static_cast<Real>(tableau_type::e[2]) * k3_;
      State filtered;
      detail::lu_solve(lu_, estimate, filtered);
      return tolerances_.norm(filtered, x, x_new);
    }

    /// F(t_new, x_new): the next step's start and the interpolant's end slope; not on the
    /// last step unless t_eval samples it.
    template <class System>
    bool complete(System& system, const Scalar& /*t*/, const State& /*x*/, const Scalar& /*h*/,
                  const Scalar& t_new, const State& x_new, bool last, bool interpolate,
                  IntegrationStatistics& stats) {
      end_current_ = !last || interpolate;
      if (!end_current_) return true;
      f_end_ = system(t_new, x_new);
      ++stats.rhs_evaluations;
      return all_finite(f_end_);
    }

    /// Cubic Hermite interpolation between the step's ends (hermite_interpolation.hpp). On
    /// the last step, where complete() did not need F at the end (events), evaluates it.
    template <class System>
    State dense_output(System& system, const Scalar& theta, const Scalar& t, const State& x,
                       const Scalar& h, const State& x_new, IntegrationStatistics& stats) {
      if (!end_current_) {
        f_end_ = system(t + h, x_new);
        ++stats.rhs_evaluations;
        end_current_ = true;
      }
      return hermite_interpolate<State>(theta, h, x, x_new, f0_, f_end_);
    }

    void accept_step() {
      f0_ = f_end_;
      jacobian_current_ = false;
    }

   private:
    /// Simplified Newton for z_ = base_ + dh F(t_stage, x + z_), from the predictor in z_.
    template <class System>
    bool solve_stage(System& system, const Scalar& t_stage, const State& x, const Scalar& dh,
                     IntegrationStatistics& stats) {
      using std::max;
      using std::pow;
      using Real = real_scalar_t<Scalar>;
      const Scalar tolerance = control_.tolerance;
      Scalar previous(0);
      for (int k = 0; k < control_.max_iterations; ++k) {
        argument_ = x + z_;
        const State f = system(t_stage, argument_);
        ++stats.rhs_evaluations;
        ++stats.newton_iterations;
        if (!all_finite(f)) return false;
        residual_ = z_ - base_ - dh * f;
        detail::lu_solve(lu_, residual_, delta_);
        z_ -= delta_;
        argument_ = x + z_;
        const Scalar norm = tolerances_.norm(delta_, x, argument_);
        if (!is_finite(norm)) return false;
        if (norm == Scalar(0)) return true;
        Scalar eta;
        if (k == 0) {
          eta = pow(max(eta_, Scalar(std::numeric_limits<Real>::epsilon())), Real(0.8));
        } else {
          const Scalar theta = norm / previous;
          if (theta >= Scalar(1)) return false;  // diverging
          eta = theta / (Scalar(1) - theta);
          eta_ = eta;
          // Too slow to meet the tolerance within the iterations left (HW IV.8).
          const Real remaining = static_cast<Real>(control_.max_iterations - 1 - k);
          if (eta * norm > tolerance && eta * pow(theta, remaining) * norm > tolerance) {
            return false;
          }
        }
        if ((k > 0 || mild_) && eta * norm <= tolerance) return true;
        previous = norm;
      }
      return false;
    }

    bool fail() {
      eta_ = Scalar(1);  // the retry starts cautiously
      return false;
    }

    ErrorTolerances<State> tolerances_;
    detail::DifferenceIncrements<State> increments_;
    NewtonControl<Scalar> control_;
    Jacobian jacobian_;
    Jacobian w_;
    Eigen::PartialPivLU<Jacobian> lu_;
    State f0_;     // F at the step's start
    State f_end_;  // F at its end, where evaluated
    State k1_;     // stage slopes h F_i
    State k2_;
    State k3_;
    State z_;  // Newton workspace: the stage increment, its constant part, ...
    State base_;
    State argument_;
    State residual_;
    State delta_;
    Scalar factored_h_{0};
    Scalar eta_{1};                  // Newton's last eta, for the next solve's first test
    bool jacobian_current_ = false;  // J belongs to the step's start
    bool factored_ = false;          // W is factorised for J and factored_h_
    bool end_current_ = false;       // f_end_ is F at the completed step's end
    bool mild_ = false;              // ||W||_inf <= 2: one Newton iteration may decide
  };
};

}  // namespace nldyn
