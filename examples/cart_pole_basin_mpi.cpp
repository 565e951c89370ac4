// SPDX-License-Identifier: MIT
// The cart-pole LQR basin of attraction of cart_pole_basin, distributed over MPI ranks with
// nldyn::integrate_ensemble_mpi, with the force limited to |F| <= 10 N and without limit: two
// n x n grids of initial (theta0, omega0), cart at rest, in one sweep of 2 n^2 members. The
// members are cart_pole_basin's (cart_pole_basin_sweep.hpp): the limited grid's CSV file is
// cart_pole_basin's bit for bit, whatever the number of ranks and threads.
//
// Members near the basin's boundary take many more steps than those that fall at once, so
// ranks take chunks of members from rank 0 as they finish (dynamic load balancing); only each
// member's FinalOutcome is kept (nldyn::no_record).
//
// Usage: [mpirun -np R] cart_pole_basin_mpi [output-directory] [grid-points-per-axis]
//        [threads-per-rank] [results-file]          (defaults: ".", 41, 0 = cores / ranks, none)
// With a results file the sweep is restartable (see duffing_bifurcation_mpi). Writes, on rank
// 0, cart_pole_basin_mpi.csv (limited force) and cart_pole_basin_mpi_unlimited.csv, in the
// columns of cart_pole_basin.csv.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nldyn/integrators/integrate.hpp>
#include <nldyn/mpi.hpp>

#include "cart_pole_basin_sweep.hpp"
#include "ensemble_progress.hpp"
#include "mpi_sweep_report.hpp"

int main(int argc, char** argv) {
  using namespace cart_pole_basin;
  const nldyn::MpiEnvironment mpi(argc, argv);
  const std::string directory = argc > 1 ? argv[1] : ".";
  const std::int64_t n = argc > 2 ? std::atoll(argv[2]) : 41;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 0;
  if (n < 3 || threads < 0) {
    if (mpi.root()) {
      std::fprintf(stderr, "cart_pole_basin_mpi: grid points per axis >= 3, threads >= 0\n");
    }
    return 2;
  }
  const CartPole model = cart_pole();
  const Design lqr = design(model);
  const Members build(model, lqr.K, n, {true, false});  // limited grid, then unlimited

  nldyn::MpiEnsembleOptions sweep;
  sweep.local.threads = threads;
  if (mpi.root()) sweep.local.progress = ensemble_example::progress_bar("cart_pole_basin_mpi");
  sweep.local.progress_interval = 0.5;
  if (argc > 4) {
    sweep.results_file = argv[4];
    sweep.resume = true;
    sweep.sweep_id = 0xCA27B01E;  // this example's sweep: other sweeps' files are rejected
  }
  const double cpu_start = mpi_example::process_cpu_seconds();
  const ensemble_example::Stopwatch clock;
  const auto result =
      nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, build.size(), build, 0.0, kHorizon,
                                    options(), nldyn::no_record, sweep, fallen());
  const double wall = clock.seconds();
  const double cpu = mpi_example::total_cpu_seconds(cpu_start);
  if (!result.root()) return 0;

  const auto end = [&](std::int64_t i) -> const auto& {
    return result.members[static_cast<std::size_t>(i)].outcome;
  };
  const auto status = [&](std::int64_t i) {
    const auto fate = result.members[static_cast<std::size_t>(i)].fate;
    return std::string(fate == nldyn::MemberFate::computed ? "computed"
                       : fate == nldyn::MemberFate::threw  ? "threw"
                                                           : "not run");
  };
  const Counts limited = write(directory + "/cart_pole_basin_mpi.csv", build, 0, n, end, status);
  const Counts unlimited =
      write(directory + "/cart_pole_basin_mpi_unlimited.csv", build, n * n, n, end, status);
  const double grid = static_cast<double>(n * n);
  std::printf(
      "Cart-pole LQR basin of attraction on a %lld x %lld grid, theta0 in [-%g, %g] rad, "
      "omega0 in [-%g, %g] rad/s, cart at rest: with |F| <= %g N %.1f%% of the initial states "
      "stabilised (|x_i| < %g at t = %g s) and %.1f%% fell below the horizontal; without the "
      "limit %.1f%% stabilised and %.1f%% fell. %lld Dormand-Prince 5(4) integrations (%.0f "
      "accepted steps each on average) %s in %.3f s: %.0f integrations/s. Wrote "
      "cart_pole_basin_mpi.csv and cart_pole_basin_mpi_unlimited.csv in %s.\n",
      static_cast<long long>(n), static_cast<long long>(n), kThetaMax, kThetaMax, kOmegaMax,
      kOmegaMax, kForceLimit, 100.0 * static_cast<double>(limited.stabilised) / grid, kSettled,
      kHorizon, 100.0 * static_cast<double>(limited.fell) / grid,
      100.0 * static_cast<double>(unlimited.stabilised) / grid,
      100.0 * static_cast<double>(unlimited.fell) / grid, static_cast<long long>(build.size()),
      static_cast<double>(limited.steps + unlimited.steps) / (2 * grid),
      mpi_example::where(result.ranks, result.threads, result.members_per_rank, cpu,
                         result.computed)
          .c_str(),
      wall, static_cast<double>(result.computed) / wall, directory.c_str());
  return result.complete() ? 0 : 1;
}
