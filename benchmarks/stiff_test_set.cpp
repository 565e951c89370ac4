// SPDX-License-Identifier: MIT
// Work-precision tables on four problems of the Bari "Test Set for IVP Solvers" (F. Mazzia,
// C. Magherini; HW II, section IV.10): HIRES (t to 321.8122), OREGO (t to 360), ROBER (t to
// 1e11) and VDPOL (eps = 1e-6, t to 2), each with the test set's reference solution at the end
// of its interval (tests/support/stiff_systems.hpp cites each value) and the test set's atol
// (1e-4 rtol for HIRES and ROBER, rtol for OREGO and VDPOL). For rtol = 10^(-4 - k/4), k = 0..24,
// every nldyn method for stiff problems (Rodas4, Rodas5P, Radau IIA 5, TR-BDF2, BDF, NDF, and
// Dormand-Prince 5(4) switching to the BDF) and CVODE (BDF, dense direct solver, the same analytic
// Jacobian) solve each problem in the same run; a row
// gives the mixed error significant correct digits (mescd, the test set's measure), the
// accepted and rejected steps, and the counts of F, Jacobian evaluations and LU
// factorisations (Radau: one real and one complex LU per count, as RADAU5 counts them; CVODE:
// its linear solver set-ups). The summary gives, per problem and for 6 and 8 correct digits, the
// cheapest run of each method that reaches them. Counts only, nothing is timed: the output is
// the same on every machine.
//
// The test set's two non-stiff problems, PLEI (Bari test set, t to 3) and AREN (HNW I, one
// period of the Arenstorf orbit; tests/support/nonstiff_test_set.hpp), get the same tables
// for the explicit pairs (Dormand-Prince 5(4), Tsitouras 5(4), Dormand-Prince 8(5,3), Verner
// 7(6) and 9(8)), three of the stiff methods, and CVODE's Adams method (orders 1-12, Newton
// with the dense solver and the analytic Jacobian) beside its BDF.
//
//   nldyn_stiff_test_set            full tables
//   nldyn_stiff_test_set --quick    rtol 1e-4 and 1e-6 only (the ctest smoke run)
//   nldyn_stiff_test_set --time     full tables, then wall time at 6 and 8 digits: for each
//                                   problem the fastest nldyn run reaching the digits against
//                                   CVODE's BDF run reaching them (minimum over repetitions)
//   --per-decade N                  N tolerances per decade instead of 4
//
// benchmarks/python/stiff_test_set_scipy.py gives SciPy's side on the same grid.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/steppers/bdf.hpp>
#include <nldyn/integrators/steppers/explicit_runge_kutta.hpp>
#include <nldyn/integrators/steppers/radau_iia.hpp>
#include <nldyn/integrators/steppers/rosenbrock.hpp>
#include <nldyn/integrators/steppers/stiffness_switching.hpp>
#include <nldyn/integrators/steppers/tr_bdf2.hpp>

#include "support/nonstiff_test_set.hpp"
#include "support/stiff_systems.hpp"

#if NLDYN_BENCH_HAVE_CVODE
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#endif

