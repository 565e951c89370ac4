// SPDX-License-Identifier: MIT
#pragma once

// Every model of the library, built from fuzzed parameters: the pendulum (both parameter
// forms and both physical constructors), the cart-pole (4th and 2nd order), Duffing, and
// MassSpring for every spring law x friction law. `visit_model(kind, next, visitor)` builds
// model number `kind` (of `kModelKinds`) taking each parameter from `next()` and calls
// `visitor(model)`; construction may throw std::invalid_argument, nothing else.
//
// Hook for the layers being built elsewhere (discretised models, batches, ensembles): add
// their constructors here as further kinds and every harness that visits the zoo covers them.

#include <cstddef>

#include <nldyn/nldyn.hpp>

namespace nldyn::fuzz {

inline constexpr std::size_t kSpringLaws = 3;
inline constexpr std::size_t kFrictionLaws = 12;
inline constexpr std::size_t kOtherModels = 7;
inline constexpr std::size_t kModelKinds = kOtherModels + kSpringLaws * kFrictionLaws;

template <class Next, class Visitor>
void visit_spring(std::size_t law, Next& next, Visitor&& visitor) {
  switch (law) {
    case 0:
      return visitor(LinearSpring<>(next()));
    case 1: {
      const double k = next();
      return visitor(SofteningSpring<>(k, next()));
    }
    default: {
      const double k = next();
      return visitor(HardeningSpring<>(k, next()));
    }
  }
}

template <class Next, class Visitor>
void visit_friction(std::size_t law, Next& next, Visitor&& visitor) {
  switch (law) {
    case 0:
      return visitor(NoFriction<>());
    case 1:
      return visitor(LinearViscousFriction<>(next()));
    case 2: {
      // A user's law h(v) = c v + d v^3 with its derivative.
      const double c = next();
      const double d = next();
      return visitor(viscous_friction([c, d](auto v) { return c * v + d * v * v * v; },
                                      [c, d](auto v) { return c + 3 * d * v * v; }));
    }
    case 3:
      return visitor(CoulombFriction<>(next()));
    case 4: {
      const double mu = next();
      return visitor(CoulombViscousFriction<>(mu, next()));
    }
    case 5: {
      const double mu_s = next();
      const double mu_k = next();
      return visitor(StaticCoulombViscousFriction<>(mu_s, mu_k, next()));
    }
    case 6:
    case 10: {
      StribeckFrictionParameters<> p;
      p.static_coefficient = next();
      p.kinetic_coefficient = next();
      p.stribeck_velocity = next();
      p.viscous_coefficient = next();
      if (law == 6) return visitor(StribeckFriction<>(p));
      const StribeckFriction<> dry(p);
      return visitor(RegularizedStribeckFriction<>(dry, next()));
    }
    case 7:
    case 11: {
      StribeckForceFrictionParameters<> p;
      p.breakaway_force = next();
      p.coulomb_force = next();
      p.stribeck_velocity = next();
      p.viscous_coefficient = next();
      if (law == 7) return visitor(StribeckForceFriction<>(p));
      const StribeckForceFriction<> dry(p);
      return visitor(RegularizedStribeckForceFriction<>(dry, next()));
    }
    case 8: {
      const CoulombFriction<> dry(next());
      return visitor(RegularizedCoulombFriction<>(dry, next()));
    }
    default: {
      const double mu = next();
      const CoulombViscousFriction<> dry(mu, next());
      return visitor(RegularizedCoulombViscousFriction<>(dry, next()));
    }
  }
}

/// The models other than the mass-springs (kinds 0 ... kOtherModels - 1): the pendulum's three
/// constructors, the cart-poles and Duffing, for harnesses that instantiate much per model.
template <class Next, class Visitor>
void visit_smooth_model(std::size_t kind, Next& next, Visitor&& visitor) {
  const std::size_t k = kind % kOtherModels;
  switch (k) {
    case 0: {
      PendulumParameters<> p;
      p.a = next();
      p.b = next();
      p.c = next();
      return visitor(Pendulum<>(p));
    }
    case 1:
    case 2: {
      PendulumPhysicalParameters<> p;
      p.mass = next();
      p.length = next();
      p.friction = next();
      p.gravity = next();
      if (k == 2) return visitor(Pendulum<>::in_seconds(p));
      const double nominal = next();
      return visitor(Pendulum<>::normalized(p, nominal));
    }
    case 3:
    case 4: {
      CartPoleParameters<> p;
      p.pendulum_mass = next();
      p.cart_mass = next();
      p.pivot_to_center = next();
      p.inertia = next();
      p.cart_friction = next();
      p.gravity = next();
      if (k == 3) return visitor(CartPole<>(p));
      return visitor(CartPoleReduced<>(p));
    }
    case 5: {
      CartPoleReducedParameters<> p;
      p.pendulum_mass = next();
      p.pivot_to_center = next();
      p.inertia = next();
      p.gravity = next();
      return visitor(CartPoleReduced<>(p));
    }
    default: {
      DuffingParameters<> p;
      p.mass = next();
      p.damping = next();
      p.stiffness = next();
      p.nonlinearity = next();
      return visitor(Duffing<>(p));
    }
  }
}

template <class Next, class Visitor>
void visit_model(std::size_t kind, Next& next, Visitor&& visitor) {
  if (kind < kOtherModels) return visit_smooth_model(kind, next, visitor);
  const std::size_t combination = (kind - kOtherModels) % (kSpringLaws * kFrictionLaws);
  MassSpringParameters<> p;
  p.mass = next();
  p.gravity = next();
  visit_spring(combination / kFrictionLaws, next, [&](auto spring) {
    visit_friction(combination % kFrictionLaws, next,
                   [&](auto friction) { visitor(make_mass_spring(p, spring, friction)); });
  });
}

}  // namespace nldyn::fuzz
