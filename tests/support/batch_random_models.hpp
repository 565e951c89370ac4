// SPDX-License-Identifier: MIT
#pragma once

// What the batch tests (and the batch fuzz harness) share: random models of each smooth kind,
// their parameters drawn per system (domain randomisation; random_model(draw, (const
// Model*)nullptr) picks the kind, `draw` is anything with uniform(lo, hi)), the scalar path a
// lane is compared with, the distance it is compared in and the bounds on that distance.

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <type_traits>

#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/steppers/explicit_runge_kutta.hpp"
#include "nldyn/integrators/steppers/structure_preserving.hpp"
#include "nldyn/models/cart_pole.hpp"
#include "nldyn/models/cart_pole_reduced.hpp"
#include "nldyn/models/duffing.hpp"
#include "nldyn/models/mass_spring.hpp"
#include "nldyn/models/pendulum.hpp"
#include "nldyn/models/regularized_friction.hpp"
#include "nldyn/models/spring_laws.hpp"
#include "nldyn/models/stribeck_friction.hpp"
#include "nldyn/models/viscous_friction.hpp"

namespace nldyn::test {

/// |a - b| in units of the spacing of doubles at max(|b|, 1, scale): ulps for values of
/// magnitude >= 1, ulps of 1 for smaller ones (where a few ulps of sin's result are absolute
/// errors near 1e-16), and ulps of `scale` for a result whose rounding is that of terms of
/// that magnitude (parameter_term_scale).
inline double ulps(double a, double b, double scale = 0) {
  return std::abs(a - b) /
         (std::numeric_limits<double>::epsilon() * std::max({std::abs(b), 1.0, scale}));
}

// The bound on the lane-against-scalar distance (ulps()) after 50 steps from random states:
// the packs' sin and cos (libmvec's, or xsimd's without it) and xsimd's exp and tanh differ
// from glibc's by up to a few ulp, and the steps carry those differences on. Measured by the
// "worst case" test of batch/batch_test.cpp, with 2 (SSE2) and 8 (AVX-512) lanes: with libmvec
// 78.5 ulps without contraction (g++ -O0, or -O2 -march=native -ffp-contract=off), 49.5 with
// g++ -O2 -march=native, 105 with clang++ -march=native (-O0 and -O2), where the compiler fuses
// a * b + c into FMAs in the scalar and the pack code at different places, and 162.5 with
// clang++ -O0 and 2 SSE2 lanes (the asan preset); with xsimd's sin and cos 53 and 70 (g++).
// The bound is a little above.
inline constexpr double kLaneUlpBound = 192;
// The same after one step: 2 ulps measured without FMA, 2.26 with (xsimd's: 1 and 2).
inline constexpr double kOneStepUlpBound = 4;
// The bound on a lane's distance from the scalar step_and_jacobians after one step of dt
// (up to 3 substeps): the packs' sin and cos differ from glibc's by a few ulp, and the
// derivatives carry those differences through the stages. Measured by the worst-case case
// of batch/batch_step_jacobians_test.cpp (g++, libmvec): 2 ulps for x+ and 4 for the
// Jacobians at -O0, 2.3 and 7.6 at -O2 -march=native (AVX-512), where FMA contraction differs
// between the scalar and the pack code.
// P(:, c) is compared in ulps of the scale of the terms it sums (parameter_term_scale), not of
// P: where the pendulum's inertia about the pivot I is small, df/dJ = -f2 / I is large and
// P(:, c) a small difference of large terms (a cart-pole of I = 0.0068 gave 16.5 ulps of P for
// 0.8 ulps of that scale).
inline constexpr double kStepJacobianUlpBound = 16;

/// The magnitude of the terms the step's parameter sensitivity P = dx+/dp sums, column by
/// column: the step's time times max |df/dp_c| at its start x0 and its end x1 (each stage adds
/// h b_i df/dp_c to P(:, c)).
template <class Model>
Eigen::Matrix<double, 1, Model::parameter_dim> parameter_term_scale(const Model& model,
                                                                    const typename Model::State& x0,
                                                                    const typename Model::State& x1,
                                                                    const typename Model::Input& u,
                                                                    double time) {
  return time * model.jacobian_p(x0, u).cwiseAbs().colwise().maxCoeff().cwiseMax(
                    model.jacobian_p(x1, u).cwiseAbs().colwise().maxCoeff());
}

// The scalar reference: `steps` steps of Method on one system, through the scalar engine.
template <class Method, class Model>
typename Model::State scalar_steps(const Model& model, typename Model::State x,
                                   const typename Model::Input& u, double h, int steps) {
  using State = typename Model::State;
  auto system = [&](double /*t*/, const State& y) -> State { return model.f(y, u); };
  for (int s = 0; s < steps; ++s) {
    State next;
    if constexpr (std::is_same_v<Method, nldyn::SemiImplicitEuler>) {
      nldyn::IntegrationStatistics statistics;
      nldyn::SemiImplicitEuler::Kernel<State>::template advance<Model>(
          system, 0.0, x, model.f(x, u), h, next, statistics);
    } else {
      using Stepper = nldyn::ExplicitRungeKutta<Method>;
      typename Stepper::template Stages<State> k;
      k[0] = model.f(x, u);
      Stepper::advance(system, 0.0, x, h, k, next);
    }
    x = next;
  }
  return x;
}

struct Draw {
  std::mt19937_64 rng;
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
};

template <class Source>
nldyn::Pendulum<double> random_model(Source& d, const nldyn::Pendulum<double>*) {
  return nldyn::Pendulum<double>(
      nldyn::PendulumParameters<double>{d.uniform(0.5, 2), d.uniform(0, 0.5), d.uniform(0.5, 2)});
}
template <class Source>
nldyn::CartPole<double> random_model(Source& d, const nldyn::CartPole<double>*) {
  return nldyn::CartPole<double>(nldyn::CartPoleParameters<double>::uniform_rod(
      d.uniform(0.05, 0.2), d.uniform(0.5, 2), d.uniform(0.3, 0.7), d.uniform(0, 0.2), 9.8));
}
template <class Source>
nldyn::CartPoleReduced<double> random_model(Source& d, const nldyn::CartPoleReduced<double>*) {
  return nldyn::CartPoleReduced<double>(nldyn::CartPoleParameters<double>::uniform_rod(
      d.uniform(0.05, 0.2), d.uniform(0.5, 2), d.uniform(0.3, 0.7), 0, 9.8));
}
template <class Source>
nldyn::Duffing<double> random_model(Source& d, const nldyn::Duffing<double>*) {
  return nldyn::Duffing<double>(nldyn::DuffingParameters<double>{
      d.uniform(0.5, 2), d.uniform(0, 0.3), d.uniform(0.5, 2), d.uniform(0, 1)});
}
using HardeningViscous =
    nldyn::MassSpring<nldyn::HardeningSpring<double>, nldyn::LinearViscousFriction<double>>;
using SofteningRegularized =
    nldyn::MassSpring<nldyn::SofteningSpring<double>, nldyn::RegularizedCoulombFriction<double>>;
using LinearStribeck =
    nldyn::MassSpring<nldyn::LinearSpring<double>, nldyn::RegularizedStribeckFriction<double>>;
template <class Source>
HardeningViscous random_model(Source& d, const HardeningViscous*) {
  return HardeningViscous({d.uniform(0.5, 2), 9.81},
                          nldyn::HardeningSpring<double>(d.uniform(0.5, 2), d.uniform(0, 1)),
                          nldyn::LinearViscousFriction<double>(d.uniform(0, 0.5)));
}
template <class Source>
SofteningRegularized random_model(Source& d, const SofteningRegularized*) {
  return SofteningRegularized(
      {d.uniform(0.5, 2), 9.81},
      nldyn::SofteningSpring<double>(d.uniform(0.5, 2), d.uniform(0, 0.3)),
      nldyn::RegularizedCoulombFriction<double>(nldyn::CoulombFriction<double>(d.uniform(0, 0.2)),
                                                d.uniform(0.01, 0.1)));
}
template <class Source>
LinearStribeck random_model(Source& d, const LinearStribeck*) {
  const double mu_k = d.uniform(0.05, 0.2);
  return LinearStribeck(
      {d.uniform(0.5, 2), 9.81}, nldyn::LinearSpring<double>(d.uniform(0.5, 2)),
      nldyn::RegularizedStribeckFriction<double>(
          nldyn::StribeckFriction<double>(mu_k + d.uniform(0, 0.1), mu_k, d.uniform(0.05, 0.5),
                                          d.uniform(0, 0.2)),
          d.uniform(0.01, 0.1)));
}

}  // namespace nldyn::test
