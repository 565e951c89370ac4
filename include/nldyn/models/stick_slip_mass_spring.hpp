// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The mass-spring model with dry friction, Khalil (A.6): a switched model whose right-hand
/// side is discontinuous across x2 = 0, where the mass sticks or slips.

#include <cmath>

#include "nldyn/core/always_inline.hpp"
#include "nldyn/core/fixed_capacity_list.hpp"
#include "nldyn/models/detail/dry_friction.hpp"
#include "nldyn/models/detail/mass_spring_base.hpp"
#include "nldyn/models/friction_mode.hpp"

namespace nldyn {

/// The mass-spring system m y'' + F_f + g(y) = F (Khalil section A.2) with a dry friction
/// law (`Friction::is_switched`: CoulombFriction, CoulombViscousFriction,
/// StaticCoulombViscousFriction, StribeckFriction, StribeckForceFriction).
///
/// State x = (x1, x2) = (y [m], y' [m/s]), input u = F [N]:
///
///     x1' = x2,   x2' = [u - g(x1) - F_f] / m
///
/// LinearSpring + StaticCoulombViscousFriction is Khalil (A.6), F_f = c x2 + eta(x1, x2).
/// The book writes eta's stuck branch for u = 0; here it holds for any spring and input: a
/// mass at rest sticks while |u - g(x1)| <= mu_s m g (see `friction_force`).
///
/// f is discontinuous across x2 = 0, and the model satisfies the switched-model contract of
/// core/switched_model.hpp (`Mode`, `f(x, u, mode)` and its Jacobians, `mode_at`,
/// `mode_guard`, `breakaway_mode`, `switching_function`) so that a hybrid integrator can
/// stick and slip exactly (integrators/switched_integration.hpp). With a softening spring
/// the equations hold only for |a x1| < 1: `in_domain(x)`, `f_checked`. Usually named
/// through `MassSpring<Spring, Friction>` (mass_spring.hpp).
template <class SpringLaw, class FrictionLaw>
class StickSlipMassSpring
    : public detail::MassSpringBase<StickSlipMassSpring, SpringLaw, FrictionLaw> {
  using Base = detail::MassSpringBase<StickSlipMassSpring, SpringLaw, FrictionLaw>;
  static_assert(FrictionLaw::is_switched,
                "StickSlipMassSpring takes a dry friction law; a smooth law gives a smooth "
                "model: use SmoothMassSpring (or MassSpring, which selects it)");

 public:
  using typename Base::EquilibriumSet;
  using typename Base::Evaluation;
  using typename Base::Input;
  using typename Base::InputJacobian;
  using typename Base::ParameterJacobian;
  using typename Base::ParameterVector;
  using typename Base::Scalar;
  using typename Base::State;
  using typename Base::StateJacobian;
  /// The modes of the switched-model contract.
  using Mode = FrictionMode;
  using Base::Base;

  // ---- the plain model: the active mode's field ---------------------------------------------

  /// x' = f(x, u) = (x2, [u - g(x1) - friction_force(x, u)] / m): (A.6) with eta resolved at
  /// x2 = 0 as `friction_force` documents. A stuck mass gets f = (0, 0) exactly; one breaking
  /// away accelerates against the static level. Precondition for a softening spring:
  /// in_domain(x) (see f_checked).
  NLDYN_ALWAYS_INLINE State f(const State& x, const Input& u) const {
    return State(x(1),
                 (u(0) - this->spring_.force(x(0)) - friction_force(x, u)) * this->inverse_mass_);
  }

  /// df/dx of the mode `mode_at(x, u)` selects. Off x2 = 0 the derivative of f in its slip
  /// region; on x2 = 0 zero when stuck (f is identically 0 on the stuck set, so the x1 column
  /// is exact and the x2 column, where no derivative exists, is taken as 0), and the
  /// breakaway direction's slip mode otherwise (exact in x1 and u, one-sided in x2).
  StateJacobian jacobian_x(const State& x, const Input& u) const {
    return jacobian_x(x, u, mode_at(x, u));
  }

  /// df/du = [0; 1 / m], or [0; 0] when `mode_at(x, u)` is stuck (a small change of u keeps
  /// the mass stuck, f stays 0).
  InputJacobian jacobian_u(const State& x, const Input& u) const {
    return jacobian_u(x, u, mode_at(x, u));
  }

  /// df/dp (order of `parameter_names`, see MassSpringBase) of the mode `mode_at(x, u)`
  /// selects, as jacobian_x does: off x2 = 0 the derivative of f in its slip region; zero when
  /// stuck (f is identically 0 on the stuck set, so exact inside it; at its boundary
  /// |u - g(x1)| = static_limit the mode itself depends on p and no derivative exists); at
  /// breakaway on x2 = 0 the slip mode's field, which the motion follows from then on (f's
  /// value there uses the static level, a set of measure zero in time).
  ParameterJacobian jacobian_p(const State& x, const Input& u) const {
    return jacobian_p(x, u, mode_at(x, u));
  }

  /// f, df/dx and df/du in one call (one spring and one friction evaluation).
  Evaluation f_and_jacobians(const State& x, const Input& u) const {
    const Mode mode = mode_at(x, u);
    Evaluation e = f_and_jacobians(x, u, mode);
    // f(x, u) differs from the mode's field only at breakaway on x2 = 0 (static level).
    if (x(1) == Scalar(0) && mode != Mode::stuck) e.f = f(x, u);
    return e;
  }

  // ---- one mode's field, defined on the whole plane -----------------------------------------

  /// The smooth vector field of `mode`, defined on the whole plane so that an integrator may
  /// evaluate it at stage points beyond the switching surface:
  ///   - slipping_forward / slipping_backward: (x2, [u - g(x1) - slip_force(x2, N, mode)] / m),
  ///     the slip branch of the friction law continued smoothly across x2 = 0;
  ///   - stuck: (0, 0), the mass held at rest (its constraint x2 = 0 is kept exactly).
  NLDYN_ALWAYS_INLINE State f(const State& x, const Input& u, Mode mode) const {
    if (mode == Mode::stuck) return State::Zero();
    return State(x(1), (u(0) - this->spring_.force(x(0)) -
                        this->friction_.slip_force(x(1), this->normal_force(), mode)) *
                           this->inverse_mass_);
  }

  /// df/dx of `f(x, u, mode)`: [[0, 1], [-g'/m, -slip_force'/m]], or 0 when stuck.
  StateJacobian jacobian_x(const State& x, const Input& /*u*/, Mode mode) const {
    if (mode == Mode::stuck) return StateJacobian::Zero();
    return this->jacobian_x_with(
        x, this->friction_.slip_force_derivative(x(1), this->normal_force(), mode));
  }

  /// df/du of `f(x, u, mode)`: [0; 1/m], or 0 when stuck.
  InputJacobian jacobian_u(const State& /*x*/, const Input& /*u*/, Mode mode) const {
    if (mode == Mode::stuck) return InputJacobian::Zero();
    return InputJacobian(Scalar(0), this->inverse_mass_);
  }

  /// df/dp of `f(x, u, mode)`: for a slip mode d(x2, [u - g(x1) - slip_force(x2, N, mode)] / m)
  /// / dp with N = m g (MassSpringBase lists the entries); 0 when stuck.
  ParameterJacobian jacobian_p(const State& x, const Input& u, Mode mode) const {
    if (mode == Mode::stuck) return ParameterJacobian::Zero();
    return this->parameter_jacobian_with(
        x, u, this->friction_.slip_force_parameter_derivatives(x(1), this->normal_force(), mode));
  }

  /// f, df/dx and df/du of `mode` in one call.
  Evaluation f_and_jacobians(const State& x, const Input& u, Mode mode) const {
    Evaluation e;
    if (mode == Mode::stuck) {
      e.f.setZero();
      e.jacobian_x.setZero();
      e.jacobian_u.setZero();
      return e;
    }
    this->write_evaluation(
        x, u, this->friction_.slip_force_and_derivative(x(1), this->normal_force(), mode), e);
    return e;
  }

  // ---- switching ----------------------------------------------------------------------------

  /// The switching surface: f is discontinuous where x2 = 0.
  Scalar switching_function(const State& x) const { return x(1); }

  /// |u - g(x1)| - static_limit(N) [N]: how far the force that the spring and the input put
  /// on a mass at rest exceeds what static friction can hold (mu_s m g for
  /// StaticCoulombViscousFriction). A mass at rest sticks while it is <= 0 and breaks away
  /// in the direction of u - g(x1) (`breakaway_mode`) when it becomes > 0.
  Scalar breakaway_margin(const State& x, const Input& u) const {
    using std::abs;
    return abs(u(0) - this->spring_.force(x(0))) -
           this->friction_.static_limit(this->normal_force());
  }

  /// d breakaway_margin / dp (order of `parameter_names`): -sign(u - g(x1)) dg(x1)/dp minus
  /// the static limit's derivatives, through N = m g for mass and gravity. Where u = g(x1)
  /// the margin has a corner and this takes sign 0.
  ParameterVector breakaway_margin_p(const State& x, const Input& u) const {
    const Scalar n = this->normal_force();
    const auto limit = this->friction_.static_limit_parameter_derivatives(n);
    const auto spring = this->spring_.force_parameter_derivatives(x(0));
    const Scalar direction = detail::sign_of(Scalar(u(0) - this->spring_.force(x(0))));
    ParameterVector gradient;
    gradient(0) = -limit.normal_force * this->parameters_.gravity;
    gradient(1) = -limit.normal_force * this->parameters_.mass;
    for (int i = 0; i < SpringLaw::parameter_dim; ++i) gradient(2 + i) = -direction * spring(i);
    for (int i = 0; i < FrictionLaw::parameter_dim; ++i) {
      gradient(Base::kFrictionOffset + i) = -limit.parameters(i);
    }
    return gradient;
  }

  /// d mode_guard(x, u, mode) / dp: zero for the slip modes (the guard is +-x2),
  /// -breakaway_margin_p(x, u) when stuck. With jacobian_p it gives a hybrid sensitivity
  /// analysis the event-time derivative at a switch.
  ParameterVector mode_guard_p(const State& x, const Input& u, Mode mode) const {
    if (mode != Mode::stuck) return ParameterVector::Zero();
    return -breakaway_margin_p(x, u);
  }

  /// The mode active at (x, u): slipping_forward for x2 > 0, slipping_backward for x2 < 0;
  /// on x2 = 0 (exactly), stuck when breakaway_margin(x, u) <= 0, otherwise the slipping
  /// mode in the direction of u - g(x1).
  Mode mode_at(const State& x, const Input& u) const {
    if (x(1) > Scalar(0)) return Mode::slipping_forward;
    if (x(1) < Scalar(0)) return Mode::slipping_backward;
    if (!(breakaway_margin(x, u) > Scalar(0))) return Mode::stuck;
    return breakaway_mode(x, u);
  }

  /// The slipping mode a mass at rest breaks away into: the direction of u - g(x1). A hybrid
  /// integrator uses it where the stuck guard reached zero, since there breakaway_margin is
  /// zero to rounding and mode_at may still answer stuck.
  Mode breakaway_mode(const State& x, const Input& u) const {
    return u(0) - this->spring_.force(x(0)) > Scalar(0) ? Mode::slipping_forward
                                                        : Mode::slipping_backward;
  }

  /// > 0 while `mode` remains valid, crossing zero from above where it ends: x2 for
  /// slipping_forward, -x2 for slipping_backward, -breakaway_margin(x, u) for stuck. A hybrid
  /// integrator advances f(x, u, mode), stops at the guard's zero (a terminal event, direction
  /// downward), sets x2 = 0 exactly when a slip ended, and continues in mode_at(x, u).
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

  // ---- friction and equilibria --------------------------------------------------------------

  /// The friction force F_f [N] at (x, u), the viscous part included, generalising Khalil's
  /// c y' + eta(y, y') of (A.6) to any spring and input:
  ///   - x2 != 0: slip_force(x2, N) (mu_k N sign(x2) + c x2 for (A.6));
  ///   - x2 = 0 and |u - g(x1)| <= static_limit: u - g(x1), the force that keeps the mass at
  ///     rest (x2' = 0); for (A.6) with u = 0 this is the book's -k y;
  ///   - x2 = 0 and |u - g(x1)| > static_limit: static_limit sign(u - g(x1)), the book's
  ///     -mu_s m g sign(y) for u = 0: the mass breaks away in the direction of u - g(x1).
  Scalar friction_force(const State& x, const Input& u) const {
    const Scalar n = this->normal_force();
    if (x(1) != Scalar(0)) return this->friction_.force(x(1), n);
    const Scalar applied = u(0) - this->spring_.force(x(0));
    const Scalar limit = this->friction_.static_limit(n);
    using std::abs;
    if (abs(applied) <= limit) return applied;
    return limit * detail::sign_of(applied);
  }

  /// Every equilibrium for the constant force u: the stuck set {x1 : |u - g(x1)| <=
  /// static_limit} on the x1 axis (x2 = 0), as segments in increasing x1. For a linear
  /// spring the one interval [(u - mu_s m g) / k, (u + mu_s m g) / k], which for u = 0 is
  /// Khalil's |x1| <= mu_s m g / k; for a softening spring up to three intervals (the spring
  /// force is small again near |a x1| = 1), open at the domain boundary.
  FixedCapacityList<EquilibriumSet, 3> equilibrium_set(const Input& u) const {
    FixedCapacityList<EquilibriumSet, 3> result;
    const Scalar limit = this->friction_.static_limit(this->normal_force());
    for (const auto& interval :
         this->spring_.displacements_with_force_in(u(0) - limit, u(0) + limit)) {
      result.push_back(EquilibriumSet{State(interval.lower, Scalar(0)),
                                      State(interval.upper, Scalar(0)), u, "stuck",
                                      interval.lower_included, interval.upper_included});
    }
    return result;
  }
  using Base::equilibrium_set;
};

}  // namespace nldyn