namespace {

struct Run {
  std::string method;
  double rtol = 0;
  double mescd = 0;
  bool ok = false;
  long steps = 0, rejected = 0, rhs = 0, jacobians = 0, lus = 0;
  std::function<Run()> repeat;  // the same run again, for timing
};

template <class Problem, class Method>
Run nldyn_run(const char* name, Method method, double rtol) {
  const Problem problem{};
  nldyn::IntegrateOptions<double> options;
  options.rtol = rtol;
  options.atol = rtol * Problem::atol_per_rtol;
  options.max_steps = 2'000'000;
  const auto result =
      nldyn::integrate(method, problem, Problem::initial(), 0.0, Problem::t_end, options);
  Run run;
  run.method = name;
  run.rtol = rtol;
  run.repeat = [name, method, rtol] { return nldyn_run<Problem>(name, method, rtol); };
  run.ok = result.ok();
  run.mescd = nldyn::test::mescd(result.x, Problem::reference(), options.rtol, options.atol);
  const auto& s = result.statistics;
  run.steps = static_cast<long>(s.accepted_steps);
  run.rejected = static_cast<long>(s.rejected_steps);
  run.rhs = static_cast<long>(s.rhs_evaluations);
  run.jacobians = static_cast<long>(s.jacobian_evaluations);
  run.lus = static_cast<long>(s.lu_factorizations);
  return run;
}

#if NLDYN_BENCH_HAVE_CVODE
template <class Problem>
int cvode_rhs(realtype t, N_Vector y, N_Vector ydot, void*) {
  using State = typename Problem::State;
  const Eigen::Map<const State> x(N_VGetArrayPointer(y));
  Eigen::Map<State>(N_VGetArrayPointer(ydot)) = Problem{}(t, State(x));
  return 0;
}

template <class Problem>
int cvode_jacobian(realtype t, N_Vector y, N_Vector, SUNMatrix jacobian, void*, N_Vector, N_Vector,
                   N_Vector) {
  using State = typename Problem::State;
  const Eigen::Map<const State> x(N_VGetArrayPointer(y));
  const auto j = Problem{}.jacobian(t, State(x));
  for (Eigen::Index r = 0; r < j.rows(); ++r) {
    for (Eigen::Index c = 0; c < j.cols(); ++c) SM_ELEMENT_D(jacobian, r, c) = j(r, c);
  }
  return 0;
}

/// CVODE's BDF (orders 1-5) or Adams (orders 1-12) method, dense LU, the analytic Jacobian, to
/// the end of the interval.
template <class Problem>
Run cvode_run(double rtol, int multistep_method = CV_BDF) {
  using State = typename Problem::State;
  constexpr int n = State::RowsAtCompileTime;
  SUNContext context = nullptr;
  SUNContext_Create(nullptr, &context);
  N_Vector y = N_VNew_Serial(n, context);
  Eigen::Map<State>(N_VGetArrayPointer(y)) = Problem::initial();
  void* memory = CVodeCreate(multistep_method, context);
  CVodeInit(memory, cvode_rhs<Problem>, 0.0, y);
  CVodeSStolerances(memory, rtol, rtol * Problem::atol_per_rtol);
  SUNMatrix matrix = SUNDenseMatrix(n, n, context);
  SUNLinearSolver solver = SUNLinSol_Dense(y, matrix, context);
  CVodeSetLinearSolver(memory, solver, matrix);
  CVodeSetJacFn(memory, cvode_jacobian<Problem>);
  CVodeSetMaxNumSteps(memory, 2'000'000);
  realtype t = 0.0;
  const int flag = CVode(memory, Problem::t_end, y, &t, CV_NORMAL);
  Run run;
  run.method = multistep_method == CV_BDF ? "CVODE BDF" : "CVODE Adams";
  run.rtol = rtol;
  run.repeat = [rtol, multistep_method] { return cvode_run<Problem>(rtol, multistep_method); };
  run.ok = flag >= 0;
  const State x = Eigen::Map<const State>(N_VGetArrayPointer(y));
  run.mescd = nldyn::test::mescd(x, Problem::reference(), rtol, rtol * Problem::atol_per_rtol);
  long steps = 0, rhs = 0, jacobians = 0, setups = 0, failures = 0;
  CVodeGetNumSteps(memory, &steps);
  CVodeGetNumRhsEvals(memory, &rhs);
  CVodeGetNumJacEvals(memory, &jacobians);
  CVodeGetNumLinSolvSetups(memory, &setups);
  CVodeGetNumErrTestFails(memory, &failures);
  run.steps = steps;
  run.rejected = failures;
  run.rhs = rhs;
  run.jacobians = jacobians;
  run.lus = setups;
  CVodeFree(&memory);
  SUNLinSolFree(solver);
  SUNMatDestroy(matrix);
  N_VDestroy(y);
  SUNContext_Free(&context);
  return run;
}
#endif

/// The cheapest run (fewest F) of `method` with at least `digits` correct digits; with `keep`,
/// only a run after which every tighter rtol of the grid reaches them too (the runs of a method
/// come in order of decreasing rtol). The end point's error can cancel by chance in one run,
/// which a fine grid finds; the kept measure does not reward that.
const Run* cheapest(const std::vector<Run>& runs, const std::string& method, double digits,
                    bool keep = false) {
  const Run* best = nullptr;
  bool kept = true;  // every tighter run of the method so far reaches the digits
  for (auto run = runs.rbegin(); run != runs.rend(); ++run) {
    if (run->method != method) continue;
    const bool reached = run->ok && run->mescd >= digits;
    kept = kept && reached;
    if (!reached || (keep && !kept)) continue;
    if (best == nullptr || run->rhs <= best->rhs) best = &*run;
  }
  return best;
}

/// F at exactly `digits`, from the least-squares line of log10(F) against mescd through the
/// method's runs within one digit of the level (at least 3, on both sides of it); 0 when there
/// are not. A line through the neighbours is not moved much by one run's lucky cancellation.
double fitted_rhs(const std::vector<Run>& runs, const std::string& method, double digits) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  bool below = false, above = false;
  for (const Run& run : runs) {
    if (run.method != method || !run.ok || std::abs(run.mescd - digits) > 1) continue;
    const double x = run.mescd;
    const double y = std::log10(static_cast<double>(run.rhs));
    n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y;
    below = below || x < digits;
    above = above || x > digits;
  }
  if (n < 3 || !below || !above) return 0;
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return std::pow(10.0, (sy - slope * sx) / n + slope * digits);
}

