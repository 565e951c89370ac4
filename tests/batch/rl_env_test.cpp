// SPDX-License-Identifier: MIT
// The vectorised environments against gymnasium's published update equations (CartPole-v1,
// Pendulum-v1), written out here independently of the models, and their episode semantics:
// rewards, terminations, truncations, both autoreset modes and seeding.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include "nldyn/batch/batch_stepper.hpp"
#include "nldyn/integrators/integrate.hpp"
#include "nldyn/rl/cart_pole_env.hpp"
#include "nldyn/rl/pendulum_env.hpp"
#include "support/catch.hpp"

namespace {

using nldyn::rl::AutoresetMode;
using nldyn::rl::CartPoleEnv;
using nldyn::rl::CartPoleKinematics;
using nldyn::rl::PendulumEnv;
using nldyn::rl::PendulumKinematics;
using State4 = std::array<double, 4>;

// gymnasium/envs/classic_control/cartpole.py, CartPoleEnv.step (v1), on (x, x_dot, theta,
// theta_dot).
State4 gym_cart_pole_step(const State4& s, int action, bool semi_implicit) {
  const double gravity = 9.8, masscart = 1.0, masspole = 0.1;
  const double total_mass = masspole + masscart;
  const double length = 0.5;
  const double polemass_length = masspole * length;
  const double force_mag = 10.0, tau = 0.02;
  double x = s[0], x_dot = s[1], theta = s[2], theta_dot = s[3];
  const double force = action == 1 ? force_mag : -force_mag;
  const double costheta = std::cos(theta), sintheta = std::sin(theta);
  const double temp = (force + polemass_length * theta_dot * theta_dot * sintheta) / total_mass;
  const double thetaacc = (gravity * sintheta - costheta * temp) /
                          (length * (4.0 / 3.0 - masspole * costheta * costheta / total_mass));
  const double xacc = temp - polemass_length * thetaacc * costheta / total_mass;
  if (!semi_implicit) {
    x = x + tau * x_dot;
    x_dot = x_dot + tau * xacc;
    theta = theta + tau * theta_dot;
    theta_dot = theta_dot + tau * thetaacc;
  } else {
    x_dot = x_dot + tau * xacc;
    x = x + tau * x_dot;
    theta_dot = theta_dot + tau * thetaacc;
    theta = theta + tau * theta_dot;
  }
  return {x, x_dot, theta, theta_dot};
}

bool gym_cart_pole_terminated(const State4& s) {
  const double theta_threshold_radians = 12 * 2 * M_PI / 360;
  const double x_threshold = 2.4;
  return s[0] < -x_threshold || s[0] > x_threshold || s[2] < -theta_threshold_radians ||
         s[2] > theta_threshold_radians;
}

bool in_reset_box(const State4& s) {
  return std::all_of(s.begin(), s.end(), [](double v) { return v >= -0.05 && v < 0.05; });
}

// Close to rounding: the environment evaluates (A.42)-(A.44), gym its own rearrangement.
bool near(double a, double b) { return std::abs(a - b) <= 1e-13 * std::max(1.0, std::abs(b)); }

// A policy that keeps some episodes long and lets others fall: random with a bias to balance.
int policy(const State4& s, std::mt19937_64& rng, double randomness) {
  const bool balance = s[2] + 0.3 * s[3] > 0;
  return std::uniform_real_distribution<double>(0, 1)(rng) < randomness
             ? static_cast<int>(rng() & 1)
             : (balance ? 1 : 0);
}

void check_cart_pole_against_gym(CartPoleKinematics kinematics) {
  const int n = 7;
  CartPoleEnv::Options options;
  options.kinematics = kinematics;
  options.max_episode_steps = 60;  // episodes end by both termination and truncation
  CartPoleEnv env(n, 42, options);
  std::mt19937_64 rng(1);
  std::vector<State4> previous(n);
  std::vector<int> steps_in_episode(n, 0);
  std::vector<bool> reset_due(n, false);
  for (int i = 0; i < n; ++i) {
    previous[static_cast<std::size_t>(i)] = env.observation(i);
    CHECK(in_reset_box(env.observation(i)));
  }
  int terminations = 0, truncations = 0;
  for (int step = 0; step < 400; ++step) {
    std::vector<int> actions(n);
    for (int i = 0; i < n; ++i) {
      actions[static_cast<std::size_t>(i)] =
          policy(previous[static_cast<std::size_t>(i)], rng, 0.6);
    }
    env.step(actions);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const State4 obs = env.observation(i);
      if (reset_due[k]) {  // next-step autoreset: a fresh episode, reward 0, no flags
        CHECK(in_reset_box(obs));
        CHECK(env.rewards()[k] == 0.0);
        CHECK(env.terminated()[k] == 0);
        CHECK(env.truncated()[k] == 0);
        reset_due[k] = false;
        steps_in_episode[k] = 0;
      } else {
        const State4 expected = gym_cart_pole_step(
            previous[k], actions[k], kinematics == CartPoleKinematics::semi_implicit_euler);
        for (int c = 0; c < 4; ++c)
          CHECK(near(obs[static_cast<std::size_t>(c)], expected[static_cast<std::size_t>(c)]));
        ++steps_in_episode[k];
        CHECK(env.rewards()[k] == 1.0);
        CHECK((env.terminated()[k] != 0) == gym_cart_pole_terminated(expected));
        CHECK((env.truncated()[k] != 0) == (steps_in_episode[k] >= 60));
        terminations += env.terminated()[k];
        truncations += env.truncated()[k];
        reset_due[k] = env.terminated()[k] != 0 || env.truncated()[k] != 0;
      }
      previous[k] = obs;
    }
  }
  // The run exercised both ends of an episode.
  CHECK(terminations > 5);
  CHECK(truncations > 5);
}

}  // namespace

