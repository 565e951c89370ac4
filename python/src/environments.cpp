// SPDX-License-Identifier: MIT
// The vectorised environments of nldyn/rl (Pendulum-v1 and CartPole-v1 semantics, stepped by
// the batch engine) with gymnasium's vector API: reset(seed, options) -> (obs, info) and
// step(actions) -> (obs, reward, terminated, truncated, info) on numpy arrays. The spaces and
// the gymnasium registration are added in Python (nldyn/vector_env.py).
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "batch_systems.hpp"
#include "bindings.hpp"
#include "nldyn/rl/cart_pole_env.hpp"
#include "nldyn/rl/pendulum_env.hpp"

namespace nldyn::python {

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

rl::AutoresetMode autoreset_from(const std::string& mode, const char* where) {
  // gymnasium's AutoresetMode values are "NextStep" and "SameStep".
  if (mode == "next_step" || mode == "NextStep") return rl::AutoresetMode::next_step;
  if (mode == "same_step" || mode == "SameStep") return rl::AutoresetMode::same_step;
  throw std::invalid_argument(std::string(where) + ": autoreset_mode '" + mode +
                              "' is invalid: it must be 'next_step' or 'same_step'");
}

// Actions as a contiguous array of doubles (converted from any numeric dtype).
using Actions = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// What differs between the environments: the C++ class, the observation size, how actions
/// arrive from numpy, and the kinematics by name.
struct PendulumTraits {
  using Env = rl::PendulumEnv;
  using Action = double;
  static constexpr int observation_dim = 3;
  static constexpr const char* name = "nldyn.PendulumVectorEnv";
  static Env::Options options(const std::string& kinematics, rl::AutoresetMode mode, int steps) {
    Env::Options o;
    if (kinematics == "euler") {
      o.kinematics = rl::PendulumKinematics::euler;
    } else if (kinematics == "rk4") {
      o.kinematics = rl::PendulumKinematics::rk4;
    } else {
      throw std::invalid_argument(std::string(name) + ": kinematics '" + kinematics +
                                  "' is invalid: it must be 'euler' (gym's) or 'rk4'");
    }
    o.autoreset = mode;
    o.max_episode_steps = steps;
    return o;
  }
  /// Torques from an array of shape (N,) or (N, 1); NaN is refused by the environment.
  static void actions_from(const py::handle& value, int n, std::vector<double>& out) {
    const auto a = Actions::ensure(value);
    const bool shape_ok = a && ((a.ndim() == 1 && a.shape(0) == n) ||
                                (a.ndim() == 2 && a.shape(0) == n && a.shape(1) == 1));
    if (!shape_ok) {
      throw std::invalid_argument(std::string(name) +
                                  ".step: actions must be an array of floats of shape (" +
                                  std::to_string(n) + ", 1) or (" + std::to_string(n) + ",)");
    }
    const double* data = a.data();
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = data[i];
  }
};

struct CartPoleTraits {
  using Env = rl::CartPoleEnv;
  using Action = int;
  static constexpr int observation_dim = 4;
  static constexpr const char* name = "nldyn.CartPoleVectorEnv";
  static Env::Options options(const std::string& kinematics, rl::AutoresetMode mode, int steps) {
    Env::Options o;
    if (kinematics == "euler") {
      o.kinematics = rl::CartPoleKinematics::euler;
    } else if (kinematics == "semi-implicit euler") {
      o.kinematics = rl::CartPoleKinematics::semi_implicit_euler;
    } else if (kinematics == "rk4") {
      o.kinematics = rl::CartPoleKinematics::rk4;
    } else {
      throw std::invalid_argument(std::string(name) + ": kinematics '" + kinematics +
                                  "' is invalid: it must be 'euler', 'semi-implicit euler' "
                                  "(gym's) or 'rk4'");
    }
    o.autoreset = mode;
    o.max_episode_steps = steps;
    return o;
  }
  /// Actions 0 or 1 from an array of shape (N,); a non-integral value is refused here (a cast
  /// would truncate it), 2 or -1 by the environment.
  static void actions_from(const py::handle& value, int n, std::vector<int>& out) {
    const auto a = Actions::ensure(value);
    if (!a || a.ndim() != 1 || a.shape(0) != n) {
      throw std::invalid_argument(std::string(name) + ".step: actions must be an array of " +
                                  std::to_string(n) + " integers (0 or 1), shape (" +
                                  std::to_string(n) + ",)");
    }
    const double* data = a.data();
    for (int i = 0; i < n; ++i) {
      const double v = data[i];
      if (!(v == 0.0 || v == 1.0)) {
        throw std::invalid_argument(std::string(name) + ".step: action " + std::to_string(i) +
                                    " = " + std::to_string(v) +
                                    " is invalid: it must be 0 (push left) or 1 (push right)");
      }
      out[static_cast<std::size_t>(i)] = v == 1.0 ? 1 : 0;
    }
  }
};

/// One vectorised environment with gymnasium's API. With copy=False (gymnasium's
/// SyncVectorEnv option), step and reset return the same arrays every call: the observations
/// in a buffer refilled in place, reward, terminated and truncated as views of the C++
/// environment's own arrays, all valid until the next call.
template <class Traits>
class VectorEnv {
  using Env = typename Traits::Env;
  static constexpr int obs_dim = Traits::observation_dim;

