// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// N pendulums with gymnasium Pendulum-v1's semantics, stepped by the batch engine.
///
/// Gym's pendulum is a uniform rod (m = 1 kg, l = 1 m, g = 10) with theta from the upright;
/// its update is
///
///     newthdot = thdot + (3 g / (2 l) sin(th) + 3 / (m l^2) u) dt,  clipped to [-8, 8]
///     newth    = th + newthdot dt
///
/// The physics is nldyn's `Pendulum` (Khalil (A.2): x1' = x2, x2' = -a sin x1 + c u, x1 from
/// the downward vertical) with a = 3 g / (2 l) = 15, b = 0, c = 3 / (m l^2) = 3 and
/// x1 = th + pi: -a sin(th + pi) = a sin(th). The "euler" kinematics is gym's: the batch
/// semi-implicit Euler step, the speed clipped, the angle advanced with the clipped speed; the
/// RK4 kinematics integrates the continuous model with classic Runge-Kutta 4 and then clips the
/// speed. The torque is clipped to [-2, 2]; reward = -(angle_normalize(th)^2 + 0.1 thdot^2 +
/// 0.001 u^2) on the state before the step; never terminated; truncated after 200 steps;
/// reset uniform in [-pi, pi) x [-1, 1) from each sub-environment's seeded generator.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "nldyn/batch/batch_model.hpp"
#include "nldyn/batch/batch_states.hpp"
#include "nldyn/batch/batch_stepper.hpp"
#include "nldyn/integrators/tableaus/fixed_step.hpp"
#include "nldyn/models/pendulum.hpp"
#include "nldyn/rl/autoreset_mode.hpp"
#include "nldyn/rl/lane_blocks.hpp"
#include "nldyn/rl/seeded_uniform.hpp"
#include "nldyn/rl/vector_episodes.hpp"

namespace nldyn::rl {

/// How a step of the pendulum environment integrates the dynamics.
enum class PendulumKinematics {
  euler,  ///< gym's update (semi-implicit Euler with the speed clipped before the angle step)
  rk4,    ///< classic Runge-Kutta 4 on the continuous model, then the speed clipped
};

/// N Pendulum-v1 environments.
class PendulumEnv {
 public:
  static constexpr double gravity = 10.0;
  static constexpr double mass = 1.0;
  static constexpr double length = 1.0;
  static constexpr double dt = 0.05;
  static constexpr double max_speed = 8.0;
  static constexpr double max_torque = 2.0;
  static constexpr double pi = 3.141592653589793;
  static constexpr int default_max_episode_steps = 200;

  struct Options {
    PendulumKinematics kinematics = PendulumKinematics::euler;
    AutoresetMode autoreset = AutoresetMode::next_step;
    int max_episode_steps = default_max_episode_steps;
  };

  /// The nldyn model of gym's equations (in x1 = th + pi).
  static Pendulum<double> model() {
    return Pendulum<double>(PendulumParameters<double>{3 * gravity / (2 * length), 0.0,
                                                       3.0 / (mass * length * length)});
  }

  /// Gym's angle_normalize: ((x + pi) mod 2 pi) - pi with Python's floored modulo.
  static double angle_normalize(double x) {
    const double period = 2 * pi;
    double r = std::fmod(x + pi, period);
    if (r != 0.0 && r < 0) r += period;
    return r - pi;
  }

  /// Throws std::invalid_argument unless N >= 1 and max_episode_steps >= 1.
  PendulumEnv(int environments, std::uint64_t seed, const Options& options)
      : options_(options),
        episodes_(environments, options.autoreset, options.max_episode_steps),
        model_(model(), environments),
        x_(environments),
        start_(environments),
        u_(environments),
        final_(environments),
        rngs_(static_cast<std::size_t>(environments)),
        terminal_(static_cast<std::size_t>(environments), 0),
        reward_(static_cast<std::size_t>(environments), 0.0) {
    reset(seed);
  }
  PendulumEnv(int environments, std::uint64_t seed) : PendulumEnv(environments, seed, Options{}) {}

  int size() const { return x_.size(); }

  /// Reseeds every sub-environment with (seed, i) and resets it.
  void reset(std::uint64_t seed) {
    for (int i = 0; i < size(); ++i) rngs_[index(i)].reseed(seed, static_cast<std::uint64_t>(i));
    for (int i = 0; i < size(); ++i) reset_one(i);
    episodes_.restart();
  }

