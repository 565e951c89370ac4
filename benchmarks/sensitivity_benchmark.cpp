// SPDX-License-Identifier: MIT
// Forward sensitivities against CVODES. Problems over t in [0, 10] with a constant input:
//   Pendulum (a = 1, b = 0.2, c = 1), x0 = (2.0, 0), u = 0.3;
//   CartPole (default parameters), x0 = (2.5, 0, 0, 0), u = 1.0;
// and every state and input direction: the n x (n + 1) matrix S = [dx/dx0 | dx/du] at t = 10.
//
// nldyn: integrate_sensitivities with DormandPrince54, DormandPrince853, Verner76, Rodas4 and
// RadauIIA5, the sensitivities' error in the step's error test off and on, rtol = atol = 1e-6,
// 1e-8, 1e-10.
//
// CVODES (SUNDIALS 6): Adams with the fixed-point nonlinear solver (no Anderson
// acceleration), and BDF with Newton, the dense linear solver and the model's Jacobian; the
// sensitivity right-hand side supplied (all directions in one call: J s_i + df/dp_i with the
// input u as the parameter, s_i(0) = e_i for the initial-state directions), CV_STAGGERED and
// CV_SIMULTANEOUS, errconS on and off, sensitivity tolerances by CVodeSensEEtolerances (equal
// to the state's, pbar = 1), fused vector operations on. CVODES's memory is created once per case
// and re-initialised for every solve (CVodeReInit, CVodeSensReInit); t = 10 is reached in CV_NORMAL
// mode and S read by CVodeGetSens (CVODES's interpolant).
//
// Counters: steps, rejected steps (error-test failures), F and Jacobian evaluations of the
// model (for CVODES the sensitivity right-hand side's calls each evaluate the Jacobian), and
// sens_error = max_ij |S_ij - R_ij| / max(|R_ij|, 1) (state_error alike for x) against a
// reference R by nldyn::Verner98 at rtol 1e-13, atol 1e-14 with the sensitivities in the error
// test. The Reference/* cases cross-check it against CVODES (Adams, errconS) at 1e-12 and
// against nldyn::DormandPrince853 at 1e-13.
//
// CVODES runs at 1e-11 and 1e-12 as well, to have cases as accurate as the tighter nldyn ones.
//
// After the runs the program prints a summary (CPU times, the median over repetitions): for
// every nldyn case, the fastest CVODES case of the same problem whose sens_error is at most
// the nldyn case's, and the ratio of their times (target: at most 0.5); and for every
// tolerance the fastest Adams and BDF settings, with the fastest nldyn case at least as
// accurate as the faster of them. The program fails when the reference and CVODES at 1e-12
// differ by more than 1e-9.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <Eigen/Core>

#include <nldyn/discrete/forward_sensitivities.hpp>
#include <nldyn/integrators/steppers/explicit_runge_kutta.hpp>
#include <nldyn/models/cart_pole.hpp>
#include <nldyn/models/pendulum.hpp>

#include "benchmark_support.hpp"

#if NLDYN_BENCH_HAVE_CVODES
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#endif

namespace {
constexpr double kT1 = 10.0;
constexpr std::array<double, 3> kTolerances{1e-6, 1e-8, 1e-10};
// CVODES also at tighter tolerances, to find a case as accurate as the tighter nldyn ones.
constexpr std::array<double, 5> kCvodesTolerances{1e-6, 1e-8, 1e-10, 1e-11, 1e-12};
// The reference must agree with CVODES at 1e-12 to this (sens_error's measure).
constexpr double kReferenceAgreement = 1e-9;
bool reference_disagrees = false;

struct PendulumProblem {
  using Model = nldyn::Pendulum<>;
  static constexpr const char* name = "Pendulum";
  static Model model() { return Model(nldyn::PendulumParameters<double>{1.0, 0.2, 1.0}); }
  static Model::State x0() { return Model::State(2.0, 0.0); }
  static Model::Input u() { return Model::Input(0.3); }
};

struct CartPoleProblem {
  using Model = nldyn::CartPole<>;
  static constexpr const char* name = "CartPole";
  static Model model() { return Model(); }
  static Model::State x0() { return Model::State(2.5, 0.0, 0.0, 0.0); }
  static Model::Input u() { return Model::Input(1.0); }
};

template <class Model>
using SensitivityMatrix =
    Eigen::Matrix<double, Model::state_dim, Model::state_dim + Model::input_dim>;

template <class Model>
SensitivityMatrix<Model> join(const typename Model::StateJacobian& S_x,
                              const typename Model::InputJacobian& S_u) {
  SensitivityMatrix<Model> S;
  S << S_x, S_u;
  return S;
}

/// max_ij |a_ij - b_ij| / max(|b_ij|, 1): relative for entries above 1, absolute below.
template <class A, class B>
double relative_error(const A& a, const B& b) {
  return ((a - b).array().abs() / b.array().abs().max(1.0)).maxCoeff();
}

nldyn::IntegrateOptions<double> tolerances(double rtol, double atol) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = rtol;
  options.atol = atol;
  return options;
}

