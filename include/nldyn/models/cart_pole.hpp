// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The inverted pendulum on a cart, Khalil (A.41)-(A.44): the 4th-order model `CartPole`
/// driven by the cart force, with its mass-matrix and Lagrangian forms. Including this header
/// also gives the 2nd-order `CartPoleReduced` (cart_pole_reduced.hpp) and the parameters
/// (cart_pole_parameters.hpp, which also states the conventions both models share).

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "nldyn/core/always_inline.hpp"
#include "nldyn/core/equilibrium.hpp"
#include "nldyn/core/fixed_capacity_list.hpp"
#include "nldyn/core/model_types.hpp"
#include "nldyn/core/sin_cos.hpp"
#include "nldyn/models/cart_pole_parameters.hpp"
#include "nldyn/models/cart_pole_reduced.hpp"

namespace nldyn {

/// The equations of motion of `CartPole` in mass-matrix form, M(q) q'' = r(q, q', F) with
/// q = (theta, y): Newton's laws with the pivot reactions eliminated (Khalil section A.11):
///
///     [ J + m L^2      m L cos(theta) ] [theta'']   [ m g L sin(theta)                   ]
///     [ m L cos(theta) m + M          ] [  y''  ] = [ F + m L theta'^2 sin(theta) - k y' ]
///
/// M(q) is symmetric positive definite with determinant Delta(theta).
template <class Scalar = double>
struct CartPoleMassMatrixForm {
  Eigen::Matrix<Scalar, 2, 2> mass_matrix;
  /// Gravity torque about the pivot, and applied force plus centripetal term minus friction.
  Eigen::Matrix<Scalar, 2, 1> right_hand_side;

  /// q'' = M(q)^-1 r by Cramer's rule: (theta'', y'').
  Eigen::Matrix<Scalar, 2, 1> accelerations() const {
    const auto& M = mass_matrix;
    const auto& r = right_hand_side;
    const Scalar determinant = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
    return Eigen::Matrix<Scalar, 2, 1>((M(1, 1) * r(0) - M(0, 1) * r(1)) / determinant,
                                       (M(0, 0) * r(1) - M(1, 0) * r(0)) / determinant);
  }
};

/// The inverted pendulum on a cart, Khalil (A.41)-(A.44): x = (theta [rad], theta' [rad/s],
/// y [m], y' [m/s]), u = F [N], with Q = u + m L x2^2 sin x1 - k x4 and
/// Delta(x1) = (J + m L^2)(m + M) - m^2 L^2 cos^2 x1,
///
///     x1' = x2                                                            (A.41)
///     x2' = [ (m + M) m g L sin x1 - m L cos x1 Q ] / Delta(x1)           (A.42)
///     x3' = x4                                                            (A.43)
///     x4' = [ -m^2 L^2 g sin x1 cos x1 + (J + m L^2) Q ] / Delta(x1)      (A.44)
///
/// Delta(x1) >= (J + m L^2) M + m J > 0, so f is smooth everywhere. Conventions: see
/// cart_pole_parameters.hpp (theta clockwise from upward, y to the right).
///
/// Parameter vector p = (m, M, L, J, k, g) = (pendulum_mass, cart_mass, pivot_to_center,
/// inertia, cart_friction, gravity), the fields of `CartPoleParameters` in order.
template <class ScalarType = double>
class CartPole : public ParameterizedModelTypes<ScalarType, 4, 1, 6> {
  using Types = ParameterizedModelTypes<ScalarType, 4, 1, 6>;

 public:
  using typename Types::Evaluation;
  using typename Types::Input;
  using typename Types::InputJacobian;
  using typename Types::ParameterJacobian;
  using typename Types::ParameterVector;
  using typename Types::Scalar;
  using typename Types::State;
  using typename Types::StateJacobian;
  using Parameters = CartPoleParameters<Scalar>;
  using MassMatrixForm = CartPoleMassMatrixForm<Scalar>;
  using Reduced = CartPoleReduced<Scalar>;
  using EquilibriumPoint = Equilibrium<State, Input>;
  /// For structure-preserving integrators: the positions (theta, y) = (x1, x3) and their
  /// velocities (theta', y') = (x2, x4).
  static constexpr std::array<int, 2> position_indices{0, 2};
  static constexpr std::array<int, 2> velocity_indices{1, 3};

  /// The default parameters (a uniform rod, see `CartPoleParameters`).
  CartPole() : CartPole(Parameters{}) {}

