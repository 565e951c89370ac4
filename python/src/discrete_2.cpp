// SPDX-License-Identifier: MIT
// The discretised models of 2-state models with an analytic step tangent (its own unit).
#include "discrete_map_impl.hpp"

namespace nldyn::python {

std::unique_ptr<DiscreteMap> discretize_erased_2(const std::string& method,
                                                 std::shared_ptr<const ModelInterface<2>> model,
                                                 double h, int substeps) {
  return detail::discretize_erased<2>(method, std::move(model), h, substeps);
}

}  // namespace nldyn::python
