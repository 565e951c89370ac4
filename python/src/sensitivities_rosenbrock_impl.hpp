// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Rodas4's and Rodas5P's forward sensitivities on the concrete model: their step contains
/// df/dx, so its tangent is the step on dual numbers with the model cast to them, which an
/// erased model cannot be. Included by sensitivities_rosenbrock*.cpp only.

#include <stdexcept>
#include <string>

#include "bound_model.hpp"
#include "sensitivities_impl.hpp"

namespace nldyn::python {

template <class Holder>
SensitivityRun rosenbrock_sensitivities_holder(const Holder& holder,
                                               const SensitivityRequest& request) {
  return with_model(holder, [&](const auto& model) -> SensitivityRun {
    using Model = std::decay_t<decltype(model)>;
    if (request.run.method == "Rodas4") {
      return detail::sensitivities_of(Rodas4{}, model, request, Model::parameter_dim);
    }
    if (request.run.method == "Rodas5P") {
      return detail::sensitivities_of(Rodas5P{}, model, request, Model::parameter_dim);
    }
    throw std::logic_error("nldyn (Python): " + request.run.method + " is not a Rosenbrock method");
  });
}

}  // namespace nldyn::python
