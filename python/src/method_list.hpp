// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Every integration method by its C++ name, for dispatch from a Python string, and what
/// each needs of a system.

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "nldyn/integrators/stepper.hpp"
#include "nldyn/integrators/steppers/bdf.hpp"
#include "nldyn/integrators/steppers/explicit_runge_kutta.hpp"
#include "nldyn/integrators/steppers/implicit_fixed_step.hpp"
#include "nldyn/integrators/steppers/radau_iia.hpp"
#include "nldyn/integrators/steppers/rosenbrock.hpp"
#include "nldyn/integrators/steppers/stiffness_switching.hpp"
#include "nldyn/integrators/steppers/structure_preserving.hpp"
#include "nldyn/integrators/steppers/tr_bdf2.hpp"

namespace nldyn::python {

/// The composite by its C++ name with its default methods: Dormand-Prince 5(4) with the
/// stiffness test, then the BDF from the step where the test reports the problem stiff.
using StiffnessSwitching = nldyn::StiffnessSwitching<>;

template <class Method>
inline constexpr bool is_structure_preserving_v =
    std::is_same_v<Method, SemiImplicitEuler> || std::is_same_v<Method, SymplecticEuler> ||
    std::is_same_v<Method, StormerVerlet>;

/// Methods that read dF/dt (Rosenbrock's non-autonomous stages).
template <class Method>
inline constexpr bool uses_time_derivative_v =
    std::is_same_v<Method, Rodas4> || std::is_same_v<Method, Rodas5P>;

/// Methods that read dF/dx (StiffnessSwitching from the switch on, in its BDF).
template <class Method>
inline constexpr bool uses_jacobian_v =
    uses_time_derivative_v<Method> || std::is_same_v<Method, TrBdf2> ||
    std::is_same_v<Method, RadauIIA5> || std::is_same_v<Method, Bdf> ||
    std::is_same_v<Method, Ndf> || std::is_same_v<Method, StiffnessSwitching> ||
    std::is_same_v<Method, BackwardEuler> || std::is_same_v<Method, ImplicitMidpoint> ||
    std::is_same_v<Method, Trapezoidal>;

// One line per method: its name and its type (X-macro, so the name list and the dispatch
// cannot disagree).
#define NLDYN_PYTHON_METHODS(X) \
  X(ExplicitEuler)              \
  X(Heun)                       \
  X(ExplicitMidpoint)           \
  X(Ralston3)                   \
  X(RungeKutta4)                \
  X(ThreeEighthsRule)           \
  X(BogackiShampine32)          \
  X(DormandPrince54)            \
  X(Tsitouras54)                \
  X(DormandPrince853)           \
  X(Verner76)                   \
  X(Verner98)                   \
  X(Rodas4)                     \
  X(Rodas5P)                    \
  X(RadauIIA5)                  \
  X(Bdf)                        \
  X(Ndf)                        \
  X(TrBdf2)                     \
  X(StiffnessSwitching)         \
  X(BackwardEuler)              \
  X(ImplicitMidpoint)           \
  X(Trapezoidal)                \
  X(SemiImplicitEuler)          \
  X(SymplecticEuler)            \
  X(StormerVerlet)

inline std::string joined_method_names() {
  std::string names;
#define NLDYN_PYTHON_METHOD_NAME(M) names += (names.empty() ? "" : ", ") + std::string(#M);
  NLDYN_PYTHON_METHODS(NLDYN_PYTHON_METHOD_NAME)
#undef NLDYN_PYTHON_METHOD_NAME
  return names;
}

/// The names of the fixed-step methods (those a discretised model takes).
inline std::string fixed_step_method_names() {
  std::string names;
#define NLDYN_PYTHON_FIXED_STEP_NAME(M) \
  if (!is_adaptive_v<M>) names += (names.empty() ? "" : ", ") + std::string(#M);
  NLDYN_PYTHON_METHODS(NLDYN_PYTHON_FIXED_STEP_NAME)
#undef NLDYN_PYTHON_FIXED_STEP_NAME
  return names;
}

/// Calls visitor(Method{}) for the method named `name`; throws std::invalid_argument
/// naming `where` and listing the known names otherwise.
template <class Visitor>
auto visit_method(const std::string& name, Visitor&& visitor,
                  const char* where = "nldyn.integrate") {
#define NLDYN_PYTHON_METHOD_CASE(M) \
  if (name == #M) return visitor(M{});
  NLDYN_PYTHON_METHODS(NLDYN_PYTHON_METHOD_CASE)
#undef NLDYN_PYTHON_METHOD_CASE
  throw std::invalid_argument(std::string(where) + ": method '" + name +
                              "' is unknown; the methods are " + joined_method_names());
}

}  // namespace nldyn::python
