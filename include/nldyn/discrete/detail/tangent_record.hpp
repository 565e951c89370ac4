// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// What every forward-sensitivity stepper keeps besides its method's stepper: the tangent at
/// the last accepted point and the trial's, the tangents at the `t_eval` samples passed so
/// far, the refusal of a non-finite tangent and the tangent's share of the error test.

#include <cmath>
#include <cstddef>
#include <vector>

#include "nldyn/core/scalar_traits.hpp"
#include "nldyn/discrete/tangent.hpp"
#include "nldyn/integrators/control/step_size_control.hpp"
#include "nldyn/integrators/integrate_options.hpp"

namespace nldyn::detail {

template <class Model, TangentColumns Columns>
class TangentRecord {
  using Layout = TangentLayout<Model, Columns>;
  using State = typename Model::State;

 public:
  using Scalar = typename Model::Scalar;
  using Tangent = typename Layout::Matrix;

  /// `include_in_error_test`: the tangent's embedded error enters the step's error norm
  /// (as CVODES's errconS), with the tolerances of the tangent's row.
  TangentRecord(const IntegrateOptions<Scalar>& options, const State& x0, const Scalar& t0,
                bool include_in_error_test)
      : t_eval_(options.t_eval),
        include_in_error_test_(include_in_error_test),
        tolerances_(options, x0.size()),
        tangent_(Layout::initial()) {
    samples_.reserve(t_eval_.size());
    while (next_sample_ < t_eval_.size() && t_eval_[next_sample_] == t0) {
      samples_.push_back(tangent_);
      ++next_sample_;
    }
  }

  bool include_in_error_test() const { return include_in_error_test_; }

  /// The state's error norm or, when the tangent enters the error test, the larger of it and
  /// the norm of the tangent's error `estimate`, weighted by atol_i + rtol_i max(|T_ij|,
  /// |T+_ij|). A NaN of either reaches the loop.
  Scalar error(const Scalar& state_error, const Tangent& estimate) const {
    if (!include_in_error_test_) return state_error;
    using std::abs;
    using std::max;
    using std::sqrt;
    using Real = real_scalar_t<Scalar>;
    Scalar sum(0);
    for (Eigen::Index i = 0; i < estimate.rows(); ++i) {
      for (Eigen::Index j = 0; j < estimate.cols(); ++j) {
        const Scalar scale =
            tolerances_.atol(i) +
            tolerances_.rtol(i) * max(Scalar(abs(tangent_(i, j))), Scalar(abs(tangent_new_(i, j))));
        const Scalar ratio = estimate(i, j) / scale;
        sum += ratio * ratio;
      }
    }
    const Scalar tangent_error = sqrt(sum / static_cast<Real>(estimate.size()));
    // max() would drop a NaN; the loop must see it.
    if (!(tangent_error == tangent_error)) return tangent_error;
    return max(state_error, tangent_error);
  }

  /// Whether the trial's tangent is finite; a step whose tangent is not is refused, as the
  /// loop refuses a non-finite state, and remembered as refused for its tangent.
  bool trial_finite() {
    tangent_refused_ = !all_finite(tangent_new_);
    return !tangent_refused_;
  }

  /// Commits the accepted step (t, h)'s tangent, and the tangents at the samples inside it
  /// from `tangent_at(theta)`, theta = (t_s - t) / h.
  template <class TangentAt>
  void accept(const Scalar& t, const Scalar& h, TangentAt&& tangent_at) {
    const Scalar t_new = t + h;
    while (next_sample_ < t_eval_.size() && within_step(t_eval_[next_sample_], t, h, t_new)) {
      const Scalar ts = t_eval_[next_sample_];
      if (ts == t_new) {
        samples_.push_back(tangent_new_);
      } else {
        samples_.push_back(tangent_at((ts - t) / h));
      }
      ++next_sample_;
    }
    tangent_ = tangent_new_;
  }

  /// T at the last accepted point, and T+ of the current trial.
  const Tangent& tangent() const { return tangent_; }
  Tangent& trial() { return tangent_new_; }
  const Tangent& trial() const { return tangent_new_; }
  /// The tangents at the samples up to the last accepted point.
  const std::vector<Tangent>& samples() const { return samples_; }
  /// Whether the last step refused was refused for its tangent.
  bool tangent_refused() const { return tangent_refused_; }

 private:
  static bool within_step(const Scalar& ts, const Scalar& t, const Scalar& h, const Scalar& t_new) {
    return h > Scalar(0) ? (ts > t && ts <= t_new) : (ts < t && ts >= t_new);
  }

  const std::vector<Scalar>& t_eval_;
  bool include_in_error_test_;
  ErrorTolerances<State> tolerances_;
  Tangent tangent_;
  Tangent tangent_new_ = Tangent::Zero();
  std::vector<Tangent> samples_;
  std::size_t next_sample_ = 0;
  bool tangent_refused_ = false;
};

}  // namespace nldyn::detail
