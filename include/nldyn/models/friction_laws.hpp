// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Friction laws F_f of the mass-spring family (Khalil section A.2, Figure A.3): small value
/// types that know their force as a function of the velocity v = y' [m/s] and the normal force
/// N = m g [N] (the model supplies N, so a law never duplicates the mass), their derivative in
/// v, their parameters with validation, and `cast<T>()`.
///
/// Two kinds, told apart by `static constexpr bool is_switched`:
///   - smooth laws (`is_switched == false`): `force(v, N)` and `force_derivative(v, N)`,
///     smooth in v with force(0, N) = 0, and both at once, `force_and_derivative(v, N)`,
///     which evaluates the law's exp and tanh once for the two (MassSpring::f_and_jacobians).
///     NoFriction, LinearViscousFriction, ViscousFriction (a user's h(v)) and the regularised dry
///     laws `RegularizedFriction<Law>`.
///   - dry laws (`is_switched == true`), discontinuous at v = 0: the force while slipping in
///     a direction, `slip_force(v, N, mode)` with mode slipping_forward or slipping_backward
///     (a smooth function of v, extended beyond its own half line so that an integrator may
///     evaluate it anywhere), its derivative (and both at once, `slip_force_and_derivative`),
///     and `static_limit(N)`, the largest friction the
///     surface can exert on a mass at rest. At v = 0 the friction is set-valued; the model
///     (MassSpring::friction_force) resolves it from the other forces. CoulombFriction,
///     CoulombViscousFriction, StaticCoulombViscousFriction and StribeckFriction.
///
/// Every dry law here has the form slip_force = +-D(v, N) + V(v): a dry part D >= 0, even in
/// v, whose sign flips with the direction of motion, plus a viscous part V(v) = c v. That
/// decomposition (`dry_force`, `viscous_force` and their derivatives) is what
/// `RegularizedFriction` smooths: F = tanh(v / v_eps) D(v, N) + V(v).

#include <cmath>
#include <string>
#include <utility>

#include "nldyn/core/errors.hpp"
#include "nldyn/core/scalar_traits.hpp"

namespace nldyn {

/// A friction force [N] and its derivative in the velocity [N s/m], evaluated together.
template <class Scalar>
struct FrictionForce {
  Scalar force;
  Scalar derivative;
};

/// The smooth pieces of a model with dry friction. `stuck` means the mass is held at rest by
/// static friction (x2 = 0 and it stays 0); the slipping modes are the regions x2 > 0 and
/// x2 < 0 of Khalil's piecewise analysis of (A.6).
enum class FrictionMode {
  slipping_forward,   ///< v > 0 (or v = 0 breaking away in the + direction)
  slipping_backward,  ///< v < 0 (or v = 0 breaking away in the - direction)
  stuck,              ///< v = 0, held by static friction
};

inline const char* to_string(FrictionMode mode) {
  switch (mode) {
    case FrictionMode::slipping_forward:
      return "slipping forward";
    case FrictionMode::slipping_backward:
      return "slipping backward";
    case FrictionMode::stuck:
      return "stuck";
  }
  return "unknown";
}

namespace detail {
/// +1, -1 or 0: the sign of v, for plain and automatic-differentiation scalars alike.
template <class Scalar>
Scalar sign_of(const Scalar& v) {
  if (v > Scalar(0)) return Scalar(1);
  if (v < Scalar(0)) return Scalar(-1);
  return Scalar(0);
}

/// +1 for slipping_forward, -1 for slipping_backward, 0 for stuck.
template <class Scalar>
Scalar direction_of(FrictionMode mode) {
  switch (mode) {
    case FrictionMode::slipping_forward:
      return Scalar(1);
    case FrictionMode::slipping_backward:
      return Scalar(-1);
    case FrictionMode::stuck:
      break;
  }
  return Scalar(0);
}

/// The slipping mode in which v != 0 moves (slipping_forward for v > 0).
template <class Scalar>
FrictionMode slip_mode_of(const Scalar& v) {
  return v < Scalar(0) ? FrictionMode::slipping_backward : FrictionMode::slipping_forward;
}

/// The part every dry law shares, built on the derived law's `dry_force` (D),
/// `viscous_force` (V), their derivatives and `static_limit`.
template <class Derived, class ScalarType>
class DryFriction {
 public:
  using Scalar = ScalarType;
  static constexpr bool is_switched = true;

