// SPDX-License-Identifier: MIT
// The basin of attraction of the cart-pole LQR (cart_pole_lqr.cpp, cart_pole_lqr_design.hpp)
// with the force saturated at |F| <= 10 N: which initial tilts and tilt rates (theta0,
// omega0), cart at rest at the origin, the regulator brings back to upright.
//
// Every grid point is one member of an nldyn thread ensemble (nldyn::integrate_ensemble_final):
// Dormand-Prince 5(4) over a fixed horizon, stopped by a terminal event when the pole falls
// below the horizontal (from there a cart force can no longer lift it: its lever arm
// m L cos(theta) has changed sign). A member is "stabilised" when it reaches the horizon with
// every state component below 1e-3 in magnitude. Only each member's end is kept, so the
// ensemble allocates nothing per member.
//
// The closed loop is odd, f(-x) = -f(x) (the model's mirror symmetry with an odd, saturated
// law), and so is the grid: the map is symmetric under (theta0, omega0) -> (-theta0, -omega0),
// which check_output.py verifies.
//
// The sweep (grid, members, options, event, CSV file) is shared with cart_pole_basin_mpi,
// which runs the same members over MPI ranks, with and without the force limit
// (cart_pole_basin_sweep.hpp).
//
// Usage: cart_pole_basin [output-directory] [grid-points-per-axis]   (defaults: ".", 41)
// Writes cart_pole_basin.csv (one row per grid point) and prints the stabilised fraction, the
// wall time and the throughput.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nldyn/ensemble/integrate_ensemble.hpp>
#include <nldyn/integrators/integrate.hpp>

#include "cart_pole_basin_sweep.hpp"
#include "ensemble_progress.hpp"

int main(int argc, char** argv) {
  using namespace cart_pole_basin;
  const std::string directory = argc > 1 ? argv[1] : ".";
  const std::int64_t n = argc > 2 ? std::atoll(argv[2]) : 41;
  if (n < 3 || n % 2 == 0) {
    std::fprintf(stderr, "cart_pole_basin: grid points per axis must be odd and >= 3\n");
    return 2;
  }
  const CartPole model = cart_pole();
  const Design lqr = design(model);
  const Members build(model, lqr.K, n, {true});  // the force limited to |F| <= kForceLimit

  nldyn::EnsembleOptions ensemble;  // threads = 0: all hardware threads
  ensemble.progress = ensemble_example::progress_bar("cart_pole_basin");
  ensemble.progress_interval = 0.5;
  const ensemble_example::Stopwatch clock;
  const auto ends = nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, build.size(), build,
                                                    0.0, kHorizon, options(), ensemble, fallen());
  const double wall = clock.seconds();

  const Counts counts = write(
      directory + "/cart_pole_basin.csv", build, 0,
      n, [&](std::int64_t i) -> const auto& { return ends[static_cast<std::size_t>(i)]; },
      [](std::int64_t) { return std::string("computed"); });
  const double members = static_cast<double>(n * n);
  std::printf(
      "Cart-pole LQR basin of attraction with |F| <= %g N on a %lld x %lld grid, theta0 in "
      "[-%g, %g] rad, omega0 in [-%g, %g] rad/s, cart at rest: %.1f%% of the initial states "
      "stabilised (|x_i| < %g at t = %g s), %.1f%% fell below the horizontal. %lld "
      "Dormand-Prince 5(4) integrations (%.0f accepted steps each on average) on %d threads "
      "in %.3f s: %.0f integrations/s. Wrote cart_pole_basin.csv in %s.\n",
      kForceLimit, static_cast<long long>(n), static_cast<long long>(n), kThetaMax, kThetaMax,
      kOmegaMax, kOmegaMax, 100.0 * static_cast<double>(counts.stabilised) / members, kSettled,
      kHorizon, 100.0 * static_cast<double>(counts.fell) / members, static_cast<long long>(n * n),
      static_cast<double>(counts.steps) / members, nldyn::resolve_thread_count(ensemble.threads),
      wall, members / wall, directory.c_str());
  return 0;
}