template <class Problem>
struct Solution {
  typename Problem::Model::State x;
  SensitivityMatrix<typename Problem::Model> S;
};

template <class Problem, class Method>
Solution<Problem> nldyn_solution(double rtol, double atol, bool error_control) {
  nldyn::SensitivityOptions sensitivity_options;
  sensitivity_options.error_control = error_control;
  const auto run =
      nldyn::integrate_sensitivities(Method{}, Problem::model(), Problem::u(), Problem::x0(), 0.0,
                                     kT1, tolerances(rtol, atol), sensitivity_options);
  return {run.x, join<typename Problem::Model>(run.sensitivities.S_x, run.sensitivities.S_u)};
}

/// The reference: Verner98 at rtol 1e-13, atol 1e-14, sensitivities in the error test.
template <class Problem>
const Solution<Problem>& reference() {
  static const Solution<Problem> solution =
      nldyn_solution<Problem, nldyn::Verner98>(1e-13, 1e-14, true);
  return solution;
}

template <class Problem>
void set_accuracy_counters(benchmark::State& state, const Solution<Problem>& solution) {
  state.counters["sens_error"] = relative_error(solution.S, reference<Problem>().S);
  state.counters["state_error"] = relative_error(solution.x, reference<Problem>().x);
}

// ---- nldyn ---------------------------------------------------------------------------------

template <class Problem, class Method>
void BM_nldyn(benchmark::State& state, double tolerance, bool error_control) {
  using Model = typename Problem::Model;
  // Through opaque, as in the other benchmarks: the parameters are read at run time.
  const Model model = nldyn::bench::opaque(Problem::model());
  const typename Model::State x0 = nldyn::bench::opaque(Problem::x0());
  const typename Model::Input u = nldyn::bench::opaque(Problem::u());
  const auto options = tolerances(tolerance, tolerance);
  nldyn::SensitivityOptions sensitivity_options;
  sensitivity_options.error_control = error_control;
  nldyn::SensitivityResult<Model, false> run;
  for (auto _ : state) {
    run = nldyn::integrate_sensitivities(Method{}, model, u, x0, 0.0, kT1, options,
                                         sensitivity_options);
    benchmark::DoNotOptimize(run.sensitivities.S_x.data());
    benchmark::DoNotOptimize(run.sensitivities.S_u.data());
  }
  if (!run.ok()) {
    state.SkipWithError("nldyn run failed");
    return;
  }
  const auto& s = run.statistics;
  state.counters["steps"] = static_cast<double>(s.accepted_steps + s.rejected_steps);
  state.counters["rejected_steps"] = static_cast<double>(s.rejected_steps);
  state.counters["rhs_evaluations"] = static_cast<double>(s.rhs_evaluations);
  state.counters["jacobian_evaluations"] = static_cast<double>(s.jacobian_evaluations);
  set_accuracy_counters<Problem>(
      state, Solution<Problem>{run.x, join<Model>(run.sensitivities.S_x, run.sensitivities.S_u)});
}

// ---- CVODES --------------------------------------------------------------------------------

#if NLDYN_BENCH_HAVE_CVODES
struct CvodesSettings {
  bool bdf = false;           ///< BDF + Newton + dense; else Adams + fixed point
  bool simultaneous = false;  ///< CV_SIMULTANEOUS; else CV_STAGGERED
  bool error_control = true;  ///< errconS
  double tolerance = 1e-6;    ///< rtol = atol for the state (and, by EE, the sensitivities)
};

