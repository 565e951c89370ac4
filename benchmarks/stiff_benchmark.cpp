// SPDX-License-Identifier: MIT
// Stiff: the overdamped hardening mass-spring m y'' + c y' + k (y + a^2 y^3) = 0 with m = 1,
// k = 1e4, c = 1e4, a = 1, y(0) = 1, y'(0) = 0, t in [0, 10] (eigenvalues near -1 and -1e4),
// rtol 1e-6, atol 1e-10, output at 40 log-spaced times in [1e-4, 10]. nldyn::Rodas4 against
// Boost.Odeint's rosenbrock4 (ublas, dense output) and CVODE (BDF, dense linear solver, user
// Jacobian). Each solve includes its set-up. Counters: steps, F and Jacobian evaluations, and
// the largest error over the outputs in y ("error_y"), in y' ("error_dy", made at the output
// time "error_dy_time") and in both (the max-norm over the components, "error"), against a
// reference by nldyn::RadauIIA5 at rtol 1e-13, atol 1e-15 (the model is nonlinear, a = 1: no closed
// form). The reference is cross-checked against DormandPrince853 at the same tolerances
// ("reference_gap_dop853", the largest difference over both components and all outputs) and, in the
// CVODE case, against CVODE at rtol 1e-12, atol 1e-14 ("reference_gap").
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include <nldyn/integrators/integrate.hpp>
#include <nldyn/integrators/steppers/radau_iia.hpp>
#include <nldyn/integrators/steppers/rosenbrock.hpp>
#include <nldyn/models/duffing.hpp>
#include <nldyn/systems/closed_system.hpp>

#if NLDYN_BENCH_HAVE_ODEINT
#include <boost/numeric/odeint/integrate/integrate_times.hpp>
#include <boost/numeric/odeint/stepper/generation.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_controller.hpp>
#include <boost/numeric/odeint/stepper/rosenbrock4_dense_output.hpp>
#endif

#if NLDYN_BENCH_HAVE_CVODE
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#endif

namespace {
constexpr double kMass = 1.0, kStiffness = 1e4, kDamping = 1e4, kNonlinearity = 1.0;
constexpr double kRtol = 1e-6, kAtol = 1e-10, kT1 = 10.0;
constexpr int kOutputs = 40;

const nldyn::Duffing<> kModel(nldyn::DuffingParameters<double>{kMass, kDamping, kStiffness,
                                                               kNonlinearity});
using State = nldyn::Duffing<>::State;
const State kX0(1.0, 0.0);

std::vector<double> output_times() {
  std::vector<double> times;
  for (int i = 0; i < kOutputs; ++i)
    times.push_back(std::pow(10.0, -4.0 + 5.0 * i / (kOutputs - 1)));
  times.back() = kT1;
  return times;
}
const std::vector<double> kTimes = output_times();

// (y, y') at each output time.
using Outputs = std::vector<std::array<double, 2>>;

template <class Method>
Outputs nldyn_outputs(double rtol, double atol) {
  nldyn::IntegrateOptions<double> options;
  options.rtol = rtol;
  options.atol = atol;
  options.t_eval = kTimes;
  const auto result = nldyn::integrate(Method{}, nldyn::unforced(kModel), kX0, 0.0, kT1, options);
  Outputs y;
  if (!result.ok()) return y;
  for (const auto& x : result.trajectory.states) y.push_back({x(0), x(1)});
  return y;
}
const Outputs kReference = nldyn_outputs<nldyn::RadauIIA5>(1e-13, 1e-15);

/// The largest |outputs - reference| over the output times in component `component`, or over
/// both components when `component` is -1; infinite if a solve did not reach every output.
double max_error(const Outputs& y, const Outputs& reference, int component = -1) {
  if (y.size() != reference.size() || reference.empty()) return INFINITY;
  double error = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    for (std::size_t j = 0; j < 2; ++j) {
      if (component < 0 || static_cast<std::size_t>(component) == j)
        error = std::max(error, std::abs(y[i][j] - reference[i][j]));
    }
  }
  return error;
}