  /// Throws std::invalid_argument unless m, M, L, g > 0 and J, k >= 0, all finite.
  explicit CartPole(const Parameters& parameters)
      : parameters_(detail::validated(parameters, "CartPole")),
        total_mass_(parameters.total_mass()),
        inertia_about_pivot_(parameters.inertia_about_pivot()),
        mass_length_(parameters.pendulum_mass * parameters.pivot_to_center),
        delta_lower_bound_(inertia_about_pivot_ * parameters.cart_mass +
                           parameters.pendulum_mass * parameters.inertia) {}

  const Parameters& parameters() const { return parameters_; }

  /// The names of p, the fields of `CartPoleParameters`.
  static constexpr std::array<const char*, 6> parameter_names{
      "pendulum_mass", "cart_mass", "pivot_to_center", "inertia", "cart_friction", "gravity"};

  /// p = (m, M, L, J, k, g).
  ParameterVector parameter_vector() const {
    const auto& p = parameters_;
    ParameterVector vector;
    vector << p.pendulum_mass, p.cart_mass, p.pivot_to_center, p.inertia, p.cart_friction,
        p.gravity;
    return vector;
  }

  /// The cart-pole of p = (m, M, L, J, k, g); throws std::invalid_argument as the constructor
  /// does.
  static CartPole from_parameter_vector(const ParameterVector& p) {
    return CartPole(Parameters{p(0), p(1), p(2), p(3), p(4), p(5)});
  }

  /// df/dp for p = (m, M, L, J, k, g), sharing sin and cos of x1, Delta and Q with f. The
  /// parameters enter through I = J + m L^2, m + M, m L, Q = u + m L x2^2 sin x1 - k x4 and g;
  /// for each parameter, with those combinations' derivatives dI, d(m + M), d(m L), dQ, dg,
  ///   dN2 = g s (d(m + M) m L + (m + M) d(m L)) + dg (m + M) m L s - c (d(m L) Q + m L dQ),
  ///   dN4 = -(2 m L d(m L) g + (m L)^2 dg) s c + dI Q + I dQ,
  ///   dDelta = dI (m + M) + I d(m + M) - 2 m L d(m L) c^2,
  /// and dx2'/dp = (dN2 - x2' dDelta) / Delta, dx4'/dp = (dN4 - x4' dDelta) / Delta (s, c =
  /// sin x1, cos x1; N2, N4 the numerators of (A.42), (A.44)). Rows 1 and 3 are zero.
  ParameterJacobian jacobian_p(const State& x, const Input& u) const {
    const Terms t = terms(x, u);
    const auto& p = parameters_;
    const Scalar& m = p.pendulum_mass;
    const Scalar& L = p.pivot_to_center;
    const Scalar& g = p.gravity;
    const Scalar zero(0);
    const Scalar one(1);
    const Scalar x2_squared_sin = x(1) * x(1) * t.s;
    // (dI, d(m + M), d(m L), dQ, dg) for m, M, L, J, k, g.
    const ParameterDirection directions[6] = {
        {L * L, one, L, L * x2_squared_sin, zero},
        {zero, one, zero, zero, zero},
        {Scalar(2) * m * L, zero, m, m * x2_squared_sin, zero},
        {one, zero, zero, zero, zero},
        {zero, zero, zero, -x(3), zero},
        {zero, zero, zero, zero, one}};
    const Scalar inverse_delta = Scalar(1) / t.delta;
    ParameterJacobian jacobian = ParameterJacobian::Zero();
    for (int j = 0; j < 6; ++j) {
      const ParameterDirection& d = directions[j];
      const Scalar dn2 = g * t.s * (d.total_mass * mass_length_ + total_mass_ * d.mass_length) +
                         d.gravity * total_mass_ * mass_length_ * t.s -
                         t.c * (d.mass_length * t.q + mass_length_ * d.q);
      const Scalar dn4 = -(Scalar(2) * mass_length_ * d.mass_length * g +
                           mass_length_ * mass_length_ * d.gravity) *
                             t.s * t.c +
                         d.inertia * t.q + inertia_about_pivot_ * d.q;
      const Scalar d_delta = d.inertia * total_mass_ + inertia_about_pivot_ * d.total_mass -
                             Scalar(2) * mass_length_ * d.mass_length * t.c * t.c;
      jacobian(1, j) = (dn2 - t.theta_acceleration * d_delta) * inverse_delta;
      jacobian(3, j) = (dn4 - t.cart_acceleration * d_delta) * inverse_delta;
    }
    return jacobian;
  }

