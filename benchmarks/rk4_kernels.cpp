// SPDX-License-Identifier: MIT
// Runs one fixed-step RK4 kernel for a given number of steps, without any timing harness, so
// that callgrind.sh can count instructions per step: the difference between two step counts
// divided by the difference of steps removes start-up and harness costs exactly.
//
//     rk4_kernels <kernel> <steps>     kernel: one of the names printed by `rk4_kernels list`
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "benchmark_support.hpp"

namespace {
using nldyn::bench::kFixedStep;

double run(const char* kernel, std::int64_t steps) {
  using namespace nldyn::bench;
  if (std::strcmp(kernel, "pendulum_nldyn") == 0) {
    const nldyn::Pendulum<>::State x0(kPendulumTheta0, 0.0);
    return nldyn_fixed<nldyn::RungeKutta4>(pendulum_system(), x0, kFixedStep, steps).x(0);
  }
  if (std::strcmp(kernel, "cart_pole_nldyn") == 0) {
    const nldyn::CartPole<>::State x0(kCartPoleTheta0, 0.0, 0.0, 0.0);
    return nldyn_fixed<nldyn::RungeKutta4>(cart_pole_system(), x0, kFixedStep, steps).x(0);
  }
  if (std::strcmp(kernel, "pendulum_plain") == 0) {
    return plain_rk4(plain_pendulum(), pendulum_x0(), kFixedStep, steps)[0];
  }
  if (std::strcmp(kernel, "cart_pole_plain") == 0) {
    return plain_rk4(plain_cart_pole(), cart_pole_x0(), kFixedStep, steps)[0];
  }
  if (std::strcmp(kernel, "pendulum_plain_scalar") == 0) {
    return plain_scalar_rk4(plain_pendulum(), pendulum_x0(), kFixedStep, steps)[0];
  }
  if (std::strcmp(kernel, "cart_pole_plain_scalar") == 0) {
    return plain_scalar_rk4(plain_cart_pole(), cart_pole_x0(), kFixedStep, steps)[0];
  }
  if (std::strcmp(kernel, "pendulum_eigenloop") == 0) {
    return eigen_rk4<PlainPendulum, 2>(plain_pendulum(), Eigen::Vector2d(kPendulumTheta0, 0.0),
                                       kFixedStep, steps)(0);
  }
  if (std::strcmp(kernel, "cart_pole_eigenloop") == 0) {
    return eigen_rk4<PlainCartPole, 4>(
        plain_cart_pole(), Eigen::Vector4d(kCartPoleTheta0, 0.0, 0.0, 0.0), kFixedStep, steps)(0);
  }
#if NLDYN_BENCH_HAVE_ODEINT
  using boost::numeric::odeint::runge_kutta4;
  using boost::numeric::odeint::runge_kutta4_classic;
  if (std::strcmp(kernel, "pendulum_odeint_rk4") == 0) {
    return odeint_fixed<runge_kutta4<std::array<double, 2>>>(plain_pendulum(), pendulum_x0(),
                                                             kFixedStep, steps)[0];
  }
  if (std::strcmp(kernel, "pendulum_odeint_rk4classic") == 0) {
    return odeint_fixed<runge_kutta4_classic<std::array<double, 2>>>(
        plain_pendulum(), pendulum_x0(), kFixedStep, steps)[0];
  }
  if (std::strcmp(kernel, "cart_pole_odeint_rk4") == 0) {
    return odeint_fixed<runge_kutta4<std::array<double, 4>>>(plain_cart_pole(), cart_pole_x0(),
                                                             kFixedStep, steps)[0];
  }
  if (std::strcmp(kernel, "cart_pole_odeint_rk4classic") == 0) {
    return odeint_fixed<runge_kutta4_classic<std::array<double, 4>>>(
        plain_cart_pole(), cart_pole_x0(), kFixedStep, steps)[0];
  }
#endif
  std::fprintf(stderr, "unknown kernel '%s'\n", kernel);
  std::exit(2);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "list") == 0) {
    std::puts(
        "pendulum_nldyn cart_pole_nldyn pendulum_plain cart_pole_plain pendulum_plain_scalar "
        "cart_pole_plain_scalar pendulum_eigenloop cart_pole_eigenloop");
#if NLDYN_BENCH_HAVE_ODEINT
    std::puts(
        "pendulum_odeint_rk4 pendulum_odeint_rk4classic cart_pole_odeint_rk4 "
        "cart_pole_odeint_rk4classic");
#endif
    return 0;
  }
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s <kernel> <steps> | list\n", argv[0]);
    return 2;
  }
  const double angle = run(argv[1], std::atoll(argv[2]));
  std::printf("%s %s steps: final angle %.17g\n", argv[1], argv[2], angle);
  return 0;
}
