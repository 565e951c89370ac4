// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The mass-spring family, Khalil section A.2, equations (A.5) and (A.6): a mass on a
/// horizontal surface, held by a spring and slowed by friction, every spring law x friction
/// law combination as one template `MassSpring<Spring, Friction>`.

#include <array>
#include <cmath>
#include <type_traits>
#include <utility>

#include "nldyn/core/equilibrium.hpp"
#include "nldyn/core/equilibrium_interval.hpp"
#include "nldyn/core/errors.hpp"
#include "nldyn/core/fixed_capacity_list.hpp"
#include "nldyn/core/model_types.hpp"
#include "nldyn/models/friction_laws.hpp"
#include "nldyn/models/spring_laws.hpp"

namespace nldyn {

/// The parameters the mass-spring model itself owns; the spring and friction laws carry
/// their own (k, a, c, mu_k, mu_s, ...).
template <class Scalar = double>
struct MassSpringParameters {
  Scalar mass = Scalar(1);        ///< m [kg], > 0
  Scalar gravity = Scalar(9.81);  ///< g [m/s^2], > 0; dry friction acts on the normal force m g
};

/// The mass-spring system m y'' + F_f(y') + g(y) = F (Khalil section A.2).
///
/// State x = (x1, x2) = (y [m], y' [m/s]), input u = F [N]:
///
///     x1' = x2,   x2' = [u - g(x1) - F_f] / m
///
/// `Spring` is a spring law from spring_laws.hpp (LinearSpring, SofteningSpring,
/// HardeningSpring, or any type with the same members) giving g(y) and its potential energy;
/// `Friction` a friction law from friction_laws.hpp. The scalar type is the laws'
/// (`Spring::Scalar`, which `Friction::Scalar` must equal). Named cases:
///   - LinearSpring + StaticCoulombViscousFriction is Khalil (A.6), generalised to any
///     spring and any input as MODELS.md states (see `friction_force`);
///   - HardeningSpring + LinearViscousFriction is Duffing's equation (A.5) (see duffing.hpp).
///
/// Smooth friction laws give a smooth model. Dry laws (`Friction::is_switched`) make f
/// discontinuous across x2 = 0; the model then also satisfies the switched-model contract of
/// core/switched_model.hpp (modes, `f(x, u, mode)`, `mode_at`, `mode_guard`,
/// `switching_function`, `breakaway_margin`) so that a hybrid integrator can stick and slip
/// exactly. With a softening spring the equations hold only for |a x1| < 1: `in_domain(x)`
/// is the predicate, `f` assumes it, and `f_checked` throws std::domain_error outside.
template <class SpringLaw, class FrictionLaw>
class MassSpring : public ModelTypes<typename SpringLaw::Scalar, 2, 1> {
  using Types = ModelTypes<typename SpringLaw::Scalar, 2, 1>;

 public:
  using typename Types::Evaluation;
  using typename Types::Input;
  using typename Types::InputJacobian;
  using typename Types::Scalar;
  using typename Types::State;
  using typename Types::StateJacobian;
  using Spring = SpringLaw;
  using Friction = FrictionLaw;
  using Parameters = MassSpringParameters<Scalar>;
  using EquilibriumPoint = Equilibrium<State, Input>;
  using EquilibriumSet = EquilibriumInterval<State, Input>;
  /// The modes of the switched-model contract (meaningful when `is_switched`).
  using Mode = FrictionMode;
  static_assert(std::is_same_v<typename Friction::Scalar, Scalar>,
                "MassSpring: the spring law and the friction law must use the same scalar type");

  /// True when the friction law is dry (discontinuous at v = 0) and the model is switched.
  static constexpr bool is_switched = Friction::is_switched;
  /// True when the spring law limits the displacement (softening spring).
  static constexpr bool has_domain = Spring::has_domain;
  /// For structure-preserving integrators: x1 = y is the position, x2 = y' its velocity.
  static constexpr std::array<int, 1> position_indices{0};
  static constexpr std::array<int, 1> velocity_indices{1};