TEST_CASE("CartPoleEnv euler: every transition is gym's CartPole-v1 update") {
  check_cart_pole_against_gym(CartPoleKinematics::euler);
}

TEST_CASE("CartPoleEnv semi-implicit euler: every transition is gym's update") {
  check_cart_pole_against_gym(CartPoleKinematics::semi_implicit_euler);
}

TEST_CASE("CartPoleEnv rk4: one step is scalar nldyn RK4 on the continuous model") {
  CartPoleEnv::Options options;
  options.kinematics = CartPoleKinematics::rk4;
  CartPoleEnv env(5, 3, options);
  CartPoleEnv euler(5, 3);
  std::vector<Eigen::Vector4d> x0;
  for (int i = 0; i < 5; ++i) x0.push_back(env.states().get(i));
  std::vector<int> actions{0, 1, 1, 0, 1};
  env.step(actions);
  euler.step(actions);
  const auto model = CartPoleEnv::model();
  for (int i = 0; i < 5; ++i) {
    const Eigen::Matrix<double, 1, 1> u(actions[static_cast<std::size_t>(i)] == 1 ? 10.0 : -10.0);
    auto system = [&](double, const Eigen::Vector4d& y) { return model.f(y, u); };
    nldyn::IntegrateOptions<double> o;
    o.dt = 0.02;
    const auto r = nldyn::integrate(nldyn::RungeKutta4{}, system, x0[static_cast<std::size_t>(i)],
                                    0.0, 0.02, o);
    for (int c = 0; c < 4; ++c) {
      CHECK(std::abs(env.states()(i, c) - r.x(c)) <= 1e-15 * std::max(1.0, std::abs(r.x(c))));
    }
    // RK4 is not gym's Euler: the velocities differ at O(dt^2).
    CHECK(std::abs(env.states()(i, 1) - euler.states()(i, 1)) > 1e-6);
  }
}