  /// x' = f(x, u), Khalil (A.41)-(A.44).
  NLDYN_ALWAYS_INLINE State f(const State& x, const Input& u) const {
    const Terms t = terms(x, u);
    return State(x(1), t.theta_acceleration, x(3), t.cart_acceleration);
  }

  /// df/dx; rows 2 and 4 by the quotient rule, N / Delta with dDelta/dx1 = 2 m^2 L^2 sin x1
  /// cos x1 (see `f_and_jacobians`).
  StateJacobian jacobian_x(const State& x, const Input& u) const {
    StateJacobian jacobian;
    write_jacobian_x(x, terms(x, u), jacobian);
    return jacobian;
  }

  /// df/du = [0; -m L cos x1; 0; J + m L^2] / Delta(x1).
  InputJacobian jacobian_u(const State& x, const Input& u) const {
    (void)u;  // the force enters f linearly
    // cos through sin_cos, as in terms(): the same value bit for bit as f_and_jacobians.
    const auto angle = sin_cos(x(0));
    return input_jacobian(angle.cos, delta_at_sin(angle.sin));
  }

  /// f, df/dx and df/du in one call, sharing sin and cos of x1 (and Delta, Q).
  ///
  /// With x2' = N2 / Delta, x4' = N4 / Delta, each partial is d(N / Delta) = (dN - f dDelta)
  /// / Delta, and only x1 enters Delta:
  ///   dQ/dx1 = m L x2^2 cos x1,  dQ/dx2 = 2 m L x2 sin x1,  dQ/dx4 = -k,  dQ/du = 1,
  ///   dN2/dx1 = (m + M) m g L cos x1 + m L sin x1 Q - m L cos x1 dQ/dx1,
  ///   dN4/dx1 = -m^2 L^2 g (cos^2 x1 - sin^2 x1) + (J + m L^2) dQ/dx1,
  ///   dN2/dv = -m L cos x1 dQ/dv and dN4/dv = (J + m L^2) dQ/dv for v = x2, x4, u.
  Evaluation f_and_jacobians(const State& x, const Input& u) const {
    const Terms t = terms(x, u);
    Evaluation e;
    e.f << x(1), t.theta_acceleration, x(3), t.cart_acceleration;
    write_jacobian_x(x, t, e.jacobian_x);
    e.jacobian_u = input_jacobian(t.c, t.delta);
    return e;
  }

  /// Delta(theta) = (J + m L^2)(m + M) - m^2 L^2 cos^2(theta) [kg^2 m^2], the determinant of
  /// the mass matrix; smallest at theta = 0 and pi, largest at theta = +-pi/2. Computed as
  /// (J + m L^2) M + m J + (m L sin theta)^2, the same value without the cancellation of the
  /// first form (which loses every digit when M << m and J << m L^2).
  Scalar delta(const Scalar& theta) const { return delta_at_sin(sin_cos(theta).sin); }

  /// (J + m L^2) M + m J = min over theta of Delta(theta) > 0.
  Scalar delta_lower_bound() const { return delta_lower_bound_; }

  /// The mass matrix M(q) alone (depends on theta only).
  Eigen::Matrix<Scalar, 2, 2> mass_matrix(const Scalar& theta) const {
    using std::cos;
    const Scalar mlc = mass_length_ * cos(theta);
    Eigen::Matrix<Scalar, 2, 2> M;
    M << inertia_about_pivot_, mlc, mlc, total_mass_;
    return M;
  }

  /// M(q) and the right-hand side r(q, q', F) before inversion; see `CartPoleMassMatrixForm`.
  MassMatrixForm mass_matrix_form(const State& x, const Input& u) const {
    using std::sin;
    MassMatrixForm form;
    form.mass_matrix = mass_matrix(x(0));
    const Scalar s = sin(x(0));
    form.right_hand_side << mass_length_ * parameters_.gravity * s,
        u(0) + mass_length_ * x(1) * x(1) * s - parameters_.cart_friction * x(3);
    return form;
  }

  /// y'' [m/s^2], the cart's acceleration (A.44): the input that makes `reduced_model()`
  /// reproduce this model's theta''.
  Scalar cart_acceleration(const State& x, const Input& u) const {
    return terms(x, u).cart_acceleration;
  }

  /// The 2nd-order model of the same pendulum (m, L, J, g), driven by the cart acceleration.
  Reduced reduced_model() const { return Reduced(Reduced::Parameters::of(parameters_)); }

