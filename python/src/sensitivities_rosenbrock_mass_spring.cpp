// SPDX-License-Identifier: MIT
// Rodas4's and Rodas5P's forward sensitivities of the smooth mass-spring family (its own
// translation unit: 21 model types).
#include "mass_spring_family.hpp"
#include "sensitivities_rosenbrock_impl.hpp"

namespace nldyn::python {

template SensitivityRun rosenbrock_sensitivities_holder<SmoothMassSpringHolder>(
    const SmoothMassSpringHolder&, const SensitivityRequest&);

}  // namespace nldyn::python
