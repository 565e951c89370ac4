// SPDX-License-Identifier: MIT
// The forward sensitivities of 2-state models (its own translation unit).
#include "sensitivities_impl.hpp"

namespace nldyn::python {

SensitivityRun run_sensitivities_2(std::shared_ptr<const ModelInterface<2>> model,
                                   const SensitivityRequest& request) {
  return detail::run_sensitivities<2>(std::move(model), request);
}

}  // namespace nldyn::python