struct CvodesCounts {
  long steps = 0, error_test_failures = 0, rhs = 0, sensitivity_rhs = 0, jacobians = 0,
       nonlinear_iterations = 0;
};

template <class Model>
struct CvodesUserData {
  Model model;
  typename Model::Input u;
};

template <class Model>
int cvodes_rhs(realtype /*t*/, N_Vector y, N_Vector ydot, void* user_data) {
  const auto& data = *static_cast<const CvodesUserData<Model>*>(user_data);
  const Eigen::Map<const typename Model::State> x(N_VGetArrayPointer(y));
  Eigen::Map<typename Model::State>(N_VGetArrayPointer(ydot)) = data.model.f(x, data.u);
  return 0;
}

/// All directions at once: s_i' = J s_i, plus df/du for the input direction(s).
template <class Model>
int cvodes_sensitivity_rhs(int directions, realtype /*t*/, N_Vector y, N_Vector /*ydot*/,
                           N_Vector* yS, N_Vector* ySdot, void* user_data, N_Vector /*tmp1*/,
                           N_Vector /*tmp2*/) {
  constexpr int n = Model::state_dim;
  const auto& data = *static_cast<const CvodesUserData<Model>*>(user_data);
  const Eigen::Map<const typename Model::State> x(N_VGetArrayPointer(y));
  const auto e = data.model.f_and_jacobians(x, data.u);
  for (int i = 0; i < directions; ++i) {
    const Eigen::Map<const typename Model::State> s(N_VGetArrayPointer(yS[i]));
    Eigen::Map<typename Model::State> ds(N_VGetArrayPointer(ySdot[i]));
    ds.noalias() = e.jacobian_x * s;
    if (i >= n) ds += e.jacobian_u.col(i - n);
  }
  return 0;
}

template <class Model>
int cvodes_jacobian(realtype /*t*/, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user_data,
                    N_Vector /*tmp1*/, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
  constexpr int n = Model::state_dim;
  const auto& data = *static_cast<const CvodesUserData<Model>*>(user_data);
  const Eigen::Map<const typename Model::State> x(N_VGetArrayPointer(y));
  // SUNDenseMatrix stores by columns, as Eigen does by default.
  Eigen::Map<Eigen::Matrix<double, n, n>>(SUNDenseMatrix_Data(J)) =
      data.model.jacobian_x(x, data.u);
  return 0;
}

/// One CVODES problem with its sensitivities, created once and re-initialised per solve.
template <class Problem>
class CvodesSolver {
  using Model = typename Problem::Model;
  static constexpr int n = Model::state_dim;
  static constexpr int directions = Model::state_dim + Model::input_dim;

