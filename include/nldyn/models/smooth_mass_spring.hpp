// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The mass-spring model with a smooth friction law, Khalil section A.2 (Duffing's equation
/// (A.5) is one case): a smooth right-hand side with isolated equilibria.

#include "nldyn/core/always_inline.hpp"
#include "nldyn/core/fixed_capacity_list.hpp"
#include "nldyn/models/detail/mass_spring_base.hpp"

namespace nldyn {

/// The mass-spring system m y'' + F_f(y') + g(y) = F (Khalil section A.2) with a smooth
/// friction law (`Friction::is_switched` false: NoFriction, LinearViscousFriction,
/// ViscousFriction, RegularizedFriction).
///
/// State x = (x1, x2) = (y [m], y' [m/s]), input u = F [N]:
///
///     x1' = x2,   x2' = [u - g(x1) - F_f(x2)] / m
///
/// `Spring` is a spring law from spring_laws.hpp giving g(y) and its potential energy; the
/// scalar type is `Spring::Scalar`, which `Friction::Scalar` must equal. HardeningSpring +
/// LinearViscousFriction is Duffing's equation (A.5) (see duffing.hpp). With a softening
/// spring the equations hold only for |a x1| < 1: `in_domain(x)` is the predicate, `f`
/// assumes it, and `f_checked` throws std::domain_error outside. Usually named through
/// `MassSpring<Spring, Friction>` (mass_spring.hpp).
template <class SpringLaw, class FrictionLaw>
class SmoothMassSpring : public detail::MassSpringBase<SmoothMassSpring, SpringLaw, FrictionLaw> {
  using Base = detail::MassSpringBase<SmoothMassSpring, SpringLaw, FrictionLaw>;
  static_assert(!FrictionLaw::is_switched,
                "SmoothMassSpring takes a smooth friction law; a dry law makes the model "
                "switched: use StickSlipMassSpring (or MassSpring, which selects it)");

 public:
  using Base::Base;
  using typename Base::EquilibriumPoint;
  using typename Base::EquilibriumSet;
  using typename Base::Evaluation;
  using typename Base::Input;
  using typename Base::InputJacobian;
  using typename Base::ParameterJacobian;
  using typename Base::Scalar;
  using typename Base::State;
  using typename Base::StateJacobian;

  /// x' = f(x, u) = (x2, [u - g(x1) - F_f(x2)] / m). Precondition for a softening spring:
  /// in_domain(x) (see f_checked).
  NLDYN_ALWAYS_INLINE State f(const State& x, const Input& u) const {
    return State(x(1),
                 (u(0) - this->spring_.force(x(0)) - friction_force(x, u)) * this->inverse_mass_);
  }

  /// df/dx = [[0, 1], [-g'(x1) / m, -F_f'(x2) / m]].
  StateJacobian jacobian_x(const State& x, const Input& /*u*/) const {
    return this->jacobian_x_with(x, this->friction_.force_derivative(x(1), this->normal_force()));
  }

  /// df/du = [0; 1 / m].
  InputJacobian jacobian_u(const State& /*x*/, const Input& /*u*/) const {
    return InputJacobian(Scalar(0), this->inverse_mass_);
  }

  /// f, df/dx and df/du in one call (one spring and one friction evaluation).
  Evaluation f_and_jacobians(const State& x, const Input& u) const {
    Evaluation e;
    this->write_evaluation(x, u, this->friction_.force_and_derivative(x(1), this->normal_force()),
                           e);
    return e;
  }

  /// df/dp at (x, u) in the order of `parameter_names` (mass, gravity, spring law's, friction
  /// law's; see MassSpringBase), from one evaluation of the friction law with its parameter
  /// derivatives. Exact wherever f is (a softening spring: in_domain(x)).
  ParameterJacobian jacobian_p(const State& x, const Input& u) const {
    return this->parameter_jacobian_with(
        x, u, this->friction_.force_parameter_derivatives(x(1), this->normal_force()));
  }

  /// The friction force F_f(x2) [N], the viscous part included.
  Scalar friction_force(const State& x, const Input& /*u*/) const {
    return this->friction_.force(x(1), this->normal_force());
  }

  /// The isolated equilibria (y*, 0) for the constant force u, g(y*) = u (every smooth
  /// friction law vanishes at v = 0). Named "rest" where g'(y*) > 0 (a centre without
  /// friction, stable with it), "saddle" where g'(y*) < 0 (a softening spring beyond its
  /// peak) and "degenerate" where g'(y*) = 0. Empty when the spring cannot balance u (a
  /// softening spring with |u| above its peak force).
  FixedCapacityList<EquilibriumPoint, 2> equilibria(const Input& u) const {
    FixedCapacityList<EquilibriumPoint, 2> result;
    for (const Scalar& y : this->spring_.displacements_with_force(u(0))) {
      const Scalar stiffness = this->spring_.force_derivative(y);
      const char* name = stiffness > Scalar(0)   ? "rest"
                         : stiffness < Scalar(0) ? "saddle"
                                                 : "degenerate";
      result.push_back(EquilibriumPoint{State(y, Scalar(0)), u, name});
    }
    return result;
  }

  /// The equilibria of the unforced system (u = 0).
  FixedCapacityList<EquilibriumPoint, 2> equilibria() const { return equilibria(Input::Zero()); }

  /// The points of `equilibria(u)` as degenerate segments of the x1 axis, in increasing x1
  /// (the same answer type as the stick-slip model's equilibrium sets).
  FixedCapacityList<EquilibriumSet, 3> equilibrium_set(const Input& u) const {
    FixedCapacityList<EquilibriumSet, 3> result;
    for (const auto& point : equilibria(u)) {
      result.push_back(EquilibriumSet{point.x, point.x, u, point.name});
    }
    return result;
  }
  using Base::equilibrium_set;
};

}  // namespace nldyn
