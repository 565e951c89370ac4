// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Rosenbrock (linearly implicit Runge-Kutta) methods for stiff systems: one engine for any
/// coefficient set in the transformed form of Hairer and Wanner, and `Rodas4`, the adaptive
/// L-stable method of order 4(3) with dense output.
///
///     auto system = nldyn::with_signal(duffing, nldyn::CosineSignal<>{1.0, 2.0});
///     auto result = nldyn::integrate(nldyn::Rodas4{}, system, x0, 0.0, 10.0, options);
///
/// Each step uses dF/dx at the step's start (the system's `jacobian(t, x)`, else a
/// finite-difference Jacobian counted in statistics.finite_difference_jacobians) and, for
/// non-autonomous systems, dF/dt (the system's `time_derivative(t, x)`, else a finite
/// difference); see detail/system_derivatives.hpp. A rejected step reuses both and only
/// refactorises W = I / (h gamma) - J. The linear solves use Eigen's PartialPivLU, which for
/// fixed-size states works in place, so the step loop does not allocate.

#include <array>
#include <cstddef>
#include <limits>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/LU>

#include "nldyn/core/scalar_traits.hpp"
#include "nldyn/integrators/control/step_size_control.hpp"
#include "nldyn/integrators/detail/codegen.hpp"
#include "nldyn/integrators/detail/system_derivatives.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/stepper.hpp"
#include "nldyn/integrators/steppers/detail/lu_solve.hpp"
#include "nldyn/integrators/tableaus/rodas4.hpp"
#include "nldyn/integrators/tableaus/rodas5p.hpp"

namespace nldyn {

namespace detail {
/// Whether a Rosenbrock tableau's continuous extension has a third term D4 (`dense4`).
template <class Tableau, class = void>
struct HasThirdDenseTerm : std::false_type {};
template <class Tableau>
struct HasThirdDenseTerm<Tableau, std::void_t<decltype(Tableau::dense4)>> : std::true_type {};
}  // namespace detail

/// A Rosenbrock method given by `Tableau` in transformed form (see tableaus/rodas4.hpp for
/// the members it needs; tableaus/rodas5p.hpp adds an optional third dense-output term
/// `dense4`). A stateless value type; the integrate function owns the storage.
template <class Tableau>
class Rosenbrock {
 public:
  using tableau_type = Tableau;
  static constexpr int stages = Tableau::stages;
  static constexpr int order = Tableau::order;
  static constexpr bool has_error_estimate = true;
  static constexpr bool has_dense_output = true;
  static constexpr bool fsal = false;
  static constexpr int dense_output_order = Tableau::dense_order;
  static constexpr const char* name = Tableau::name;
  /// The error estimate is of order error_order: local error h^(error_order + 1).
  static constexpr int controller_order = Tableau::error_order;
  /// The controller: PI gain 0.04 on the previous error, as for the explicit 5(4) pairs, and
  /// no holding of h (see StepSizeControl::hold_low).
  static constexpr ControllerDefaults controller_defaults{0.04, 1.0, 1.0};

  template <class State>
  using Stages = std::array<State, stages>;
  template <class State>
  using Jacobian = detail::JacobianMatrix<State>;
  template <class State>
  using Factorization = Eigen::PartialPivLU<Jacobian<State>>;

  /// Evaluations of F per step beyond F(t, x): one per stage after the first.
  static constexpr int stage_evaluations = stages - 1;

  /// Factorises W = I / (h gamma) - J for the signed step h.
  template <class State>
  static void factorize(const typename State::Scalar& h, const Jacobian<State>& jacobian,
                        Factorization<State>& lu, Jacobian<State>& w) {
    using Real = real_scalar_t<typename State::Scalar>;
    const typename State::Scalar diagonal = Real(1) / (h * static_cast<Real>(Tableau::gamma));
    w = -jacobian;
    w.diagonal().array() += diagonal;
    lu.compute(w);
  }

