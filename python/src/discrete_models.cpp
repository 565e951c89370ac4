// SPDX-License-Identifier: MIT
// The discretised models of the bound model types: the erased maps for the methods with an
// analytic step tangent, and StormerVerlet and SymplecticEuler on the concrete model, whose
// tangent is autodiff through the stepper (the model on an autodiff scalar); and their
// forward sensitivities, on the erased model (Rodas4 and Rodas5P: on the concrete model,
// sensitivities_rosenbrock*.cpp).
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "discrete_map_impl.hpp"
#include "mass_spring_family.hpp"
#include "nldyn/models/cart_pole.hpp"
#include "nldyn/models/cart_pole_reduced.hpp"
#include "nldyn/models/duffing.hpp"
#include "nldyn/models/pendulum.hpp"
#include "sensitivities.hpp"

namespace nldyn::python {

namespace {

template <class Model>
std::unique_ptr<DiscreteMap> discretize_model(const Model& model, const std::string& name, double h,
                                              int substeps) {
  return detail::visit_fixed_step_method(name, [&](auto method) -> std::unique_ptr<DiscreteMap> {
    using Method = decltype(method);
    if constexpr (detail::has_autodiff_tangent_v<Method>) {
      return std::make_unique<detail::DiscreteMapOf<Method, Model>>(name, model, h, substeps);
    } else {
      auto erased = std::make_shared<const ModelInterfaceOf<Model>>(model);
      if constexpr (Model::state_dim == 2) {
        return discretize_erased_2(name, std::move(erased), h, substeps);
      } else {
        static_assert(Model::state_dim == 4, "the bindings discretise 2- and 4-state models");
        return discretize_erased_4(name, std::move(erased), h, substeps);
      }
    }
  });
}

}  // namespace

template <class Holder>
std::unique_ptr<DiscreteMap> discretize_holder(const Holder& holder, const std::string& method,
                                               double h, int substeps) {
  if constexpr (std::is_same_v<Holder, StickSlipMassSpringHolder>) {
    (void)holder;
    (void)h;
    (void)substeps;
    throw std::invalid_argument(
        "nldyn.DiscretizedModel: a StickSlipMassSpring switches between stick and slip, so one "
        "step of '" +
        method +
        "' is not a smooth map; discretise a SmoothMassSpring (e.g. with RegularizedFriction)");
  } else {
    return with_model(
        holder, [&](const auto& model) { return discretize_model(model, method, h, substeps); });
  }
}

template <class Holder>
SensitivityRun sensitivities_holder(const Holder& holder, const SensitivityRequest& request) {
  if constexpr (std::is_same_v<Holder, StickSlipMassSpringHolder>) {
    (void)holder;
    (void)request;
    throw std::invalid_argument(
        "nldyn.integrate_sensitivities: a StickSlipMassSpring switches between stick and slip, "
        "so its flow is not differentiable; use a SmoothMassSpring (e.g. with "
        "RegularizedFriction)");
  } else {
    if (is_rosenbrock_method(request.run.method)) {
      return rosenbrock_sensitivities_holder(holder, request);
    }
    return with_model(holder, [&](const auto& model) {
      using Model = std::decay_t<decltype(model)>;
      auto erased = std::make_shared<const ModelInterfaceOf<Model>>(model);
      if constexpr (Model::state_dim == 2) {
        return run_sensitivities_2(std::move(erased), request);
      } else {
        return run_sensitivities_4(std::move(erased), request);
      }
    });
  }
}

#define NLDYN_PYTHON_DISCRETIZE_HOLDER(Holder)                     \
  template std::unique_ptr<DiscreteMap> discretize_holder<Holder>( \
      const Holder&, const std::string&, double, int);             \
  template SensitivityRun sensitivities_holder<Holder>(const Holder&, const SensitivityRequest&);
NLDYN_PYTHON_DISCRETIZE_HOLDER(Pendulum<>)
NLDYN_PYTHON_DISCRETIZE_HOLDER(Duffing<>)
NLDYN_PYTHON_DISCRETIZE_HOLDER(CartPole<>)
NLDYN_PYTHON_DISCRETIZE_HOLDER(CartPoleReduced<>)
NLDYN_PYTHON_DISCRETIZE_HOLDER(SmoothMassSpringHolder)
NLDYN_PYTHON_DISCRETIZE_HOLDER(StickSlipMassSpringHolder)
#undef NLDYN_PYTHON_DISCRETIZE_HOLDER

}  // namespace nldyn::python