 public:
  VectorEnv(int num_envs, const py::object& seed, const std::string& kinematics,
            const std::string& autoreset_mode, int max_episode_steps, bool copy)
      : env_(num_envs, seed_from(seed),
             Traits::options(kinematics, autoreset_from(autoreset_mode, Traits::name),
                             max_episode_steps)),
        kinematics_(kinematics),
        mode_(autoreset_from(autoreset_mode, Traits::name)),
        max_episode_steps_(max_episode_steps),
        copy_(copy),
        actions_(static_cast<std::size_t>(num_envs)),
        observations_({static_cast<py::ssize_t>(num_envs), static_cast<py::ssize_t>(obs_dim)}) {
    fill_observations();
  }

  int num_envs() const { return env_.size(); }

  py::tuple reset(const py::object& seed, const py::object& options) {
    if (!options.is_none() && py::len(options) != 0) {
      throw std::invalid_argument(std::string(Traits::name) +
                                  ".reset: options are not supported (give None or {})");
    }
    env_.reset(seed_from(seed));
    fill_observations();
    return py::make_tuple(observations(), py::dict());
  }

  py::tuple step(const py::handle& self, const py::handle& actions) {
    Traits::actions_from(actions, num_envs(), actions_);
    env_.step(actions_);
    fill_observations();
    return py::make_tuple(observations(), vector_view(self, env_.rewards()),
                          flags_view(self, env_.terminated()), flags_view(self, env_.truncated()),
                          info());
  }