TEST_CASE("CartPoleEnv: the default episode is truncated at step 500") {
  CHECK(CartPoleEnv::default_max_episode_steps == 500);
  CHECK(CartPoleEnv::theta_threshold == 12 * 2 * M_PI / 360);
  // A balancing policy on the cart-pole of gym: some episode reaches the time limit.
  const int n = 16;
  CartPoleEnv env(n, 5);
  std::mt19937_64 rng(2);
  bool truncated_at_500 = false;
  for (int step = 1; step <= 500; ++step) {
    std::vector<int> actions(n);
    for (int i = 0; i < n; ++i) {
      const State4 s = env.observation(i);
      actions[static_cast<std::size_t>(i)] =
          s[2] + 0.5 * s[3] + 0.05 * s[0] + 0.2 * s[1] > 0 ? 1 : 0;
    }
    env.step(actions);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (env.truncated()[k] != 0) {
        CHECK(step == 500);
        CHECK(env.elapsed_steps()[k] == 500);
        truncated_at_500 = true;
      }
    }
  }
  CHECK(truncated_at_500);
}

TEST_CASE(
    "CartPoleEnv same-step autoreset: the final observation is kept, the new episode returned") {
  CartPoleEnv::Options options;
  options.autoreset = AutoresetMode::same_step;
  const int n = 3;
  CartPoleEnv env(n, 9, options);
  std::vector<State4> previous(n);
  for (int i = 0; i < n; ++i) previous[static_cast<std::size_t>(i)] = env.observation(i);
  int finished = 0;
  for (int step = 0; step < 200; ++step) {
    const std::vector<int> actions(n, 1);  // always push right: the pole falls
    env.step(actions);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const State4 expected = gym_cart_pole_step(previous[k], 1, false);
      CHECK(env.rewards()[k] == 1.0);
      if (env.terminated()[k] != 0) {
        ++finished;
        const State4 last = env.final_observation(i);
        for (int c = 0; c < 4; ++c)
          CHECK(near(last[static_cast<std::size_t>(c)], expected[static_cast<std::size_t>(c)]));
        CHECK(gym_cart_pole_terminated(expected));
        CHECK(in_reset_box(env.observation(i)));
        CHECK(env.elapsed_steps()[k] == 0);
      } else {
        const State4 obs = env.observation(i);
        for (int c = 0; c < 4; ++c)
          CHECK(near(obs[static_cast<std::size_t>(c)], expected[static_cast<std::size_t>(c)]));
      }
      previous[k] = env.observation(i);
    }
  }
  CHECK(finished >= 3 * n);
}

TEST_CASE("CartPoleEnv seeding: one generator per sub-environment, reproducible") {
  CartPoleEnv a(3, 123), b(5, 123), c(3, 124);
  for (int i = 0; i < 3; ++i) CHECK(a.observation(i) == b.observation(i));
  CHECK(a.observation(0) != c.observation(0));
  CHECK(a.observation(0) != a.observation(1));
  std::vector<State4> first;
  for (int step = 0; step < 50; ++step) a.step({1, 0, 1});
  a.reset(123);
  for (int i = 0; i < 3; ++i) CHECK(a.observation(i) == b.observation(i));
  CHECK_THROWS_AS(a.step({1, 0}), std::invalid_argument);
  CHECK_THROWS_WITH(a.step({1, 2, 0}), Catch::Contains("action 1 = 2"));
  CHECK_THROWS_AS(CartPoleEnv(0, 1), std::invalid_argument);
}

