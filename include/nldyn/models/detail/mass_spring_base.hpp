// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// What the smooth and the stick-slip mass-spring models share: their parameters and laws,
/// the parameter vector (m, g, spring law's, friction law's) and df/dp of a given friction
/// force, the right-hand side of a given friction force, energy and power, and the spring's
/// domain.

#include <array>
#include <type_traits>
#include <utility>

#include "nldyn/core/equilibrium.hpp"
#include "nldyn/core/equilibrium_interval.hpp"
#include "nldyn/core/errors.hpp"
#include "nldyn/core/fixed_capacity_list.hpp"
#include "nldyn/core/model_types.hpp"
#include "nldyn/models/detail/parameter_names.hpp"
#include "nldyn/models/friction_mode.hpp"
#include "nldyn/models/mass_spring_parameters.hpp"

namespace nldyn::detail {

/// The base of `Model<SpringLaw, FrictionLaw>` (SmoothMassSpring or StickSlipMassSpring):
/// m y'' + F_f + g(y) = F with x = (y [m], y' [m/s]), u = F [N] (Khalil section A.2). The
/// model supplies `f(x, u)` and `friction_force(x, u)`.
///
/// Parameter vector p = (mass, gravity, the spring law's parameters..., the friction law's
/// parameters...), named by `parameter_names` (e.g. LinearSpring + StaticCoulombViscousFriction:
/// (mass, gravity, stiffness, static_coefficient, kinetic_coefficient, viscous_coefficient)).
/// Gravity enters only through the normal force N = m g of the friction law: its column of
/// df/dp is zero for laws that ignore N (none, viscous, a user's h(v), Stribeck in newtons).
template <template <class, class> class Model, class SpringLaw, class FrictionLaw>
class MassSpringBase
    : public ParameterizedModelTypes<typename SpringLaw::Scalar, 2, 1,
                                     2 + SpringLaw::parameter_dim + FrictionLaw::parameter_dim> {
  using Types = ParameterizedModelTypes<typename SpringLaw::Scalar, 2, 1,
                                        2 + SpringLaw::parameter_dim + FrictionLaw::parameter_dim>;
  using Derived = Model<SpringLaw, FrictionLaw>;

 public:
  using typename Types::Evaluation;
  using typename Types::Input;
  using typename Types::ParameterJacobian;
  using typename Types::ParameterVector;
  using typename Types::Scalar;
  using typename Types::State;
  using typename Types::StateJacobian;
  using Types::parameter_dim;
  using Spring = SpringLaw;
  using Friction = FrictionLaw;
  using Parameters = MassSpringParameters<Scalar>;
  using EquilibriumPoint = Equilibrium<State, Input>;
  using EquilibriumSet = EquilibriumInterval<State, Input>;
  static_assert(std::is_same_v<typename Friction::Scalar, Scalar>,
                "MassSpring: the spring law and the friction law must use the same scalar type");

  /// True when the friction law is dry (discontinuous at v = 0) and the model is switched.
  static constexpr bool is_switched = Friction::is_switched;
  /// True when the spring law limits the displacement (softening spring).
  static constexpr bool has_domain = Spring::has_domain;
  /// For structure-preserving integrators: x1 = y is the position, x2 = y' its velocity.
  static constexpr std::array<int, 1> position_indices{0};
  static constexpr std::array<int, 1> velocity_indices{1};

  /// Throws std::invalid_argument unless m > 0 and g > 0 (finite), with 1/m and the normal
  /// force m g finite too (f divides by m, and dry friction scales with m g); the laws
  /// validated their own parameters when they were built.
  MassSpringBase(const Parameters& parameters, Spring spring, Friction friction)
      : parameters_(parameters), spring_(std::move(spring)), friction_(std::move(friction)) {
    const auto mass = parameter_name("MassSpring", "m", "mass [kg]");
    const auto gravity = parameter_name("MassSpring", "g", "gravity [m/s^2]");
    require_positive(mass, parameters.mass);
    require_positive(gravity, parameters.gravity);
    inverse_mass_ = Scalar(1) / parameters.mass;
    require(is_finite(inverse_mass_), mass, parameters.mass, "finite and > 0 with 1/m finite");
    require(is_finite(normal_force()), gravity, parameters.gravity,
            "finite and > 0 with the normal force m g finite");
    // The friction law's level at this normal force (mu N may overflow although both are
    // finite): the static limit of a dry law, the force and damping at v = 0 of a smooth one.
    const auto friction_name = [] {
      return parameter_name("MassSpring", "friction", "law at the normal force m g") + " at rest";
    };
    if constexpr (Friction::is_switched) {
      require(is_finite(friction_.static_limit(normal_force())), friction_name,
              friction_.static_limit(normal_force()), "finite (its static limit)");
    } else {
      const auto at_rest = friction_.force_and_derivative(Scalar(0), normal_force());
      require(is_finite(at_rest.force) && is_finite(at_rest.derivative), friction_name,
              is_finite(at_rest.force) ? at_rest.derivative : at_rest.force,
              "finite (its force and damping at v = 0)");
    }
  }

  /// (mass, gravity, spring law's names..., friction law's names...).
  static constexpr std::array<const char*, parameter_dim> parameter_names =
      concatenate_names(std::array<const char*, 2>{"mass", "gravity"},
                        concatenate_names(Spring::parameter_names, Friction::parameter_names));

  /// p = (m, g, spring law's p, friction law's p), the order of `parameter_names`.
  ParameterVector parameter_vector() const {
    ParameterVector p;
    p(0) = parameters_.mass;
    p(1) = parameters_.gravity;
    const auto spring = spring_.parameter_vector();
    const auto friction = friction_.parameter_vector();
    for (int i = 0; i < Spring::parameter_dim; ++i) p(2 + i) = spring(i);
    for (int i = 0; i < Friction::parameter_dim; ++i) p(kFrictionOffset + i) = friction(i);
    return p;
  }

  /// The model of p, validated as the constructors of the model and of both laws validate
  /// (std::invalid_argument naming the parameter). Offered when both laws can be built from
  /// their vectors (not for a ViscousFriction whose callables are lambdas).
  template <class S = Spring, class F = Friction,
            class = decltype(S::from_parameter_vector(
                std::declval<const typename S::ParameterVector&>())),
            class = decltype(F::from_parameter_vector(
                std::declval<const typename F::ParameterVector&>()))>
  static Derived from_parameter_vector(const ParameterVector& p) {
    typename S::ParameterVector spring;
    typename F::ParameterVector friction;
    for (int i = 0; i < S::parameter_dim; ++i) spring(i) = p(2 + i);
    for (int i = 0; i < F::parameter_dim; ++i) friction(i) = p(kFrictionOffset + i);
    return Derived(Parameters{p(0), p(1)}, S::from_parameter_vector(spring),
                   F::from_parameter_vector(friction));
  }

  const Parameters& parameters() const { return parameters_; }
  const Spring& spring() const { return spring_; }
  const Friction& friction() const { return friction_; }
  /// N = m g [N], the normal force dry friction is proportional to.
  Scalar normal_force() const { return parameters_.mass * parameters_.gravity; }

  /// E = m x2^2 / 2 + V(x1) [J]: kinetic plus spring potential energy.
  Scalar energy(const State& x) const {
    return parameters_.mass * x(1) * x(1) / Scalar(2) + spring_.potential_energy(x(0));
  }

  /// F_f x2 [W], the power friction removes (>= 0 for a dissipative law).
  Scalar dissipated_power(const State& x, const Input& u) const {
    return derived().friction_force(x, u) * x(1);
  }

  /// dE/dt = (u - F_f) x2 [W] along solutions: input power minus dissipated power. An exact
  /// identity of f: grad E . f(x, u) = power(x, u).
  Scalar power(const State& x, const Input& u) const {
    return (u(0) - derived().friction_force(x, u)) * x(1);
  }

  /// Whether x lies where the spring law holds (|a x1| < 1 for a softening spring): a bool,
  /// a mask of lanes for a pack scalar. Present only for springs with a limited domain, so
  /// integrators and the batch layer report `domain_left` for them.
  template <class S = Spring, std::enable_if_t<S::has_domain, int> = 0>
  auto in_domain(const State& x) const {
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
    return derived().f(x, u);
  }

  /// The equilibrium set of the unforced system (u = 0).
  FixedCapacityList<EquilibriumSet, 3> equilibrium_set() const {
    return derived().equilibrium_set(Input::Zero());
  }

  /// The same model on another scalar type (e.g. an automatic-differentiation scalar).
  template <class NewScalar>
  auto cast() const {
    using NewSpring = decltype(spring_.template cast<NewScalar>());
    using NewFriction = decltype(friction_.template cast<NewScalar>());
    return Model<NewSpring, NewFriction>(
        MassSpringParameters<NewScalar>{NewScalar(parameters_.mass),
                                        NewScalar(parameters_.gravity)},
        spring_.template cast<NewScalar>(), friction_.template cast<NewScalar>());
  }

 protected:
  /// Index of the friction law's first parameter in p.
  static constexpr int kFrictionOffset = 2 + Spring::parameter_dim;

  /// df/dp of f = (x2, [u - g(x1) - F_f] / m) for the friction force F_f with its derivatives
  /// in the law's parameters and in N = m g:
  ///   d/dm = -(g dF_f/dN + f2) / m,  d/dg = -dF_f/dN,  d/dp_spring = -dg(x1)/dp_spring / m,
  ///   d/dp_friction = -dF_f/dp_friction / m;  the first row is zero.
  template <int FrictionDim>
  ParameterJacobian parameter_jacobian_with(
      const State& x, const Input& u,
      const FrictionParameterDerivatives<Scalar, FrictionDim>& friction) const {
    static_assert(FrictionDim == Friction::parameter_dim, "one derivative per friction parameter");
    const Scalar acceleration = (u(0) - spring_.force(x(0)) - friction.force) * inverse_mass_;
    const auto spring = spring_.force_parameter_derivatives(x(0));
    ParameterJacobian jacobian = ParameterJacobian::Zero();
    jacobian(1, 0) = -(parameters_.gravity * friction.normal_force + acceleration) * inverse_mass_;
    jacobian(1, 1) = -friction.normal_force;
    for (int i = 0; i < Spring::parameter_dim; ++i) jacobian(1, 2 + i) = -spring(i) * inverse_mass_;
    for (int i = 0; i < Friction::parameter_dim; ++i) {
      jacobian(1, kFrictionOffset + i) = -friction.parameters(i) * inverse_mass_;
    }
    return jacobian;
  }

  /// Writes f = (x2, [u - g(x1) - F_f] / m) and its Jacobians [[0, 1], [-g'(x1) / m,
  /// -F_f' / m]], [0; 1 / m] into e, for the friction force F_f and its derivative F_f' in x2.
  void write_evaluation(const State& x, const Input& u, const FrictionForce<Scalar>& friction,
                        Evaluation& e) const {
    e.f << x(1), (u(0) - spring_.force(x(0)) - friction.force) * inverse_mass_;
    e.jacobian_x << Scalar(0), Scalar(1), -spring_.force_derivative(x(0)) * inverse_mass_,
        -friction.derivative * inverse_mass_;
    e.jacobian_u << Scalar(0), inverse_mass_;
  }

  /// df/dx = [[0, 1], [-g'(x1) / m, -F_f' / m]] for the friction derivative F_f' in x2.
  StateJacobian jacobian_x_with(const State& x, const Scalar& friction_derivative) const {
    StateJacobian A;
    A << Scalar(0), Scalar(1), -spring_.force_derivative(x(0)) * inverse_mass_,
        -friction_derivative * inverse_mass_;
    return A;
  }

  Parameters parameters_;
  Spring spring_;
  Friction friction_;
  // 1/m, so that f and the Jacobians multiply instead of divide.
  Scalar inverse_mass_;

 private:
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
};

}  // namespace nldyn::detail