  /// The stages U_i and x_new of the step (t, x) -> t + h, given f0 = F(t, x), dF/dt at
  /// (t, x) and the factorisation of W for this h. Calls F `stage_evaluations` times.
  template <class System, class State>
  EIGEN_ALWAYS_INLINE static void advance(System& system, const typename State::Scalar& t,
                                          const State& x, const State& f0, const State& dfdt,
                                          const typename State::Scalar& h,
                                          const Factorization<State>& lu, Stages<State>& u,
                                          State& x_new) {
    using Scalar = typename State::Scalar;
    using Real = real_scalar_t<Scalar>;
    State argument;
    State rhs;
    for (std::size_t i = 0; i < static_cast<std::size_t>(stages); ++i) {
      if (i == 0) {
        rhs = f0;
      } else {
        argument = x;
        for (std::size_t j = 0; j < i; ++j) {
          if (Tableau::a[i][j] != 0) argument += static_cast<Real>(Tableau::a[i][j]) * u[j];
        }
        rhs = system(t + static_cast<Real>(Tableau::nodes[i]) * h, argument);
        for (std::size_t j = 0; j < i; ++j) {
          if (Tableau::c[i][j] != 0) rhs += (static_cast<Real>(Tableau::c[i][j]) / h) * u[j];
        }
      }
      if (Tableau::gamma_sums[i] != 0)
        rhs += (h * static_cast<Real>(Tableau::gamma_sums[i])) * dfdt;
      detail::lu_solve(lu, rhs, u[i]);
    }
    x_new = x;
    for (std::size_t i = 0; i < static_cast<std::size_t>(stages); ++i) {
      if (Tableau::m[i] != 0) x_new += static_cast<Real>(Tableau::m[i]) * u[i];
    }
  }

  /// The RMS norm of the embedded error estimate sum_i e_i U_i.
  template <class State>
  static typename State::Scalar error_norm(const Stages<State>& u, const State& x,
                                           const State& x_new,
                                           const ErrorTolerances<State>& tolerances) {
    using Real = real_scalar_t<typename State::Scalar>;
    State error = State::Zero(x.size());
    for (std::size_t i = 0; i < static_cast<std::size_t>(stages); ++i) {
      if (Tableau::e[i] != 0) error += static_cast<Real>(Tableau::e[i]) * u[i];
    }
    return tolerances.norm(error, x, x_new);
  }

  /// x(t + theta h), theta in [0, 1], within the step x -> x_new with stages u:
  /// (1 - theta) x + theta (x_new + (1 - theta) (D2 + theta D3)), with D3 + theta D4 in place
  /// of D3 for tableaus with `dense4`.
  template <class State>
  EIGEN_ALWAYS_INLINE static State dense_output(const typename State::Scalar& theta, const State& x,
                                                const State& x_new, const Stages<State>& u) {
    using Scalar = typename State::Scalar;
    using Real = real_scalar_t<Scalar>;
    State d2 = State::Zero(x.size());
    State d3 = State::Zero(x.size());
    for (std::size_t i = 0; i < static_cast<std::size_t>(stages); ++i) {
      if (Tableau::dense2[i] != 0) d2 += static_cast<Real>(Tableau::dense2[i]) * u[i];
      if (Tableau::dense3[i] != 0) d3 += static_cast<Real>(Tableau::dense3[i]) * u[i];
    }
    if constexpr (detail::HasThirdDenseTerm<Tableau>::value) {
      State d4 = State::Zero(x.size());
      for (std::size_t i = 0; i < static_cast<std::size_t>(stages); ++i) {
        if (Tableau::dense4[i] != 0) d4 += static_cast<Real>(Tableau::dense4[i]) * u[i];
      }
      d3 += theta * d4;
    }
    const Scalar one_minus = Scalar(1) - theta;
    State result = one_minus * x + theta * (x_new + one_minus * (d2 + theta * d3));
    return result;
  }
  /// The stepper of integrate's loop (stepper.hpp). dF/dx and dF/dt are evaluated once per
  /// accepted step and kept across rejections; W is factorised once per attempt.
  template <class State>
  class Stepper {
   public:
    using Scalar = typename State::Scalar;
    static constexpr bool adaptive = true;
    static constexpr int controller_order = Rosenbrock::controller_order;
    static constexpr ControllerDefaults controller_defaults = Rosenbrock::controller_defaults;
    static constexpr bool checks_trial_end = true;

    Stepper(const IntegrateOptions<Scalar>& options, const State& x0)
        : tolerances_(options, x0.size()),
          increments_(options, x0.size()),
          jacobian_(x0.size(), x0.size()),
          w_(x0.size(), x0.size()),
          lu_(x0.size()),
          f0_(x0.size()),
          f_end_(x0.size()),
          dfdt_(x0.size()),
          jacobian_end_(x0.size(), x0.size()) {}

