// SPDX-License-Identifier: MIT
// The discretised models of 4-state models with an analytic step tangent (its own unit).
#include "discrete_map_impl.hpp"

namespace nldyn::python {

std::unique_ptr<DiscreteMap> discretize_erased_4(const std::string& method,
                                                 std::shared_ptr<const ModelInterface<4>> model,
                                                 double h, int substeps) {
  return detail::discretize_erased<4>(method, std::move(model), h, substeps);
}

}  // namespace nldyn::python
