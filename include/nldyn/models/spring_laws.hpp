// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Spring laws F_sp = g(y), g(0) = 0, of the mass-spring family (Khalil section A.2): linear,
/// softening and hardening. Each law is a small value type that knows its force g(y), its
/// local stiffness g'(y), its potential energy V(y) (V' = g, V(0) = 0), its domain of
/// validity, the displacements where it exerts a given force, and how to `cast<T>()` itself
/// to another scalar type. They are the `Spring` argument of `MassSpring` (mass_spring.hpp).
///
/// Each law's parameters form a vector p (`parameter_dim`, `ParameterVector`, in the order of
/// `parameter_names`): (stiffness) for the linear spring, (stiffness, nonlinearity) = (k, a)
/// for the cubic ones; `parameter_vector()`, `from_parameter_vector(p)` (validated as the
/// constructor validates) and `force_parameter_derivatives(y)` = dg/dp, which the mass-spring
/// models' df/dp is built from.

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "nldyn/core/errors.hpp"
#include "nldyn/core/fixed_capacity_list.hpp"
#include "nldyn/core/scalar_traits.hpp"

namespace nldyn {

/// A set of displacements [lower, upper] [m]; an end at the open boundary of a spring's domain
/// is excluded (`*_included` false).
template <class Scalar>
struct DisplacementInterval {
  Scalar lower;
  Scalar upper;
  bool lower_included = true;
  bool upper_included = true;
};

namespace detail {
// Root of the increasing (`increasing` true) or decreasing function `g(y) - target` on
// [lo, hi], which must bracket it, by bisection to the last representable bit. Used off the
// hot path (equilibria), where robustness near a double root matters more than speed.
template <class Scalar, class Function>
Scalar bisect_monotone(const Function& g, const Scalar& target, Scalar lo, Scalar hi,
                       bool increasing) {
  for (int iteration = 0; iteration < 400; ++iteration) {
    const Scalar mid = (lo + hi) / Scalar(2);
    if (!(lo < mid && mid < hi)) break;  // lo and hi are adjacent numbers
    const bool below = increasing ? g(mid) < target : g(mid) > target;
    if (below) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  using std::abs;
  return abs(g(lo) - target) <= abs(g(hi) - target) ? lo : hi;
}

// The nonlinearity a of the hardening and softening laws: finite, >= 0, and with 3 a^2 finite,
// since g = k (1 -+ a^2 y^2) y and g' = k (1 -+ 3 a^2 y^2) (inf would make g'(0) = inf * 0).
template <class Scalar>
void require_nonlinearity(const char* law, const Scalar& a) {
  const auto name = parameter_name(law, "a", "nonlinearity [1/m]");
  require_non_negative(name, a);
  require(is_finite(Scalar(Scalar(3) * a * a)), name, a, "finite and >= 0 with 3 a^2 finite");
}

}  // namespace detail

/// Linear spring g(y) = k y, V(y) = k y^2 / 2.
template <class ScalarType = double>
class LinearSpring {
 public:
  using Scalar = ScalarType;
  /// The law holds for every displacement.
  static constexpr bool has_domain = false;

  /// Throws std::invalid_argument unless the stiffness k [N/m] is finite and > 0.
  explicit LinearSpring(const Scalar& stiffness = Scalar(1)) : stiffness_(stiffness) {
    detail::require_positive(detail::parameter_name("LinearSpring", "k", "stiffness [N/m]"),
                             stiffness);
  }

  const Scalar& stiffness() const { return stiffness_; }

  /// p = (stiffness) = (k [N/m]).
  static constexpr int parameter_dim = 1;
  using ParameterVector = Eigen::Matrix<Scalar, parameter_dim, 1>;
  static constexpr std::array<const char*, parameter_dim> parameter_names{"stiffness"};
  ParameterVector parameter_vector() const { return ParameterVector(stiffness_); }
  /// The spring of p; throws std::invalid_argument as the constructor does.
  static LinearSpring from_parameter_vector(const ParameterVector& p) { return LinearSpring(p(0)); }
  /// dg/dp = (dg/dk) = (y).
  ParameterVector force_parameter_derivatives(const Scalar& y) const { return ParameterVector(y); }