  /// One step; torques[i] is clipped to [-2, 2]. Throws std::invalid_argument for a wrong
  /// number of torques or a NaN torque.
  void step(const std::vector<double>& torques) {
    // The names are built only when a check fails (describe() calls them): no allocation per
    // step. NaN is tested on its bits, which -ffast-math cannot fold away.
    constexpr const char* where = "nldyn::rl::PendulumEnv::step: ";
    nldyn::detail::require(
        torques.size() == index(size()),
        [] { return std::string(where) + "the number of torques"; },
        static_cast<double>(torques.size()), "the number of environments");
    unsigned not_a_number = 0;
    detail::for_each_block(torques.size(), [&](std::size_t first, auto count) {
      not_a_number |= clipped_torques(count, torques.data() + first, u_.component(0) + first);
    });
    if (not_a_number != 0) {
      for (int i = 0; i < size(); ++i) {
        const double t = torques[index(i)];
        nldyn::detail::require(
            !is_nan(t), [&] { return std::string(where) + "torque " + std::to_string(i); }, t,
            "a number");
      }
    }
    start_ = x_;
    const bool euler = options_.kinematics == PendulumKinematics::euler;
    // Unmasked: the lanes not active are reset after the step (VectorEpisodes::active()).
    if (euler) {
      batch::BatchStepper<SemiImplicitEuler>::step(model_, x_, u_, dt, 1, status_);
    } else {
      batch::BatchStepper<tableaus::ClassicRungeKutta4>::step(model_, x_, u_, dt, 1, status_);
    }
    detail::for_each_block(terminal_.size(), [&](std::size_t first, auto count) {
      clip_speeds(count, euler, episodes_.active().data() + first, status_.data() + first,
                  start_.component(0) + first, x_.component(0) + first, x_.component(1) + first,
                  terminal_.data() + first);
    });
    const double* torque = u_.component(0);
    for (int i = 0; i < size(); ++i) {
      const auto k = index(i);
      const double th = start_(i, 0) - pi;
      const double thdot = start_(i, 1);
      const double u = torque[k];
      const double a = angle_normalize(th);
      reward_[k] = -(a * a + 0.1 * (thdot * thdot) + 0.001 * (u * u));
    }
    episodes_.end_step(
        terminal_, reward_, ResetOne{this}, [&](int i) { final_.set(i, x_.get(i)); },
        [&](int i) { detail::prefetch(&rngs_[index(i)]); });
  }

  /// Gym's observation (cos th, sin th, thdot) of sub-environment i.
  std::array<double, 3> observation(int i) const { return observation_of(x_, i); }
  /// Same-step mode: the last observation of the episode sub-environment i last finished.
  std::array<double, 3> final_observation(int i) const { return observation_of(final_, i); }
  /// Gym's (th, thdot) of sub-environment i.
  std::array<double, 2> gym_state(int i) const { return {x_(i, 0) - pi, x_(i, 1)}; }
  /// The states in nldyn's coordinates (th + pi, thdot), structure of arrays.
  const batch::BatchStates<2>& states() const { return x_; }
  const std::vector<double>& rewards() const { return episodes_.rewards(); }
  const std::vector<unsigned char>& terminated() const { return episodes_.terminated(); }
  const std::vector<unsigned char>& truncated() const { return episodes_.truncated(); }

 private:
  static std::size_t index(int i) { return static_cast<std::size_t>(i); }

  static std::array<double, 3> observation_of(const batch::BatchStates<2>& x, int i) {
    const double th = x(i, 0) - pi;
    return {std::cos(th), std::sin(th), x(i, 1)};
  }

  // The torques [0, count) of a block clipped to [-2, 2]; nonzero if one of them is NaN (tested
  // on its bits, which -ffast-math cannot fold away).
  template <class Count>
  static NLDYN_ALWAYS_INLINE unsigned clipped_torques(Count count,
                                                      const double* NLDYN_RESTRICT torque,
                                                      double* NLDYN_RESTRICT clipped) {
    unsigned not_a_number = 0;
    for (std::size_t j = 0; j < count; ++j) {
      not_a_number |= is_nan(torque[j]) ? 1u : 0u;
      clipped[j] = std::clamp(torque[j], -max_torque, max_torque);
    }
    return not_a_number;
  }

  // After the physics, the lanes [0, count) of a block: the speed of a stepped lane clipped to
  // [-8, 8] and, in gym's update, the angle advanced with the clipped speed; the terminal flag
  // (only a non-finite step).
  template <class Count>
  static NLDYN_ALWAYS_INLINE void clip_speeds(Count count, bool euler,
                                              const unsigned char* NLDYN_RESTRICT active,
                                              const batch::LaneStatus* NLDYN_RESTRICT status,
                                              const double* NLDYN_RESTRICT start_angle,
                                              double* NLDYN_RESTRICT angle,
                                              double* NLDYN_RESTRICT speed,
                                              unsigned char* NLDYN_RESTRICT terminal) {
    for (std::size_t j = 0; j < count; ++j) {
      const double v = speed[j];
      const bool clip = (active[j] != 0) & ((v > max_speed) | (v < -max_speed));
      const double limited = std::clamp(v, -max_speed, max_speed);
      speed[j] = clip ? limited : v;
      if (euler) angle[j] = clip ? start_angle[j] + dt * limited : angle[j];
      terminal[j] = status[j] != batch::LaneStatus::ok ? 1 : 0;
    }
  }

  // reset_one as a callable that compilers inline into end_step (clang does not inline the
  // call of a lambda there).
  struct ResetOne {
    PendulumEnv* env;
    NLDYN_ALWAYS_INLINE void operator()(int i) const { env->reset_one(i); }
  };

  NLDYN_ALWAYS_INLINE void reset_one(int i) {
    SeededUniform& rng = rngs_[index(i)];
    x_(i, 0) = rng.uniform(-pi, pi) + pi;
    x_(i, 1) = rng.uniform(-1.0, 1.0);
    if (!status_.empty()) status_[index(i)] = batch::LaneStatus::ok;
  }

  Options options_;
  VectorEpisodes episodes_;
  batch::BatchModel<Pendulum<double>> model_;
  batch::BatchStates<2> x_;
  batch::BatchStates<2> start_;
  batch::BatchStates<1> u_;
  batch::BatchStates<2> final_;
  std::vector<SeededUniform> rngs_;
  std::vector<batch::LaneStatus> status_;
  std::vector<unsigned char> terminal_;  // scratch: the terminal flags of a step
  std::vector<double> reward_;           // scratch: the rewards of a step
};

}  // namespace nldyn::rl
