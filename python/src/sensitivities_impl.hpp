// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The body of the sensitivity entry points; included by sensitivities_2.cpp,
/// sensitivities_4.cpp and sensitivities_rosenbrock.cpp only.

#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "conversions.hpp"
#include "method_list.hpp"
#include "nldyn/discrete/forward_sensitivities.hpp"
#include "sensitivities.hpp"

namespace nldyn::python::detail {

template <class Method>
struct IsExplicitRungeKutta : std::false_type {};
template <class Tableau>
struct IsExplicitRungeKutta<ExplicitRungeKutta<Tableau>> : std::true_type {};

template <class Method>
inline constexpr bool is_rosenbrock_v =
    std::is_same_v<Method, Rodas4> || std::is_same_v<Method, Rodas5P>;

/// The methods nldyn::integrate_sensitivities takes (forward_sensitivities.hpp).
template <class Method>
inline constexpr bool has_forward_sensitivities_v =
    IsExplicitRungeKutta<Method>::value || std::is_same_v<Method, RadauIIA5> ||
    is_rosenbrock_v<Method>;

/// Their names, for the error message.
inline std::string sensitivity_method_names() {
  std::string names;
#define NLDYN_PYTHON_SENSITIVITY_NAME(M) \
  if (has_forward_sensitivities_v<M>) names += (names.empty() ? "" : ", ") + std::string(#M);
  NLDYN_PYTHON_METHODS(NLDYN_PYTHON_SENSITIVITY_NAME)
#undef NLDYN_PYTHON_SENSITIVITY_NAME
  return "the methods with forward sensitivities are " + names;
}

template <class Model, bool WithParameters>
SensitivityRun to_sensitivity_run(const SensitivityResult<Model, WithParameters>& r,
                                  int parameter_dim) {
  SensitivityRun out;
  out.result = to_run_result(static_cast<const IntegrationResult<typename Model::State>&>(r));
  auto convert = [&](const Sensitivities<Model, WithParameters>& s, Eigen::MatrixXd& S_x,
                     Eigen::MatrixXd& S_u, Eigen::MatrixXd& S_p) {
    S_x = s.S_x;
    S_u = s.S_u;
    // The erased model's padding columns are dropped: S_p has the model's own parameters.
    if constexpr (WithParameters) S_p = s.S_p.leftCols(parameter_dim);
  };
  convert(r.sensitivities, out.S_x, out.S_u, out.S_p);
  for (const auto& s : r.sample_sensitivities) {
    Eigen::MatrixXd S_x, S_u, S_p;
    convert(s, S_x, S_u, S_p);
    out.sample_S_x.push_back(std::move(S_x));
    out.sample_S_u.push_back(std::move(S_u));
    if constexpr (WithParameters) out.sample_S_p.push_back(std::move(S_p));
  }
  return out;
}

/// `method`'s sensitivities of `model` as `request` says; `parameter_dim` columns of S_p are
/// the model's own (the erased model pads its parameter vector).
template <class Method, class Model>
SensitivityRun sensitivities_of(const Method& method, const Model& model,
                                const SensitivityRequest& request, int parameter_dim) {
  using State = typename Model::State;
  using Input = typename Model::Input;
  const State x0 = to_fixed<State>(request.run.x0, "x0");
  const Input u = request.u.size() == 0 ? Input::Zero().eval()
                                        : to_fixed<Input>(request.u, "the constant input u");
  SensitivityOptions sensitivity_options;
  sensitivity_options.error_control = request.error_control;
  const auto& r = request.run;
  if (request.parameters) {
    return to_sensitivity_run(integrate_sensitivities(method, model, u, x0, r.t0, r.t1, r.options,
                                                      sensitivity_options, parameter_jacobian),
                              parameter_dim);
  }
  return to_sensitivity_run(
      integrate_sensitivities(method, model, u, x0, r.t0, r.t1, r.options, sensitivity_options),
      parameter_dim);
}

/// The explicit Runge-Kutta methods (adaptive and fixed-step) and RadauIIA5, whose step
/// tangents read only the model's Jacobians, on the erased model; Rodas4 and Rodas5P
/// differentiate their step on dual numbers and run on the concrete model
/// (sensitivities_rosenbrock.cpp).
template <int N>
SensitivityRun run_sensitivities(std::shared_ptr<const ModelInterface<N>> interface,
                                 const SensitivityRequest& request) {
  const ErasedModel<N> model(std::move(interface));
  return visit_method(
      request.run.method,
      [&](auto method) -> SensitivityRun {
        using Method = decltype(method);
        if constexpr (is_rosenbrock_v<Method>) {
          throw std::logic_error("nldyn (Python): " + request.run.method +
                                 " differentiates the concrete model");
        } else if constexpr (has_forward_sensitivities_v<Method>) {
          return sensitivities_of(method, model, request, model.model_parameter_dim());
        } else {
          throw std::invalid_argument("nldyn.integrate_sensitivities: method '" +
                                      request.run.method + "' has no forward sensitivities; " +
                                      sensitivity_method_names());
        }
      },
      "nldyn.integrate_sensitivities");
}

}  // namespace nldyn::python::detail