namespace {
// SplitMix64 and xoshiro256** written out from their authors' reference code (prng.di.unimi.it),
// the generator SeededUniform documents.
std::uint64_t reference_split_mix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
std::uint64_t reference_rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
std::uint64_t reference_xoshiro(std::array<std::uint64_t, 4>& s) {
  const std::uint64_t result = reference_rotl(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = reference_rotl(s[3], 45);
  return result;
}
}  // namespace

TEST_CASE("SeededUniform: SplitMix64 and xoshiro256** as published") {
  // The reference code's known outputs: SplitMix64 from 0, xoshiro256** from (1, 2, 3, 4).
  std::uint64_t zero = 0;
  CHECK(reference_split_mix(zero) == 0xe220a8397b1dcdafull);
  std::array<std::uint64_t, 4> s{1, 2, 3, 4};
  for (const std::uint64_t expected : {11520ull, 0ull, 1509978240ull, 1215971899390074240ull,
                                       1216172134540287360ull, 607988272756665600ull}) {
    CHECK(reference_xoshiro(s) == expected);
  }
  // SeededUniform(seed, index): the state filled by SplitMix64 from SplitMix64(seed) ^ index.
  for (const std::uint64_t seed : {0ull, 1ull, 123ull, 0xffffffffffffffffull}) {
    for (const std::uint64_t index : {0ull, 1ull, 9999ull}) {
      std::uint64_t mix = seed;
      std::uint64_t stream = reference_split_mix(mix) ^ index;
      std::array<std::uint64_t, 4> state{};
      for (auto& word : state) word = reference_split_mix(stream);
      nldyn::rl::SeededUniform rng(seed, index);
      for (int k = 0; k < 100; ++k) REQUIRE(rng.next() == reference_xoshiro(state));
      const double u = static_cast<double>(reference_xoshiro(state) >> 11) * 0x1.0p-53;
      CHECK(rng.uniform(-2.0, 3.0) == -2.0 + 5.0 * u);
    }
  }
}

namespace {
// gymnasium/envs/classic_control/pendulum.py, PendulumEnv.step (v1).
struct GymPendulumStep {
  double th, thdot, reward;
};
GymPendulumStep gym_pendulum_step(double th, double thdot, double u_in) {
  const double g = 10.0, m = 1.0, l = 1.0, dt = 0.05, max_speed = 8, max_torque = 2.0;
  const double u = std::clamp(u_in, -max_torque, max_torque);
  const double normalized = std::fmod(std::fmod(th + M_PI, 2 * M_PI) + 2 * M_PI, 2 * M_PI) - M_PI;
  const double costs = normalized * normalized + .1 * thdot * thdot + .001 * (u * u);
  double newthdot = thdot + (3 * g / (2 * l) * std::sin(th) + 3.0 / (m * l * l) * u) * dt;
  newthdot = std::clamp(newthdot, -max_speed, max_speed);
  const double newth = th + newthdot * dt;
  return {newth, newthdot, -costs};
}
}  // namespace

TEST_CASE("PendulumEnv: every transition and reward is gym's Pendulum-v1 update") {
  const int n = 5;
  PendulumEnv env(n, 11);
  std::mt19937_64 rng(4);
  std::vector<std::array<double, 2>> previous(n);
  for (int i = 0; i < n; ++i) {
    previous[static_cast<std::size_t>(i)] = env.gym_state(i);
    CHECK(std::abs(previous[static_cast<std::size_t>(i)][0]) <= M_PI);
    CHECK(std::abs(previous[static_cast<std::size_t>(i)][1]) <= 1.0);
  }
  int clipped = 0;
  for (int step = 1; step <= 201; ++step) {
    std::vector<double> torques(n);
    for (auto& t : torques) t = std::uniform_real_distribution<double>(-3, 3)(rng);
    env.step(torques);
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (step == 201) {  // next-step autoreset after the truncation at 200
        CHECK(env.rewards()[k] == 0.0);
        CHECK(env.truncated()[k] == 0);
        continue;
      }
      const auto expected = gym_pendulum_step(previous[k][0], previous[k][1], torques[k]);
      const auto s = env.gym_state(i);
      CHECK(std::abs(s[0] - expected.th) <= 1e-12 * std::max(1.0, std::abs(expected.th)));
      CHECK(std::abs(s[1] - expected.thdot) <= 1e-12);
      CHECK(std::abs(env.rewards()[k] - expected.reward) <=
            1e-12 * std::max(1.0, -expected.reward));
      CHECK(env.terminated()[k] == 0);
      CHECK((env.truncated()[k] != 0) == (step == 200));
      const auto obs = env.observation(i);
      CHECK(std::abs(obs[0] - std::cos(expected.th)) <= 1e-12);
      CHECK(std::abs(obs[1] - std::sin(expected.th)) <= 1e-12);
      clipped += std::abs(expected.thdot) == 8.0 ? 1 : 0;
      previous[k] = s;
    }
  }
  CHECK(clipped > 0);  // the speed limit was exercised
  CHECK(PendulumEnv::angle_normalize(-M_PI - 0.5) == Approx(M_PI - 0.5));
  CHECK(PendulumEnv::angle_normalize(3 * M_PI + 0.25) == Approx(-M_PI + 0.25));
  CHECK_THROWS_AS(env.step(std::vector<double>(n, std::nan(""))), std::invalid_argument);
}