/// The output time at which |y' - reference y'| is largest (where the y' error is made).
double time_of_largest_dy_error(const Outputs& y) {
  std::size_t worst = 0;
  for (std::size_t i = 0; i < y.size() && i < kReference.size(); ++i) {
    if (std::abs(y[i][1] - kReference[i][1]) > std::abs(y[worst][1] - kReference[worst][1]))
      worst = i;
  }
  return y.empty() ? NAN : kTimes[worst];
}

void report_errors(benchmark::State& state, const Outputs& y) {
  state.counters["error"] = max_error(y, kReference);
  state.counters["error_y"] = max_error(y, kReference, 0);
  state.counters["error_dy"] = max_error(y, kReference, 1);
  state.counters["error_dy_time"] = time_of_largest_dy_error(y);
}

// Plain right-hand side and Jacobian with nldyn::Duffing's arithmetic.
void rhs(const double* x, double* dx) {
  dx[0] = x[1];
  dx[1] = (-(kStiffness * x[0] + kStiffness * kNonlinearity * kNonlinearity * x[0] * x[0] * x[0]) -
           kDamping * x[1]) /
          kMass;
}
std::array<double, 4> jacobian(const double* x) {  // row-major
  return {0.0, 1.0, -kStiffness * (1.0 + 3.0 * kNonlinearity * kNonlinearity * x[0] * x[0]) / kMass,
          -kDamping / kMass};
}

void BM_Stiff_nldyn_rodas4(benchmark::State& state) {
  const auto system = nldyn::unforced(kModel);
  nldyn::IntegrateOptions<double> options;
  options.rtol = kRtol;
  options.atol = kAtol;
  options.t_eval = kTimes;
  nldyn::IntegrationResult<State> result;
  for (auto _ : state) {
    result = nldyn::integrate(nldyn::Rodas4{}, system, kX0, 0.0, kT1, options);
    benchmark::DoNotOptimize(result.x);
  }
  Outputs y;
  for (const auto& x : result.trajectory.states) y.push_back({x(0), x(1)});
  const auto& s = result.statistics;
  state.counters["steps"] = static_cast<double>(s.accepted_steps + s.rejected_steps);
  state.counters["rejected_steps"] = static_cast<double>(s.rejected_steps);
  state.counters["rhs_evaluations"] = static_cast<double>(s.rhs_evaluations);
  state.counters["jacobian_evaluations"] = static_cast<double>(s.jacobian_evaluations);
  report_errors(state, y);
  state.counters["reference_gap_dop853"] =
      max_error(nldyn_outputs<nldyn::DormandPrince853>(1e-13, 1e-15), kReference);
}
BENCHMARK(BM_Stiff_nldyn_rodas4)->Unit(benchmark::kMicrosecond);

#if NLDYN_BENCH_HAVE_ODEINT
namespace odeint = boost::numeric::odeint;
using UblasVector = boost::numeric::ublas::vector<double>;
using UblasMatrix = boost::numeric::ublas::matrix<double>;

struct OdeintRhs {
  std::int64_t* evaluations;
  void operator()(const UblasVector& x, UblasVector& dxdt, double) const {
    ++*evaluations;
    rhs(&x[0], &dxdt[0]);
  }
};
struct OdeintJacobian {
  std::int64_t* evaluations;
  void operator()(const UblasVector& x, UblasMatrix& J, double, UblasVector& dfdt) const {
    ++*evaluations;
    const auto j = jacobian(&x[0]);
    J(0, 0) = j[0];
    J(0, 1) = j[1];
    J(1, 0) = j[2];
    J(1, 1) = j[3];
    dfdt[0] = dfdt[1] = 0.0;
  }
};