  /// E = (M + m) y'^2 / 2 + m L y' theta' cos(theta) + (J + m L^2) theta'^2 / 2
  ///     + m g L cos(theta) [J]: kinetic energy plus potential energy with zero at pivot
  /// height. Conserved when k = 0 and F = 0; in general dE/dt = `power(x, u)`.
  Scalar energy(const State& x) const {
    using std::cos;
    const Scalar c = cos(x(0));
    return total_mass_ * x(3) * x(3) / Scalar(2) + mass_length_ * x(3) * x(1) * c +
           inertia_about_pivot_ * x(1) * x(1) / Scalar(2) + mass_length_ * parameters_.gravity * c;
  }

  /// dE/dt = F y' - k y'^2 [W]: input power minus friction loss, exact along solutions.
  Scalar power(const State& x, const Input& u) const {
    return u(0) * x(3) - parameters_.cart_friction * x(3) * x(3);
  }

  /// p = (M + m) y' + m L theta' cos(theta) [kg m/s], the horizontal momentum of cart and
  /// pendulum. Conserved when k = 0 and F = 0; in general dp/dt = `momentum_rate(x, u)`.
  Scalar momentum(const State& x) const {
    using std::cos;
    return total_mass_ * x(3) + mass_length_ * x(1) * cos(x(0));
  }

  /// dp/dt = F - k y' [N]: the net external horizontal force, exact along solutions.
  Scalar momentum_rate(const State& x, const Input& u) const {
    return u(0) - parameters_.cart_friction * x(3);
  }

  // ---- Lagrangian form (for SymplecticEuler, integrators/structure_preserving.hpp) ---------
  //
  // L = T - V with T = q'^T M(theta) q' / 2 (the mass matrix of CartPoleMassMatrixForm),
  // V = m g L cos(theta), generalised coordinates q = (theta, y) and the non-conservative
  // forces Q = (0, F - k y'). The kinetic energy depends on theta, so the momenta are not
  // proportional to the velocities: an integrator that is to be symplectic must step p.

  /// (theta, y)-shaped vectors: velocities, momenta, generalised forces.
  using Coordinates = Eigen::Matrix<Scalar, 2, 1>;

  /// p = dL/dq' = M(theta) (theta', y') [kg m^2/s, kg m/s]; p(1) is `momentum(x)`.
  Coordinates generalized_momenta(const State& x) const {
    return mass_matrix(x(0)) * Coordinates(x(1), x(3));
  }

  /// dp/dt = dL/dq + Q = (m g L sin(theta) - m L sin(theta) theta' y', F - k y') by
  /// Lagrange's equations; dT/dtheta = q'^T (dM/dtheta) q' / 2 = -m L sin(theta) theta' y'.
  /// With dM/dt q' moved to the right this is the mass-matrix form r(q, q', F).
  Coordinates generalized_force(const State& x, const Input& u) const {
    using std::sin;
    return Coordinates(mass_length_ * sin(x(0)) * (parameters_.gravity - x(1) * x(3)),
                       momentum_rate(x, u));
  }

  /// (theta', y') = M(theta)^-1 p at the angle of x, by Cramer's rule (det M = Delta(theta)).
  Coordinates velocities_from_momenta(const State& x, const Coordinates& p) const {
    using std::cos;
    const Scalar mlc = mass_length_ * cos(x(0));
    const Scalar inverse_delta = Scalar(1) / (inertia_about_pivot_ * total_mass_ - mlc * mlc);
    return Coordinates((total_mass_ * p(0) - mlc * p(1)) * inverse_delta,
                       (inertia_about_pivot_ * p(1) - mlc * p(0)) * inverse_delta);
  }

  /// The unforced equilibria with the cart at `cart_position`: (0, 0, y, 0) "upright"
  /// (unstable) and (pi, 0, y, 0) "hanging". Every y is an equilibrium (a line of them);
  /// angles 2 pi n apart are the same configuration. A constant F != 0 has none.
  FixedCapacityList<EquilibriumPoint, 2> equilibria(const Scalar& cart_position = Scalar(0)) const {
    FixedCapacityList<EquilibriumPoint, 2> result;
    const Scalar zero(0);
    result.push_back(
        EquilibriumPoint{State(zero, zero, cart_position, zero), Input::Zero(), "upright"});
    result.push_back(
        EquilibriumPoint{State(detail::cart_pole_pi<Scalar>(), zero, cart_position, zero),
                         Input::Zero(), "hanging"});
    return result;
  }