TEST_CASE("PendulumEnv rk4: a step is scalar nldyn RK4 on the continuous pendulum") {
  PendulumEnv::Options options;
  options.kinematics = PendulumKinematics::rk4;
  PendulumEnv env(3, 8, options);
  std::vector<Eigen::Vector2d> x0;
  for (int i = 0; i < 3; ++i) x0.push_back(env.states().get(i));
  env.step({0.5, -1.0, 2.5});
  const auto model = PendulumEnv::model();
  const double torque[3] = {0.5, -1.0, 2.0};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Matrix<double, 1, 1> u(torque[i]);
    auto system = [&](double, const Eigen::Vector2d& y) { return model.f(y, u); };
    nldyn::IntegrateOptions<double> o;
    o.dt = 0.05;
    const auto r = nldyn::integrate(nldyn::RungeKutta4{}, system, x0[static_cast<std::size_t>(i)],
                                    0.0, 0.05, o);
    CHECK(std::abs(env.states()(i, 0) - r.x(0)) <= 1e-15 * std::max(1.0, std::abs(r.x(0))));
    CHECK(std::abs(env.states()(i, 1) - std::clamp(r.x(1), -8.0, 8.0)) <= 1e-15);
  }
}

namespace {
// The environments' step written out as the plain sequence it is defined by: the inputs, the
// batch engine's masked step (BatchStepper with the active flags), then scalar bookkeeping
// lane by lane (gymnasium's TimeLimit and autoreset) and the resets from each
// sub-environment's SeededUniform in index order. The environments must give the same bits.
struct ReferenceEpisodes {
  ReferenceEpisodes(int n, AutoresetMode mode, int max_episode_steps)
      : same_step(mode == AutoresetMode::same_step),
        max_steps(max_episode_steps),
        elapsed(static_cast<std::size_t>(n), 0),
        pending(static_cast<std::size_t>(n), 0),
        active(static_cast<std::size_t>(n), 1),
        rewards(static_cast<std::size_t>(n), 0.0),
        terminated(static_cast<std::size_t>(n), 0),
        truncated(static_cast<std::size_t>(n), 0) {}

  void begin_step() {
    for (std::size_t i = 0; i < active.size(); ++i) active[i] = pending[i] != 0 ? 0 : 1;
  }

  // terminal(i), reward(i) of the stepped lanes; reset(i) and save_final(i) as they are due.
  template <class Terminal, class Reward, class Reset, class SaveFinal>
  void end_step(Terminal terminal, Reward reward, Reset reset, SaveFinal save_final) {
    std::vector<int> due;
    for (std::size_t i = 0; i < active.size(); ++i) {
      const int k = static_cast<int>(i);
      const bool stepped = active[i] != 0;
      if (stepped) {
        ++elapsed[i];
        terminated[i] = terminal(k) ? 1 : 0;
        truncated[i] = elapsed[i] >= max_steps ? 1 : 0;
        rewards[i] = reward(k);
      } else {
        elapsed[i] = 0;
        terminated[i] = 0;
        truncated[i] = 0;
        rewards[i] = 0.0;
      }
      const bool done = terminated[i] != 0 || truncated[i] != 0;
      pending[i] = done && !same_step ? 1 : 0;
      if (same_step ? done : !stepped) due.push_back(k);
    }
    for (const int i : due) {
      if (same_step) {
        save_final(i);
        elapsed[static_cast<std::size_t>(i)] = 0;
      }
      reset(i);
    }
  }