void BM_Stiff_odeint_rosenbrock4(benchmark::State& state) {
  std::int64_t rhs_evaluations = 0, jacobian_evaluations = 0;
  std::size_t steps = 0;
  Outputs y;
  for (auto _ : state) {
    rhs_evaluations = jacobian_evaluations = 0;
    y.clear();
    UblasVector x(2);
    x[0] = kX0(0);
    x[1] = kX0(1);
    // integrate_times needs the start time among the times: t = 0 is recorded and dropped.
    std::vector<double> times{0.0};
    times.insert(times.end(), kTimes.begin(), kTimes.end());
    steps = odeint::integrate_times(
        odeint::make_dense_output(kAtol, kRtol, odeint::rosenbrock4<double>()),
        std::make_pair(OdeintRhs{&rhs_evaluations}, OdeintJacobian{&jacobian_evaluations}), x,
        times.begin(), times.end(), 1e-6, [&](const UblasVector& xs, double t) {
          if (t > 0.0) y.push_back({xs[0], xs[1]});
        });
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rhs_evaluations"] = static_cast<double>(rhs_evaluations);
  state.counters["jacobian_evaluations"] = static_cast<double>(jacobian_evaluations);
  report_errors(state, y);
}
BENCHMARK(BM_Stiff_odeint_rosenbrock4)->Unit(benchmark::kMicrosecond);
#endif

#if NLDYN_BENCH_HAVE_CVODE
struct CvodeCounts {
  long steps = 0, rhs = 0, jacobians = 0;
};

int cvode_rhs(realtype, N_Vector y, N_Vector ydot, void*) {
  rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}
int cvode_jacobian(realtype, N_Vector y, N_Vector, SUNMatrix J, void*, N_Vector, N_Vector,
                   N_Vector) {
  const auto j = jacobian(N_VGetArrayPointer(y));
  SM_ELEMENT_D(J, 0, 0) = j[0];
  SM_ELEMENT_D(J, 0, 1) = j[1];
  SM_ELEMENT_D(J, 1, 0) = j[2];
  SM_ELEMENT_D(J, 1, 1) = j[3];
  return 0;
}

/// One CVODE solve (BDF, dense direct solver, user Jacobian), set-up included.
Outputs cvode_solve(double rtol, double atol, CvodeCounts& counts) {
  SUNContext context = nullptr;
  SUNContext_Create(nullptr, &context);
  N_Vector y = N_VNew_Serial(2, context);
  NV_Ith_S(y, 0) = kX0(0);
  NV_Ith_S(y, 1) = kX0(1);
  void* memory = CVodeCreate(CV_BDF, context);
  CVodeInit(memory, cvode_rhs, 0.0, y);
  CVodeSStolerances(memory, rtol, atol);
  SUNMatrix matrix = SUNDenseMatrix(2, 2, context);
  SUNLinearSolver solver = SUNLinSol_Dense(y, matrix, context);
  CVodeSetLinearSolver(memory, solver, matrix);
  CVodeSetJacFn(memory, cvode_jacobian);
  CVodeSetMaxNumSteps(memory, 1000000);
  Outputs outputs;
  for (double t_out : kTimes) {
    realtype t = 0.0;
    if (CVode(memory, t_out, y, &t, CV_NORMAL) < 0) break;  // a short list: infinite error
    outputs.push_back({NV_Ith_S(y, 0), NV_Ith_S(y, 1)});
  }
  CVodeGetNumSteps(memory, &counts.steps);
  CVodeGetNumRhsEvals(memory, &counts.rhs);
  CVodeGetNumJacEvals(memory, &counts.jacobians);
  CVodeFree(&memory);
  SUNLinSolFree(solver);
  SUNMatDestroy(matrix);
  N_VDestroy(y);
  SUNContext_Free(&context);
  return outputs;
}

void BM_Stiff_cvode_bdf(benchmark::State& state) {
  CvodeCounts counts;
  Outputs y;
  for (auto _ : state) {
    y = cvode_solve(kRtol, kAtol, counts);
    benchmark::DoNotOptimize(y.data());
  }
  CvodeCounts tight;
  state.counters["steps"] = static_cast<double>(counts.steps);
  state.counters["rhs_evaluations"] = static_cast<double>(counts.rhs);
  state.counters["jacobian_evaluations"] = static_cast<double>(counts.jacobians);
  report_errors(state, y);
  state.counters["reference_gap"] = max_error(cvode_solve(1e-12, 1e-14, tight), kReference);
}
BENCHMARK(BM_Stiff_cvode_bdf)->Unit(benchmark::kMicrosecond);
#endif

}  // namespace

BENCHMARK_MAIN();
