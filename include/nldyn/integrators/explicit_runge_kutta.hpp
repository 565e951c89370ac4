// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The one engine behind every explicit Runge-Kutta method in nldyn: it runs any tableau
/// that satisfies butcher_tableau.hpp. Stage sums are unrolled at compile time with zero
/// coefficients skipped; for small fixed-size states they are also written per component
/// in plain scalar arithmetic, which keeps the state out of SIMD registers (packing a 2- or
/// 4-element state serialises the latency-bound sin/cos chains of the stages; see
/// BENCHMARKS.md), while the public interface stays in Eigen types.

#include <array>
#include <type_traits>

#include <Eigen/Core>

#include "nldyn/core/scalar_traits.hpp"
#include "nldyn/integrators/butcher_tableau.hpp"
#include "nldyn/integrators/detail/state_copy.hpp"
#include "nldyn/integrators/detail/static_for.hpp"
#include "nldyn/integrators/hermite_interpolation.hpp"
#include "nldyn/integrators/step_size_control.hpp"
#include "nldyn/integrators/tableaus/bogacki_shampine32.hpp"
#include "nldyn/integrators/tableaus/dormand_prince54.hpp"
#include "nldyn/integrators/tableaus/dormand_prince853.hpp"
#include "nldyn/integrators/tableaus/fixed_step.hpp"
#include "nldyn/integrators/tableaus/tsitouras54.hpp"
#include "nldyn/integrators/tableaus/verner76.hpp"
#include "nldyn/integrators/tableaus/verner98.hpp"

namespace nldyn {

namespace detail {

template <class Tableau>
constexpr int total_stages() {
  if constexpr (HasDenseOutput<Tableau>::value) {
    return Tableau::dense_stages;
  } else {
    return Tableau::stages;
  }
}

template <class Tableau>
constexpr bool dense_row_is_zero(int j) {
  for (int q = 0; q < Tableau::dense_degree; ++q) {
    if (Tableau::dense[j][q] != 0) return false;
  }
  return true;
}

template <class Row>
constexpr int first_nonzero_weight() {
  for (int j = 0; j < Row::count; ++j) {
    if (Row::weight(j) != 0) return j;
  }
  return Row::count;
}

template <class Row>
constexpr int nonzero_weights() {
  int count = 0;
  for (int j = 0; j < Row::count; ++j) count += Row::weight(j) != 0 ? 1 : 0;
  return count;
}

/// Keeps one component's value out of the compiler's SLP vectoriser: without it GCC and Clang
/// pack the components of a small state into one SIMD register, which makes every component
/// of the next stage wait for the slowest one (a sin or a division) and costs 15-30% on the
/// pendulum and the cart-pole (BENCHMARKS.md). Emits no instruction.
/// The constraint names a floating-point register ("x" on x86, "w" on Arm): with a choice that
/// includes memory, as in EIGEN_OPTIMIZATION_BARRIER, Clang stores and reloads the value.
template <class Scalar>
EIGEN_ALWAYS_INLINE void keep_scalar(Scalar& value) {
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__SSE2__) || defined(__aarch64__))
  if constexpr (std::is_same_v<Scalar, double> || std::is_same_v<Scalar, float>) {
#if defined(__SSE2__)
    __asm__("" : "+x"(value));
#else
    __asm__("" : "+w"(value));
#endif
    return;
  }
#endif
  (void)value;
}

/// out = base + h * sum_j Row::weight(j) k[j], or h * sum_j ... when `base` is null.
template <class T>
struct NonDeduced {
  using type = T;
};