  /// Throws std::invalid_argument unless m > 0 and g > 0 (finite); the laws validated their
  /// own parameters when they were built.
  MassSpring(const Parameters& parameters, Spring spring, Friction friction)
      : parameters_(parameters), spring_(std::move(spring)), friction_(std::move(friction)) {
    detail::require_positive(detail::parameter_name("MassSpring", "m", "mass [kg]"),
                             parameters.mass);
    detail::require_positive(detail::parameter_name("MassSpring", "g", "gravity [m/s^2]"),
                             parameters.gravity);
    inverse_mass_ = Scalar(1) / parameters.mass;
  }

  const Parameters& parameters() const { return parameters_; }
  const Spring& spring() const { return spring_; }
  const Friction& friction() const { return friction_; }
  /// N = m g [N], the normal force dry friction is proportional to.
  Scalar normal_force() const { return parameters_.mass * parameters_.gravity; }

  // ---- right-hand side and Jacobians -------------------------------------------------------

  /// x' = f(x, u) = (x2, [u - g(x1) - friction_force(x, u)] / m). For dry friction this is
  /// (A.6) with eta resolved at x2 = 0 as `friction_force` documents: a stuck mass gets
  /// f = (0, 0) exactly; one breaking away accelerates against the static level. Precondition
  /// for a softening spring: in_domain(x) (see f_checked).
  State f(const State& x, const Input& u) const {
    return State(x(1), (u(0) - spring_.force(x(0)) - friction_force(x, u)) * inverse_mass_);
  }

  /// df/dx = [[0, 1], [-g'(x1) / m, -F_f'(x2) / m]]. For dry friction, off x2 = 0 this is the
  /// derivative of f in its slip region; on x2 = 0 it is the Jacobian of the mode that
  /// `mode_at(x, u)` selects: zero when stuck (f is identically 0 on the stuck set, so the
  /// x1 column is exact and the x2 column, where no derivative exists, is taken as 0), and the
  /// breakaway direction's slip mode otherwise (exact in x1 and u, one-sided in x2).
  StateJacobian jacobian_x(const State& x, const Input& u) const {
    if constexpr (is_switched) {
      return jacobian_x(x, u, mode_at(x, u));
    } else {
      // One division shared by both entries: at this size a division costs more than the
      // rest of the Jacobian together.
      const Scalar& inverse_mass = inverse_mass_;
      StateJacobian A;
      A << Scalar(0), Scalar(1), -spring_.force_derivative(x(0)) * inverse_mass,
          -friction_.force_derivative(x(1), normal_force()) * inverse_mass;
      return A;
    }
  }

  /// df/du = [0; 1 / m]; for dry friction, [0; 0] when `mode_at(x, u)` is stuck (a small
  /// change of u keeps the mass stuck, f stays 0).
  InputJacobian jacobian_u(const State& x, const Input& u) const {
    if constexpr (is_switched) {
      return jacobian_u(x, u, mode_at(x, u));
    } else {
      return InputJacobian(Scalar(0), inverse_mass_);
    }
  }

  /// f, df/dx and df/du in one call (one spring and one friction evaluation).
  Evaluation f_and_jacobians(const State& x, const Input& u) const {
    if constexpr (is_switched) {
      const Mode mode = mode_at(x, u);
      Evaluation e = f_and_jacobians(x, u, mode);
      // f(x, u) differs from the mode's field only at breakaway on x2 = 0 (static level).
      if (x(1) == Scalar(0) && mode != Mode::stuck) e.f = f(x, u);
      return e;
    } else {
      const auto friction = friction_.force_and_derivative(x(1), normal_force());
      Evaluation e;
      const Scalar& inverse_mass = inverse_mass_;
      e.f << x(1), (u(0) - spring_.force(x(0)) - friction.force) * inverse_mass;
      e.jacobian_x << Scalar(0), Scalar(1), -spring_.force_derivative(x(0)) * inverse_mass,
          -friction.derivative * inverse_mass;
      e.jacobian_u << Scalar(0), inverse_mass;
      return e;
    }
  }

  // ---- switched-model contract (dry friction only) -----------------------------------------

