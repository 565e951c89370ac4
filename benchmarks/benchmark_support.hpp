// SPDX-License-Identifier: MIT
#pragma once

// What the benchmark programs share: the two test problems (frictionless pendulum, cart-pole)
// as plain-double right-hand sides with exactly the arithmetic of nldyn's models, and
// hand-written RK4 loops over them. These are the "practical limit" the library is compared
// with. Every kernel is a non-inlined function of the step count so that a profiler or
// callgrind can attribute its cost.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include <nldyn/integrators/integrate.hpp>
#include <nldyn/models/cart_pole.hpp>
#include <nldyn/models/pendulum.hpp>
#include <nldyn/systems/closed_system.hpp>

#if NLDYN_BENCH_HAVE_ODEINT
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4_classic.hpp>
#endif

#if defined(__GNUC__)
#define NLDYN_BENCH_NOINLINE __attribute__((noinline))
#else
#define NLDYN_BENCH_NOINLINE
#endif

namespace nldyn::bench {

/// `count` states and inputs of `Model`, each component uniform in [-range, range], drawn from
/// a fixed seed so that every run evaluates the same points.
template <class Model>
struct RandomPoints {
  std::vector<typename Model::State, Eigen::aligned_allocator<typename Model::State>> x;
  std::vector<typename Model::Input, Eigen::aligned_allocator<typename Model::Input>> u;

  RandomPoints(std::size_t count, std::uint32_t seed, double range) {
    std::mt19937 generator(seed);
    std::uniform_real_distribution<double> uniform(-range, range);
    for (std::size_t i = 0; i < count; ++i) {
      typename Model::State xi;
      for (Eigen::Index j = 0; j < xi.size(); ++j) xi(j) = uniform(generator);
      typename Model::Input ui;
      for (Eigen::Index j = 0; j < ui.size(); ++j) ui(j) = uniform(generator);
      x.push_back(xi);
      u.push_back(ui);
    }
  }
};

/// `value`, hidden from the optimiser. Every variant gets its model this way and so reads
/// the parameters at run time, as an application that loads them does; otherwise defaults
/// such as a = 1, b = 0 fold into the code of whichever variant the compiler sees through.
template <class T>
T opaque(T value) {
#if defined(__GNUC__)
  __asm__ __volatile__("" : : "g"(&value) : "memory");
#endif
  return value;
}

// ---- the problems ------------------------------------------------------------------------

constexpr double kPendulumTheta0 = 2.5;  // rad from hanging; a large swing, period ~ 9.8
constexpr double kCartPoleTheta0 = 0.1;  // rad from upright, F = 0: falls over and swings
constexpr double kFixedStep = 1e-3;
constexpr std::int64_t kFixedSteps = 1'000'000;

/// x2' = -a sin x1 - b x2 + c u, as nldyn::Pendulum::f computes it.
struct PlainPendulum {
  static constexpr int kDim = 2;
  double a = 1.0, b = 0.0, c = 1.0, u = 0.0;

  void operator()(const double* x, double* dx) const {
    dx[0] = x[1];
    dx[1] = -a * std::sin(x[0]) - b * x[1] + c * u;
  }
};

/// Khalil (A.41)-(A.44), as nldyn::CartPole::f computes it (same parameters by default).
struct PlainCartPole {
  static constexpr int kDim = 4;
  double total_mass, inertia_about_pivot, mass_length, gravity, friction, u = 0.0;

  explicit PlainCartPole(const CartPoleParameters<double>& p = {})
      : total_mass(p.total_mass()),
        inertia_about_pivot(p.inertia_about_pivot()),
        mass_length(p.pendulum_mass * p.pivot_to_center),
        gravity(p.gravity),
        friction(p.cart_friction) {}