  /// The friction while slipping in `mode` [N]: +D(v, N) + V(v) forward, -D(v, N) + V(v)
  /// backward; a smooth function of v on the whole line. For `stuck` it returns 0: the
  /// friction of a stuck mass is not the law's but whatever holds it (see MassSpring).
  Scalar slip_force(const Scalar& v, const Scalar& normal_force, FrictionMode mode) const {
    const Derived& law = derived();
    if (mode == FrictionMode::stuck) return Scalar(0);
    return direction_of<Scalar>(mode) * law.dry_force(v, normal_force) + law.viscous_force(v);
  }
  /// d slip_force / dv [N s/m] in `mode` (0 for `stuck`).
  Scalar slip_force_derivative(const Scalar& v, const Scalar& normal_force,
                               FrictionMode mode) const {
    const Derived& law = derived();
    if (mode == FrictionMode::stuck) return Scalar(0);
    return direction_of<Scalar>(mode) * law.dry_force_derivative(v, normal_force) +
           law.viscous_force_derivative(v);
  }
  /// slip_force and slip_force_derivative at once, sharing the law's transcendental functions.
  FrictionForce<Scalar> slip_force_and_derivative(const Scalar& v, const Scalar& normal_force,
                                                  FrictionMode mode) const {
    const Derived& law = derived();
    if (mode == FrictionMode::stuck) return {Scalar(0), Scalar(0)};
    const Scalar direction = direction_of<Scalar>(mode);
    const FrictionForce<Scalar> dry = law.dry_force_and_derivative(v, normal_force);
    return {direction * dry.force + law.viscous_force(v),
            direction * dry.derivative + law.viscous_force_derivative(v)};
  }
  /// D and dD/dv at once. Laws whose D has a transcendental part share it (StribeckFriction).
  FrictionForce<Scalar> dry_force_and_derivative(const Scalar& v,
                                                 const Scalar& normal_force) const {
    const Derived& law = derived();
    return {law.dry_force(v, normal_force), law.dry_force_derivative(v, normal_force)};
  }
  /// The friction at a velocity v != 0 [N], slip_force in the direction of v. At v = 0 the
  /// force is set-valued (anything in [-static_limit, static_limit]); this returns 0 there.
  Scalar force(const Scalar& v, const Scalar& normal_force) const {
    if (v == Scalar(0)) return Scalar(0);
    return slip_force(v, normal_force, slip_mode_of(v));
  }
  /// d force / dv at v != 0 [N s/m]; at v = 0, the forward slipping derivative.
  Scalar force_derivative(const Scalar& v, const Scalar& normal_force) const {
    return slip_force_derivative(v, normal_force, slip_mode_of(v));
  }

 private:
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
};

template <class Scalar>
std::string upper_bound_rule(const char* name, const Scalar& bound) {
  return std::string("<= ") + name + " = " + format_value(bound);
}
}  // namespace detail

/// No friction: F_f = 0 (the conservative spring-mass).
template <class ScalarType = double>
struct NoFriction {
  using Scalar = ScalarType;
  static constexpr bool is_switched = false;

  Scalar force(const Scalar& /*v*/, const Scalar& /*normal_force*/) const { return Scalar(0); }
  Scalar force_derivative(const Scalar& /*v*/, const Scalar& /*normal_force*/) const {
    return Scalar(0);
  }
  FrictionForce<Scalar> force_and_derivative(const Scalar& /*v*/, const Scalar& /*n*/) const {
    return {Scalar(0), Scalar(0)};
  }
  template <class NewScalar>
  NoFriction<NewScalar> cast() const {
    return {};
  }
};

/// Linear viscous friction F_v = c v (Khalil A.2).
template <class ScalarType = double>
class LinearViscousFriction {
 public:
  using Scalar = ScalarType;
  static constexpr bool is_switched = false;

  /// Throws std::invalid_argument unless c [N s/m] is finite and >= 0.
  explicit LinearViscousFriction(const Scalar& viscous_coefficient = Scalar(0))
      : c_(viscous_coefficient) {
    detail::require_non_negative(
        detail::parameter_name("LinearViscousFriction", "c", "viscous coefficient [N s/m]"), c_);
  }
  const Scalar& viscous_coefficient() const { return c_; }