  bool same_step;
  int max_steps;
  std::vector<int> elapsed;
  std::vector<unsigned char> pending, active;
  std::vector<double> rewards;
  std::vector<unsigned char> terminated, truncated;
};

struct ReferenceCartPole {
  ReferenceCartPole(int n, std::uint64_t seed, const CartPoleEnv::Options& options)
      : kinematics(options.kinematics),
        episodes(n, options.autoreset, options.max_episode_steps),
        model(CartPoleEnv::model(), n),
        x(n),
        final_x(n),
        u(n),
        rngs(static_cast<std::size_t>(n)) {
    for (int i = 0; i < n; ++i) {
      rngs[static_cast<std::size_t>(i)].reseed(seed, static_cast<std::uint64_t>(i));
      reset_one(i);
    }
  }

  void reset_one(int i) {
    auto& rng = rngs[static_cast<std::size_t>(i)];
    x(i, 2) = rng.uniform(-0.05, 0.05);
    x(i, 3) = rng.uniform(-0.05, 0.05);
    x(i, 0) = rng.uniform(-0.05, 0.05);
    x(i, 1) = rng.uniform(-0.05, 0.05);
    if (!status.empty()) status[static_cast<std::size_t>(i)] = nldyn::batch::LaneStatus::ok;
  }

  void step(const std::vector<int>& actions) {
    for (int i = 0; i < x.size(); ++i)
      u(i, 0) = actions[static_cast<std::size_t>(i)] == 1 ? 10.0 : -10.0;
    episodes.begin_step();
    using nldyn::batch::BatchStepper;
    if (kinematics == CartPoleKinematics::euler) {
      BatchStepper<nldyn::tableaus::Euler>::step(model, x, u, 0.02, 1, status, &episodes.active);
    } else if (kinematics == CartPoleKinematics::semi_implicit_euler) {
      BatchStepper<nldyn::SemiImplicitEuler>::step(model, x, u, 0.02, 1, status, &episodes.active);
    } else {
      BatchStepper<nldyn::tableaus::ClassicRungeKutta4>::step(model, x, u, 0.02, 1, status,
                                                              &episodes.active);
    }
    episodes.end_step(
        [&](int i) {
          const double y = x(i, 2), theta = x(i, 0);
          return status[static_cast<std::size_t>(i)] != nldyn::batch::LaneStatus::ok || y < -2.4 ||
                 y > 2.4 || theta < -CartPoleEnv::theta_threshold ||
                 theta > CartPoleEnv::theta_threshold;
        },
        [](int) { return 1.0; }, [&](int i) { reset_one(i); },
        [&](int i) { final_x.set(i, x.get(i)); });
  }

  CartPoleKinematics kinematics;
  ReferenceEpisodes episodes;
  nldyn::batch::BatchModel<nldyn::CartPole<double>> model;
  nldyn::batch::BatchStates<4> x, final_x;
  nldyn::batch::BatchStates<1> u;
  std::vector<nldyn::rl::SeededUniform> rngs;
  std::vector<nldyn::batch::LaneStatus> status;
};

struct ReferencePendulum {
  ReferencePendulum(int n, std::uint64_t seed, const PendulumEnv::Options& options)
      : kinematics(options.kinematics),
        episodes(n, options.autoreset, options.max_episode_steps),
        model(PendulumEnv::model(), n),
        x(n),
        start(n),
        final_x(n),
        u(n),
        rngs(static_cast<std::size_t>(n)) {
    for (int i = 0; i < n; ++i) {
      rngs[static_cast<std::size_t>(i)].reseed(seed, static_cast<std::uint64_t>(i));
      reset_one(i);
    }
  }