  void operator()(const double* x, double* dx) const {
    // sin and cos in one call, as nldyn::sin_cos does (g++ fuses two calls into this one
    // anyway; Clang does not).
    double s;
    double c;
    ::sincos(x[0], &s, &c);
    const double q = u + mass_length * x[1] * x[1] * s - friction * x[3];
    const double mlc = mass_length * c;
    const double delta = inertia_about_pivot * total_mass - mlc * mlc;
    dx[0] = x[1];
    dx[1] = (total_mass * mass_length * gravity * s - mlc * q) / delta;
    dx[2] = x[3];
    dx[3] = (-mass_length * mass_length * gravity * s * c + inertia_about_pivot * q) / delta;
  }
};

inline PlainPendulum plain_pendulum() { return opaque(PlainPendulum{}); }
inline PlainCartPole plain_cart_pole() { return opaque(PlainCartPole{}); }

inline std::array<double, 2> pendulum_x0() { return {kPendulumTheta0, 0.0}; }
inline std::array<double, 4> cart_pole_x0() { return {kCartPoleTheta0, 0.0, 0.0, 0.0}; }

// ---- hand-written RK4 ----------------------------------------------------------------------

/// One classic RK4 step in plain doubles, every component written out by the compiler's full
/// unrolling of the constant-trip loops (the reference "plain loop"). `Unit` is a type local
/// to a translation unit compiled with other flags (plain_scalar_rk4.cpp): it makes that
/// unit's instantiations its own, so that the linker cannot merge them with another unit's.
template <class Rhs, std::size_t N, class Unit = void>
inline void plain_rk4_step(const Rhs& rhs, std::array<double, N>& x, double h) {
  std::array<double, N> k1, k2, k3, k4, y;
  const double half = 0.5 * h;
  const double sixth = h / 6.0;
  rhs(x.data(), k1.data());
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + half * k1[i];
  rhs(y.data(), k2.data());
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + half * k2[i];
  rhs(y.data(), k3.data());
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + h * k3[i];
  rhs(y.data(), k4.data());
  for (std::size_t i = 0; i < N; ++i) x[i] += sixth * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

template <class Rhs, std::size_t N, class Unit = void>
NLDYN_BENCH_NOINLINE std::array<double, N> plain_rk4(const Rhs& rhs, std::array<double, N> x,
                                                     double h, std::int64_t steps) {
  for (std::int64_t step = 0; step < steps; ++step) plain_rk4_step<Rhs, N, Unit>(rhs, x, h);
  return x;
}

/// plain_rk4 compiled without the compilers' auto-vectorisation (plain_scalar_rk4.cpp, built
/// with -fno-tree-vectorize -fno-tree-slp-vectorize or -fno-vectorize -fno-slp-vectorize):
/// with -march=native, g++ packs the cart-pole's four-component state of plain_rk4 into ymm
/// registers, which costs more than it saves; the "/ plain" ratios use the faster of the two.
std::array<double, 2> plain_scalar_rk4(const PlainPendulum& rhs, std::array<double, 2> x, double h,
                                       std::int64_t steps);
std::array<double, 4> plain_scalar_rk4(const PlainCartPole& rhs, std::array<double, 4> x, double h,
                                       std::int64_t steps);

/// The same RK4 written naively on Eigen fixed-size vectors (what a user of Eigen would write;
/// shown to explain why nldyn does not do this internally).
template <class Rhs, int N>
NLDYN_BENCH_NOINLINE Eigen::Matrix<double, N, 1> eigen_rk4(const Rhs& rhs,
                                                           Eigen::Matrix<double, N, 1> x, double h,
                                                           std::int64_t steps) {
  using V = Eigen::Matrix<double, N, 1>;
  auto f = [&](const V& v) {
    V d;
    rhs(v.data(), d.data());
    return d;
  };
  for (std::int64_t step = 0; step < steps; ++step) {
    const V k1 = f(x);
    const V k2 = f(x + (0.5 * h) * k1);
    const V k3 = f(x + (0.5 * h) * k2);
    const V k4 = f(x + h * k3);
    x += (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4);
  }
  return x;
}

// ---- nldyn ---------------------------------------------------------------------------------

template <class Method, class System, class State>
NLDYN_BENCH_NOINLINE IntegrationResult<State> nldyn_fixed(const System& system, const State& x0,
                                                          double h, std::int64_t steps) {
  IntegrateOptions<double> options;
  options.dt = h;
  return integrate(Method{}, system, x0, 0.0, static_cast<double>(steps) * h, options);
}

inline auto pendulum_system() { return opaque(unforced(Pendulum<>{})); }
inline auto cart_pole_system() { return opaque(unforced(CartPole<>{})); }

// ---- Boost.Odeint ------------------------------------------------------------------------

#if NLDYN_BENCH_HAVE_ODEINT
/// A plain right-hand side in odeint's system signature dxdt = F(x, t).
template <class Rhs, std::size_t N>
struct OdeintSystem {
  Rhs rhs;
  void operator()(const std::array<double, N>& x, std::array<double, N>& dxdt, double) const {
    rhs(x.data(), dxdt.data());
  }
};

template <class Stepper, class Rhs, std::size_t N>
NLDYN_BENCH_NOINLINE std::array<double, N> odeint_fixed(const Rhs& rhs, std::array<double, N> x,
                                                        double h, std::int64_t steps) {
  Stepper stepper;
  const OdeintSystem<Rhs, N> system{rhs};
  // Time as t0 + k h, as odeint's own integrate_n_steps does.
  for (std::int64_t step = 0; step < steps; ++step) {
    stepper.do_step(system, x, static_cast<double>(step) * h, h);
  }
  return x;
}

#endif

}  // namespace nldyn::bench