  /// c v [N].
  Scalar force(const Scalar& v, const Scalar& /*normal_force*/) const { return c_ * v; }
  /// c [N s/m].
  Scalar force_derivative(const Scalar& /*v*/, const Scalar& /*normal_force*/) const { return c_; }
  FrictionForce<Scalar> force_and_derivative(const Scalar& v, const Scalar& /*n*/) const {
    return {c_ * v, c_};
  }
  template <class NewScalar>
  LinearViscousFriction<NewScalar> cast() const {
    return LinearViscousFriction<NewScalar>(NewScalar(c_));
  }

 private:
  Scalar c_;
};

/// A user's smooth viscous law F_v = h(v) with its derivative h'(v) (Khalil A.2: h(0) = 0).
///
/// `Law` and `Derivative` are callables taking and returning a scalar. Write them generic
/// (`[](auto v) { using std::tanh; return 2 * v + tanh(v); }`) so that the model works with
/// every scalar type, including automatic differentiation (`cast<T>()` keeps the callables).
/// Build one with `viscous_friction(h, dh)`. The law should be dissipative, v h(v) >= 0, for
/// the energy to decrease; that is not checked (a negative-damping law is legitimate).
template <class ScalarType, class Law, class Derivative>
class ViscousFriction {
 public:
  using Scalar = ScalarType;
  static constexpr bool is_switched = false;

  /// Throws std::invalid_argument unless h(0) = 0 and h'(0) is finite.
  ViscousFriction(Law law, Derivative derivative)
      : law_(std::move(law)), derivative_(std::move(derivative)) {
    const Scalar zero(0);
    detail::require(
        value_of(Scalar(law_(zero))) == 0,
        detail::parameter_name("ViscousFriction", "h", "viscous law h(v)") + " at v = 0",
        Scalar(law_(zero)), "0 (h(0) = 0)");
    detail::require_finite(
        detail::parameter_name("ViscousFriction", "dh", "derivative h'(v)") + " at v = 0",
        Scalar(derivative_(zero)));
  }

  /// h(v) [N].
  Scalar force(const Scalar& v, const Scalar& /*normal_force*/) const { return Scalar(law_(v)); }
  /// h'(v) [N s/m].
  Scalar force_derivative(const Scalar& v, const Scalar& /*normal_force*/) const {
    return Scalar(derivative_(v));
  }
  FrictionForce<Scalar> force_and_derivative(const Scalar& v, const Scalar& /*n*/) const {
    return {Scalar(law_(v)), Scalar(derivative_(v))};
  }
  const Law& law() const { return law_; }
  const Derivative& derivative() const { return derivative_; }

  template <class NewScalar>
  ViscousFriction<NewScalar, Law, Derivative> cast() const {
    return ViscousFriction<NewScalar, Law, Derivative>(law_, derivative_);
  }

 private:
  Law law_;
  Derivative derivative_;
};

/// The viscous law h(v) with derivative dh(v) on scalar type `Scalar` (default double).
template <class Scalar = double, class Law, class Derivative>
ViscousFriction<Scalar, Law, Derivative> viscous_friction(Law law, Derivative derivative) {
  return ViscousFriction<Scalar, Law, Derivative>(std::move(law), std::move(derivative));
}

/// Coulomb friction F_c = mu_k N sign(v) for v != 0 (Khalil A.2, Figure A.3(a)). At rest it
/// is set-valued in [-mu_k N, mu_k N]: static friction with mu_s = mu_k (Coulomb's law as a
/// set-valued map, the usual reading of the book's "sign(0)").
template <class ScalarType = double>
class CoulombFriction : public detail::DryFriction<CoulombFriction<ScalarType>, ScalarType> {
 public:
  using Scalar = ScalarType;

  /// Throws std::invalid_argument unless mu_k is finite and >= 0.
  explicit CoulombFriction(const Scalar& kinetic_coefficient) : mu_k_(kinetic_coefficient) {
    detail::require_non_negative(
        detail::parameter_name("CoulombFriction", "mu_k", "kinetic friction coefficient"), mu_k_);
  }
  const Scalar& kinetic_coefficient() const { return mu_k_; }