  void reset_one(int i) {
    auto& rng = rngs[static_cast<std::size_t>(i)];
    x(i, 0) = rng.uniform(-M_PI, M_PI) + M_PI;
    x(i, 1) = rng.uniform(-1.0, 1.0);
    if (!status.empty()) status[static_cast<std::size_t>(i)] = nldyn::batch::LaneStatus::ok;
  }

  void step(const std::vector<double>& torques) {
    for (int i = 0; i < x.size(); ++i)
      u(i, 0) = std::clamp(torques[static_cast<std::size_t>(i)], -2.0, 2.0);
    start = x;
    episodes.begin_step();
    using nldyn::batch::BatchStepper;
    if (kinematics == PendulumKinematics::euler) {
      BatchStepper<nldyn::SemiImplicitEuler>::step(model, x, u, 0.05, 1, status, &episodes.active);
    } else {
      BatchStepper<nldyn::tableaus::ClassicRungeKutta4>::step(model, x, u, 0.05, 1, status,
                                                              &episodes.active);
    }
    for (int i = 0; i < x.size(); ++i) {
      if (episodes.active[static_cast<std::size_t>(i)] == 0) continue;
      if (std::abs(x(i, 1)) > 8.0) {
        x(i, 1) = std::clamp(x(i, 1), -8.0, 8.0);
        if (kinematics == PendulumKinematics::euler) x(i, 0) = start(i, 0) + 0.05 * x(i, 1);
      }
    }
    episodes.end_step(
        [&](int i) { return status[static_cast<std::size_t>(i)] != nldyn::batch::LaneStatus::ok; },
        [&](int i) {
          const double a = PendulumEnv::angle_normalize(start(i, 0) - M_PI);
          const double thdot = start(i, 1), t = u(i, 0);
          return -(a * a + 0.1 * (thdot * thdot) + 0.001 * (t * t));
        },
        [&](int i) { reset_one(i); }, [&](int i) { final_x.set(i, x.get(i)); });
  }

  PendulumKinematics kinematics;
  ReferenceEpisodes episodes;
  nldyn::batch::BatchModel<nldyn::Pendulum<double>> model;
  nldyn::batch::BatchStates<2> x, start, final_x;
  nldyn::batch::BatchStates<1> u;
  std::vector<nldyn::rl::SeededUniform> rngs;
  std::vector<nldyn::batch::LaneStatus> status;
};

// Bit for bit (memcmp: -0.0 against 0.0 or two NaNs would differ too).
template <class T>
bool same_bits(const T* a, const T* b, int n) {
  return std::memcmp(a, b, sizeof(T) * static_cast<std::size_t>(n)) == 0;
}

// The environment against the reference on every step of a long seeded run: states, rewards
// and flags, and what `same_rest(env, reference)` compares (step counts, final
// observations). `draw(i)` gives sub-environment i's action.
template <int Dim, class Env, class Reference, class Draw, class SameRest>
void check_against_reference(Env& env, Reference& reference, int steps, Draw draw,
                             SameRest same_rest) {
  const int n = env.size();
  int ends = 0, truncations = 0;
  for (int step = 0; step < steps; ++step) {
    std::vector<decltype(draw(0))> actions(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) actions[static_cast<std::size_t>(i)] = draw(i);
    env.step(actions);
    reference.step(actions);
    bool same = true;
    for (int c = 0; c < Dim; ++c) {
      same = same && same_bits(env.states().component(c), reference.x.component(c), n);
    }
    same = same && same_bits(env.rewards().data(), reference.episodes.rewards.data(), n);
    same = same && env.terminated() == reference.episodes.terminated;
    same = same && env.truncated() == reference.episodes.truncated;
    same = same && same_rest(env, reference);
    if (!same) {
      FAIL_CHECK("the environment differs from the reference at step " << step);
      return;
    }
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      ends += env.terminated()[k] != 0 || env.truncated()[k] != 0 ? 1 : 0;
      truncations += env.truncated()[k];
    }
  }
  CHECK(ends > 2 * n);  // episodes ended and restarted many times
  CHECK(truncations > 0);
}

