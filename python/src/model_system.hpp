// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// A model closed with an input chosen at run time (constant, a C++ cosine signal, a Python
/// signal u(t), or a Python feedback u(t, x) with an optional gain du/dx), as the
/// SystemInterface the integration entry points take: the bindings' counterpart of
/// `nldyn::with_input`, `with_signal` and `with_feedback` (systems/closed_system.hpp), with
/// the same dF/dx = df/dx + df/du du/dx and dF/dt = df/du du/dt.

#include <memory>
#include <stdexcept>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "conversions.hpp"
#include "erased_system.hpp"
#include "nldyn/core/model_traits.hpp"
#include "nldyn/core/signals.hpp"

namespace nldyn::python {

/// How the model's input is closed.
struct InputSpec {
  enum class Kind { constant, cosine, signal, feedback };
  Kind kind = Kind::constant;
  Eigen::VectorXd value;        ///< constant: u (empty: zero)
  CosineSignal<double> cosine;  ///< cosine: A cos(w t + phi)
  pybind11::object function;    ///< signal: u(t); feedback: u(t, x)
  pybind11::object gain;        ///< feedback: du/dx(t, x), or None
  /// True when evaluating the input calls Python (the GIL must then be held).
  bool calls_python() const { return kind == Kind::signal || kind == Kind::feedback; }
};

template <class Model>
class ModelSystem final : public SystemInterface<Model::state_dim> {
  static constexpr int N = Model::state_dim;
  using Base = SystemInterface<N>;

 public:
  using State = typename Model::State;
  using Input = typename Model::Input;
  using Coordinates = typename Base::Coordinates;

  /// `spec` must outlive the system, which refers to it: copying its Python objects would
  /// need the GIL, which integrate_ensemble's threads do not hold.
  ModelSystem(const Model& model, const InputSpec& spec) : model_(model), spec_(spec) {
    if (spec_.kind == InputSpec::Kind::constant) {
      constant_ = spec_.value.size() == 0 ? Input::Zero().eval()
                                          : to_fixed<Input>(spec_.value, "the constant input u");
    }
    if (spec_.kind == InputSpec::Kind::cosine && Model::input_dim != 1) {
      throw std::invalid_argument(
          "nldyn: a CosineSignal drives a model with one input; this one has " +
          std::to_string(Model::input_dim));
    }
  }

  /// u(t, x) as the closed system applies it.
  Input input(double t, const State& x) const {
    switch (spec_.kind) {
      case InputSpec::Kind::constant:
        break;
      case InputSpec::Kind::cosine: {
        Input u;
        u.setConstant(spec_.cosine(t));
        return u;
      }
      case InputSpec::Kind::signal: {
        const pybind11::gil_scoped_acquire gil;
        return input_from_python<Input>(spec_.function(t), "the signal u(t)");
      }
      case InputSpec::Kind::feedback: {
        const pybind11::gil_scoped_acquire gil;
        return input_from_python<Input>(spec_.function(t, x), "the feedback u(t, x)");
      }
    }
    return constant_;
  }

  Vector<N> f(double t, const Vector<N>& x) const override { return model_.f(x, input(t, x)); }

  Matrix<N> jacobian(double t, const Vector<N>& x) const override {
    const Input u = input(t, x);
    if (spec_.kind == InputSpec::Kind::feedback) {
      using Gain = Eigen::Matrix<double, Model::input_dim, N>;
      const Gain gain = [&] {
        const pybind11::gil_scoped_acquire gil;
        return matrix_from_python<Gain>(spec_.gain(t, x), "the feedback gain du/dx(t, x)");
      }();
      const auto e = model_.f_and_jacobians(x, u);
      return e.jacobian_x + e.jacobian_u * gain;
    }
    return model_.jacobian_x(x, u);
  }

  Vector<N> time_derivative(double t, const Vector<N>& x) const override {
    if (spec_.kind == InputSpec::Kind::cosine) {
      Input du;
      du.setConstant(spec_.cosine.derivative(t));
      return model_.jacobian_u(x, input(t, x)) * du;
    }
    return Vector<N>::Zero();  // constant input: autonomous
  }

  bool in_domain(const Vector<N>& x) const override {
    if constexpr (has_domain_v<Model>) {
      return model_.in_domain(x);
    } else {
      (void)x;
      return true;
    }
  }

  Capability capability() const override {
    switch (spec_.kind) {
      case InputSpec::Kind::constant:
      case InputSpec::Kind::cosine:
        return Capability::time_derivative;
      case InputSpec::Kind::signal:
        return Capability::jacobian;
      case InputSpec::Kind::feedback:
        break;
    }
    return spec_.gain ? Capability::jacobian : Capability::none;
  }

  Eigen::Index dimension() const override { return N; }

  bool has_lagrangian_form() const override { return has_lagrangian_form_v<Model>; }
  Coordinates generalized_momenta(const Vector<N>& x) const override {
    if constexpr (has_lagrangian_form_v<Model>) {
      return model_.generalized_momenta(x);
    } else {
      return Base::generalized_momenta(x);
    }
  }
  Coordinates generalized_force(double t, const Vector<N>& x) const override {
    if constexpr (has_lagrangian_form_v<Model>) {
      return model_.generalized_force(x, input(t, x));
    } else {
      return Base::generalized_force(t, x);
    }
  }
  Coordinates velocities_from_momenta(const Vector<N>& x, const Coordinates& p) const override {
    if constexpr (has_lagrangian_form_v<Model>) {
      return model_.velocities_from_momenta(x, p);
    } else {
      return Base::velocities_from_momenta(x, p);
    }
  }

  const Model& model() const { return model_; }

 private:
  Model model_;
  const InputSpec& spec_;
  Input constant_ = Input::Zero();
};

}  // namespace nldyn::python