  Scalar dry_force(const Scalar& /*v*/, const Scalar& n) const { return mu_k_ * n; }
  Scalar dry_force_derivative(const Scalar& /*v*/, const Scalar& /*n*/) const { return Scalar(0); }
  Scalar viscous_force(const Scalar& /*v*/) const { return Scalar(0); }
  Scalar viscous_force_derivative(const Scalar& /*v*/) const { return Scalar(0); }
  /// mu_k N: without a separate static coefficient the mass sticks below the kinetic level.
  Scalar static_limit(const Scalar& n) const { return mu_k_ * n; }

  template <class NewScalar>
  CoulombFriction<NewScalar> cast() const {
    return CoulombFriction<NewScalar>(NewScalar(mu_k_));
  }

 private:
  Scalar mu_k_;
};

/// Coulomb plus linear viscous friction, mu_k N sign(v) + c v (Khalil Figure A.3(b)); at rest
/// set-valued in [-mu_k N, mu_k N] like CoulombFriction.
template <class ScalarType = double>
class CoulombViscousFriction
    : public detail::DryFriction<CoulombViscousFriction<ScalarType>, ScalarType> {
 public:
  using Scalar = ScalarType;

  /// Throws std::invalid_argument unless mu_k and c [N s/m] are finite and >= 0.
  CoulombViscousFriction(const Scalar& kinetic_coefficient, const Scalar& viscous_coefficient)
      : mu_k_(kinetic_coefficient), c_(viscous_coefficient) {
    detail::require_non_negative(
        detail::parameter_name("CoulombViscousFriction", "mu_k", "kinetic friction coefficient"),
        mu_k_);
    detail::require_non_negative(
        detail::parameter_name("CoulombViscousFriction", "c", "viscous coefficient [N s/m]"), c_);
  }
  const Scalar& kinetic_coefficient() const { return mu_k_; }
  const Scalar& viscous_coefficient() const { return c_; }

  Scalar dry_force(const Scalar& /*v*/, const Scalar& n) const { return mu_k_ * n; }
  Scalar dry_force_derivative(const Scalar& /*v*/, const Scalar& /*n*/) const { return Scalar(0); }
  Scalar viscous_force(const Scalar& v) const { return c_ * v; }
  Scalar viscous_force_derivative(const Scalar& /*v*/) const { return c_; }
  Scalar static_limit(const Scalar& n) const { return mu_k_ * n; }

  template <class NewScalar>
  CoulombViscousFriction<NewScalar> cast() const {
    return CoulombViscousFriction<NewScalar>(NewScalar(mu_k_), NewScalar(c_));
  }

 private:
  Scalar mu_k_;
  Scalar c_;
};

/// Static + Coulomb + viscous friction, the c y' + eta(y, y') of Khalil (A.6) (Figure
/// A.3(c)): mu_k N sign(v) + c v while slipping; at rest up to mu_s N >= mu_k N holds the
/// mass, and breakaway starts at the static level (see MassSpring::friction_force).
template <class ScalarType = double>
class StaticCoulombViscousFriction
    : public detail::DryFriction<StaticCoulombViscousFriction<ScalarType>, ScalarType> {
 public:
  using Scalar = ScalarType;

  /// Throws std::invalid_argument unless 0 <= mu_k <= mu_s and c >= 0, all finite.
  StaticCoulombViscousFriction(const Scalar& static_coefficient, const Scalar& kinetic_coefficient,
                               const Scalar& viscous_coefficient)
      : mu_s_(static_coefficient), mu_k_(kinetic_coefficient), c_(viscous_coefficient) {
    const char* name = "StaticCoulombViscousFriction";
    detail::require_non_negative(
        detail::parameter_name(name, "mu_s", "static friction coefficient"), mu_s_);
    detail::require_non_negative(
        detail::parameter_name(name, "mu_k", "kinetic friction coefficient"), mu_k_);
    detail::require(mu_k_ <= mu_s_,
                    detail::parameter_name(name, "mu_k", "kinetic friction coefficient"), mu_k_,
                    detail::upper_bound_rule("mu_s", mu_s_).c_str());
    detail::require_non_negative(detail::parameter_name(name, "c", "viscous coefficient [N s/m]"),
                                 c_);
  }
  const Scalar& static_coefficient() const { return mu_s_; }
  const Scalar& kinetic_coefficient() const { return mu_k_; }
  const Scalar& viscous_coefficient() const { return c_; }

  Scalar dry_force(const Scalar& /*v*/, const Scalar& n) const { return mu_k_ * n; }
  Scalar dry_force_derivative(const Scalar& /*v*/, const Scalar& /*n*/) const { return Scalar(0); }
  Scalar viscous_force(const Scalar& v) const { return c_ * v; }
  Scalar viscous_force_derivative(const Scalar& /*v*/) const { return c_; }
  /// mu_s N.
  Scalar static_limit(const Scalar& n) const { return mu_s_ * n; }

  template <class NewScalar>
  StaticCoulombViscousFriction<NewScalar> cast() const {
    return StaticCoulombViscousFriction<NewScalar>(NewScalar(mu_s_), NewScalar(mu_k_),
                                                   NewScalar(c_));
  }

 private:
  Scalar mu_s_;
  Scalar mu_k_;
  Scalar c_;
};

/// Stribeck friction (Khalil Figure A.3(d)): the dry friction falls continuously from the
/// static level F_s = mu_s N to the Coulomb level F_c = mu_k N as |v| grows,
///
///     F(v) = sign(v) (F_c + (F_s - F_c) exp(-(v / v_s)^2)) + c v,
///
/// the exponential Stribeck model with exponent 2 (Armstrong-Helouvry, Dupont and Canudas de
/// Wit, "A survey of models, analysis tools and compensation methods for the control of
/// machines with friction", Automatica 30(7), 1994; Olsson et al., "Friction models and
/// friction compensation", European Journal of Control 4(3), 1998). At rest it holds up to
/// mu_s N, and the slipping force tends to +-mu_s N as v -> 0, so breakaway is continuous.
template <class ScalarType = double>
class StribeckFriction : public detail::DryFriction<StribeckFriction<ScalarType>, ScalarType> {
 public:
  using Scalar = ScalarType;