template <class Row, class State, class Stages>
EIGEN_ALWAYS_INLINE void combine_stages(State& out, const typename NonDeduced<State>::type* base,
                                        const typename State::Scalar& h, const Stages& k) {
  using Scalar = typename State::Scalar;
  using Real = real_scalar_t<Scalar>;
  constexpr int first = first_nonzero_weight<Row>();
  if constexpr (first == Row::count) {
    if (base != nullptr) {
      out = *base;
    } else {
      out.setZero();
    }
  } else if constexpr (combine_per_component<State> && nonzero_weights<Row>() == 1) {
    // One stage (every row of RK4, and the first rows of most tableaus): h * weight is
    // shared by the components, one multiplication and one addition each.
    const Scalar hw = h * static_cast<Real>(Row::weight(first));
    static_for<0, State::SizeAtCompileTime>([&](auto component) NLDYN_DETAIL_INLINE_LAMBDA {
      constexpr Eigen::Index n = decltype(component)::value;
      Scalar value =
          base != nullptr ? Scalar((*base)(n) + hw * k[first](n)) : Scalar(hw * k[first](n));
      keep_scalar(value);
      out(n) = value;
    });
  } else if constexpr (combine_per_component<State>) {
    // base + sum_j (h a_j) k_j accumulated in stage order, so that the newest stage enters
    // last: everything else is summed while F of that stage is still being evaluated, and
    // one multiply and one add separate it from the next stage's argument (summing the
    // a_j k_j first and scaling by h afterwards put two more operations on that critical
    // path, about 7 cycles per stage; BENCHMARKS.md). The products h a_j are shared by
    // the components.
    static_for<0, State::SizeAtCompileTime>([&](auto component) NLDYN_DETAIL_INLINE_LAMBDA {
      constexpr Eigen::Index n = decltype(component)::value;
      const Scalar h_first = h * static_cast<Real>(Row::weight(first));
      Scalar value = base != nullptr ? Scalar((*base)(n) + h_first * k[first](n))
                                     : Scalar(h_first * k[first](n));
      static_for<first + 1, Row::count>([&](auto stage) NLDYN_DETAIL_INLINE_LAMBDA {
        constexpr int j = decltype(stage)::value;
        if constexpr (Row::weight(j) != 0) {
          value += Scalar(h * static_cast<Real>(Row::weight(j))) * k[j](n);
        }
      });
      keep_scalar(value);
      out(n) = value;
    });
  } else {
    out = (h * static_cast<Real>(Row::weight(first))) * k[first];
    static_for<first + 1, Row::count>([&](auto stage) NLDYN_DETAIL_INLINE_LAMBDA {
      constexpr int j = decltype(stage)::value;
      if constexpr (Row::weight(j) != 0) out += (h * static_cast<Real>(Row::weight(j))) * k[j];
    });
    if (base != nullptr) out += *base;
  }
}

}  // namespace detail

/// An explicit Runge-Kutta method given by `Tableau`. A small value type with no state:
/// the integrate functions own the stage storage, so one stepper object may serve many
/// integrations at once.
template <class Tableau>
class ExplicitRungeKutta {
  static_assert(detail::tableau_is_consistent<Tableau>(),
                "the Butcher tableau is inconsistent: a must be strictly lower triangular with "
                "row sums equal to c, b must sum to 1, error weights to 0, and an FSAL "
                "tableau's last row of a must equal b");

 public:
  using tableau_type = Tableau;
  static constexpr int stages = Tableau::stages;
  static constexpr int order = Tableau::order;
  static constexpr bool has_error_estimate = has_error_estimate_v<Tableau>;
  static constexpr bool fsal = is_fsal_v<Tableau>;
  static constexpr bool has_dense_output = has_dense_output_v<Tableau>;
  static constexpr const char* name = Tableau::name;
  /// Stages of one step plus those evaluated only for dense output (DOP853's three).
  static constexpr int total_stages = detail::total_stages<Tableau>();
  /// Order of the dense output: the method's own interpolant, else cubic Hermite, which
  /// is of order 3 but no better than the method's own end points.
  static constexpr int dense_output_order = [] {
    if constexpr (has_dense_output_v<Tableau>) {
      return Tableau::dense_order;
    } else {
      return Tableau::order < 3 ? Tableau::order : 3;
    }
  }();
  /// Order p of the error estimate as the step-size controller sees it (h^(p+1) local
  /// error): the embedded order; for DOP853's combined estimator, 7 as in Hairer's code.
  static constexpr int controller_order = [] {
    if constexpr (detail::HasThirdOrderEstimator<Tableau>::value) {
      return Tableau::order - 1;
    } else if constexpr (has_error_estimate_v<Tableau>) {
      return Tableau::error_order;
    } else {
      return Tableau::order;
    }
  }();
  /// The controller: PI gain beta 0.04 as in Hairer's DOPRI5, for every pair; h held for
  /// changes under 5% down or 10% up (StepSizeControl::hold_low). Hairer's DOP853 defaults
  /// to beta = 0, but with it DOP853 rejected 18% of its steps on the pendulum, cart-pole and
  /// Duffing work-precision runs, and 0.04 took 11% fewer evaluations (BENCHMARKS.md).
  static constexpr ControllerDefaults controller_defaults{0.04, 0.95, 1.1};

  template <class State>
  using Stages = std::array<State, total_stages>;

