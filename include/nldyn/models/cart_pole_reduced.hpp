// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The 2nd-order cart-pole model `CartPoleReduced`, Khalil section A.11: the pendulum on a
/// cart driven by the cart's acceleration, with its own parameters (m, L, J, g).
/// Conventions: see cart_pole_parameters.hpp.

#include <array>
#include <cmath>

#include "nldyn/core/always_inline.hpp"
#include "nldyn/core/equilibrium.hpp"
#include "nldyn/core/errors.hpp"
#include "nldyn/core/fixed_capacity_list.hpp"
#include "nldyn/core/model_types.hpp"
#include "nldyn/core/sin_cos.hpp"
#include "nldyn/models/cart_pole_parameters.hpp"

namespace nldyn {

/// The parameters `CartPoleReduced` uses: the pendulum's, without the cart's M and k.
/// The defaults are those of `CartPoleParameters` (a uniform 1 m rod of 0.1 kg).
template <class Scalar = double>
struct CartPoleReducedParameters {
  Scalar pendulum_mass = Scalar(0.1);    ///< m [kg], > 0
  Scalar pivot_to_center = Scalar(0.5);  ///< L [m], pivot to the pendulum's centre of gravity, > 0
  /// J [kg m^2], the pendulum's moment of inertia about its centre of gravity, >= 0.
  Scalar inertia = Scalar(0.1) * Scalar(0.5) * Scalar(0.5) / Scalar(3);
  Scalar gravity = Scalar(9.81);  ///< g [m/s^2], > 0

  /// m, L, J and g of a full cart-pole parameter set (M and k are dropped).
  static CartPoleReducedParameters of(const CartPoleParameters<Scalar>& full) {
    return CartPoleReducedParameters{full.pendulum_mass, full.pivot_to_center, full.inertia,
                                     full.gravity};
  }

  /// A uniform rod of length 2 L pivoted at one end: J = m L^2 / 3.
  static CartPoleReducedParameters uniform_rod(const Scalar& pendulum_mass,
                                               const Scalar& pivot_to_center,
                                               const Scalar& gravity = Scalar(9.81)) {
    return CartPoleReducedParameters{pendulum_mass, pivot_to_center,
                                     pendulum_mass * pivot_to_center * pivot_to_center / Scalar(3),
                                     gravity};
  }

  /// A point mass m on a massless rod of length L: J = 0.
  static CartPoleReducedParameters point_mass(const Scalar& pendulum_mass, const Scalar& rod_length,
                                              const Scalar& gravity = Scalar(9.81)) {
    return CartPoleReducedParameters{pendulum_mass, rod_length, Scalar(0), gravity};
  }

  /// J + m L^2 [kg m^2], the pendulum's moment of inertia about the pivot.
  Scalar inertia_about_pivot() const {
    return inertia + pendulum_mass * pivot_to_center * pivot_to_center;
  }

  /// The same parameters on another scalar type.
  template <class NewScalar>
  CartPoleReducedParameters<NewScalar> cast() const {
    return CartPoleReducedParameters<NewScalar>{NewScalar(pendulum_mass),
                                                NewScalar(pivot_to_center), NewScalar(inertia),
                                                NewScalar(gravity)};
  }
};

namespace detail {
/// Checks m, L, g > 0 and J >= 0 (finite) under the name CartPoleReduced, and returns p.
template <class Scalar>
const CartPoleReducedParameters<Scalar>& validated(const CartPoleReducedParameters<Scalar>& p) {
  validate_pendulum_on_cart(p.pendulum_mass, p.pivot_to_center, p.inertia, p.gravity,
                            "CartPoleReduced");
  return p;
}
}  // namespace detail

/// The pendulum of a cart-pole driven by the cart's acceleration: the first row of the
/// mass-matrix form, (J + m L^2) theta'' = m g L sin(theta) - m L a cos(theta), with
/// x = (theta [rad], theta' [rad/s]) and u = a = y'' [m/s^2] (Khalil section A.11):
///
///     x1' = x2,   x2' = [ m g L sin x1 - m L u cos x1 ] / (J + m L^2)
///
/// Exact for any cart motion: feeding it `CartPole::cart_acceleration(x, F)` reproduces the
/// full model's theta''. It is the usual model when the cart is position- or
/// velocity-controlled by a stiff servo. Conventions: see cart_pole_parameters.hpp.
///
/// Parameter vector p = (m, L, J, g) = (pendulum_mass, pivot_to_center, inertia, gravity), the
/// fields of `CartPoleReducedParameters`. m and J enter only through m L / (J + m L^2), so
/// their columns of df/dp are parallel (df/dm = -(J / m) df/dJ): from the pendulum's motion
/// alone, m and J cannot be told apart.
template <class ScalarType = double>
class CartPoleReduced : public ParameterizedModelTypes<ScalarType, 2, 1, 4> {
  using Types = ParameterizedModelTypes<ScalarType, 2, 1, 4>;

