// SPDX-License-Identifier: MIT
// The cost of one member of the MPI examples' sweeps and its spread (inputs to the scaling
// model of BENCHMARKS.md section 10): each member of duffing_bifurcation_mpi (2000 amplitudes)
// and every `stride`-th member of cart_pole_basin_mpi (512 x 512, both force settings) is
// integrated alone on one thread and timed.
//
// Usage: sweep_member_cost [stride]   (default 7). Not a test: run it from a Release build.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <nldyn/ensemble/integrate_ensemble.hpp>
#include <nldyn/integrators/integrate.hpp>

#include "cart_pole_basin_sweep.hpp"
#include "duffing_bifurcation_sweep.hpp"

namespace {

template <class Build, class... Events>
void report(const char* name, const Build& build, std::int64_t members, std::int64_t stride,
            double t1, const nldyn::IntegrateOptions<>& options, const Events&... events) {
  std::vector<double> seconds;
  std::int64_t steps = 0;
  for (std::int64_t i = 0; i < members; i += stride) {
    const auto start = std::chrono::steady_clock::now();
    const auto r = nldyn::detail::integrate_member(nldyn::DormandPrince54{}, build, i, 0.0, t1,
                                                   options, events...);
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    steps += r.statistics.accepted_steps;
  }
  const double n = static_cast<double>(seconds.size());
  double sum = 0;
  double squares = 0;
  for (const double s : seconds) {
    sum += s;
    squares += s * s;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(std::max(0.0, squares / n - mean * mean));
  std::sort(seconds.begin(), seconds.end());
  const auto q = [&](double p) { return seconds[static_cast<std::size_t>(p * (n - 1))]; };
  std::printf(
      "%s: %zu members timed, %.0f accepted steps each on average; time per member (us): mean "
      "%.1f, sd %.1f (cv %.2f), min %.1f, p10 %.1f, median %.1f, p90 %.1f, p99 %.1f, max %.1f "
      "(max / median %.1f)\n",
      name, seconds.size(), static_cast<double>(steps) / n, 1e6 * mean, 1e6 * sd, sd / mean,
      1e6 * seconds.front(), 1e6 * q(0.1), 1e6 * q(0.5), 1e6 * q(0.9), 1e6 * q(0.99),
      1e6 * seconds.back(), seconds.back() / q(0.5));
}

}  // namespace

int main(int argc, char** argv) {
  const std::int64_t stride = argc > 1 ? std::max(1LL, std::atoll(argv[1])) : 7;
  {
    using namespace duffing_sweep;
    const Members build(2000);
    const auto options = duffing_sweep::options();
    report("duffing_bifurcation_mpi (2000 amplitudes)", build, 2000, 1, options.t_eval.back(),
           options);
  }
  {
    using namespace cart_pole_basin;
    const CartPole model = cart_pole();
    const Members build(model, design(model).K, 512, {true, false});
    report("cart_pole_basin_mpi (2 x 512 x 512)", build, build.size(), stride, kHorizon, options(),
           fallen());
  }
  return 0;
}