 public:
  explicit CvodesSolver(const CvodesSettings& settings)
      : settings_(settings), data_{Problem::model(), Problem::u()} {
    SUNContext_Create(nullptr, &context_);
    y_ = N_VNew_Serial(n, context_);
    // Fused vector operations (inherited by the clones): ~10% faster on these problems.
    N_VEnableFusedOps_Serial(y_, SUNTRUE);
    yS_ = N_VCloneVectorArray(directions, y_);
    set_initial_values();
    memory_ = CVodeCreate(settings.bdf ? CV_BDF : CV_ADAMS, context_);
    ok_ = CVodeInit(memory_, cvodes_rhs<Model>, 0.0, y_) == CV_SUCCESS;
    ok_ = ok_ && CVodeSetUserData(memory_, &data_) == CV_SUCCESS;
    ok_ = ok_ && CVodeSStolerances(memory_, settings.tolerance, settings.tolerance) == CV_SUCCESS;
    ok_ = ok_ && CVodeSetMaxNumSteps(memory_, 1000000) == CV_SUCCESS;
    if (settings.bdf) {
      matrix_ = SUNDenseMatrix(n, n, context_);
      linear_solver_ = SUNLinSol_Dense(y_, matrix_, context_);
      ok_ = ok_ && CVodeSetLinearSolver(memory_, linear_solver_, matrix_) == CV_SUCCESS;
      ok_ = ok_ && CVodeSetJacFn(memory_, cvodes_jacobian<Model>) == CV_SUCCESS;
    } else {
      nonlinear_solver_ = SUNNonlinSol_FixedPoint(y_, 0, context_);
      ok_ = ok_ && CVodeSetNonlinearSolver(memory_, nonlinear_solver_) == CV_SUCCESS;
    }
    const int ism = settings.simultaneous ? CV_SIMULTANEOUS : CV_STAGGERED;
    ok_ = ok_ &&
          CVodeSensInit(memory_, directions, ism, cvodes_sensitivity_rhs<Model>, yS_) == CV_SUCCESS;
    ok_ = ok_ && CVodeSensEEtolerances(memory_) == CV_SUCCESS;
    ok_ = ok_ &&
          CVodeSetSensErrCon(memory_, settings.error_control ? SUNTRUE : SUNFALSE) == CV_SUCCESS;
    if (!settings.bdf) {
      // The fixed-point iteration for the sensitivities too (the default would be Newton's,
      // which needs a linear solver): on the combined system when simultaneous.
      const int count = settings.simultaneous ? directions + 1 : directions;
      sensitivity_nonlinear_solver_ = SUNNonlinSol_FixedPointSens(count, y_, 0, context_);
      ok_ = ok_ && (settings.simultaneous
                        ? CVodeSetNonlinearSolverSensSim(memory_, sensitivity_nonlinear_solver_)
                        : CVodeSetNonlinearSolverSensStg(memory_, sensitivity_nonlinear_solver_)) ==
                       CV_SUCCESS;
    }
  }
  CvodesSolver(const CvodesSolver&) = delete;
  CvodesSolver& operator=(const CvodesSolver&) = delete;
  ~CvodesSolver() {
    CVodeFree(&memory_);
    if (sensitivity_nonlinear_solver_ != nullptr) SUNNonlinSolFree(sensitivity_nonlinear_solver_);
    if (nonlinear_solver_ != nullptr) SUNNonlinSolFree(nonlinear_solver_);
    if (linear_solver_ != nullptr) SUNLinSolFree(linear_solver_);
    if (matrix_ != nullptr) SUNMatDestroy(matrix_);
    N_VDestroyVectorArray(yS_, directions);
    N_VDestroy(y_);
    SUNContext_Free(&context_);
  }

  bool ok() const { return ok_; }

  /// Solves from t = 0 to 10; false when CVODES fails.
  bool solve() {
    set_initial_values();
    const int ism = settings_.simultaneous ? CV_SIMULTANEOUS : CV_STAGGERED;
    if (CVodeReInit(memory_, 0.0, y_) != CV_SUCCESS) return false;
    if (CVodeSensReInit(memory_, ism, yS_) != CV_SUCCESS) return false;
    realtype t = 0.0;
    if (CVode(memory_, kT1, y_, &t, CV_NORMAL) < 0) return false;
    return CVodeGetSens(memory_, &t, yS_) == CV_SUCCESS;
  }

  Solution<Problem> solution() const {
    Solution<Problem> s;
    s.x = Eigen::Map<const typename Model::State>(N_VGetArrayPointer(y_));
    for (int i = 0; i < directions; ++i)
      s.S.col(i) = Eigen::Map<const typename Model::State>(N_VGetArrayPointer(yS_[i]));
    return s;
  }

  CvodesCounts counts() const {
    CvodesCounts c;
    long state_failures = 0, sensitivity_failures = 0, sensitivity_iterations = 0;
    CVodeGetNumSteps(memory_, &c.steps);
    CVodeGetNumErrTestFails(memory_, &state_failures);
    CVodeGetSensNumErrTestFails(memory_, &sensitivity_failures);
    c.error_test_failures = state_failures + sensitivity_failures;
    CVodeGetNumRhsEvals(memory_, &c.rhs);
    CVodeGetSensNumRhsEvals(memory_, &c.sensitivity_rhs);
    if (settings_.bdf) CVodeGetNumJacEvals(memory_, &c.jacobians);
    CVodeGetNumNonlinSolvIters(memory_, &c.nonlinear_iterations);
    if (!settings_.simultaneous &&
        CVodeGetSensNumNonlinSolvIters(memory_, &sensitivity_iterations) == CV_SUCCESS) {
      c.nonlinear_iterations += sensitivity_iterations;
    }
    return c;
  }

