// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// How a model lives in Python: `BoundModel<Holder>` holds one C++ model, or a
/// `ModelVariant` of the mass-spring family's spring x friction types, behind the common base
/// `AnyModel`, whose `integrate` closes the model's input and calls the integration entry
/// point of its state dimension. `with_model` hands the concrete model to a generic lambda.

#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "discrete_map.hpp"
#include "model_system.hpp"
#include "run_integration.hpp"
#include "sensitivities.hpp"

namespace nldyn::python {

/// One of several model types (the mass-spring family's spring x friction combinations).
template <class... Models>
struct ModelVariant {
  std::variant<Models...> model;
  using First = std::tuple_element_t<0, std::tuple<Models...>>;
};

template <class Model, class Function>
decltype(auto) with_model(const Model& model, Function&& function) {
  return function(model);
}
template <class... Models, class Function>
decltype(auto) with_model(const ModelVariant<Models...>& holder, Function&& function) {
  return std::visit(std::forward<Function>(function), holder.model);
}

/// The representative model type of a holder, for compile-time traits (every alternative of
/// a variant has the same dimensions and members).
template <class Holder>
struct RepresentativeModel {
  using type = Holder;
};
template <class... Models>
struct RepresentativeModel<ModelVariant<Models...>> {
  using type = typename ModelVariant<Models...>::First;
};
template <class Holder>
using representative_t = typename RepresentativeModel<Holder>::type;

/// The base of every model class in Python.
class AnyModel {
 public:
  AnyModel() = default;
  AnyModel(const AnyModel&) = default;
  AnyModel& operator=(const AnyModel&) = default;
  virtual ~AnyModel() = default;
  virtual int state_dim() const = 0;
  virtual int input_dim() const = 0;
  /// Integrates the model closed with `input` as `request` says.
  virtual RunResult integrate(const RunRequest& request, const InputSpec& input) const = 0;
  /// The discrete-time model of the fixed-step `method` with step h (discrete_map.hpp).
  virtual std::unique_ptr<DiscreteMap> discretize(const std::string& method, double h,
                                                  int substeps) const = 0;
  /// A run with its forward sensitivities (sensitivities.hpp).
  virtual SensitivityRun sensitivities(const SensitivityRequest& request) const = 0;
};

template <class Model>
RunResult integrate_model(const Model& model, const RunRequest& request, const InputSpec& input) {
  const ModelSystem<Model> system(model, input);
  if constexpr (Model::state_dim == 2) {
    return run_integration_2(system, request);
  } else {
    static_assert(Model::state_dim == 4, "the bindings integrate 2- and 4-state models");
    return run_integration_4(system, request);
  }
}

template <class Holder>
class BoundModel final : public AnyModel {
 public:
  using Model = representative_t<Holder>;
  explicit BoundModel(Holder holder) : holder_(std::move(holder)) {}
  const Holder& holder() const { return holder_; }
  int state_dim() const override { return Model::state_dim; }
  int input_dim() const override { return Model::input_dim; }
  RunResult integrate(const RunRequest& request, const InputSpec& input) const override {
    return with_model(holder_,
                      [&](const auto& model) { return integrate_model(model, request, input); });
  }
  std::unique_ptr<DiscreteMap> discretize(const std::string& method, double h,
                                          int substeps) const override {
    return discretize_holder(holder_, method, h, substeps);
  }
  SensitivityRun sensitivities(const SensitivityRequest& request) const override {
    return sensitivities_holder(holder_, request);
  }

 private:
  Holder holder_;
};

}  // namespace nldyn::python