  /// Computes the stages k[1], ..., k[s-1] of the step (t, x) -> t + h, given
  /// k[0] = F(t, x), and the new state x_new. For an FSAL tableau the last stage is
  /// F(t + h, x_new), ready to be the next step's k[0]. Calls F exactly s - 1 times.
  template <class System, class State>
  EIGEN_ALWAYS_INLINE static void advance(System& system, const typename State::Scalar& t,
                                          const State& x, const typename State::Scalar& h,
                                          Stages<State>& k, State& x_new) {
    using Real = real_scalar_t<typename State::Scalar>;
    detail::static_for<1, Tableau::stages>([&](auto stage) NLDYN_DETAIL_INLINE_LAMBDA {
      constexpr int i = decltype(stage)::value;
      State& argument = (fsal && i == Tableau::stages - 1) ? x_new : k[i];
      detail::combine_stages<detail::StageRow<Tableau, i>>(argument, &x, h, k);
      detail::copy_state(k[i], system(t + static_cast<Real>(Tableau::c[i]) * h, argument));
    });
    if constexpr (!fsal) detail::combine_stages<detail::SolutionWeights<Tableau>>(x_new, &x, h, k);
  }

  /// The embedded error estimate h * sum_j e_j k_j of the step whose stages are `k`.
  template <class State>
  static void error_estimate(const typename State::Scalar& h, const Stages<State>& k,
                             State& error) {
    static_assert(has_error_estimate, "this Runge-Kutta method has no embedded error estimate");
    detail::combine_stages<detail::ErrorWeights<Tableau>>(error, nullptr, h, k);
  }

  /// The error norm of the step (x -> x_new, stages k) that the step-size controller
  /// compares with 1. For most pairs the RMS norm of h sum_j e_j k_j. For DOP853, Hairer's
  /// combination of the fifth-order estimate err5 = h sum e_j k_j and the third-order
  /// err3 = h sum e3_j k_j: ||err5||^2 / sqrt(||err5||^2 + 0.01 ||err3||^2) (in scaled
  /// sums), which behaves like the 5th-order estimate on smooth problems but avoids
  /// accepting steps that the 5th-order estimate alone misjudges.
  template <class State>
  static typename State::Scalar error_norm(const typename State::Scalar& h, const Stages<State>& k,
                                           const State& x, const State& x_new,
                                           const ErrorTolerances<State>& tolerances) {
    using Scalar = typename State::Scalar;
    using Real = real_scalar_t<Scalar>;
    using std::abs;
    using std::sqrt;
    if constexpr (detail::HasThirdOrderEstimator<Tableau>::value) {
      State err5;
      State err3;
      detail::combine_stages<detail::ErrorWeights<Tableau>>(err5, nullptr, Scalar(1), k);
      detail::combine_stages<detail::ThirdOrderErrorWeights<Tableau>>(err3, nullptr, Scalar(1), k);
      Scalar sum5(0);
      Scalar sum3(0);
      for (Eigen::Index i = 0; i < x.size(); ++i) {
        const Scalar sc = tolerances.scale(i, x, x_new);
        sum5 += (err5(i) / sc) * (err5(i) / sc);
        sum3 += (err3(i) / sc) * (err3(i) / sc);
      }
      Scalar denominator = sum5 + Scalar(Real(0.01)) * sum3;
      if (!(denominator > Scalar(0))) denominator = Scalar(1);
      return Scalar(abs(h)) * sum5 / sqrt(static_cast<Real>(x.size()) * denominator);
    } else {
      State error;
      error_estimate(h, k, error);
      return tolerances.norm(error, x, x_new);
    }
  }

  /// Evaluates the stages that only the dense output needs (none for most methods); the
  /// step's stages k[0..stages-1] must be complete. Returns the number of F evaluations.
  template <class System, class State>
  static int complete_dense_stages(System& system, const typename State::Scalar& t, const State& x,
                                   const typename State::Scalar& h, Stages<State>& k) {
    if constexpr (detail::HasExtraDenseStages<Tableau>::value) {
      using Real = real_scalar_t<typename State::Scalar>;
      State argument;
      detail::static_for<Tableau::stages, total_stages>([&](auto stage) NLDYN_DETAIL_INLINE_LAMBDA {
        constexpr int i = decltype(stage)::value;
        detail::combine_stages<detail::ExtraStageRow<Tableau, i>>(argument, &x, h, k);
        k[i] = system(t + static_cast<Real>(Tableau::c_extra[i - Tableau::stages]) * h, argument);
      });
      return total_stages - Tableau::stages;
    } else {
      (void)system, (void)t, (void)x, (void)h, (void)k;
      return 0;
    }
  }

