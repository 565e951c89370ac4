// SPDX-License-Identifier: MIT
#pragma once

// Every method `integrate` offers, by index: `visit_method(i, visitor)` calls visitor(method)
// with method number i of kMethods. A new method is one more case here, and the integrate
// harness then covers it.

#include <cstddef>

#include <nldyn/integrators/integrate.hpp>

namespace nldyn::fuzz {

inline constexpr std::size_t kMethods = 20;

template <class Visitor>
void visit_method(std::size_t index, Visitor&& visitor) {
  switch (index % kMethods) {
    case 0:
      return visitor(ExplicitEuler{});
    case 1:
      return visitor(Heun{});
    case 2:
      return visitor(ExplicitMidpoint{});
    case 3:
      return visitor(Ralston3{});
    case 4:
      return visitor(RungeKutta4{});
    case 5:
      return visitor(ThreeEighthsRule{});
    case 6:
      return visitor(BogackiShampine32{});
    case 7:
      return visitor(DormandPrince54{});
    case 8:
      return visitor(Tsitouras54{});
    case 9:
      return visitor(DormandPrince853{});
    case 10:
      return visitor(Verner76{});
    case 11:
      return visitor(Verner98{});
    case 12:
      return visitor(BackwardEuler{});
    case 13:
      return visitor(ImplicitMidpoint{});
    case 14:
      return visitor(Trapezoidal{});
    case 15:
      return visitor(Rodas4{});
    case 16:
      return visitor(TrBdf2{});
    case 17:
      return visitor(SemiImplicitEuler{});
    case 18:
      return visitor(SymplecticEuler{});
    default:
      return visitor(StormerVerlet{});
  }
}

/// A few methods, one of each family and step control (explicit fixed and adaptive, implicit,
/// Rosenbrock, TR-BDF2, structure preserving), for the harnesses whose subject is not the
/// method.
template <class Visitor>
void visit_family_method(std::size_t index, Visitor&& visitor) {
  switch (index % 6) {
    case 0:
      return visitor(RungeKutta4{});
    case 1:
      return visitor(DormandPrince54{});
    case 2:
      return visitor(Rodas4{});
    case 3:
      return visitor(TrBdf2{});
    case 4:
      return visitor(BackwardEuler{});
    default:
      return visitor(StormerVerlet{});
  }
}

/// Every fixed-step method, the ones a DiscretizedModel takes (explicit, implicit, structure
/// preserving).
inline constexpr std::size_t kFixedStepMethods = 12;

template <class Visitor>
void visit_fixed_step_method(std::size_t index, Visitor&& visitor) {
  switch (index % kFixedStepMethods) {
    case 0:
      return visitor(ExplicitEuler{});
    case 1:
      return visitor(Heun{});
    case 2:
      return visitor(ExplicitMidpoint{});
    case 3:
      return visitor(Ralston3{});
    case 4:
      return visitor(RungeKutta4{});
    case 5:
      return visitor(ThreeEighthsRule{});
    case 6:
      return visitor(BackwardEuler{});
    case 7:
      return visitor(ImplicitMidpoint{});
    case 8:
      return visitor(Trapezoidal{});
    case 9:
      return visitor(SemiImplicitEuler{});
    case 10:
      return visitor(SymplecticEuler{});
    default:
      return visitor(StormerVerlet{});
  }
}

/// The methods of integrate_sensitivities, one per tangent engine and step control: explicit
/// fixed-step and adaptive (with and without their own dense output), Rosenbrock, Radau IIA.
template <class Visitor>
void visit_sensitivity_method(std::size_t index, Visitor&& visitor) {
  switch (index % 6) {
    case 0:
      return visitor(RungeKutta4{});
    case 1:
      return visitor(BogackiShampine32{});
    case 2:
      return visitor(DormandPrince54{});
    case 3:
      return visitor(Verner98{});
    case 4:
      return visitor(Rodas4{});
    default:
      return visitor(RadauIIA5{});
  }
}

}  // namespace nldyn::fuzz