  /// g(y) = k y [N].
  Scalar force(const Scalar& y) const { return stiffness_ * y; }
  /// g'(y) = k [N/m].
  Scalar force_derivative(const Scalar& /*y*/) const { return stiffness_; }
  /// V(y) = k y^2 / 2 [J].
  Scalar potential_energy(const Scalar& y) const { return stiffness_ * y * y / Scalar(2); }
  bool in_domain(const Scalar& /*y*/) const { return true; }
  /// Same as `force`: the law has no domain limit.
  Scalar checked_force(const Scalar& y) const { return force(y); }

  /// The displacements with g(y) = force: y = force / k.
  FixedCapacityList<Scalar, 2> displacements_with_force(const Scalar& force) const {
    FixedCapacityList<Scalar, 2> result;
    result.push_back(force / stiffness_);
    return result;
  }
  /// All y with lower <= g(y) <= upper: [lower / k, upper / k] (empty when lower > upper).
  FixedCapacityList<DisplacementInterval<Scalar>, 3> displacements_with_force_in(
      const Scalar& lower, const Scalar& upper) const {
    FixedCapacityList<DisplacementInterval<Scalar>, 3> result;
    if (lower <= upper) result.push_back({lower / stiffness_, upper / stiffness_});
    return result;
  }

  template <class NewScalar>
  LinearSpring<NewScalar> cast() const {
    return LinearSpring<NewScalar>(NewScalar(stiffness_));
  }

 private:
  Scalar stiffness_;
};

/// Hardening spring g(y) = k (1 + a^2 y^2) y, V(y) = k y^2 / 2 + k a^2 y^4 / 4 (Khalil A.2;
/// the spring of Duffing's equation (A.5)). a = 0 is the linear spring.
template <class ScalarType = double>
class HardeningSpring {
 public:
  using Scalar = ScalarType;
  static constexpr bool has_domain = false;

  /// Throws std::invalid_argument unless k [N/m] is finite and > 0 and a [1/m] finite, >= 0.
  explicit HardeningSpring(const Scalar& stiffness = Scalar(1),
                           const Scalar& nonlinearity = Scalar(0))
      : stiffness_(stiffness), nonlinearity_(nonlinearity) {
    detail::require_positive(detail::parameter_name("HardeningSpring", "k", "stiffness [N/m]"),
                             stiffness);
    detail::require_nonlinearity("HardeningSpring", nonlinearity);
  }

  const Scalar& stiffness() const { return stiffness_; }
  const Scalar& nonlinearity() const { return nonlinearity_; }

  /// p = (stiffness, nonlinearity) = (k [N/m], a [1/m]).
  static constexpr int parameter_dim = 2;
  using ParameterVector = Eigen::Matrix<Scalar, parameter_dim, 1>;
  static constexpr std::array<const char*, parameter_dim> parameter_names{"stiffness",
                                                                          "nonlinearity"};
  ParameterVector parameter_vector() const { return ParameterVector(stiffness_, nonlinearity_); }
  /// The spring of p; throws std::invalid_argument as the constructor does.
  static HardeningSpring from_parameter_vector(const ParameterVector& p) {
    return HardeningSpring(p(0), p(1));
  }
  /// dg/dp = (dg/dk, dg/da) = ((1 + a^2 y^2) y, 2 k a y^3).
  ParameterVector force_parameter_derivatives(const Scalar& y) const {
    const Scalar y3 = y * y * y;
    return ParameterVector(y + nonlinearity_ * nonlinearity_ * y3,
                           Scalar(2) * stiffness_ * nonlinearity_ * y3);
  }