 private:
  void set_initial_values() {
    Eigen::Map<typename Model::State>(N_VGetArrayPointer(y_)) = Problem::x0();
    for (int i = 0; i < directions; ++i) {
      Eigen::Map<typename Model::State> s(N_VGetArrayPointer(yS_[i]));
      s.setZero();
      if (i < n) s(i) = 1.0;
    }
  }

  CvodesSettings settings_;
  CvodesUserData<Model> data_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector* yS_ = nullptr;
  void* memory_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  SUNNonlinearSolver nonlinear_solver_ = nullptr;
  SUNNonlinearSolver sensitivity_nonlinear_solver_ = nullptr;
  bool ok_ = false;
};

template <class Problem>
void BM_cvodes(benchmark::State& state, CvodesSettings settings) {
  CvodesSolver<Problem> solver(settings);
  if (!solver.ok()) {
    state.SkipWithError("CVODES set-up failed");
    return;
  }
  bool solved = true;
  for (auto _ : state) {
    solved = solver.solve() && solved;
    benchmark::ClobberMemory();
  }
  if (!solved) {
    state.SkipWithError("CVODES solve failed");
    return;
  }
  const CvodesCounts c = solver.counts();
  state.counters["steps"] = static_cast<double>(c.steps);
  state.counters["rejected_steps"] = static_cast<double>(c.error_test_failures);
  state.counters["rhs_evaluations"] = static_cast<double>(c.rhs);
  state.counters["sens_rhs_evaluations"] = static_cast<double>(c.sensitivity_rhs);
  // Every call of the model's Jacobian: one per sensitivity right-hand side, plus Newton's.
  state.counters["jacobian_evaluations"] = static_cast<double>(c.sensitivity_rhs + c.jacobians);
  state.counters["nonlinear_iterations"] = static_cast<double>(c.nonlinear_iterations);
  set_accuracy_counters<Problem>(state, solver.solution());
}
#endif

/// The reference against CVODES at 1e-12 (Adams, staggered, errconS) and DormandPrince853 at
/// 1e-13; the gaps must be ~1e-9 or less for sens_error to be meaningful down to there.
template <class Problem>
void BM_reference(benchmark::State& state) {
  Solution<Problem> dp853;
  for (auto _ : state) {
    dp853 = nldyn_solution<Problem, nldyn::DormandPrince853>(1e-13, 1e-14, true);
    benchmark::DoNotOptimize(dp853.S.data());
  }
  const auto& r = reference<Problem>();
  state.counters["dp853_sens_gap"] = relative_error(dp853.S, r.S);
  state.counters["dp853_state_gap"] = relative_error(dp853.x, r.x);
  state.counters["sens_max_abs"] = r.S.cwiseAbs().maxCoeff();
#if NLDYN_BENCH_HAVE_CVODES
  CvodesSettings settings;
  settings.tolerance = 1e-12;
  CvodesSolver<Problem> solver(settings);
  if (!solver.ok() || !solver.solve()) {
    state.SkipWithError("CVODES at 1e-12 failed");
    return;
  }
  const auto cvodes = solver.solution();
  state.counters["cvodes_sens_gap"] = relative_error(cvodes.S, r.S);
  if (!(relative_error(cvodes.S, r.S) <= kReferenceAgreement)) {
    reference_disagrees = true;
    state.SkipWithError("the reference and CVODES at 1e-12 disagree");
  }
  state.counters["cvodes_state_gap"] = relative_error(cvodes.x, r.x);
#endif
}

// ---- registration and summary --------------------------------------------------------------

struct CaseInfo {
  std::string problem;
  bool nldyn = false;
  std::string label;  ///< settings without the problem and tolerance
  double tolerance = 0.0;
};
std::map<std::string, CaseInfo>& cases() {
  static std::map<std::string, CaseInfo> registry;
  return registry;
}

std::string tolerance_name(double tolerance) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%.0e", tolerance);
  return buffer;
}

template <class Function, class... Args>
void add_case(const CaseInfo& info, Function function, Args... args) {
  const std::string name = info.problem + "/" + (info.nldyn ? "nldyn/" : "cvodes/") + info.label +
                           "/tol:" + tolerance_name(info.tolerance);
  cases()[name] = info;
  benchmark::RegisterBenchmark(name.c_str(), function, args...)->Unit(benchmark::kMicrosecond);
}