/// Wall time of one run: the minimum over at least 5 repetitions and 0.3 s (at most 200).
double seconds_per_run(const Run& run) {
  using Clock = std::chrono::steady_clock;
  double best = std::numeric_limits<double>::infinity();
  const auto begin = Clock::now();
  for (int k = 0; k < 200; ++k) {
    const auto start = Clock::now();
    const Run again = run.repeat();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - start).count());
    if (again.rhs != run.rhs) std::printf("(a repeated run differs from the first)\n");
    if (k >= 4 && std::chrono::duration<double>(Clock::now() - begin).count() > 0.3) break;
  }
  return best;
}

/// The fastest run reaching `digits` among the methods `in_family` accepts: each method's
/// cheapest run (fewest F) reaching them, timed.
template <class InFamily>
std::pair<const Run*, double> fastest(const std::vector<Run>& runs, double digits,
                                      InFamily in_family) {
  std::vector<std::string> methods;
  for (const Run& run : runs) {
    if (in_family(run.method) &&
        std::find(methods.begin(), methods.end(), run.method) == methods.end()) {
      methods.push_back(run.method);
    }
  }
  std::pair<const Run*, double> best{nullptr, std::numeric_limits<double>::infinity()};
  for (const auto& method : methods) {
    const Run* run = cheapest(runs, method, digits);
    if (run == nullptr) continue;
    const double seconds = seconds_per_run(*run);
    if (seconds < best.second) best = {run, seconds};
  }
  return best;
}

/// One row per digits level: the fastest nldyn run against CVODE's BDF at the same digits.
void time_table(const char* name, const std::vector<Run>& runs) {
  const auto is_cvode_bdf = [](const std::string& m) { return m == "CVODE BDF"; };
  const auto is_nldyn = [](const std::string& m) { return m.rfind("CVODE", 0) != 0; };
  for (double digits : {6.0, 8.0}) {
    const auto ours = fastest(runs, digits, is_nldyn);
    const auto peer = fastest(runs, digits, is_cvode_bdf);
    std::printf("| %s | %.0f |", name, digits);
    if (ours.first == nullptr) {
      std::printf(" not reached |");
    } else {
      std::printf(" %s (%.3g): %.1f us |", ours.first->method.c_str(), ours.first->rtol,
                  ours.second * 1e6);
    }
    if (peer.first == nullptr) {
      std::printf(" not reached | |\n");
    } else {
      std::printf(" %.3g: %.1f us |", peer.first->rtol, peer.second * 1e6);
      if (ours.first != nullptr) {
        std::printf(" %.3f |\n", ours.second / peer.second);
      } else {
        std::printf(" |\n");
      }
    }
  }
}

