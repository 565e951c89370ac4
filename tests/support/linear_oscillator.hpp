// SPDX-License-Identifier: MIT
#pragma once
// A linear model with a parameter vector, for tests whose reference is a closed form or the
// matrix exponential.
#include <array>

#include <Eigen/Core>

#include <nldyn/core/model_types.hpp>

namespace nldyn::test {
// x' = A(p) x + B(p) u with A = [[0, 1], [-p0, -p1]], B = [0; p2]: a linear model with a
// parameter vector, whose RK4 step map is known in closed form. Templated on the scalar so
// that dual numbers go through it (the Rosenbrock sensitivities need `cast`).
template <class Real = double>
struct BasicLinearOscillator : nldyn::ModelTypes<Real, 2, 1> {
  using Base = nldyn::ModelTypes<Real, 2, 1>;
  using typename Base::Evaluation;
  using typename Base::Input;
  using typename Base::InputJacobian;
  using typename Base::State;
  using typename Base::StateJacobian;
  static constexpr int parameter_dim = 3;
  using ParameterVector = Eigen::Matrix<Real, 3, 1>;
  using ParameterJacobian = Eigen::Matrix<Real, 2, 3>;
  ParameterVector p{Real(4.0), Real(0.3), Real(1.5)};
  StateJacobian a() const { return (StateJacobian() << Real(0), Real(1), -p(0), -p(1)).finished(); }
  InputJacobian b() const { return InputJacobian(Real(0), p(2)); }
  State f(const State& x, const Input& u) const { return a() * x + b() * u; }
  StateJacobian jacobian_x(const State& /*x*/, const Input& /*u*/) const { return a(); }
  InputJacobian jacobian_u(const State& /*x*/, const Input& /*u*/) const { return b(); }
  Evaluation f_and_jacobians(const State& x, const Input& u) const { return {f(x, u), a(), b()}; }
  ParameterJacobian jacobian_p(const State& x, const Input& u) const {
    ParameterJacobian j = ParameterJacobian::Zero();
    j(1, 0) = -x(0);
    j(1, 1) = -x(1);
    j(1, 2) = u(0);
    return j;
  }
  static constexpr std::array<const char*, 3> parameter_names{"stiffness", "damping", "gain"};
  ParameterVector parameter_vector() const { return p; }
  static BasicLinearOscillator from_parameter_vector(const ParameterVector& q) {
    BasicLinearOscillator model;
    model.p = q;
    return model;
  }
  template <class NewScalar>
  BasicLinearOscillator<NewScalar> cast() const {
    BasicLinearOscillator<NewScalar> model;
    model.p = p.template cast<NewScalar>();
    return model;
  }
};

using LinearOscillator = BasicLinearOscillator<double>;

}  // namespace nldyn::test
