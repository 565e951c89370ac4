// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Batch stepping from Python (batch_systems.cpp): N systems of one model class with their own
/// parameters, stepped in SIMD lanes by nldyn::batch::BatchStepper.

#include <pybind11/pybind11.h>

namespace nldyn::python {

/// BatchSystems (needs the batch layer, i.e. xsimd).
void bind_batch_systems(pybind11::module_& m);

}  // namespace nldyn::python