/// Every stiff method on every tolerance, and CVODE's BDF.
template <class Problem>
std::vector<Run> stiff_runs(const std::vector<double>& rtols) {
  std::vector<Run> runs;
  for (double rtol : rtols) {
    runs.push_back(nldyn_run<Problem>("Rodas4", nldyn::Rodas4{}, rtol));
    runs.push_back(nldyn_run<Problem>("Rodas5P", nldyn::Rodas5P{}, rtol));
    runs.push_back(nldyn_run<Problem>("Radau IIA 5", nldyn::RadauIIA5{}, rtol));
    runs.push_back(nldyn_run<Problem>("TR-BDF2", nldyn::TrBdf2{}, rtol));
    runs.push_back(nldyn_run<Problem>("BDF", nldyn::Bdf{}, rtol));
    runs.push_back(nldyn_run<Problem>("NDF", nldyn::Ndf{}, rtol));
    runs.push_back(nldyn_run<Problem>("DP54 -> BDF", nldyn::StiffnessSwitching<>{}, rtol));
#if NLDYN_BENCH_HAVE_CVODE
    runs.push_back(cvode_run<Problem>(rtol));
#endif
  }
  return runs;
}

/// The explicit pairs, the stiff methods of order 5, the BDF, and CVODE's Adams and BDF.
template <class Problem>
std::vector<Run> nonstiff_runs(const std::vector<double>& rtols) {
  std::vector<Run> runs;
  for (double rtol : rtols) {
    runs.push_back(nldyn_run<Problem>("DP54", nldyn::DormandPrince54{}, rtol));
    runs.push_back(nldyn_run<Problem>("Tsit5", nldyn::Tsitouras54{}, rtol));
    runs.push_back(nldyn_run<Problem>("DOP853", nldyn::DormandPrince853{}, rtol));
    runs.push_back(nldyn_run<Problem>("Verner 7(6)", nldyn::Verner76{}, rtol));
    runs.push_back(nldyn_run<Problem>("Verner 9(8)", nldyn::Verner98{}, rtol));
    runs.push_back(nldyn_run<Problem>("Rodas5P", nldyn::Rodas5P{}, rtol));
    runs.push_back(nldyn_run<Problem>("Radau IIA 5", nldyn::RadauIIA5{}, rtol));
    runs.push_back(nldyn_run<Problem>("BDF", nldyn::Bdf{}, rtol));
#if NLDYN_BENCH_HAVE_CVODE
    runs.push_back(cvode_run<Problem>(rtol, CV_ADAMS));
    runs.push_back(cvode_run<Problem>(rtol));
#endif
  }
  return runs;
}

