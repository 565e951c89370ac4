// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// N cart-poles with gymnasium CartPole-v1's semantics, stepped by the batch engine.
///
/// The physics is nldyn's `CartPole` (Khalil (A.42)-(A.44)) with
/// `CartPoleParameters<double>::classic_benchmark()`: pole mass m = 0.1 kg, cart mass
/// M = 1 kg, pivot to centre of gravity L = 0.5 m (gym's "length", half the pole), a uniform
/// rod (J = m L^2 / 3 about its centre, so J + m L^2 = 4/3 m L^2, gym's 4/3), no friction,
/// g = 9.8. Both measure theta from the upright with the same sign (gravity accelerates theta
/// like sin theta) and push the cart with the force F; the state orders differ: nldyn's
/// x = (theta, theta', y, y'), gym's observation (y, y', theta, theta'). Gym's
///
///     temp     = (F + m L theta'^2 sin theta) / (m + M)
///     thetaacc = (g sin theta - cos theta temp) / (L (4/3 - m cos^2 theta / (m + M)))
///     xacc     = temp - m L thetaacc cos theta / (m + M)
///
/// are (A.42) and (A.44) solved for the accelerations, rounded differently.
///
/// Kinematics: gym's "euler" (explicit Euler on (y, y', theta, theta')), "semi-implicit
/// euler" (velocities first, then positions with the new velocities), or RK4 on the exact
/// continuous model. Actions: 0 pushes left (F = -10 N), 1 right (F = +10 N). Reward 1 per
/// step (the terminating one included); terminated when |y| > 2.4 m or
/// |theta| > 12 * 2 pi / 360; truncated after 500 steps; reset uniform in [-0.05, 0.05)^4 from
/// each sub-environment's own seeded generator (SeededUniform: the same numbers on every
/// platform, not numpy's).

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "nldyn/batch/batch_model.hpp"
#include "nldyn/batch/batch_states.hpp"
#include "nldyn/batch/batch_stepper.hpp"
#include "nldyn/integrators/tableaus/fixed_step.hpp"
#include "nldyn/models/cart_pole.hpp"
#include "nldyn/rl/autoreset_mode.hpp"
#include "nldyn/rl/lane_blocks.hpp"
#include "nldyn/rl/seeded_uniform.hpp"
#include "nldyn/rl/vector_episodes.hpp"

namespace nldyn::rl {

/// How a step of the cart-pole environment integrates the dynamics.
enum class CartPoleKinematics {
  euler,                ///< gym's kinematics_integrator = "euler" (its default)
  semi_implicit_euler,  ///< gym's "semi-implicit euler"
  rk4,                  ///< classic Runge-Kutta 4 on the continuous model (not in gym)
};

/// N CartPole-v1 environments.
class CartPoleEnv {
 public:
  static constexpr double force_magnitude = 10.0;                              ///< [N]
  static constexpr double tau = 0.02;                                          ///< [s] per step
  static constexpr double x_threshold = 2.4;                                   ///< [m]
  static constexpr double theta_threshold = 12 * 2 * 3.141592653589793 / 360;  ///< [rad]
  static constexpr int default_max_episode_steps = 500;

  struct Options {
    CartPoleKinematics kinematics = CartPoleKinematics::euler;
    AutoresetMode autoreset = AutoresetMode::next_step;
    int max_episode_steps = default_max_episode_steps;
  };

  /// The nldyn model that reproduces gym's equations.
  static CartPole<double> model() {
    return CartPole<double>(CartPoleParameters<double>::classic_benchmark());
  }

  /// N environments, reset with `seed` (sub-environment i draws from SeededUniform(seed, i)).
  /// Throws std::invalid_argument unless N >= 1 and max_episode_steps >= 1.
  CartPoleEnv(int environments, std::uint64_t seed, const Options& options)
      : options_(options),
        episodes_(environments, options.autoreset, options.max_episode_steps),
        model_(model(), environments),
        x_(environments),
        u_(environments),
        final_(environments),
        rngs_(static_cast<std::size_t>(environments)),
        terminal_(static_cast<std::size_t>(environments), 0) {
    reset(seed);
  }
  CartPoleEnv(int environments, std::uint64_t seed) : CartPoleEnv(environments, seed, Options{}) {}

  int size() const { return x_.size(); }

  /// Reseeds every sub-environment with (seed, i) and resets it.
  void reset(std::uint64_t seed) {
    for (int i = 0; i < size(); ++i) rngs_[index(i)].reseed(seed, static_cast<std::uint64_t>(i));
    for (int i = 0; i < size(); ++i) reset_one(i);
    episodes_.restart();
  }