  /// The smooth vector field of `mode`, defined on the whole plane so that an integrator may
  /// evaluate it at stage points beyond the switching surface:
  ///   - slipping_forward / slipping_backward: (x2, [u - g(x1) - slip_force(x2, N, mode)] / m),
  ///     the slip branch of the friction law continued smoothly across x2 = 0;
  ///   - stuck: (0, 0), the mass held at rest (its constraint x2 = 0 is kept exactly).
  template <class F = Friction, std::enable_if_t<F::is_switched, int> = 0>
  State f(const State& x, const Input& u, Mode mode) const {
    if (mode == Mode::stuck) return State::Zero();
    return State(x(1),
                 (u(0) - spring_.force(x(0)) - friction_.slip_force(x(1), normal_force(), mode)) *
                     inverse_mass_);
  }

  /// df/dx of `f(x, u, mode)`: [[0, 1], [-g'/m, -slip_force'/m]], or 0 when stuck.
  template <class F = Friction, std::enable_if_t<F::is_switched, int> = 0>
  StateJacobian jacobian_x(const State& x, const Input& /*u*/, Mode mode) const {
    if (mode == Mode::stuck) return StateJacobian::Zero();
    StateJacobian A;
    A << Scalar(0), Scalar(1), -spring_.force_derivative(x(0)) * inverse_mass_,
        -friction_.slip_force_derivative(x(1), normal_force(), mode) * inverse_mass_;
    return A;
  }

  /// df/du of `f(x, u, mode)`: [0; 1/m], or 0 when stuck.
  template <class F = Friction, std::enable_if_t<F::is_switched, int> = 0>
  InputJacobian jacobian_u(const State& /*x*/, const Input& /*u*/, Mode mode) const {
    if (mode == Mode::stuck) return InputJacobian::Zero();
    return InputJacobian(Scalar(0), inverse_mass_);
  }

  /// f, df/dx and df/du of `mode` in one call.
  template <class F = Friction, std::enable_if_t<F::is_switched, int> = 0>
  Evaluation f_and_jacobians(const State& x, const Input& u, Mode mode) const {
    Evaluation e;
    if (mode == Mode::stuck) {
      e.f.setZero();
      e.jacobian_x.setZero();
      e.jacobian_u.setZero();
      return e;
    }
    const auto friction = friction_.slip_force_and_derivative(x(1), normal_force(), mode);
    e.f << x(1), (u(0) - spring_.force(x(0)) - friction.force) * inverse_mass_;
    e.jacobian_x << Scalar(0), Scalar(1), -spring_.force_derivative(x(0)) * inverse_mass_,
        -friction.derivative * inverse_mass_;
    e.jacobian_u << Scalar(0), inverse_mass_;
    return e;
  }

  /// The switching surface: f is discontinuous where x2 = 0.
  template <class F = Friction, std::enable_if_t<F::is_switched, int> = 0>
  Scalar switching_function(const State& x) const {
    return x(1);
  }

  /// |u - g(x1)| - static_limit(N) [N]: how far the force that the spring and the input put
  /// on a mass at rest exceeds what static friction can hold (mu_s m g for
  /// StaticCoulombViscousFriction). A mass at rest sticks while it is <= 0 and breaks away
  /// in the direction of u - g(x1) when it becomes > 0.
  template <class F = Friction, std::enable_if_t<F::is_switched, int> = 0>
  Scalar breakaway_margin(const State& x, const Input& u) const {
    using std::abs;
    return abs(u(0) - spring_.force(x(0))) - friction_.static_limit(normal_force());
  }

  /// The mode active at (x, u): slipping_forward for x2 > 0, slipping_backward for x2 < 0;
  /// on x2 = 0 (exactly), stuck when breakaway_margin(x, u) <= 0, otherwise the slipping
  /// mode in the direction of u - g(x1).
  template <class F = Friction, std::enable_if_t<F::is_switched, int> = 0>
  Mode mode_at(const State& x, const Input& u) const {
    if (x(1) > Scalar(0)) return Mode::slipping_forward;
    if (x(1) < Scalar(0)) return Mode::slipping_backward;
    if (!(breakaway_margin(x, u) > Scalar(0))) return Mode::stuck;
    return breakaway_mode(x, u);
  }