    const ErrorTolerances<State>& tolerances() const { return tolerances_; }
    const State& start_derivative() const { return f0_; }

    template <class System>
    EIGEN_ALWAYS_INLINE bool start(System& system, const Scalar& t, const State& x,
                                   bool /*interpolate*/, IntegrationStatistics& stats) {
      f0_ = system(t, x);
      ++stats.rhs_evaluations;
      derivatives_current_ = false;
      jacobian_ahead_ = false;
      end_evaluated_ = false;
      return all_finite(f0_);
    }

    template <class System>
    EIGEN_ALWAYS_INLINE bool attempt(System& system, const Scalar& t, const State& x,
                                     const Scalar& h, State& x_new, IntegrationStatistics& stats) {
      end_evaluated_ = false;
      if (!derivatives_current_) {
        if (!jacobian_ahead_) {
          detail::system_jacobian(system, t, x, f0_, h, increments_, jacobian_, stats);
        }
        jacobian_ahead_ = false;
        detail::system_time_derivative(system, t, x, f0_, dfdt_, stats);
        derivatives_current_ = true;
      }
      factorize<State>(h, jacobian_, lu_, w_);
      ++stats.lu_factorizations;
      // Partial pivoting makes an inf of J a pivot of W, and dividing by it gives finite,
      // wrong stages (zero components, an error estimate of 0): such an attempt fails, and
      // the next one evaluates the derivatives afresh. A NaN pivot, or an inf off the pivots,
      // gives non-finite stages, which the loop refuses as a non-finite state.
      if (NLDYN_DETAIL_UNLIKELY(!detail::finite_state(lu_.matrixLU().diagonal())) &&
          infinite_pivot()) {
        derivatives_current_ = false;
        return false;
      }
      advance(system, t, x, f0_, dfdt_, h, lu_, u_, x_new);
      stats.rhs_evaluations += stage_evaluations;
      return true;
    }

    /// Whether a pivot of W's LU is +-inf (not NaN).
    bool infinite_pivot() const {
      const auto& lu = lu_.matrixLU();
      for (Eigen::Index i = 0; i < lu.rows(); ++i) {
        if (!is_finite(lu(i, i)) && !is_nan(lu(i, i))) return true;
      }
      return false;
    }

    EIGEN_ALWAYS_INLINE Scalar error(const Scalar& /*h*/, const State& x,
                                     const State& x_new) const {
      return error_norm(u_, x, x_new, tolerances_);
    }

    /// The check of a trial's end (stepper.hpp), after error() passed. Every stage of a
    /// Rosenbrock step sees F only through W^-1, with J from the step's start: where the
    /// stiffness falls within a long step (a stiff phase that ends), that W damps every stage
    /// and the embedded estimate with them, and a step whose end is far off passes error().
    /// This evaluates F and J at the end, which the next step needs anyway (J is kept for it),
    /// and measures there the defect of the dense output, d = h F(t_new, x_new) - h x'(t_new)
    /// with h x'(t_new) = x_new - x - (D2 + D3 + D4), filtered with the end's own W = I -
    /// gamma h J_end through the lower bound ||W^-1 d|| >= ||d|| / ||W||_inf. The defect is of
    /// the order of the local error (dense output of order p - 1), so a step is rejected only
    /// when it exceeds the tolerances tenfold. Where no row of J changed by more than a
    /// quarter over the step, the start's W fits the end too and the check is skipped (0). NaN
    /// when F at the end is not finite.
    template <class System>
    Scalar end_error(System& system, const Scalar& /*t*/, const State& x, const Scalar& h,
                     const Scalar& t_new, const State& x_new, IntegrationStatistics& stats) {
      using Real = real_scalar_t<Scalar>;
      f_end_ = system(t_new, x_new);
      ++stats.rhs_evaluations;
      if (!all_finite(f_end_)) return Scalar(std::numeric_limits<Real>::quiet_NaN());
      detail::system_jacobian(system, t_new, x_new, f_end_, h, increments_, jacobian_end_, stats);
      end_evaluated_ = true;
      if (!jacobian_changed(jacobian_, jacobian_end_)) return Scalar(0);
      State defect = h * f_end_ - (x_new - x);
      for (std::size_t i = 0; i < static_cast<std::size_t>(stages); ++i) {
        Real weight = static_cast<Real>(Tableau::dense2[i]) + static_cast<Real>(Tableau::dense3[i]);
        if constexpr (detail::HasThirdDenseTerm<Tableau>::value) {
          weight += static_cast<Real>(Tableau::dense4[i]);
        }
        if (weight != 0) defect += weight * u_[i];
      }
      w_ = (-h * static_cast<Real>(Tableau::gamma)) * jacobian_end_;
      w_.diagonal().array() += Scalar(1);
      const Scalar w_norm = w_.cwiseAbs().rowwise().sum().maxCoeff();
      // A non-finite J at the end leaves the bound at 0: the next attempt's pivots see it.
      if (!is_finite(w_norm)) return Scalar(0);
      return tolerances_.norm(defect, x, x_new) / (Real(10) * w_norm);
    }