  /// The states in nldyn's coordinates, (state_dim, N), a read-only view of the environment's
  /// structure-of-arrays storage.
  py::array states(const py::handle& self) const {
    const auto& x = env_.states();
    const auto n = static_cast<py::ssize_t>(num_envs());
    const auto dim = static_cast<py::ssize_t>(x.dim);
    py::array view(
        py::dtype::of<double>(), {dim, n},
        {n * static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
        x.component(0), self);
    read_only(view);
    return view;
  }

  const std::string& kinematics() const { return kinematics_; }
  std::string autoreset_mode() const {
    return mode_ == rl::AutoresetMode::next_step ? "next_step" : "same_step";
  }
  int max_episode_steps() const { return max_episode_steps_; }
  bool copy() const { return copy_; }

 private:
  // None draws a fresh seed from the OS, like gymnasium's reset without a seed.
  static std::uint64_t seed_from(const py::object& seed) {
    if (seed.is_none()) {
      std::random_device device;
      return (std::uint64_t(device()) << 32) ^ std::uint64_t(device());
    }
    if (!py::isinstance<py::int_>(seed)) {
      throw std::invalid_argument(std::string(Traits::name) +
                                  ": seed must be None or an integer (one seed; sub-environment "
                                  "i draws from the stream (seed, i))");
    }
    const auto value = seed.cast<long long>();
    if (value < 0) {
      throw std::invalid_argument(std::string(Traits::name) + ": seed = " + std::to_string(value) +
                                  " is invalid: it must be >= 0");
    }
    return static_cast<std::uint64_t>(value);
  }

  static void read_only(py::array& a) {
    py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  }

  void fill_observations() {
    auto out = observations_.mutable_unchecked<2>();
    for (int i = 0; i < num_envs(); ++i) {
      const auto o = env_.observation(i);
      for (int c = 0; c < obs_dim; ++c) out(i, c) = o[static_cast<std::size_t>(c)];
    }
  }

  py::array observations() const {
    if (copy_) return observations_.attr("copy")();
    return observations_;
  }

  template <class T>
  py::array vector_view(const py::handle& self, const std::vector<T>& values) const {
    py::array view(py::dtype::of<T>(), {static_cast<py::ssize_t>(values.size())},
                   {static_cast<py::ssize_t>(sizeof(T))}, values.data(), self);
    read_only(view);
    return copy_ ? py::array(view.attr("copy")()) : view;
  }

  // The environment's 0/1 bytes read as numpy booleans (both one byte).
  py::array flags_view(const py::handle& self, const std::vector<unsigned char>& flags) const {
    py::array view(py::dtype("bool"), {static_cast<py::ssize_t>(flags.size())},
                   {static_cast<py::ssize_t>(1)}, flags.data(), self);
    read_only(view);
    return copy_ ? py::array(view.attr("copy")()) : view;
  }

  // Same-step mode: gymnasium 1.x's final_obs / final_info with their masks.
  py::dict info() const {
    py::dict info;
    if (mode_ != rl::AutoresetMode::same_step) return info;
    const auto& terminated = env_.terminated();
    const auto& truncated = env_.truncated();
    const auto n = static_cast<py::ssize_t>(num_envs());
    py::array_t<bool> mask(n);
    auto m = mask.mutable_unchecked<1>();
    bool any = false;
    for (py::ssize_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      m(i) = terminated[k] != 0 || truncated[k] != 0;
      any = any || m(i);
    }
    if (!any) return info;
    py::module_ numpy = py::module_::import("numpy");
    py::array final_obs = numpy.attr("full")(n, py::none(), "dtype"_a = "object");
    py::array final_info = numpy.attr("full")(n, py::none(), "dtype"_a = "object");
    for (py::ssize_t i = 0; i < n; ++i) {
      if (!m(i)) continue;
      const auto o = env_.final_observation(static_cast<int>(i));
      py::array_t<double> row(obs_dim);
      for (int c = 0; c < obs_dim; ++c) row.mutable_at(c) = o[static_cast<std::size_t>(c)];
      final_obs[py::int_(i)] = row;
      final_info[py::int_(i)] = py::dict();
    }
    info["final_obs"] = final_obs;
    info["_final_obs"] = mask;
    info["final_info"] = final_info;
    info["_final_info"] = mask.attr("copy")();
    return info;
  }

  Env env_;
  std::string kinematics_;
  rl::AutoresetMode mode_;
  int max_episode_steps_;
  bool copy_;
  std::vector<typename Traits::Action> actions_;
  py::array_t<double> observations_;
};

template <class Traits>
void bind_env(py::module_& m, const char* name, const char* doc, const char* default_kinematics,
              int default_steps) {
  using Bound = VectorEnv<Traits>;
  py::class_<Bound>(m, name, doc)
      .def(py::init<int, const py::object&, const std::string&, const std::string&, int, bool>(),
           py::arg("num_envs"), py::kw_only(), py::arg("seed") = py::none(),
           py::arg("kinematics") = default_kinematics, py::arg("autoreset_mode") = "next_step",
           py::arg("max_episode_steps") = default_steps, py::arg("copy") = true)
      .def("reset", &Bound::reset, py::kw_only(), py::arg("seed") = py::none(),
           py::arg("options") = py::none(),
           "(obs, info): every sub-environment reset; sub-environment i draws from the stream\n"
           "(seed, i), so a seed reproduces the episode starts exactly (None: a fresh seed).")
      .def(
          "step",
          [](py::object self, const py::handle& actions) {
            return self.cast<Bound&>().step(self, actions);
          },
          py::arg("actions"),
          "(obs, reward, terminated, truncated, info) after one step of every sub-environment,\n"
          "with the autoreset of `autoreset_mode`. Bad actions raise ValueError.")
      .def_property_readonly("num_envs", &Bound::num_envs)
      .def_property_readonly(
          "states", [](py::object self) { return self.cast<const Bound&>().states(self); },
          "The states in nldyn's coordinates, (state_dim, num_envs): a read-only view.")
      .def_property_readonly("kinematics", &Bound::kinematics)
      .def_property_readonly("autoreset_mode", &Bound::autoreset_mode)
      .def_property_readonly("max_episode_steps", &Bound::max_episode_steps)
      .def_property_readonly("copy", &Bound::copy,
                             "False: step and reset return the same arrays every call.");
}

}  // namespace

void bind_environments(py::module_& m) {
  bind_env<PendulumTraits>(
      m, "PendulumVectorEnv",
      "num_envs pendulums with gymnasium Pendulum-v1's semantics (nldyn::rl::PendulumEnv).\n\n"
      "Observation (cos th, sin th, thdot), th from the upright; action the torque, clipped to\n"
      "[-2, 2]; reward -(angle_normalize(th)^2 + 0.1 thdot^2 + 0.001 u^2) on the state before\n"
      "the step; never terminated; truncated after max_episode_steps (200). dt = 0.05, g = 10,\n"
      "m = l = 1; kinematics 'euler' is gym's update (speed clipped to [-8, 8] before the angle\n"
      "step), 'rk4' classic Runge-Kutta 4 of the continuous model, then the speed clipped.\n"
      "Reset uniform in [-pi, pi) x [-1, 1). Arrays are float64.",
      "euler", rl::PendulumEnv::default_max_episode_steps);
  bind_env<CartPoleTraits>(
      m, "CartPoleVectorEnv",
      "num_envs cart-poles with gymnasium CartPole-v1's semantics (nldyn::rl::CartPoleEnv).\n\n"
      "Observation (y, y', theta, theta'); action 0 pushes left (-10 N), 1 right (+10 N);\n"
      "reward 1 per step; terminated when |y| > 2.4 or |theta| > 12 degrees; truncated after\n"
      "max_episode_steps (500); tau = 0.02. kinematics 'euler' (gym's default), 'semi-implicit\n"
      "euler' or 'rk4'. Reset uniform in [-0.05, 0.05)^4. Arrays are float64.",
      "euler", rl::CartPoleEnv::default_max_episode_steps);
  bind_batch_systems(m);
}

}  // namespace nldyn::python