  /// One step of every sub-environment; actions[i] in {0, 1}. Throws std::invalid_argument
  /// for a wrong number of actions or an action outside {0, 1} (nothing is changed then).
  void step(const std::vector<int>& actions) {
    // The names are built only when a check fails (describe() calls them): no allocation per
    // step.
    constexpr const char* where = "nldyn::rl::CartPoleEnv::step: ";
    nldyn::detail::require(
        actions.size() == index(size()),
        [] { return std::string(where) + "the number of actions"; },
        static_cast<double>(actions.size()), "the number of environments");
    // One pass sets the forces and finds an invalid action; the forces are scratch, so that
    // nothing the environment shows has changed when it throws.
    unsigned invalid = 0;
    detail::for_each_block(actions.size(), [&](std::size_t first, auto count) {
      invalid |= forces(count, actions.data() + first, u_.component(0) + first);
    });
    if (invalid != 0) {
      for (std::size_t i = 0; i < actions.size(); ++i) {
        nldyn::detail::require(actions[i] == 0 || actions[i] == 1,
                               std::string(where) + "action " + std::to_string(i),
                               static_cast<double>(actions[i]), "0 or 1");
      }
    }
    switch (options_.kinematics) {
      case CartPoleKinematics::euler:
        advance<tableaus::Euler>();
        break;
      case CartPoleKinematics::semi_implicit_euler:
        advance<SemiImplicitEuler>();
        break;
      case CartPoleKinematics::rk4:
        advance<tableaus::ClassicRungeKutta4>();
        break;
    }
    detail::for_each_block(terminal_.size(), [&](std::size_t first, auto count) {
      terminal_flags(count, status_.data() + first, x_.component(0) + first,
                     x_.component(2) + first, terminal_.data() + first);
    });
    episodes_.end_step(
        terminal_, 1.0, ResetOne{this}, [&](int i) { final_.set(i, x_.get(i)); },
        [&](int i) { detail::prefetch(&rngs_[index(i)]); });
  }

  /// Gym's observation (y, y', theta, theta') of sub-environment i.
  std::array<double, 4> observation(int i) const {
    return {x_(i, 2), x_(i, 3), x_(i, 0), x_(i, 1)};
  }
  /// Same-step mode: the last observation of the episode that sub-environment i finished
  /// on the last step it finished one.
  std::array<double, 4> final_observation(int i) const {
    return {final_(i, 2), final_(i, 3), final_(i, 0), final_(i, 1)};
  }
  /// The states in nldyn's order (theta, theta', y, y'), structure of arrays.
  const batch::BatchStates<4>& states() const { return x_; }
  const std::vector<double>& rewards() const { return episodes_.rewards(); }
  const std::vector<unsigned char>& terminated() const { return episodes_.terminated(); }
  const std::vector<unsigned char>& truncated() const { return episodes_.truncated(); }
  const std::vector<int>& elapsed_steps() const { return episodes_.elapsed_steps(); }

 private:
  static std::size_t index(int i) { return static_cast<std::size_t>(i); }

  template <class Method>
  void advance() {
    // Unmasked: the lanes not active are reset after the step (VectorEpisodes::active()).
    batch::BatchStepper<Method>::step(model_, x_, u_, tau, 1, status_);
  }

  // The forces of the actions [0, count) of a block; nonzero if one of them is not 0 or 1.
  template <class Count>
  static NLDYN_ALWAYS_INLINE unsigned forces(Count count, const int* NLDYN_RESTRICT action,
                                             double* NLDYN_RESTRICT force) {
    unsigned invalid = 0;
    for (std::size_t j = 0; j < count; ++j) {
      invalid |= static_cast<unsigned>(action[j]) > 1u ? 1u : 0u;
      force[j] = action[j] == 1 ? force_magnitude : -force_magnitude;
    }
    return invalid;
  }

  // The terminal flags of the lanes [0, count) of a block after the physics. A non-finite
  // step (never with these parameters) ends the episode too.
  template <class Count>
  static NLDYN_ALWAYS_INLINE void terminal_flags(Count count,
                                                 const batch::LaneStatus* NLDYN_RESTRICT status,
                                                 const double* NLDYN_RESTRICT theta,
                                                 const double* NLDYN_RESTRICT y,
                                                 unsigned char* NLDYN_RESTRICT terminal) {
    for (std::size_t j = 0; j < count; ++j) {
      const bool out = (status[j] != batch::LaneStatus::ok) | (y[j] < -x_threshold) |
                       (y[j] > x_threshold) | (theta[j] < -theta_threshold) |
                       (theta[j] > theta_threshold);
      terminal[j] = out ? 1 : 0;
    }
  }

  // reset_one as a callable that compilers inline into end_step (clang does not inline the
  // call of a lambda there).
  struct ResetOne {
    CartPoleEnv* env;
    NLDYN_ALWAYS_INLINE void operator()(int i) const { env->reset_one(i); }
  };

  // Gym draws (y, y', theta, theta') in this order.
  NLDYN_ALWAYS_INLINE void reset_one(int i) {
    SeededUniform& rng = rngs_[index(i)];
    x_(i, 2) = rng.uniform(-0.05, 0.05);
    x_(i, 3) = rng.uniform(-0.05, 0.05);
    x_(i, 0) = rng.uniform(-0.05, 0.05);
    x_(i, 1) = rng.uniform(-0.05, 0.05);
    if (!status_.empty()) status_[index(i)] = batch::LaneStatus::ok;
  }

  Options options_;
  VectorEpisodes episodes_;
  batch::BatchModel<CartPole<double>> model_;
  batch::BatchStates<4> x_;
  batch::BatchStates<1> u_;
  batch::BatchStates<4> final_;
  std::vector<SeededUniform> rngs_;
  std::vector<batch::LaneStatus> status_;
  std::vector<unsigned char> terminal_;  // scratch: the terminal flags of a step
};

}  // namespace nldyn::rl
