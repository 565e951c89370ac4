// SPDX-License-Identifier: MIT
// The forward sensitivities of 4-state models (its own translation unit).
#include "sensitivities_impl.hpp"

namespace nldyn::python {

SensitivityRun run_sensitivities_4(std::shared_ptr<const ModelInterface<4>> model,
                                   const SensitivityRequest& request) {
  return detail::run_sensitivities<4>(std::move(model), request);
}

}  // namespace nldyn::python
