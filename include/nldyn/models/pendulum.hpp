// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The pendulum, Khalil section A.1, equations (A.1)-(A.4).

#include <array>
#include <cmath>

#include "nldyn/core/always_inline.hpp"
#include "nldyn/core/equilibrium.hpp"
#include "nldyn/core/errors.hpp"
#include "nldyn/core/fixed_capacity_list.hpp"
#include "nldyn/core/model_types.hpp"
#include "nldyn/core/sin_cos.hpp"

namespace nldyn {

/// Coefficients of x2' = -a sin(x1) - b x2 + c u.
///
/// Normalised time tau = Omega t (Khalil (A.2)): a = 1, b = k / (m Omega), c = m_o / m and
/// u = T / (m_o g l). In seconds: a = g / l [1/s^2], b = k / m [1/s], c = 1 / (m l^2)
/// [1/(kg m^2)] and u = T [N m]. Build either from physical quantities with
/// `Pendulum::normalized` or `Pendulum::in_seconds`.
template <class Scalar = double>
struct PendulumParameters {
  Scalar a = Scalar(1);  ///< gravity coefficient, > 0
  Scalar b = Scalar(0);  ///< viscous friction coefficient, >= 0 (0: conservative, (A.4))
  Scalar c = Scalar(1);  ///< input gain, finite
};

/// The physical pendulum: m l^2 theta'' + m g l sin(theta) + k l^2 theta' = T.
template <class Scalar = double>
struct PendulumPhysicalParameters {
  Scalar mass = Scalar(1);        ///< m [kg], bob mass, > 0
  Scalar length = Scalar(1);      ///< l [m], rod length, > 0
  Scalar friction = Scalar(0);    ///< k [kg/s], friction force k l theta' on the bob, >= 0
  Scalar gravity = Scalar(9.81);  ///< g [m/s^2], > 0
};

/// The pendulum x1' = x2, x2' = -a sin(x1) - b x2 + c u (Khalil (A.2), generalised by the
/// coefficient a so that one type covers normalised time and seconds).
///
/// State x = (theta [rad] from the downward vertical, theta' [rad per time unit]); input
/// u = the scaled applied torque (see `PendulumParameters`). With u = 0 this is (A.3), and
/// with b = 0 as well the conservative (A.4).
///
/// Parameter vector: the coefficients p = (a, b, c) the model holds (`PendulumParameters`),
/// not the physical (m, l, k, g): those enter only through a, b and c (`normalized`,
/// `in_seconds`), so that df/d(physical) = jacobian_p times d(a, b, c)/d(physical).
template <class ScalarType = double>
class Pendulum : public ParameterizedModelTypes<ScalarType, 2, 1, 3> {
  using Types = ParameterizedModelTypes<ScalarType, 2, 1, 3>;

 public:
  using typename Types::Evaluation;
  using typename Types::Input;
  using typename Types::InputJacobian;
  using typename Types::ParameterJacobian;
  using typename Types::ParameterVector;
  using typename Types::Scalar;
  using typename Types::State;
  using typename Types::StateJacobian;
  using Parameters = PendulumParameters<Scalar>;
  using PhysicalParameters = PendulumPhysicalParameters<Scalar>;
  /// For structure-preserving integrators: x1 = theta is the position, x2 = theta' its
  /// velocity (x1' = x2).
  static constexpr std::array<int, 1> position_indices{0};
  static constexpr std::array<int, 1> velocity_indices{1};

  /// Normalised pendulum (A.1) with a = 1, b = 0, c = 1.
  Pendulum() : Pendulum(Parameters{}) {}

  /// Throws std::invalid_argument unless a > 0, b >= 0 and c is finite.
  explicit Pendulum(const Parameters& parameters) : parameters_(parameters) {
    detail::require_positive(detail::parameter_name("Pendulum", "a", "gravity coefficient"),
                             parameters.a);
    detail::require_non_negative(detail::parameter_name("Pendulum", "b", "friction coefficient"),
                                 parameters.b);
    detail::require_finite(detail::parameter_name("Pendulum", "c", "input gain"), parameters.c);
  }

  /// Normalised-time model (A.1) of a physical pendulum whose torque is scaled by the
  /// nominal mass m_o: b = k / (m Omega), c = m_o / m, u = T / (m_o g l), tau = Omega t.
  /// Use an uncertain mass m with a fixed m_o to study robustness (b and c change together).
  static Pendulum normalized(const PhysicalParameters& physical, const Scalar& nominal_mass) {
    validate(physical);
    detail::require_positive(detail::parameter_name("Pendulum", "nominal_mass", "m_o [kg]"),
                             nominal_mass);
    const Scalar omega = natural_frequency(physical);
    return Pendulum(Parameters{Scalar(1), physical.friction / (physical.mass * omega),
                               nominal_mass / physical.mass});
  }

  /// Normalised-time model (A.1) with the nominal mass equal to the mass (c = 1).
  static Pendulum normalized(const PhysicalParameters& physical) {
    return normalized(physical, physical.mass);
  }

  /// Model in seconds with the torque T [N m] as input: a = g / l, b = k / m, c = 1/(m l^2).
  static Pendulum in_seconds(const PhysicalParameters& physical) {
    validate(physical);
    const Scalar& m = physical.mass;
    const Scalar& l = physical.length;
    return Pendulum(
        Parameters{physical.gravity / l, physical.friction / m, Scalar(1) / (m * l * l)});
  }

  /// Omega = sqrt(g / l) [1/s]: normalised time is tau = Omega t, and d/dt = Omega d/dtau.
  static Scalar natural_frequency(const PhysicalParameters& physical) {
    using std::sqrt;
    validate(physical);
    return sqrt(physical.gravity / physical.length);
  }