  /// The same model on another scalar type (e.g. an automatic-differentiation scalar).
  template <class NewScalar>
  CartPole<NewScalar> cast() const {
    return CartPole<NewScalar>(parameters_.template cast<NewScalar>());
  }

 private:
  // The derivatives of the combinations the parameters enter through, along one parameter.
  struct ParameterDirection {
    Scalar inertia;      // d(J + m L^2)
    Scalar total_mass;   // d(m + M)
    Scalar mass_length;  // d(m L)
    Scalar q;            // dQ
    Scalar gravity;      // dg
  };

  // What f and its Jacobians share.
  struct Terms {
    Scalar s, c;                // sin x1, cos x1
    Scalar q;                   // Q = u + m L x2^2 sin x1 - k x4
    Scalar delta;               // Delta(x1)
    Scalar theta_acceleration;  // x2' (A.42)
    Scalar cart_acceleration;   // x4' (A.44)
  };

  // Delta from s = sin x1, without cancellation (see `delta`).
  Scalar delta_at_sin(const Scalar& s) const {
    const Scalar mls = mass_length_ * s;
    return delta_lower_bound_ + mls * mls;
  }

  // df/du = [0; -m L c; 0; J + m L^2] / Delta.
  InputJacobian input_jacobian(const Scalar& c, const Scalar& delta) const {
    const Scalar inverse_delta = Scalar(1) / delta;
    InputJacobian jacobian;
    jacobian << Scalar(0), -mass_length_ * c * inverse_delta, Scalar(0),
        inertia_about_pivot_ * inverse_delta;
    return jacobian;
  }

  // df/dx from the shared terms (the partials are listed at f_and_jacobians).
  void write_jacobian_x(const State& x, const Terms& t, StateJacobian& jacobian) const {
    const Scalar& g = parameters_.gravity;
    const Scalar& I = inertia_about_pivot_;
    const Scalar mlc = mass_length_ * t.c;
    const Scalar d_delta = Scalar(2) * mass_length_ * mass_length_ * t.c * t.s;
    const Scalar dq_dtheta = mass_length_ * x(1) * x(1) * t.c;
    const Scalar dq_domega = Scalar(2) * mass_length_ * x(1) * t.s;
    const Scalar dq_dv = -parameters_.cart_friction;
    const Scalar dn2_dtheta =
        total_mass_ * mass_length_ * g * t.c + mass_length_ * t.s * t.q - mlc * dq_dtheta;
    const Scalar dn4_dtheta =
        -mass_length_ * mass_length_ * g * (t.c * t.c - t.s * t.s) + I * dq_dtheta;
    jacobian.setZero();
    jacobian(0, 1) = Scalar(1);
    // One division shared by the six quotients (a division costs as much as several
    // multiplications, and they would dominate the Jacobian's cost).
    const Scalar inverse_delta = Scalar(1) / t.delta;
    jacobian(1, 0) = (dn2_dtheta - t.theta_acceleration * d_delta) * inverse_delta;
    jacobian(1, 1) = -mlc * dq_domega * inverse_delta;
    jacobian(1, 3) = -mlc * dq_dv * inverse_delta;
    jacobian(2, 3) = Scalar(1);
    jacobian(3, 0) = (dn4_dtheta - t.cart_acceleration * d_delta) * inverse_delta;
    jacobian(3, 1) = I * dq_domega * inverse_delta;
    jacobian(3, 3) = I * dq_dv * inverse_delta;
  }

  NLDYN_ALWAYS_INLINE Terms terms(const State& x, const Input& u) const {
    const Scalar& g = parameters_.gravity;
    Terms t;
    const auto angle = sin_cos(x(0));
    t.s = angle.sin;
    t.c = angle.cos;
    t.q = u(0) + mass_length_ * x(1) * x(1) * t.s - parameters_.cart_friction * x(3);
    const Scalar mlc = mass_length_ * t.c;
    t.delta = delta_at_sin(t.s);
    t.theta_acceleration = (total_mass_ * mass_length_ * g * t.s - mlc * t.q) / t.delta;
    t.cart_acceleration =
        (-mass_length_ * mass_length_ * g * t.s * t.c + inertia_about_pivot_ * t.q) / t.delta;
    return t;
  }

  Parameters parameters_;
  Scalar total_mass_;           // m + M
  Scalar inertia_about_pivot_;  // J + m L^2
  Scalar mass_length_;          // m L
  Scalar delta_lower_bound_;    // (J + m L^2) M + m J
};

}  // namespace nldyn