template <class Problem>
void register_problem() {
  const std::string problem = Problem::name;
  benchmark::RegisterBenchmark((problem + "/Reference").c_str(), BM_reference<Problem>)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);
  for (double tolerance : kTolerances) {
    for (bool error_control : {false, true}) {
      const std::string errcon = error_control ? "/errcon:on" : "/errcon:off";
      add_case({problem, true, "DP54" + errcon, tolerance},
               BM_nldyn<Problem, nldyn::DormandPrince54>, tolerance, error_control);
      add_case({problem, true, "DP853" + errcon, tolerance},
               BM_nldyn<Problem, nldyn::DormandPrince853>, tolerance, error_control);
      add_case({problem, true, "Verner76" + errcon, tolerance}, BM_nldyn<Problem, nldyn::Verner76>,
               tolerance, error_control);
      // The stiff methods' sensitivities (dual-number Rosenbrock step, Radau's
      // implicit-function theorem), beside CVODES's BDF/Newton.
      add_case({problem, true, "Rodas4" + errcon, tolerance}, BM_nldyn<Problem, nldyn::Rodas4>,
               tolerance, error_control);
      add_case({problem, true, "Radau5" + errcon, tolerance}, BM_nldyn<Problem, nldyn::RadauIIA5>,
               tolerance, error_control);
    }
  }
#if NLDYN_BENCH_HAVE_CVODES
  for (double tolerance : kCvodesTolerances) {
    for (bool bdf : {false, true}) {
      for (bool simultaneous : {false, true}) {
        for (bool error_control : {false, true}) {
          CvodesSettings settings;
          settings.bdf = bdf;
          settings.simultaneous = simultaneous;
          settings.error_control = error_control;
          settings.tolerance = tolerance;
          const std::string label = std::string(bdf ? "bdf_newton" : "adams_fp") +
                                    (simultaneous ? "/simultaneous" : "/staggered") +
                                    (error_control ? "/errconS:on" : "/errconS:off");
          add_case({problem, false, label, tolerance}, BM_cvodes<Problem>, settings);
        }
      }
    }
  }
#endif
}

/// Keeps every run's CPU time per iteration (us) and counters for the summary.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  struct Record {
    std::vector<double> times;
    benchmark::UserCounters counters;
  };
  std::map<std::string, Record> records;

  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& run : runs) {
      if (run.error_occurred || run.run_type != Run::RT_Iteration) continue;
      auto& record = records[run.run_name.str()];
      record.times.push_back(run.GetAdjustedCPUTime());
      record.counters = run.counters;
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t k = values.size() / 2;
  return values.size() % 2 == 1 ? values[k] : 0.5 * (values[k - 1] + values[k]);
}