  /// The normalised input u = T / (m_o g l) for torque T [N m] (Khalil (A.1)).
  static Scalar normalized_input(const Scalar& torque, const PhysicalParameters& physical,
                                 const Scalar& nominal_mass) {
    return torque / (nominal_mass * physical.gravity * physical.length);
  }

  const Parameters& parameters() const { return parameters_; }

  /// The names of p = (a, b, c), as in `PendulumParameters`.
  static constexpr std::array<const char*, 3> parameter_names{"a", "b", "c"};

  /// p = (a, b, c).
  ParameterVector parameter_vector() const {
    return ParameterVector(parameters_.a, parameters_.b, parameters_.c);
  }

  /// The pendulum of p = (a, b, c); throws std::invalid_argument as the constructor does.
  static Pendulum from_parameter_vector(const ParameterVector& p) {
    return Pendulum(Parameters{p(0), p(1), p(2)});
  }

  /// df/dp = [[0, 0, 0], [-sin x1, -x2, u]] for p = (a, b, c).
  ParameterJacobian jacobian_p(const State& x, const Input& u) const {
    using std::sin;
    ParameterJacobian jacobian;
    jacobian << Scalar(0), Scalar(0), Scalar(0), -sin(x(0)), -x(1), u(0);
    return jacobian;
  }

  /// x' = f(x, u), Khalil (A.2).
  NLDYN_ALWAYS_INLINE State f(const State& x, const Input& u) const {
    using std::sin;
    const auto& p = parameters_;
    return State(x(1), -p.a * sin(x(0)) - p.b * x(1) + p.c * u(0));
  }

  /// df/dx = [[0, 1], [-a cos(x1), -b]].
  StateJacobian jacobian_x(const State& x, const Input& /*u*/) const {
    using std::cos;
    StateJacobian A;
    A << Scalar(0), Scalar(1), -parameters_.a * cos(x(0)), -parameters_.b;
    return A;
  }

  /// df/du = [0; c].
  InputJacobian jacobian_u(const State& /*x*/, const Input& /*u*/) const {
    return InputJacobian(Scalar(0), parameters_.c);
  }

  /// f, df/dx and df/du in one call, sharing sin and cos of x1.
  Evaluation f_and_jacobians(const State& x, const Input& u) const {
    const auto& p = parameters_;
    const auto [s, c] = sin_cos(x(0));
    Evaluation e;
    e.f << x(1), -p.a * s - p.b * x(1) + p.c * u(0);
    e.jacobian_x << Scalar(0), Scalar(1), -p.a * c, -p.b;
    e.jacobian_u << Scalar(0), p.c;
    return e;
  }

  /// E = x2^2 / 2 + a (1 - cos x1), zero at rest hanging down. Conserved when b = 0 and
  /// u = 0; in general dE/dt = x2 (c u - b x2). In seconds this is the mechanical energy
  /// divided by m l^2.
  Scalar energy(const State& x) const {
    using std::cos;
    return x(1) * x(1) / Scalar(2) + parameters_.a * (Scalar(1) - cos(x(0)));
  }

  /// dE/dt = x2 (c u - b x2): input power minus friction loss, exact along solutions.
  Scalar power(const State& x, const Input& u) const {
    return x(1) * (parameters_.c * u(0) - parameters_.b * x(1));
  }

  using EquilibriumPoint = Equilibrium<State, Input>;

  /// The two physically distinct equilibria for the constant input u: sin(x1) = c u / a,
  /// x2 = 0; "hanging" near x1 = 0 and "inverted" near x1 = pi. Empty when |c u / a| > 1
  /// (the torque exceeds what gravity can hold). All others are these plus 2 pi n.
  FixedCapacityList<EquilibriumPoint, 2> equilibria(const Input& u) const {
    using std::abs;
    using std::asin;
    FixedCapacityList<EquilibriumPoint, 2> result;
    const Scalar ratio = parameters_.c * u(0) / parameters_.a;
    if (abs(ratio) > Scalar(1)) return result;
    const Scalar angle = asin(ratio);
    const Scalar pi = Scalar(3.141592653589793238462643383279502884L);
    result.push_back(EquilibriumPoint{State(angle, Scalar(0)), u, "hanging"});
    result.push_back(EquilibriumPoint{State(pi - angle, Scalar(0)), u, "inverted"});
    return result;
  }

  /// The equilibria (0, 0) "hanging" and (pi, 0) "inverted" of the unforced pendulum.
  FixedCapacityList<EquilibriumPoint, 2> equilibria() const { return equilibria(Input::Zero()); }

  /// The same pendulum on another scalar type (e.g. an automatic-differentiation scalar).
  template <class NewScalar>
  Pendulum<NewScalar> cast() const {
    return Pendulum<NewScalar>(PendulumParameters<NewScalar>{
        NewScalar(parameters_.a), NewScalar(parameters_.b), NewScalar(parameters_.c)});
  }

 private:
  static void validate(const PhysicalParameters& physical) {
    detail::require_positive(detail::parameter_name("Pendulum", "mass", "m [kg]"), physical.mass);
    detail::require_positive(detail::parameter_name("Pendulum", "length", "l [m]"),
                             physical.length);
    detail::require_non_negative(detail::parameter_name("Pendulum", "friction", "k [kg/s]"),
                                 physical.friction);
    detail::require_positive(detail::parameter_name("Pendulum", "gravity", "g [m/s^2]"),
                             physical.gravity);
  }

  Parameters parameters_;
};

}  // namespace nldyn