  /// g(y) = k (1 + a^2 y^2) y [N].
  Scalar force(const Scalar& y) const {
    const Scalar a2 = nonlinearity_ * nonlinearity_;
    return stiffness_ * (Scalar(1) + a2 * y * y) * y;
  }
  /// g'(y) = k (1 + 3 a^2 y^2) [N/m], >= k.
  Scalar force_derivative(const Scalar& y) const {
    const Scalar a2 = nonlinearity_ * nonlinearity_;
    return stiffness_ * (Scalar(1) + Scalar(3) * a2 * y * y);
  }
  /// V(y) = k y^2 / 2 + k a^2 y^4 / 4 [J].
  Scalar potential_energy(const Scalar& y) const {
    const Scalar a2 = nonlinearity_ * nonlinearity_;
    const Scalar y2 = y * y;
    return stiffness_ * y2 * (Scalar(2) + a2 * y2) / Scalar(4);
  }
  bool in_domain(const Scalar& /*y*/) const { return true; }
  Scalar checked_force(const Scalar& y) const { return force(y); }

  /// The one displacement with g(y) = force (g is strictly increasing onto the reals).
  FixedCapacityList<Scalar, 2> displacements_with_force(const Scalar& force) const {
    FixedCapacityList<Scalar, 2> result;
    result.push_back(inverse(force));
    return result;
  }
  /// All y with lower <= g(y) <= upper: [g^-1(lower), g^-1(upper)].
  FixedCapacityList<DisplacementInterval<Scalar>, 3> displacements_with_force_in(
      const Scalar& lower, const Scalar& upper) const {
    FixedCapacityList<DisplacementInterval<Scalar>, 3> result;
    if (lower <= upper) result.push_back({inverse(lower), inverse(upper)});
    return result;
  }

  template <class NewScalar>
  HardeningSpring<NewScalar> cast() const {
    return HardeningSpring<NewScalar>(NewScalar(stiffness_), NewScalar(nonlinearity_));
  }

 private:
  Scalar inverse(const Scalar& target) const {
    using std::abs;
    if (nonlinearity_ == Scalar(0)) return target / stiffness_;
    // |g(y)| >= k |y|, so the root lies in [-|F|/k, |F|/k].
    const Scalar bound = abs(target) / stiffness_;
    return detail::bisect_monotone([&](const Scalar& y) { return force(y); }, target,
                                   Scalar(-bound), bound, true);
  }

  Scalar stiffness_;
  Scalar nonlinearity_;
};

/// Softening spring g(y) = k (1 - a^2 y^2) y, V(y) = k y^2 / 2 - k a^2 y^4 / 4 (Khalil A.2),
/// valid only for |a y| < 1. It pulls back toward 0 throughout its domain, but its stiffness
/// g'(y) = k (1 - 3 a^2 y^2) is negative for |a y| > 1/sqrt(3), where g peaks at
/// +-(2/3) k y_peak, y_peak = 1 / (sqrt(3) a). a = 0 is the linear spring.
///
/// `force` evaluates the polynomial without checking (the fast path the model's f uses, with
/// `in_domain` as its precondition); `checked_force` throws std::domain_error outside.
template <class ScalarType = double>
class SofteningSpring {
 public:
  using Scalar = ScalarType;
  /// The law holds only for |a y| < 1: `in_domain` is its predicate.
  static constexpr bool has_domain = true;

  /// Throws std::invalid_argument unless k [N/m] is finite and > 0 and a [1/m] finite, >= 0.
  explicit SofteningSpring(const Scalar& stiffness = Scalar(1),
                           const Scalar& nonlinearity = Scalar(0))
      : stiffness_(stiffness), nonlinearity_(nonlinearity) {
    detail::require_positive(detail::parameter_name("SofteningSpring", "k", "stiffness [N/m]"),
                             stiffness);
    detail::require_nonlinearity("SofteningSpring", nonlinearity);
  }

  const Scalar& stiffness() const { return stiffness_; }
  const Scalar& nonlinearity() const { return nonlinearity_; }