    /// Whether some row of dF/dx changed over the step by more than a quarter of its size (in
    /// the 1-norm of the row), or is not finite.
    static bool jacobian_changed(const Jacobian<State>& start, const Jacobian<State>& end) {
      using Real = real_scalar_t<Scalar>;
      for (Eigen::Index i = 0; i < start.rows(); ++i) {
        const Scalar change = (end.row(i) - start.row(i)).cwiseAbs().sum();
        if (!(change <= Real(0.25) * start.row(i).cwiseAbs().sum())) return true;
      }
      return false;
    }

    /// F at the new point starts the next step (end_error evaluated it); the interpolant does
    /// not need it.
    template <class System>
    EIGEN_ALWAYS_INLINE bool complete(System& system, const Scalar& /*t*/, const State& /*x*/,
                                      const Scalar& /*h*/, const Scalar& t_new, const State& x_new,
                                      bool last, bool /*interpolate*/,
                                      IntegrationStatistics& stats) {
      if (end_evaluated_ || last) return true;
      f_end_ = system(t_new, x_new);
      ++stats.rhs_evaluations;
      return all_finite(f_end_);
    }

    template <class System>
    EIGEN_ALWAYS_INLINE State dense_output(System& /*system*/, const Scalar& theta,
                                           const Scalar& /*t*/, const State& x, const Scalar& /*h*/,
                                           const State& x_new,
                                           IntegrationStatistics& /*stats*/) const {
      return Rosenbrock::dense_output(theta, x, x_new, u_);
    }

    EIGEN_ALWAYS_INLINE void accept_step() {
      f0_ = f_end_;
      derivatives_current_ = false;
      if (end_evaluated_) {
        jacobian_.swap(jacobian_end_);
        jacobian_ahead_ = true;
        end_evaluated_ = false;
      }
    }

    /// The stages U_i of the last attempt (forward sensitivities differentiate them).
    const Stages<State>& stage_values() const { return u_; }

   private:
    ErrorTolerances<State> tolerances_;
    detail::DifferenceIncrements<State> increments_;
    Stages<State> u_;
    Jacobian<State> jacobian_;
    Jacobian<State> w_;
    Factorization<State> lu_;
    State f0_;
    State f_end_;
    State dfdt_;
    Jacobian<State> jacobian_end_;      // dF/dx at the trial's end (end_error)
    bool derivatives_current_ = false;  // dF/dx and dF/dt belong to the step's start
    bool jacobian_ahead_ = false;       // jacobian_ is dF/dx at the next step's start
    bool end_evaluated_ = false;        // f_end_ and jacobian_end_ belong to this trial's end
  };
};

/// Rodas4 (Hairer-Wanner): L-stable, stiffly accurate, order 4(3), dense output of order 3.
/// The default for stiff problems at moderate tolerances (rtol 1e-3 to 1e-8).
using Rodas4 = Rosenbrock<tableaus::Rodas4>;

/// Rodas5P (Steinebach 2023): L-stable, stiffly accurate, order 5(4), dense output of order 4.
/// Eight stages (seven evaluations of F and one LU per step): fewer steps than Rodas4 at
/// tight tolerances (rtol 1e-6 and below).
using Rodas5P = Rosenbrock<tableaus::Rodas5P>;

}  // namespace nldyn
