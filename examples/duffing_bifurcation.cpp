// SPDX-License-Identifier: MIT
// A bifurcation diagram of the forced Duffing oscillator over the forcing amplitude A: one
// member of an nldyn thread ensemble (nldyn::integrate_ensemble) per amplitude, each a
// stroboscopic Poincare section.
//
// The model is Khalil (A.5), m y'' + c y' + k y + k a^2 y^3 = A cos(w t), with m = 1 kg,
// c = 0.2 N s/m, k a^2 = 1 N/m^3, w = 1 rad/s and a linear stiffness k = 0.01 N/m two orders of
// magnitude below the cubic one: close to Ueda's oscillator y'' + c y' + y^3 = A cos t (Y.
// Ueda, "Randomly transitional phenomena in the system governed by Duffing's equation", J.
// Stat. Phys. 20 (1979) 181-196). The small linear stiffness is kept because at small A the
// mean position relaxes at a rate of about (k + 3/2 k a^2 Y^2) / c, too slowly without it to
// settle within the transient. From rest the response is period-1 up to A of about 5 N (with
// jumps where the attractor reached from rest changes), then doubles its period, turns chaotic with
// period-3 windows, and is period-1 again at large A. check_output.py compares the period-1
// response at small A with the harmonic-balance amplitude Y, Y^2 ((k - m w^2 + 3/4 k a^2 Y^2)^2 +
// (c w)^2) = A^2.
//
// Every member starts at rest, is integrated by Dormand-Prince 5(4) past a transient of
// kTransient forcing periods, and samples (y, y') once per period T = 2 pi / w through
// t_eval, i.e. on the dense output. The period of the sampled sequence (1, 2, 3, ... or none
// up to kMaxPeriod: chaotic or long-period) is detected per member.
//
// The sweep (model, members, options, period detection, CSV files) is shared with
// duffing_bifurcation_mpi, which runs the same members over MPI ranks
// (duffing_bifurcation_sweep.hpp).
//
// Usage: duffing_bifurcation [output-directory] [amplitudes]   (defaults: ".", 41)
// Writes duffing_bifurcation.csv (amplitude, sample, y, v) and duffing_bifurcation_period.csv
// (amplitude, detected period, status, the model's parameters) and prints the period-1 range, the
// wall time and throughput.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nldyn/ensemble/integrate_ensemble.hpp>
#include <nldyn/integrators/integrate.hpp>

#include "duffing_bifurcation_sweep.hpp"
#include "ensemble_progress.hpp"

int main(int argc, char** argv) {
  using namespace duffing_sweep;
  const std::string directory = argc > 1 ? argv[1] : ".";
  const std::int64_t members = argc > 2 ? std::atoll(argv[2]) : 41;
  if (members < 2) {
    std::fprintf(stderr, "duffing_bifurcation: at least 2 amplitudes\n");
    return 2;
  }
  const Members build(members);
  const nldyn::IntegrateOptions<> options = duffing_sweep::options();  // shared, t_eval included
  const double t1 = options.t_eval.back();

  nldyn::EnsembleOptions ensemble;  // threads = 0: all hardware threads
  ensemble.progress = ensemble_example::progress_bar("duffing_bifurcation");
  ensemble.progress_interval = 0.5;
  const ensemble_example::Stopwatch clock;
  const auto results = nldyn::integrate_ensemble(nldyn::DormandPrince54{}, members, build, 0.0, t1,
                                                 options, ensemble);
  const double wall = clock.seconds();

  const auto& at = [&](std::int64_t i) -> const nldyn::IntegrationResult<State>& {
    return results[static_cast<std::size_t>(i)];
  };
  const Summary summary = write(
      directory, "duffing_bifurcation", members,
      [&](std::int64_t i) { return std::string(nldyn::to_string(at(i).status)); },
      [&](std::int64_t i) { return at(i).trajectory.states; });
  print_summary("duffing_bifurcation", members, summary,
                "on " + std::to_string(nldyn::resolve_thread_count(ensemble.threads)) + " threads",
                wall, directory);
  return summary.failed == 0 ? 0 : 1;
}