  /// p = (stiffness, nonlinearity) = (k [N/m], a [1/m]).
  static constexpr int parameter_dim = 2;
  using ParameterVector = Eigen::Matrix<Scalar, parameter_dim, 1>;
  static constexpr std::array<const char*, parameter_dim> parameter_names{"stiffness",
                                                                          "nonlinearity"};
  ParameterVector parameter_vector() const { return ParameterVector(stiffness_, nonlinearity_); }
  /// The spring of p; throws std::invalid_argument as the constructor does.
  static SofteningSpring from_parameter_vector(const ParameterVector& p) {
    return SofteningSpring(p(0), p(1));
  }
  /// dg/dp = (dg/dk, dg/da) = ((1 - a^2 y^2) y, -2 k a y^3).
  ParameterVector force_parameter_derivatives(const Scalar& y) const {
    const Scalar y3 = y * y * y;
    return ParameterVector(y - nonlinearity_ * nonlinearity_ * y3,
                           Scalar(-2) * stiffness_ * nonlinearity_ * y3);
  }

  /// g(y) = k (1 - a^2 y^2) y [N]; precondition in_domain(y) (unchecked).
  Scalar force(const Scalar& y) const {
    const Scalar a2 = nonlinearity_ * nonlinearity_;
    return stiffness_ * (Scalar(1) - a2 * y * y) * y;
  }
  /// g'(y) = k (1 - 3 a^2 y^2) [N/m]; precondition in_domain(y).
  Scalar force_derivative(const Scalar& y) const {
    const Scalar a2 = nonlinearity_ * nonlinearity_;
    return stiffness_ * (Scalar(1) - Scalar(3) * a2 * y * y);
  }
  /// V(y) = k y^2 / 2 - k a^2 y^4 / 4 [J]; precondition in_domain(y).
  Scalar potential_energy(const Scalar& y) const {
    const Scalar a2 = nonlinearity_ * nonlinearity_;
    const Scalar y2 = y * y;
    return stiffness_ * y2 * (Scalar(2) - a2 * y2) / Scalar(4);
  }
  /// |a y| < 1 (false for NaN): a bool, or lane by lane a mask when Scalar is a pack of lanes
  /// (nldyn/batch/simd_scalar.hpp), so that the batch layer tests its lanes' domains.
  auto in_domain(const Scalar& y) const {
    using std::abs;
    return abs(nonlinearity_ * y) < Scalar(1);
  }
  /// Throws std::domain_error unless in_domain(y).
  void require_in_domain(const Scalar& y) const {
    if (in_domain(y)) return;
    std::ostringstream message;
    message.precision(17);
    message << "nldyn::SofteningSpring: displacement y = " << value_of(y)
            << " is outside the spring's domain |a y| < 1 (a = " << value_of(nonlinearity_)
            << " 1/m); the softening law k (1 - a^2 y^2) y does not hold there";
    throw std::domain_error(message.str());
  }
  /// g(y), or std::domain_error when |a y| >= 1 (never a silently wrong force or a NaN).
  Scalar checked_force(const Scalar& y) const {
    require_in_domain(y);
    return force(y);
  }

  /// y_peak = 1 / (sqrt(3) a) [m], where g is largest (infinite when a = 0).
  Scalar peak_displacement() const {
    using std::sqrt;
    return Scalar(1) / (sqrt(Scalar(3)) * nonlinearity_);
  }
  /// max g = g(y_peak) = (2/3) k y_peak [N] over the domain (infinite when a = 0).
  Scalar peak_force() const { return Scalar(2) * stiffness_ * peak_displacement() / Scalar(3); }

  /// The displacements in the domain with g(y) = force, in increasing order: none when
  /// |force| > peak_force(); one for force = 0 or +-peak_force(); otherwise two, on the
  /// stiffening branch |y| < y_peak and beyond the peak.
  FixedCapacityList<Scalar, 2> displacements_with_force(const Scalar& force) const {
    FixedCapacityList<Scalar, 2> result;
    if (nonlinearity_ == Scalar(0)) {
      result.push_back(force / stiffness_);
      return result;
    }
    using std::abs;
    const Scalar peak = peak_displacement();
    const Scalar limit = Scalar(1) / nonlinearity_;
    const Scalar g_peak = peak_force();
    if (abs(force) > g_peak) return result;
    const Scalar central = inverse_on(force, Scalar(-peak), peak, true);
    // Beyond the peak g falls back to 0 at the open domain boundary +-1/a.
    const bool outer = force != Scalar(0) && abs(force) < g_peak;
    if (outer && force < Scalar(0)) result.push_back(inverse_on(force, -limit, -peak, false));
    result.push_back(central);
    if (outer && force > Scalar(0)) result.push_back(inverse_on(force, peak, limit, false));
    return result;
  }

