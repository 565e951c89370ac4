// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The parts of the Python module, each bound in its own translation unit.

#include <pybind11/pybind11.h>

namespace nldyn::python {

/// The model classes, the spring and friction laws, Equilibrium and Linearization.
void bind_models(pybind11::module_& m);

/// DiscretizedModel and exact_discretization.
void bind_discrete(pybind11::module_& m);

#if NLDYN_PYTHON_ENVIRONMENTS
/// The vectorised environments (needs the batch layer, i.e. xsimd).
void bind_environments(pybind11::module_& m);
#endif

}  // namespace nldyn::python