  /// The slipping mode a mass at rest breaks away into: the direction of u - g(x1). A hybrid
  /// integrator uses it where the stuck guard reached zero, since there breakaway_margin is
  /// zero to rounding and mode_at may still answer stuck.
  template <class F = Friction, std::enable_if_t<F::is_switched, int> = 0>
  Mode breakaway_mode(const State& x, const Input& u) const {
    return u(0) - spring_.force(x(0)) > Scalar(0) ? Mode::slipping_forward
                                                  : Mode::slipping_backward;
  }

  /// > 0 while `mode` remains valid, crossing zero from above where it ends: x2 for
  /// slipping_forward, -x2 for slipping_backward, -breakaway_margin(x, u) for stuck. A hybrid
  /// integrator advances f(x, u, mode), stops at the guard's zero (a terminal event, direction
  /// downward), sets x2 = 0 exactly when a slip ended, and continues in mode_at(x, u).
  template <class F = Friction, std::enable_if_t<F::is_switched, int> = 0>
  Scalar mode_guard(const State& x, const Input& u, Mode mode) const {
    switch (mode) {
      case Mode::slipping_forward:
        return x(1);
      case Mode::slipping_backward:
        return -x(1);
      case Mode::stuck:
        break;
    }
    return -breakaway_margin(x, u);
  }

  // ---- friction, energy and power ----------------------------------------------------------

  /// The friction force F_f [N] at (x, u), the viscous part included. Smooth laws:
  /// Friction::force(x2, N). Dry laws, generalising Khalil's c y' + eta(y, y') of (A.6) to
  /// any spring and input:
  ///   - x2 != 0: slip_force(x2, N) (mu_k N sign(x2) + c x2 for (A.6));
  ///   - x2 = 0 and |u - g(x1)| <= static_limit: u - g(x1), the force that keeps the mass at
  ///     rest (x2' = 0); for (A.6) with u = 0 this is the book's -k y;
  ///   - x2 = 0 and |u - g(x1)| > static_limit: static_limit sign(u - g(x1)), the book's
  ///     -mu_s m g sign(y) for u = 0: the mass breaks away in the direction of u - g(x1).
  Scalar friction_force(const State& x, const Input& u) const {
    const Scalar n = normal_force();
    if constexpr (is_switched) {
      if (x(1) != Scalar(0)) return friction_.force(x(1), n);
      const Scalar applied = u(0) - spring_.force(x(0));
      const Scalar limit = friction_.static_limit(n);
      using std::abs;
      if (abs(applied) <= limit) return applied;
      return limit * detail::sign_of(applied);
    } else {
      return friction_.force(x(1), n);
    }
  }

  /// E = m x2^2 / 2 + V(x1) [J]: kinetic plus spring potential energy.
  Scalar energy(const State& x) const {
    return parameters_.mass * x(1) * x(1) / Scalar(2) + spring_.potential_energy(x(0));
  }

  /// F_f x2 [W], the power friction removes (>= 0 for a dissipative law).
  Scalar dissipated_power(const State& x, const Input& u) const {
    return friction_force(x, u) * x(1);
  }

  /// dE/dt = (u - F_f) x2 [W] along solutions: input power minus dissipated power. An exact
  /// identity of f: grad E . f(x, u) = power(x, u).
  Scalar power(const State& x, const Input& u) const {
    return (u(0) - friction_force(x, u)) * x(1);
  }

  // ---- domain --------------------------------------------------------------------------------

  /// Whether x lies where the spring law holds (|a x1| < 1 for a softening spring). Present
  /// only for springs with a limited domain, so integrators report `domain_left` for them.
  template <class S = Spring, std::enable_if_t<S::has_domain, int> = 0>
  bool in_domain(const State& x) const {
    return spring_.in_domain(x(0));
  }

  /// Throws std::domain_error when x lies outside the spring's domain; no-op otherwise.
  void require_in_domain(const State& x) const {
    if constexpr (Spring::has_domain) spring_.require_in_domain(x(0));
  }

  /// f(x, u) after require_in_domain(x): std::domain_error instead of a force computed from
  /// a law outside its validity.
  State f_checked(const State& x, const Input& u) const {
    require_in_domain(x);
    return f(x, u);
  }