  /// All y in the domain with lower <= g(y) <= upper, as at most three disjoint intervals in
  /// increasing order (the monotone branches (-1/a, -y_peak], [-y_peak, y_peak] and
  /// [y_peak, 1/a), merged where they touch). Ends at +-1/a are excluded.
  FixedCapacityList<DisplacementInterval<Scalar>, 3> displacements_with_force_in(
      const Scalar& lower, const Scalar& upper) const {
    FixedCapacityList<DisplacementInterval<Scalar>, 3> result;
    if (!(lower <= upper)) return result;
    if (nonlinearity_ == Scalar(0)) {
      result.push_back({lower / stiffness_, upper / stiffness_});
      return result;
    }
    const Scalar peak = peak_displacement();
    const Scalar limit = Scalar(1) / nonlinearity_;
    const Scalar g_peak = peak_force();
    DisplacementInterval<Scalar> pieces[3];
    bool present[3] = {false, false, false};
    using std::max;
    using std::min;
    // Branch 1: (-1/a, -y_peak], g decreasing from 0 (not attained) to -g_peak.
    {
      const Scalar lo = max(lower, Scalar(-g_peak));
      const Scalar hi = min(upper, Scalar(0));
      if (lo <= hi && lo < Scalar(0)) {
        const bool open_end = hi == Scalar(0);
        pieces[0] = {open_end ? -limit : inverse_on(hi, -limit, -peak, false),
                     inverse_on(lo, -limit, -peak, false), !open_end, true};
        if (lo == -g_peak) pieces[0].upper = -peak;
        present[0] = true;
      }
    }
    // Branch 2: [-y_peak, y_peak], g increasing from -g_peak to g_peak.
    {
      const Scalar lo = max(lower, Scalar(-g_peak));
      const Scalar hi = min(upper, g_peak);
      if (lo <= hi) {
        pieces[1] = {lo == -g_peak ? -peak : inverse_on(lo, -peak, peak, true),
                     hi == g_peak ? peak : inverse_on(hi, -peak, peak, true)};
        present[1] = true;
      }
    }
    // Branch 3: [y_peak, 1/a), g decreasing from g_peak to 0 (not attained).
    {
      const Scalar lo = max(lower, Scalar(0));
      const Scalar hi = min(upper, g_peak);
      if (lo <= hi && hi > Scalar(0)) {
        const bool open_end = lo == Scalar(0);
        pieces[2] = {hi == g_peak ? peak : inverse_on(hi, peak, limit, false),
                     open_end ? limit : inverse_on(lo, peak, limit, false), true, !open_end};
        present[2] = true;
      }
    }
    bool have_current = false;
    DisplacementInterval<Scalar> current{};
    for (int i = 0; i < 3; ++i) {
      if (!present[i]) continue;
      if (have_current && current.upper == pieces[i].lower) {
        current.upper = pieces[i].upper;
        current.upper_included = pieces[i].upper_included;
        continue;
      }
      if (have_current) result.push_back(current);
      current = pieces[i];
      have_current = true;
    }
    if (have_current) result.push_back(current);
    return result;
  }

  template <class NewScalar>
  SofteningSpring<NewScalar> cast() const {
    return SofteningSpring<NewScalar>(NewScalar(stiffness_), NewScalar(nonlinearity_));
  }

 private:
  Scalar inverse_on(const Scalar& target, const Scalar& lo, const Scalar& hi,
                    bool increasing) const {
    return detail::bisect_monotone([&](const Scalar& y) { return force(y); }, target, lo, hi,
                                   increasing);
  }

  Scalar stiffness_;
  Scalar nonlinearity_;
};

}  // namespace nldyn