void print_summary(const RecordingReporter& reporter) {
  struct Entry {
    std::string name;
    CaseInfo info;
    double us, error, steps;
  };
  std::vector<Entry> nldyn_entries, cvodes_entries;
  for (const auto& [name, record] : reporter.records) {
    const auto found = cases().find(name);
    if (found == cases().end() || record.times.empty()) continue;
    const auto& counters = record.counters;
    const auto counter = [&counters](const char* key) {
      const auto it = counters.find(key);
      return it == counters.end() ? NAN : it->second.value;
    };
    Entry entry{name, found->second, median(record.times), counter("sens_error"), counter("steps")};
    (entry.info.nldyn ? nldyn_entries : cvodes_entries).push_back(entry);
  }
  for (const auto& [name, record] : reporter.records) {
    if (name.find("/Reference") == std::string::npos) continue;
    std::printf("\n%s:", name.c_str());
    for (const auto& [key, counter] : record.counters)
      std::printf(" %s = %.3g", key.c_str(), counter.value);
    std::printf("\n");
  }
  if (nldyn_entries.empty()) return;
  std::printf(
      "\nnldyn against the fastest CVODES case of equal or better sensitivity accuracy "
      "(CPU time, us; target ratio <= 0.5)\n\n");
  std::printf(
      "| nldyn case | sens_error | steps | us | CVODES case | sens_error | steps | us | "
      "ratio | |\n|---|---|---|---|---|---|---|---|---|---|\n");
  int met = 0, compared = 0;
  for (const auto& a : nldyn_entries) {
    const Entry* best = nullptr;
    for (const auto& b : cvodes_entries) {
      if (b.info.problem != a.info.problem || !(b.error <= a.error)) continue;
      if (best == nullptr || b.us < best->us) best = &b;
    }
    if (best == nullptr) {
      std::printf("| %s | %.2e | %.0f | %.1f | none as accurate | | | | | |\n", a.name.c_str(),
                  a.error, a.steps, a.us);
      continue;
    }
    const double ratio = a.us / best->us;
    ++compared;
    met += ratio <= 0.5 ? 1 : 0;
    std::printf("| %s | %.2e | %.0f | %.1f | %s | %.2e | %.0f | %.1f | %.3f | %s |\n",
                a.name.c_str(), a.error, a.steps, a.us, best->name.c_str(), best->error,
                best->steps, best->us, ratio, ratio <= 0.5 ? "met" : "MISSED");
  }
  std::printf("\ntarget met in %d of %d compared nldyn cases\n", met, compared);
  if (cvodes_entries.empty()) return;
  // The fastest Adams and BDF settings per tolerance, and the fastest nldyn case at least as
  // accurate as the faster of the two.
  std::map<std::pair<std::string, double>, std::array<const Entry*, 2>> fastest;
  for (const auto& b : cvodes_entries) {
    auto& slot = fastest[{b.info.problem, b.info.tolerance}][b.info.label.rfind("bdf", 0) == 0];
    if (slot == nullptr || b.us < slot->us) slot = &b;
  }
  std::printf(
      "\nFastest CVODES settings per tolerance (us, sens_error), and the fastest nldyn case "
      "of equal or better sensitivity accuracy than the faster\n\n");
  std::printf(
      "| problem | tol | Adams fixed point | BDF Newton | faster | nldyn case | us | "
      "ratio | |\n|---|---|---|---|---|---|---|---|---|\n");
  met = compared = 0;
  for (const auto& [key, pair] : fastest) {
    std::string cells[2];
    for (std::size_t i = 0; i < 2; ++i) {
      if (pair[i] == nullptr) continue;
      char buffer[160];
      std::snprintf(buffer, sizeof buffer, "%s: %.1f, %.2e", pair[i]->info.label.c_str(),
                    pair[i]->us, pair[i]->error);
      cells[i] = buffer;
    }
    const Entry* faster = pair[0] == nullptr                                 ? pair[1]
                          : pair[1] == nullptr || pair[0]->us <= pair[1]->us ? pair[0]
                                                                             : pair[1];
    const Entry* best = nullptr;
    for (const auto& a : nldyn_entries) {
      if (a.info.problem != key.first || !(a.error <= faster->error)) continue;
      if (best == nullptr || a.us < best->us) best = &a;
    }
    std::string paired = "none as accurate", ratio_cells = " | |";
    if (best != nullptr) {
      const double ratio = best->us / faster->us;
      ++compared;
      met += ratio <= 0.5 ? 1 : 0;
      char buffer[200];
      std::snprintf(buffer, sizeof buffer, "%s (%.2e)", best->info.label.c_str(), best->error);
      paired = buffer;
      std::snprintf(buffer, sizeof buffer, "%.1f | %.3f | %s", best->us, ratio,
                    ratio <= 0.5 ? "met" : "MISSED");
      ratio_cells = std::string(" | ") + buffer;
    }
    std::printf("| %s | %s | %s | %s | %s | %s%s |\n", key.first.c_str(),
                tolerance_name(key.second).c_str(), cells[0].c_str(), cells[1].c_str(),
                faster == pair[0] ? "Adams" : "BDF", paired.c_str(), ratio_cells.c_str());
  }
  std::printf("\ntarget met against %d of %d fastest CVODES settings\n", met, compared);
}
}  // namespace

int main(int argc, char** argv) {
  register_problem<PendulumProblem>();
  register_problem<CartPoleProblem>();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  print_summary(reporter);
  benchmark::Shutdown();
  if (reference_disagrees) {
    std::fprintf(stderr, "the reference and CVODES at 1e-12 disagree by more than %g\n",
                 kReferenceAgreement);
    return 1;
  }
  return 0;
}