  // ---- equilibria ----------------------------------------------------------------------------

  /// The isolated equilibria (y*, 0) for the constant force u, g(y*) = u (smooth friction
  /// laws, which all vanish at v = 0). Named "rest" where g'(y*) > 0 (a centre without
  /// friction, stable with it), "saddle" where g'(y*) < 0 (a softening spring beyond its
  /// peak) and "degenerate" where g'(y*) = 0. Empty when the spring cannot balance u (a
  /// softening spring with |u| above its peak force).
  template <class F = Friction, std::enable_if_t<!F::is_switched, int> = 0>
  FixedCapacityList<EquilibriumPoint, 2> equilibria(const Input& u) const {
    FixedCapacityList<EquilibriumPoint, 2> result;
    for (const Scalar& y : spring_.displacements_with_force(u(0))) {
      const Scalar stiffness = spring_.force_derivative(y);
      const char* name = stiffness > Scalar(0)   ? "rest"
                         : stiffness < Scalar(0) ? "saddle"
                                                 : "degenerate";
      result.push_back(EquilibriumPoint{State(y, Scalar(0)), u, name});
    }
    return result;
  }

  /// The equilibria of the unforced system (u = 0).
  template <class F = Friction, std::enable_if_t<!F::is_switched, int> = 0>
  FixedCapacityList<EquilibriumPoint, 2> equilibria() const {
    return equilibria(Input::Zero());
  }

  /// Every equilibrium for the constant force u, as segments of the x1 axis (x2 = 0), in
  /// increasing x1. Smooth friction: the isolated points of `equilibria(u)` as degenerate
  /// segments. Dry friction: the stuck set {x1 : |u - g(x1)| <= static_limit}; for a linear
  /// spring the one interval [(u - mu_s m g) / k, (u + mu_s m g) / k], which for u = 0 is
  /// Khalil's |x1| <= mu_s m g / k; for a softening spring up to three intervals (the spring
  /// force is small again near |a x1| = 1), open at the domain boundary.
  FixedCapacityList<EquilibriumSet, 3> equilibrium_set(const Input& u) const {
    FixedCapacityList<EquilibriumSet, 3> result;
    if constexpr (is_switched) {
      const Scalar limit = friction_.static_limit(normal_force());
      for (const auto& interval : spring_.displacements_with_force_in(u(0) - limit, u(0) + limit)) {
        result.push_back(EquilibriumSet{State(interval.lower, Scalar(0)),
                                        State(interval.upper, Scalar(0)), u, "stuck",
                                        interval.lower_included, interval.upper_included});
      }
    } else {
      for (const auto& point : equilibria(u)) {
        result.push_back(EquilibriumSet{point.x, point.x, u, point.name});
      }
    }
    return result;
  }

  /// The equilibrium set of the unforced system (u = 0).
  FixedCapacityList<EquilibriumSet, 3> equilibrium_set() const {
    return equilibrium_set(Input::Zero());
  }

  /// The same model on another scalar type (e.g. an automatic-differentiation scalar).
  template <class NewScalar>
  auto cast() const {
    using NewSpring = decltype(spring_.template cast<NewScalar>());
    using NewFriction = decltype(friction_.template cast<NewScalar>());
    return MassSpring<NewSpring, NewFriction>(
        MassSpringParameters<NewScalar>{NewScalar(parameters_.mass),
                                        NewScalar(parameters_.gravity)},
        spring_.template cast<NewScalar>(), friction_.template cast<NewScalar>());
  }

 private:
  Parameters parameters_;
  Spring spring_;
  Friction friction_;
  // 1/m, so that f and the Jacobians multiply instead of divide: a division costs as much
  // as the rest of a polynomial spring's f (BENCHMARKS.md, Duffing).
  Scalar inverse_mass_;
};

/// `MassSpring` from its parts, deducing the law types.
template <class Spring, class Friction>
MassSpring<Spring, Friction> make_mass_spring(
    const MassSpringParameters<typename Spring::Scalar>& parameters, Spring spring,
    Friction friction) {
  return MassSpring<Spring, Friction>(parameters, std::move(spring), std::move(friction));
}

}  // namespace nldyn
