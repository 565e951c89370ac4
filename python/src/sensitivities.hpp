// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Forward sensitivities from Python: `nldyn::integrate_sensitivities` of a bound model under a
/// constant input. The explicit Runge-Kutta methods and RadauIIA5 run on `ErasedModel<N>` (one
/// instantiation per method and state dimension: sensitivities_2.cpp, sensitivities_4.cpp);
/// Rodas4 and Rodas5P, whose step is differentiated on dual numbers, on the concrete model
/// cast to them (sensitivities_rosenbrock*.cpp).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "erased_model.hpp"
#include "run_integration.hpp"

namespace nldyn::python {

/// An integration with S_x = dx/dx0, S_u = dx/du and (when asked for) S_p = dx/dp at the end
/// and at each sample.
struct SensitivityRun {
  RunResult result;
  Eigen::MatrixXd S_x, S_u, S_p;
  std::vector<Eigen::MatrixXd> sample_S_x, sample_S_u, sample_S_p;
};

/// What a sensitivity run takes besides the model.
struct SensitivityRequest {
  RunRequest run;     ///< method, x0, interval, options (events are not taken)
  Eigen::VectorXd u;  ///< the constant input (empty: zero)
  bool parameters = false;
  bool error_control = false;
};

/// Throws std::invalid_argument for a method without forward sensitivities, wrong sizes, and
/// whatever `nldyn::integrate_sensitivities` refuses.
SensitivityRun run_sensitivities_2(std::shared_ptr<const ModelInterface<2>> model,
                                   const SensitivityRequest& request);
SensitivityRun run_sensitivities_4(std::shared_ptr<const ModelInterface<4>> model,
                                   const SensitivityRequest& request);

/// The methods that differentiate their step on the concrete model's dual-number cast.
inline bool is_rosenbrock_method(const std::string& name) {
  return name == "Rodas4" || name == "Rodas5P";
}

/// Rodas4's or Rodas5P's sensitivities (request.run.method) of the model held by `holder`;
/// instantiated for the smooth holders in sensitivities_rosenbrock*.cpp.
template <class Holder>
SensitivityRun rosenbrock_sensitivities_holder(const Holder& holder,
                                               const SensitivityRequest& request);

/// The sensitivities of the model held by `holder`; instantiated in discrete_models.cpp.
template <class Holder>
SensitivityRun sensitivities_holder(const Holder& holder, const SensitivityRequest& request);

}  // namespace nldyn::python
