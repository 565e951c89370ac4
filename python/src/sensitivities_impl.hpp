// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The body of the sensitivity entry points; included by sensitivities_2.cpp and
/// sensitivities_4.cpp only.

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

template <int N>
SensitivityRun run_sensitivities(std::shared_ptr<const ModelInterface<N>> interface,
                                 const SensitivityRequest& request) {
  using Model = ErasedModel<N>;
  using State = typename Model::State;
  using Input = typename Model::Input;
  const Model model(std::move(interface));
  const State x0 = to_fixed<State>(request.run.x0, "x0");
  const Input u = request.u.size() == 0 ? Input::Zero().eval()
                                        : to_fixed<Input>(request.u, "the constant input u");
  SensitivityOptions sensitivity_options;
  sensitivity_options.error_control = request.error_control;
  const int p = model.model_parameter_dim();
  return visit_method(
      request.run.method,
      [&](auto method) -> SensitivityRun {
        using Method = decltype(method);
        if constexpr ((IsExplicitRungeKutta<Method>::value && is_adaptive_v<Method>) ||
                      std::is_same_v<Method, RadauIIA5>) {
          const auto& r = request.run;
          if (request.parameters) {
            return to_sensitivity_run(
                integrate_sensitivities(method, model, u, x0, r.t0, r.t1, r.options,
                                        sensitivity_options, parameter_jacobian),
                p);
          }
          return to_sensitivity_run(integrate_sensitivities(method, model, u, x0, r.t0, r.t1,
                                                            r.options, sensitivity_options),
                                    p);
        } else {
          throw std::invalid_argument(
              "nldyn.integrate_sensitivities: method '" + request.run.method +
              "' is not an explicit adaptive Runge-Kutta method (BogackiShampine32, "
              "DormandPrince54, Tsitouras54, DormandPrince853, Verner76, Verner98) or "
              "RadauIIA5");
        }
      },
      "nldyn.integrate_sensitivities");
}

}  // namespace nldyn::python::detail
