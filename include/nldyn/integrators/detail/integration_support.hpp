// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The step loop's time keeping (step_loop.hpp): the fixed grid, the adaptive trial step, the
/// step-size underflow test, and the rejection of an adaptive trial.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "nldyn/core/errors.hpp"
#include "nldyn/core/scalar_traits.hpp"
#include "nldyn/integrators/control/step_size_control.hpp"
#include "nldyn/integrators/detail/codegen.hpp"
#include "nldyn/integrators/detail/domain.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"

namespace nldyn::detail {

/// A result standing at the initial point, status success until something else happens.
template <class State>
IntegrationResult<State> initial_result(const typename State::Scalar& t0, const State& x0) {
  IntegrationResult<State> result;
  result.t = t0;
  result.x = x0;
  result.failure_time = t0;
  return result;
}

/// The next trial step of an adaptive loop at time t with proposed step size h > 0.
template <class Scalar>
struct TrialStep {
  Scalar step;      ///< its size, > 0
  Scalar signed_h;  ///< direction * step
  Scalar t_new;     ///< its end, exactly t1 for the last step
  bool last;        ///< it ends the integration at t1
};

/// Plans the step; one that would leave a sliver before t1 is stretched to end on t1
/// (Hairer: within 1% of t1).
template <class Scalar>
TrialStep<Scalar> plan_trial_step(const Scalar& t, const Scalar& t1, const Scalar& h,
                                  const Scalar& direction) {
  using std::abs;
  const Scalar remaining = abs(Scalar(t1 - t));
  const bool last = Scalar(1.01) * h >= remaining;
  const Scalar step = last ? remaining : h;
  const Scalar signed_h = direction * step;
  return {step, signed_h, last ? t1 : Scalar(t + signed_h), last};
}

/// True when a step of size h no longer changes t (Hairer's test 0.1 |h| <= eps |t|).
template <class Scalar>
bool step_size_underflows(const Scalar& t, const Scalar& h) {
  using std::abs;
  using Real = real_scalar_t<Scalar>;
  return Scalar(0.1) * h <= abs(t) * std::numeric_limits<Real>::epsilon() ||
         h <= std::numeric_limits<Real>::min();
}

/// Why the last trial step of an adaptive loop was rejected.
enum class Rejection { none, error_too_large, non_finite, out_of_domain, solver_failure };

/// Why the step size underflowed: the retries after non-finite or out-of-domain trial
/// steps that located a failure, or the error test itself.
inline IntegrationStatus underflow_status(Rejection last) {
  if (last == Rejection::non_finite) return IntegrationStatus::non_finite_state;
  if (last == Rejection::out_of_domain) return IntegrationStatus::domain_left;
  if (last == Rejection::solver_failure) return IntegrationStatus::solver_failure;
  return IntegrationStatus::step_size_underflow;
}

/// The verdict on a rejected adaptive trial step (a failed Newton solve, a non-finite result
/// or derivative, a state outside the model's domain, or an error norm above 1), with the
/// retry size in `h`. Out of line, and called from one place (codegen.hpp, "rejection").
template <class System, class State, class Scalar>
EIGEN_DONT_INLINE Rejection reject_trial_step(const System& system, const State& x_new, bool solved,
                                              bool finite, const Scalar& err, const Scalar& step,
                                              PIController<Scalar>& controller,
                                              IntegrationStatistics& stats, Scalar& h) {
  Rejection verdict = Rejection::error_too_large;
  if (!solved) {
    verdict = Rejection::solver_failure;
  } else if (!finite || !is_finite(err)) {
    verdict = Rejection::non_finite;
  } else if (!inside_domain(system, x_new)) {
    verdict = Rejection::out_of_domain;
  }
  ++stats.rejected_steps;
  if (verdict == Rejection::error_too_large) {
    h = controller.after_reject(step, err);
  } else {
    h = (verdict == Rejection::solver_failure ? Scalar(0.25) : Scalar(0.1)) * step;
    controller.after_reject(step, Scalar(10));  // remember the rejection: no growth next
  }
  return verdict;
}

/// Number of fixed steps of size dt from t0 to t1 (t1 != t0): a span that is a whole
/// number of steps up to the rounding of t0, t1 and dt takes exactly that many, so that the
/// last lands on t1 instead of adding a sliver step; otherwise the last step is shortened.
/// The rounding of t1 - t0 is relative to max(|t0|, |t1|), not to the span: one step of
/// 1e-3 at t = 1e4 has a span 1e-9 off in relative terms.
template <class Scalar>
NLDYN_DETAIL_ALWAYS_INLINE std::int64_t fixed_step_count(const Scalar& t0, const Scalar& t1,
                                                         const Scalar& dt) {
  using Real = real_scalar_t<Scalar>;
  using std::abs;
  const Real span = abs(value_of(t1) - value_of(t0));
  const Real ratio = span / value_of(dt);
  require(ratio <= Real(9007199254740992.0),
          "nldyn::integrate: |t1 - t0| / options.dt (the number of fixed steps)", ratio,
          "finite and at most 2^53");
  // Rounded by an integer conversion (floor, for ratio >= 0): std::round and std::ceil are
  // library calls on x86-64 without SSE4.1, and this runs once per integrate call.
  const Real below = static_cast<Real>(static_cast<std::int64_t>(ratio));
  const Real nearest = ratio - below < Real(0.5) ? below : below + 1;
  const Real magnitude = std::max(abs(value_of(t0)), abs(value_of(t1)));
  const Real eps = std::numeric_limits<Real>::epsilon();
  const Real slack = 64 * eps * (std::max(nearest, Real(1)) + magnitude / value_of(dt));
  const Real steps = abs(ratio - nearest) <= slack ? nearest : (ratio == below ? below : below + 1);
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(steps));
}

}  // namespace nldyn::detail