 public:
  using typename Types::Evaluation;
  using typename Types::Input;
  using typename Types::InputJacobian;
  using typename Types::ParameterJacobian;
  using typename Types::ParameterVector;
  using typename Types::Scalar;
  using typename Types::State;
  using typename Types::StateJacobian;
  using Parameters = CartPoleReducedParameters<Scalar>;
  using EquilibriumPoint = Equilibrium<State, Input>;
  /// For structure-preserving integrators: x1 = theta is the position, x2 = theta' its
  /// velocity.
  static constexpr std::array<int, 1> position_indices{0};
  static constexpr std::array<int, 1> velocity_indices{1};

  /// The default parameters (a uniform rod, see `CartPoleReducedParameters`).
  CartPoleReduced() : CartPoleReduced(Parameters{}) {}

  /// Throws std::invalid_argument unless m, L, g > 0 and J >= 0, all finite.
  explicit CartPoleReduced(const Parameters& parameters)
      : parameters_(detail::validated(parameters)),
        inertia_about_pivot_(parameters.inertia_about_pivot()),
        mass_length_(parameters.pendulum_mass * parameters.pivot_to_center) {}

  /// The pendulum of a full cart-pole parameter set. Throws std::invalid_argument unless the
  /// whole set is valid as for `CartPole` (m, M, L, g > 0 and J, k >= 0): it describes a
  /// cart-pole, so an invalid M or k is an error even though this model keeps only m, L, J, g.
  explicit CartPoleReduced(const CartPoleParameters<Scalar>& parameters)
      : CartPoleReduced(Parameters::of(detail::validated(parameters, "CartPoleReduced"))) {}

  const Parameters& parameters() const { return parameters_; }

  /// The names of p, the fields of `CartPoleReducedParameters`.
  static constexpr std::array<const char*, 4> parameter_names{"pendulum_mass", "pivot_to_center",
                                                              "inertia", "gravity"};

  /// p = (m, L, J, g).
  ParameterVector parameter_vector() const {
    const auto& p = parameters_;
    return ParameterVector(p.pendulum_mass, p.pivot_to_center, p.inertia, p.gravity);
  }

  /// The model of p = (m, L, J, g); throws std::invalid_argument as the constructor does.
  static CartPoleReduced from_parameter_vector(const ParameterVector& p) {
    return CartPoleReduced(Parameters{p(0), p(1), p(2), p(3)});
  }

  /// df/dp for p = (m, L, J, g): with I = J + m L^2 and x2' = m L (g s - u c) / I,
  /// dx2'/dp = [d(m L) (g s - u c) + m L dg s - x2' dI] / I, where (d(m L), dI, dg) is
  /// (L, L^2, 0), (m, 2 m L, 0), (0, 1, 0), (0, 0, 1) for m, L, J, g; the first row is zero.
  ParameterJacobian jacobian_p(const State& x, const Input& u) const {
    const auto [s, c] = sin_cos(x(0));
    const auto& p = parameters_;
    const Scalar& m = p.pendulum_mass;
    const Scalar& L = p.pivot_to_center;
    const Scalar inverse_inertia = Scalar(1) / inertia_about_pivot_;
    const Scalar drive = p.gravity * s - u(0) * c;  // g s - u c
    const Scalar acceleration = mass_length_ * drive * inverse_inertia;
    ParameterJacobian jacobian;
    jacobian.row(0).setZero();
    jacobian(1, 0) = (L * drive - acceleration * L * L) * inverse_inertia;
    jacobian(1, 1) = (m * drive - acceleration * Scalar(2) * m * L) * inverse_inertia;
    jacobian(1, 2) = -acceleration * inverse_inertia;
    jacobian(1, 3) = mass_length_ * s * inverse_inertia;
    return jacobian;
  }