  /// Throws std::invalid_argument unless 0 <= mu_k <= mu_s, v_s > 0 and c >= 0, all finite.
  StribeckFriction(const Scalar& static_coefficient, const Scalar& kinetic_coefficient,
                   const Scalar& stribeck_velocity, const Scalar& viscous_coefficient)
      : mu_s_(static_coefficient),
        mu_k_(kinetic_coefficient),
        v_s_(stribeck_velocity),
        c_(viscous_coefficient) {
    const char* name = "StribeckFriction";
    detail::require_non_negative(
        detail::parameter_name(name, "mu_s", "static friction coefficient"), mu_s_);
    detail::require_non_negative(
        detail::parameter_name(name, "mu_k", "kinetic friction coefficient"), mu_k_);
    detail::require(mu_k_ <= mu_s_,
                    detail::parameter_name(name, "mu_k", "kinetic friction coefficient"), mu_k_,
                    detail::upper_bound_rule("mu_s", mu_s_).c_str());
    detail::require_positive(detail::parameter_name(name, "v_s", "Stribeck velocity [m/s]"), v_s_);
    detail::require_non_negative(detail::parameter_name(name, "c", "viscous coefficient [N s/m]"),
                                 c_);
  }
  const Scalar& static_coefficient() const { return mu_s_; }
  const Scalar& kinetic_coefficient() const { return mu_k_; }
  const Scalar& stribeck_velocity() const { return v_s_; }
  const Scalar& viscous_coefficient() const { return c_; }

  /// D = N (mu_k + (mu_s - mu_k) exp(-(v / v_s)^2)).
  Scalar dry_force(const Scalar& v, const Scalar& n) const {
    return dry_force_and_derivative(v, n).force;
  }
  /// dD/dv = -2 N (mu_s - mu_k) exp(-(v / v_s)^2) v / v_s^2.
  Scalar dry_force_derivative(const Scalar& v, const Scalar& n) const {
    return dry_force_and_derivative(v, n).derivative;
  }
  /// D and dD/dv from one exp (the unused one of the two costs a multiplication or two).
  FrictionForce<Scalar> dry_force_and_derivative(const Scalar& v, const Scalar& n) const {
    using std::exp;
    const Scalar r = v / v_s_;
    const Scalar peak = (mu_s_ - mu_k_) * exp(-r * r);
    return {n * (mu_k_ + peak), Scalar(-2) * n * peak * r / v_s_};
  }
  Scalar viscous_force(const Scalar& v) const { return c_ * v; }
  Scalar viscous_force_derivative(const Scalar& /*v*/) const { return c_; }
  /// mu_s N.
  Scalar static_limit(const Scalar& n) const { return mu_s_ * n; }