// The final observations of the lanes that finished on the last step (same-step mode).
template <class Env, class Reference, class Observation>
bool same_final_observations(const Env& env, const Reference& reference,
                             Observation observation_of) {
  if (!reference.episodes.same_step) return true;
  bool same = true;
  for (int i = 0; i < env.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (env.terminated()[k] == 0 && env.truncated()[k] == 0) continue;
    const auto kept = env.final_observation(i);
    const auto expected = observation_of(reference.final_x, i);
    same = same && same_bits(kept.data(), expected.data(), static_cast<int>(kept.size()));
  }
  return same;
}
}  // namespace

TEST_CASE(
    "CartPoleEnv: every step is bit for bit the masked batch step and lane-wise bookkeeping") {
  // 203 sub-environments: not a multiple of any lane width or block, so partial chunks run.
  for (const int n : {1, 203}) {
    for (const auto kinematics :
         {CartPoleKinematics::euler, CartPoleKinematics::semi_implicit_euler,
          CartPoleKinematics::rk4}) {
      for (const auto mode : {AutoresetMode::next_step, AutoresetMode::same_step}) {
        CAPTURE(n, static_cast<int>(kinematics), static_cast<int>(mode));
        CartPoleEnv::Options options;
        options.kinematics = kinematics;
        options.autoreset = mode;
        options.max_episode_steps = 40;
        CartPoleEnv env(n, 77, options);
        ReferenceCartPole reference(n, 77, options);
        std::mt19937_64 rng(5);
        // Balancing with random pushes: some episodes fall early, others reach the limit.
        auto draw = [&](int i) {
          const State4 s = env.observation(i);
          return policy(s, rng, 0.4);
        };
        check_against_reference<4>(env, reference, n == 1 ? 600 : 300, draw,
                                   [](const CartPoleEnv& e, const ReferenceCartPole& r) {
                                     return e.elapsed_steps() == r.episodes.elapsed &&
                                            same_final_observations(e, r, [](const auto& x, int i) {
                                              return State4{x(i, 2), x(i, 3), x(i, 0), x(i, 1)};
                                            });
                                   });
      }
    }
  }
}

TEST_CASE(
    "PendulumEnv: every step is bit for bit the masked batch step and lane-wise bookkeeping") {
  for (const int n : {1, 203}) {
    for (const auto kinematics : {PendulumKinematics::euler, PendulumKinematics::rk4}) {
      for (const auto mode : {AutoresetMode::next_step, AutoresetMode::same_step}) {
        CAPTURE(n, static_cast<int>(kinematics), static_cast<int>(mode));
        PendulumEnv::Options options;
        options.kinematics = kinematics;
        options.autoreset = mode;
        options.max_episode_steps = 25;
        PendulumEnv env(n, 31, options);
        ReferencePendulum reference(n, 31, options);
        std::mt19937_64 rng(6);
        // Torques beyond the clip, and speeds beyond it after a few steps.
        auto draw = [&](int) { return std::uniform_real_distribution<double>(-3, 3)(rng); };
        check_against_reference<2>(
            env, reference, 200, draw, [](const PendulumEnv& e, const ReferencePendulum& r) {
              return same_final_observations(e, r, [](const auto& x, int i) {
                const double th = x(i, 0) - M_PI;
                return std::array<double, 3>{std::cos(th), std::sin(th), x(i, 1)};
              });
            });
      }
    }
  }
}