  /// x' = f(x, u): x2' = m L (g sin x1 - u cos x1) / (J + m L^2).
  NLDYN_ALWAYS_INLINE State f(const State& x, const Input& u) const {
    const auto [s, c] = sin_cos(x(0));
    return State(x(1), mass_length_ * (parameters_.gravity * s - u(0) * c) / inertia_about_pivot_);
  }

  /// df/dx = [[0, 1], [m L (g cos x1 + u sin x1) / (J + m L^2), 0]].
  StateJacobian jacobian_x(const State& x, const Input& u) const {
    return f_and_jacobians(x, u).jacobian_x;
  }

  /// df/du = [0; -m L cos x1 / (J + m L^2)].
  InputJacobian jacobian_u(const State& x, const Input& u) const {
    return f_and_jacobians(x, u).jacobian_u;
  }

  /// f, df/dx and df/du in one call, sharing sin and cos of x1.
  Evaluation f_and_jacobians(const State& x, const Input& u) const {
    const auto [s, c] = sin_cos(x(0));
    const Scalar& g = parameters_.gravity;
    const Scalar gain = mass_length_ / inertia_about_pivot_;
    Evaluation e;
    e.f << x(1), mass_length_ * (g * s - u(0) * c) / inertia_about_pivot_;
    e.jacobian_x << Scalar(0), Scalar(1), gain * (g * c + u(0) * s), Scalar(0);
    e.jacobian_u << Scalar(0), -gain * c;
    return e;
  }

  /// E = (J + m L^2) x2^2 / 2 + m g L cos x1 [J]: the pendulum's energy in the cart's frame,
  /// zero potential at pivot height (m g L upright at rest, -m g L hanging at rest). The
  /// quantity energy-based swing-up controllers regulate; dE/dt = `power(x, u)`.
  Scalar energy(const State& x) const {
    using std::cos;
    return inertia_about_pivot_ * x(1) * x(1) / Scalar(2) +
           mass_length_ * parameters_.gravity * cos(x(0));
  }

  /// dE/dt = -m L u cos(x1) x2 [W]: the work rate of the inertial force -m a in the cart's
  /// frame, exact along solutions.
  Scalar power(const State& x, const Input& u) const {
    using std::cos;
    return -mass_length_ * u(0) * cos(x(0)) * x(1);
  }

  /// The equilibria for the constant acceleration u: tan(x1) = u / g, x2 = 0; "upright"
  /// leaning into the acceleration (x1 in (-pi/2, pi/2), 0 for u = 0) and "hanging"
  /// (that angle + pi). All others are these plus 2 pi n.
  FixedCapacityList<EquilibriumPoint, 2> equilibria(const Input& u) const {
    using std::atan2;
    const Scalar angle = atan2(u(0), parameters_.gravity);
    FixedCapacityList<EquilibriumPoint, 2> result;
    result.push_back(EquilibriumPoint{State(angle, Scalar(0)), u, "upright"});
    result.push_back(
        EquilibriumPoint{State(angle + detail::cart_pole_pi<Scalar>(), Scalar(0)), u, "hanging"});
    return result;
  }

  /// (0, 0) "upright" (a saddle) and (pi, 0) "hanging" (a centre) for u = 0.
  FixedCapacityList<EquilibriumPoint, 2> equilibria() const { return equilibria(Input::Zero()); }

  /// The same model on another scalar type (e.g. an automatic-differentiation scalar).
  template <class NewScalar>
  CartPoleReduced<NewScalar> cast() const {
    return CartPoleReduced<NewScalar>(parameters_.template cast<NewScalar>());
  }

 private:
  Parameters parameters_;
  Scalar inertia_about_pivot_;  // J + m L^2
  Scalar mass_length_;          // m L
};

}  // namespace nldyn