  template <class NewScalar>
  StribeckFriction<NewScalar> cast() const {
    return StribeckFriction<NewScalar>(NewScalar(mu_s_), NewScalar(mu_k_), NewScalar(v_s_),
                                       NewScalar(c_));
  }

 private:
  Scalar mu_s_;
  Scalar mu_k_;
  Scalar v_s_;
  Scalar c_;
};

/// The smooth counterpart of a dry law `DryLaw`: its sign(v) replaced by tanh(v / v_eps),
///
///     F(v) = tanh(v / v_eps) D(v, N) + V(v),
///
/// smooth everywhere with F(0) = 0, for gradient-based users (optimal control, sensitivity
/// analysis) and plain ODE solvers. As the width v_eps -> 0 it converges to the dry law at
/// every v != 0, with |F - slip_force| <= 2 D(v, N) exp(-2 |v| / v_eps). The price is that it
/// cannot hold a mass at rest against a net force: it creeps at a speed of order v_eps, and
/// a static level above the kinetic one (StaticCoulombViscousFriction's mu_s) has no effect
/// (use RegularizedFriction<StribeckFriction> for a peak near v = 0). The right-hand side is
/// stiff for small v_eps: its Jacobian has an entry D / (m v_eps).
template <class DryLaw>
class RegularizedFriction {
 public:
  using Scalar = typename DryLaw::Scalar;
  using Law = DryLaw;
  static constexpr bool is_switched = false;
  static_assert(DryLaw::is_switched, "RegularizedFriction smooths a dry (switched) friction law");

  /// Throws std::invalid_argument unless the width v_eps [m/s] is finite and > 0.
  RegularizedFriction(DryLaw law, const Scalar& width) : law_(std::move(law)), width_(width) {
    detail::require_positive(
        detail::parameter_name("RegularizedFriction", "v_eps", "regularisation width [m/s]"),
        width_);
  }
  const DryLaw& law() const { return law_; }
  const Scalar& width() const { return width_; }

  /// tanh(v / v_eps) D(v, N) + V(v) [N].
  Scalar force(const Scalar& v, const Scalar& n) const {
    using std::tanh;
    return tanh(v / width_) * law_.dry_force(v, n) + law_.viscous_force(v);
  }
  /// (1 - tanh^2) / v_eps D + tanh D' + V' [N s/m].
  Scalar force_derivative(const Scalar& v, const Scalar& n) const {
    return force_and_derivative(v, n).derivative;
  }
  /// force and force_derivative from one tanh and one evaluation of D and D'.
  FrictionForce<Scalar> force_and_derivative(const Scalar& v, const Scalar& n) const {
    using std::tanh;
    const Scalar t = tanh(v / width_);
    const FrictionForce<Scalar> dry = law_.dry_force_and_derivative(v, n);
    return {t * dry.force + law_.viscous_force(v), (Scalar(1) - t * t) / width_ * dry.force +
                                                       t * dry.derivative +
                                                       law_.viscous_force_derivative(v)};
  }

  template <class NewScalar>
  auto cast() const {
    using NewLaw = decltype(law_.template cast<NewScalar>());
    return RegularizedFriction<NewLaw>(law_.template cast<NewScalar>(), NewScalar(width_));
  }

 private:
  DryLaw law_;
  Scalar width_;
};

/// mu_k N tanh(v / v_eps).
template <class Scalar = double>
using RegularizedCoulombFriction = RegularizedFriction<CoulombFriction<Scalar>>;
/// mu_k N tanh(v / v_eps) + c v.
template <class Scalar = double>
using RegularizedCoulombViscousFriction = RegularizedFriction<CoulombViscousFriction<Scalar>>;
/// tanh(v / v_eps) N (mu_k + (mu_s - mu_k) exp(-(v / v_s)^2)) + c v.
template <class Scalar = double>
using RegularizedStribeckFriction = RegularizedFriction<StribeckFriction<Scalar>>;

/// `law` with sign(v) smoothed to tanh(v / width).
template <class DryLaw>
RegularizedFriction<DryLaw> regularized(DryLaw law, const typename DryLaw::Scalar& width) {
  return RegularizedFriction<DryLaw>(std::move(law), width);
}

}  // namespace nldyn
