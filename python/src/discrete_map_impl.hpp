// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// `DiscreteMapOf<Method, Model>`: `DiscreteMap` over `nldyn::DiscretizedModel<Method, Model>`,
/// and the method dispatch of the erased maps. Included by the discrete_*.cpp units only.

#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "conversions.hpp"
#include "discrete_map.hpp"
#include "method_list.hpp"
#include "nldyn/discrete/discretized_model.hpp"

namespace nldyn::python::detail {

/// The methods whose step tangent is autodiff through the stepper (discrete/tangents/).
template <class Method>
inline constexpr bool has_autodiff_tangent_v =
    std::is_same_v<Method, StormerVerlet> || std::is_same_v<Method, SymplecticEuler>;

template <class Model>
int parameter_count(const Model& model) {
  if constexpr (std::is_same_v<Model, ErasedModel<Model::state_dim>>) {
    return model.model_parameter_dim();
  } else {
    (void)model;
    return Model::parameter_dim;
  }
}

template <class Method, class Model>
class DiscreteMapOf final : public DiscreteMap {
  using Plant = DiscretizedModel<Method, Model>;
  using State = typename Model::State;
  using Input = typename Model::Input;

 public:
  DiscreteMapOf(std::string method, const Model& model, double h, int substeps)
      : method_(std::move(method)), plant_(model, h, substeps) {}

  DiscreteStepResult step(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const override {
    const auto next = plant_.step(state(x), input(u));
    DiscreteStepResult result;
    result.x = next.x;
    result.status = next.status;
    return result;
  }

  DiscreteStepResult step_and_jacobians(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                        bool parameters) const override {
    DiscreteStepResult result;
    auto fill = [&](const auto& next) {
      result.x = next.x;
      result.A = next.A;
      result.B = next.B;
      result.status = next.status;
    };
    if (parameters) {
      const auto next = plant_.step_and_jacobians(state(x), input(u), parameter_jacobian);
      fill(next);
      // The erased model's padding columns are dropped: P has the model's own parameters.
      result.P = next.P.leftCols(parameter_dim());
    } else {
      fill(plant_.step_and_jacobians(state(x), input(u)));
    }
    return result;
  }

  int state_dim() const override { return Model::state_dim; }
  int input_dim() const override { return Model::input_dim; }
  int parameter_dim() const override { return parameter_count(plant_.model()); }
  double step_size() const override { return plant_.step_size(); }
  int substeps() const override { return plant_.substeps(); }
  const std::string& method() const override { return method_; }

 private:
  static State state(const Eigen::VectorXd& x) { return to_fixed<State>(x, "the state x"); }
  static Input input(const Eigen::VectorXd& u) {
    if (u.size() == 0) return Input::Zero();
    return to_fixed<Input>(u, "the input u");
  }

  std::string method_;
  Plant plant_;
};

/// Calls visitor(Method{}) for the fixed-step method named `name`; throws
/// std::invalid_argument for an unknown or adaptive method.
template <class Visitor>
std::unique_ptr<DiscreteMap> visit_fixed_step_method(const std::string& name, Visitor&& visitor) {
  return visit_method(
      name,
      [&](auto method) -> std::unique_ptr<DiscreteMap> {
        using Method = decltype(method);
        if constexpr (is_adaptive_v<Method>) {
          throw std::invalid_argument(
              "nldyn.DiscretizedModel: method '" + name +
              "' is adaptive; a discretised model takes a fixed-step method "
              "(its step is a map of fixed size h): " +
              fixed_step_method_names());
        } else {
          return visitor(method);
        }
      },
      "nldyn.DiscretizedModel");
}

template <int N>
std::unique_ptr<DiscreteMap> discretize_erased(const std::string& name,
                                               std::shared_ptr<const ModelInterface<N>> model,
                                               double h, int substeps) {
  const ErasedModel<N> erased(std::move(model));
  return visit_fixed_step_method(name, [&](auto method) -> std::unique_ptr<DiscreteMap> {
    using Method = decltype(method);
    if constexpr (has_autodiff_tangent_v<Method>) {
      throw std::logic_error("nldyn (Python): " + name + " steps the concrete model");
    } else {
      return std::make_unique<DiscreteMapOf<Method, ErasedModel<N>>>(name, erased, h, substeps);
    }
  });
}

}  // namespace nldyn::python::detail