  /// Whether the stages that only the dense output uses are all finite (true when there are
  /// none); `k` as completed by complete_dense_stages.
  template <class State>
  static bool dense_stages_finite(const Stages<State>& k) {
    for (int i = Tableau::stages; i < total_stages; ++i) {
      if (!all_finite(k[static_cast<std::size_t>(i)])) return false;
    }
    return true;
  }

  /// x(t + theta h) for theta in [0, 1] within the step (t, x) -> (t + h, x_new) whose
  /// stages are k (dense stages completed) and whose end derivative is f_new. Uses the
  /// method's interpolant, or cubic Hermite when it has none.
  template <class State>
  static State dense_output(const typename State::Scalar& theta, const typename State::Scalar& h,
                            const State& x, const State& x_new, const Stages<State>& k,
                            const State& f_new) {
    using Scalar = typename State::Scalar;
    using Real = real_scalar_t<Scalar>;
    if constexpr (has_dense_output_v<Tableau>) {
      (void)x_new, (void)f_new;
      State sum = State::Zero(x.size());
      detail::static_for<0, total_stages>([&](auto stage) NLDYN_DETAIL_INLINE_LAMBDA {
        constexpr int j = decltype(stage)::value;
        if constexpr (!detail::dense_row_is_zero<Tableau>(j)) {
          // b_j(theta) = theta (d_0 + theta (d_1 + ...)) by Horner's rule.
          Scalar weight = static_cast<Real>(Tableau::dense[j][Tableau::dense_degree - 1]);
          for (int q = Tableau::dense_degree - 2; q >= 0; --q) {
            weight = static_cast<Real>(Tableau::dense[j][q]) + theta * weight;
          }
          sum += (theta * weight) * k[j];
        }
      });
      return x + h * sum;
    } else {
      return hermite_interpolate<State>(theta, h, x, x_new, k[0], f_new);
    }
  }

  /// One step of size h from (t, x): s evaluations of F.
  template <class System, class State>
  static State step(System& system, const typename State::Scalar& t, const State& x,
                    const typename State::Scalar& h) {
    Stages<State> k;
    k[0] = system(t, x);
    State x_new;
    advance(system, t, x, h, k, x_new);
    return x_new;
  }
};

/// Explicit Euler, order 1 (fixed step).
using ExplicitEuler = ExplicitRungeKutta<tableaus::Euler>;
/// Heun's method, order 2 (fixed step).
using Heun = ExplicitRungeKutta<tableaus::Heun>;
/// Explicit midpoint rule, order 2 (fixed step).
using ExplicitMidpoint = ExplicitRungeKutta<tableaus::Midpoint>;
/// Ralston's method, order 3 (fixed step).
using Ralston3 = ExplicitRungeKutta<tableaus::Ralston3>;
/// The classic Runge-Kutta method, order 4 (fixed step).
using RungeKutta4 = ExplicitRungeKutta<tableaus::ClassicRungeKutta4>;
/// Kutta's 3/8 rule, order 4 (fixed step).
using ThreeEighthsRule = ExplicitRungeKutta<tableaus::ThreeEighthsRule>;

/// Bogacki-Shampine 3(2), FSAL, Hermite dense output (adaptive; loose tolerances).
using BogackiShampine32 = ExplicitRungeKutta<tableaus::BogackiShampine32>;
/// Dormand-Prince 5(4), FSAL, 4th-order dense output (adaptive; the general default).
using DormandPrince54 = ExplicitRungeKutta<tableaus::DormandPrince54>;
/// Tsitouras 5(4), FSAL, 4th-order dense output (adaptive; often cheaper than DP5).
using Tsitouras54 = ExplicitRungeKutta<tableaus::Tsitouras54>;
/// Hairer's DOP853, 8th order with 7th-order dense output (adaptive; tight tolerances).
using DormandPrince853 = ExplicitRungeKutta<tableaus::DormandPrince853>;
/// Verner's 7(6) pair with 6th-order dense output (adaptive; moderate accuracy, where its
/// 10 evaluations per step can beat DOP853's 12 and Verner 9(8)'s 16).
using Verner76 = ExplicitRungeKutta<tableaus::Verner76>;
/// Verner's 9(8) pair with 8th-order dense output (adaptive; the tightest tolerances, where
/// it needs fewer evaluations than DOP853 for the same error).
using Verner98 = ExplicitRungeKutta<tableaus::Verner98>;

}  // namespace nldyn
