// SPDX-License-Identifier: MIT
// The plain RK4 loops of benchmark_support.hpp in a unit that CMake compiles without
// auto-vectorisation (loop and SLP vectorisers off): the fastest scalar plain loop, which
// the fixed-step benchmark and the callgrind kernels report beside the vectorised one.
#include "benchmark_support.hpp"

namespace nldyn::bench {
namespace {
struct ScalarUnit {};  // keeps this unit's instantiations of plain_rk4 its own
}  // namespace

std::array<double, 2> plain_scalar_rk4(const PlainPendulum& rhs, std::array<double, 2> x, double h,
                                       std::int64_t steps) {
  return plain_rk4<PlainPendulum, 2, ScalarUnit>(rhs, x, h, steps);
}

std::array<double, 4> plain_scalar_rk4(const PlainCartPole& rhs, std::array<double, 4> x, double h,
                                       std::int64_t steps) {
  return plain_rk4<PlainCartPole, 4, ScalarUnit>(rhs, x, h, steps);
}

}  // namespace nldyn::bench