/// The work-precision table of one problem and the cheapest run of each method reaching 6 and
/// 8 digits; `scipy_best` (the bar) is printed when given.
template <class Problem>
void problem_table(const char* name, const std::vector<Run>& runs,
                   const double* scipy_best = nullptr) {
  std::printf("\n## %s (atol = %g rtol)\n\n", name, Problem::atol_per_rtol);
  std::printf("| method | rtol | mescd | steps | rejected | F | J | LU |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Run& run : runs) {
    std::printf("| %s | %.3g | %s%.2f | %ld | %ld | %ld | %ld | %ld |\n", run.method.c_str(),
                run.rtol, run.ok ? "" : "FAILED ", run.mescd, run.steps, run.rejected, run.rhs,
                run.jacobians, run.lus);
  }
  std::printf(
      "\nCheapest run reaching 6 and 8 digits (F, J, LU at that run's rtol), the cheapest that\n"
      "keeps them (every tighter rtol reaches them too), and F at the digits from a line fitted\n"
      "through the runs within one digit:\n\n");
  std::printf(
      "| method | 6 digits: F / J / LU (rtol) | kept: F (rtol) | fitted F | 8 digits: F / J / LU "
      "(rtol) | kept: F (rtol) | fitted F |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  std::vector<std::string> methods;
  for (const Run& run : runs) {
    bool seen = false;
    for (const auto& m : methods) seen = seen || m == run.method;
    if (!seen) methods.push_back(run.method);
  }
  for (const auto& method : methods) {
    std::printf("| %s |", method.c_str());
    for (double digits : {6.0, 8.0}) {
      const Run* best = cheapest(runs, method, digits);
      if (best == nullptr) {
        std::printf(" not reached |");
      } else {
        std::printf(" %ld / %ld / %ld (%.3g) |", best->rhs, best->jacobians, best->lus, best->rtol);
      }
      const Run* kept = cheapest(runs, method, digits, true);
      if (kept == nullptr) {
        std::printf(" not kept |");
      } else {
        std::printf(" %ld (%.3g) |", kept->rhs, kept->rtol);
      }
      const double fitted = fitted_rhs(runs, method, digits);
      if (fitted > 0) {
        std::printf(" %.0f |", fitted);
      } else {
        std::printf(" - |");
      }
    }
    std::printf("\n");
  }
  if (scipy_best != nullptr) {
    std::printf("| SciPy's best (issue 23) | %.0f F | | | %.0f F | | |\n", scipy_best[0],
                scipy_best[1]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  bool timed = false;
  int per_decade = 4;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--time") == 0) {
      timed = true;
    } else if (std::strcmp(argv[i], "--per-decade") == 0 && i + 1 < argc) {
      per_decade = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: %s [--quick | --time] [--per-decade N]\n", argv[0]);
      return 2;
    }
  }
  std::vector<double> rtols;
  if (quick) {
    rtols = {1e-4, 1e-6};
  } else {
    for (int k = 0; k <= 6 * per_decade; ++k) {
      rtols.push_back(std::pow(10.0, -4.0 - static_cast<double>(k) / per_decade));
    }
  }
  std::printf("# Stiff test set: work against precision (counts%s)\n",
              timed ? ", then wall time" : ", nothing timed");
  // SciPy's best RHS evaluations at 6 / 8 digits, the targets of issue 23 (stiff problems).
  const double hires[2] = {1244, 3129}, orego[2] = {6035, 12205}, rober[2] = {1329, 3705},
               vdpol[2] = {2646, 4572};
  const auto hires_runs = stiff_runs<nldyn::test::Hires>(rtols);
  const auto orego_runs = stiff_runs<nldyn::test::Orego>(rtols);
  const auto rober_runs = stiff_runs<nldyn::test::RobertsonTestSet>(rtols);
  const auto vdpol_runs = stiff_runs<nldyn::test::VanDerPol>(rtols);
  const auto plei_runs = nonstiff_runs<nldyn::test::Pleiades>(rtols);
  const auto aren_runs = nonstiff_runs<nldyn::test::Arenstorf>(rtols);
  problem_table<nldyn::test::Hires>("HIRES", hires_runs, hires);
  problem_table<nldyn::test::Orego>("OREGO", orego_runs, orego);
  problem_table<nldyn::test::RobertsonTestSet>("ROBER", rober_runs, rober);
  problem_table<nldyn::test::VanDerPol>("VDPOL", vdpol_runs, vdpol);
  problem_table<nldyn::test::Pleiades>("PLEI", plei_runs);
  problem_table<nldyn::test::Arenstorf>("AREN", aren_runs);
#if NLDYN_BENCH_HAVE_CVODE
  if (timed) {
    std::printf("\n## Wall time at 6 and 8 digits (minimum over repetitions)\n\n");
    std::printf(
        "| problem | digits | fastest nldyn run (rtol): time | CVODE BDF (rtol): time | "
        "nldyn / CVODE |\n");
    std::printf("|---|---|---|---|---|\n");
    time_table("HIRES", hires_runs);
    time_table("OREGO", orego_runs);
    time_table("ROBER", rober_runs);
    time_table("VDPOL", vdpol_runs);
    time_table("PLEI", plei_runs);
    time_table("AREN", aren_runs);
  }
#else
  if (timed) std::printf("\n(--time compares with CVODE, which this build does not have)\n");
#endif
  return 0;
}
