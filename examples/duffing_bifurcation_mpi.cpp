// SPDX-License-Identifier: MIT
// The Duffing bifurcation diagram of duffing_bifurcation, distributed over MPI ranks with
// nldyn::integrate_ensemble_mpi: the same members (duffing_bifurcation_sweep.hpp), each a
// stroboscopic Poincare section of the forced oscillator near Ueda's regime, and the same CSV
// files, bit for bit, whatever the number of ranks and threads.
//
// Each rank integrates the members rank 0 hands it and keeps of each only its FinalOutcome and
// a record of kSamples Poincare points (a trivially copyable std::array, sent to rank 0 and
// written to the optional results file), not the whole IntegrationResult.
//
// Usage: [mpirun -np R] duffing_bifurcation_mpi [output-directory] [amplitudes]
//        [threads-per-rank] [results-file]          (defaults: ".", 41, 0 = cores / ranks, none)
// With a results file the sweep is restartable: run the same command again after the job died
// and only the members the file lacks are computed. Writes duffing_bifurcation_mpi.csv and
// duffing_bifurcation_mpi_period.csv (the columns of duffing_bifurcation's files) on rank 0.

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <nldyn/integrators/integrate.hpp>
#include <nldyn/mpi.hpp>

#include "duffing_bifurcation_sweep.hpp"
#include "ensemble_progress.hpp"
#include "mpi_sweep_report.hpp"

namespace {

using namespace duffing_sweep;

// What a member keeps: its Poincare samples (y, y'), kSamples at most.
struct PoincareSamples {
  std::array<std::array<double, 2>, kSamples> points{};
  std::int64_t count = 0;
};

PoincareSamples poincare(const nldyn::IntegrationResult<State>& r) {
  PoincareSamples s;
  s.count = static_cast<std::int64_t>(r.trajectory.size());
  for (std::size_t j = 0; j < r.trajectory.size() && j < s.points.size(); ++j) {
    s.points[j] = {r.trajectory.states[j](0), r.trajectory.states[j](1)};
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const nldyn::MpiEnvironment mpi(argc, argv);
  const std::string directory = argc > 1 ? argv[1] : ".";
  const std::int64_t members = argc > 2 ? std::atoll(argv[2]) : 41;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 0;
  if (members < 2 || threads < 0) {
    if (mpi.root()) {
      std::fprintf(stderr, "duffing_bifurcation_mpi: at least 2 amplitudes, threads >= 0\n");
    }
    return 2;
  }
  nldyn::MpiEnsembleOptions sweep;
  sweep.local.threads = threads;
  if (mpi.root()) sweep.local.progress = ensemble_example::progress_bar("duffing_bifurcation_mpi");
  sweep.local.progress_interval = 0.5;
  if (argc > 4) {
    sweep.results_file = argv[4];
    sweep.resume = true;
    sweep.sweep_id = 0xD0FF1;  // this example's sweep: other sweeps' files are rejected
  }
  const Members build(members);
  const nldyn::IntegrateOptions<> options = duffing_sweep::options();
  const double cpu_start = mpi_example::process_cpu_seconds();
  const ensemble_example::Stopwatch clock;
  const auto result =
      nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, members, build, 0.0,
                                    options.t_eval.back(), options, poincare, sweep);
  const double wall = clock.seconds();
  const double cpu = mpi_example::total_cpu_seconds(cpu_start);
  if (!result.root()) return 0;

  const auto& at = [&](std::int64_t i) -> const auto& {
    return result.members[static_cast<std::size_t>(i)];
  };
  const Summary summary = write(
      directory, "duffing_bifurcation_mpi", members,
      [&](std::int64_t i) {
        const auto& m = at(i);
        return m.fate == nldyn::MemberFate::computed
                   ? std::string(nldyn::to_string(m.outcome.status))
               : m.fate == nldyn::MemberFate::threw ? "threw: " + m.error
                                                    : std::string("not run");
      },
      [&](std::int64_t i) {
        const PoincareSamples& s = at(i).record;
        std::vector<State> points;
        for (std::int64_t j = 0; j < s.count; ++j) {
          points.emplace_back(s.points[static_cast<std::size_t>(j)][0],
                              s.points[static_cast<std::size_t>(j)][1]);
        }
        return points;
      });
  print_summary("duffing_bifurcation_mpi", members, summary,
                mpi_example::where(result.ranks, result.threads, result.members_per_rank, cpu,
                                   result.computed) +
                    (result.restored > 0 ? " (" + std::to_string(result.restored) +
                                               " members restored from the results file)"
                                         : ""),
                wall, directory);
  return summary.failed == 0 ? 0 : 1;
}
