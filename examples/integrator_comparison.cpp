// SPDX-License-Identifier: MIT
// How much work each nldyn integrator needs for a given accuracy, on a problem with a known
// exact solution: the frictionless pendulum x1' = x2, x2' = -sin(x1) (Khalil (A.4)) released
// from rest at theta0 = 2.5 rad, integrated over t in [0, 100] (about 14 swings).
//
//  1. Work-precision: every adaptive method over a tolerance sweep rtol = atol = 1e-3 ... 1e-13,
//     and fixed-step RK4 over a step-size sweep. Work is counted as right-hand-side
//     evaluations (result.statistics.rhs_evaluations); the error is the largest deviation from
//     the exact solution over all accepted steps (the global error, not the local estimate).
//  2. Long-run energy drift: RK4, semi-implicit (symplectic) Euler and Stormer-Verlet with the
//     same step dt = 0.1 over t in [0, 10^4]. The energy E = x2^2/2 + 1 - cos(x1) is conserved
//     exactly; RK4's error in it grows with time, the symplectic methods' stays bounded.
//
// The exact solution is sin(x1/2) = k sn(K(k) - t, k), k = sin(theta0/2), x2 = -2 k cn(K - t, k)
// (Khalil section A.1), with the Jacobi functions computed below by the arithmetic-geometric
// mean (Abramowitz & Stegun 16.4.3), independently of any integrator.
//
// Usage: integrator_comparison [output-directory]   (default: the current directory)
// Writes integrator_work_precision.csv and integrator_energy_drift.csv.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nldyn/nldyn.hpp>

namespace {

using Pendulum = nldyn::Pendulum<>;
using State = Pendulum::State;

constexpr double kTheta0 = 2.5;  // rad, released from rest
constexpr double kTEnd = 100.0;  // normalised time

// ---- the exact solution ------------------------------------------------------------------

struct JacobiElliptic {
  double sn, cn, dn;
};

// sn, cn, dn of argument u and modulus k (0 <= k < 1) by the descending arithmetic-geometric
// mean (Abramowitz & Stegun 16.4.3); accurate to a few ulps for |u| of a few periods.
JacobiElliptic jacobi_elliptic(double u, double k) {
  constexpr int kMaxTerms = 16;
  double a[kMaxTerms + 1];
  double c[kMaxTerms + 1];
  a[0] = 1.0;
  c[0] = k;
  double b = std::sqrt(1.0 - k * k);
  int n = 0;
  while (std::abs(c[n]) > 1e-17 && n < kMaxTerms) {
    a[n + 1] = (a[n] + b) / 2;
    c[n + 1] = (a[n] - b) / 2;
    b = std::sqrt(a[n] * b);
    ++n;
  }
  double phi = std::ldexp(a[n] * u, n);
  for (int i = n; i > 0; --i) phi = (phi + std::asin(c[i] / a[i] * std::sin(phi))) / 2;
  const double sn = std::sin(phi);
  return {sn, std::cos(phi), std::sqrt(1.0 - k * k * sn * sn)};
}

// The exact state at time t of x1'' = -sin(x1) released from rest at theta0 in (0, pi).
State exact_state(double t) {
  const double k = std::sin(kTheta0 / 2);
  const double quarter_period = std::comp_ellint_1(k);  // K(k)
  // sn and cn have period 4K: reducing the argument keeps the AGM's phase small.
  const double u = std::fmod(quarter_period - t, 4 * quarter_period);
  const JacobiElliptic e = jacobi_elliptic(u, k);
  return State(2 * std::asin(k * e.sn), -2 * k * e.cn);
}

double energy(const State& x) { return x(1) * x(1) / 2 + 1 - std::cos(x(0)); }

// ---- work-precision ----------------------------------------------------------------------

struct WorkPrecisionPoint {
  double tolerance_or_dt;
  std::int64_t rhs_evaluations;
  std::int64_t steps;
  double max_error;  // largest |x - x_exact| (max norm) over all accepted steps
};

// One integration of the pendulum over [0, kTEnd]; the error is measured at every accepted
// step against the exact solution.
template <class Method>
WorkPrecisionPoint run(const Method& method, const nldyn::IntegrateOptions<double>& options,
                       double parameter) {
  const auto system = nldyn::unforced(Pendulum{});
  double max_error = 0;
  const auto result = nldyn::integrate(
      method, system, State(kTheta0, 0.0), 0.0, kTEnd, options, [&](double t, const State& x) {
        const double error = (x - exact_state(t)).cwiseAbs().maxCoeff();
        max_error = std::max(max_error, error);
      });
  if (!result.ok()) {
    std::fprintf(stderr, "%s failed: %s at t = %g\n", Method::name, nldyn::to_string(result.status),
                 result.t);
    return {parameter, result.statistics.rhs_evaluations, 0, NAN};
  }
  return {parameter, result.statistics.rhs_evaluations, result.statistics.accepted_steps,
          max_error};
}

template <class Method>
std::vector<WorkPrecisionPoint> tolerance_sweep(const Method& method, double tightest) {
  std::vector<WorkPrecisionPoint> points;
  // Half decades from 1e-3 down to `tightest`.
  for (int i = 0; i <= 20; ++i) {
    const double tolerance = std::pow(10.0, -3.0 - 0.5 * i);
    if (tolerance < tightest * 0.999) break;
    nldyn::IntegrateOptions<double> options;
    options.rtol = tolerance;
    options.atol = tolerance;
    points.push_back(run(method, options, tolerance));
  }
  return points;
}

void write_points(std::ofstream& out, const char* method, const char* kind,
                  const std::vector<WorkPrecisionPoint>& points) {
  for (const auto& p : points) {
    // Quoted: method names may contain commas, e.g. "Dormand-Prince 8(5,3) (DOP853)".
    out << '"' << method << "\"," << kind << ',' << p.tolerance_or_dt << ',' << p.rhs_evaluations
        << ',' << p.steps << ',' << p.max_error << '\n';
  }
}

// The point of a sweep at tolerance `tolerance` (for the printed table).
const WorkPrecisionPoint* at_tolerance(const std::vector<WorkPrecisionPoint>& points,
                                       double tolerance) {
  for (const auto& p : points) {
    if (std::abs(p.tolerance_or_dt / tolerance - 1) < 1e-9) return &p;
  }
  return nullptr;
}

// ---- energy drift ------------------------------------------------------------------------

// Integrates to t_end with the fixed step dt and writes |E - E0| every `stride` steps.
template <class Method>
double energy_drift(std::ofstream& out, const Method& method, double dt, double t_end, int stride) {
  const auto system = nldyn::unforced(Pendulum{});
  const State x0(kTheta0, 0.0);
  const double e0 = energy(x0);
  nldyn::IntegrateOptions<double> options;
  options.dt = dt;
  std::int64_t step = 0;
  double worst = 0;
  const auto result =
      nldyn::integrate(method, system, x0, 0.0, t_end, options, [&](double t, const State& x) {
        const double drift = std::abs(energy(x) - e0);
        worst = std::max(worst, drift);
        if (step++ % stride == 0) out << '"' << Method::name << "\"," << t << ',' << drift << '\n';
      });
  if (!result.ok()) {
    std::fprintf(stderr, "%s failed: %s at t = %g\n", Method::name, nldyn::to_string(result.status),
                 result.t);
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string directory = argc > 1 ? argv[1] : ".";

  // 1. Work-precision. Bogacki-Shampine 3(2) is a low-order pair meant for loose tolerances:
  // below 1e-10 it needs millions of steps, so its sweep stops there.
  const auto bs3 = tolerance_sweep(nldyn::BogackiShampine32{}, 1e-10);
  const auto dp5 = tolerance_sweep(nldyn::DormandPrince54{}, 1e-13);
  const auto tsit5 = tolerance_sweep(nldyn::Tsitouras54{}, 1e-13);
  const auto dop853 = tolerance_sweep(nldyn::DormandPrince853{}, 1e-13);
  const auto verner76 = tolerance_sweep(nldyn::Verner76{}, 1e-13);
  const auto verner98 = tolerance_sweep(nldyn::Verner98{}, 1e-13);
  const auto rodas4 = tolerance_sweep(nldyn::Rodas4{}, 1e-13);
  std::vector<WorkPrecisionPoint> rk4;
  for (int n = 250; n <= 64000; n *= 2) {
    nldyn::IntegrateOptions<double> options;
    options.dt = kTEnd / n;
    rk4.push_back(run(nldyn::RungeKutta4{}, options, options.dt));
  }

  std::ofstream work(directory + "/integrator_work_precision.csv");
  work.precision(10);
  work << "method,kind,tolerance_or_dt,rhs_evaluations,steps,max_error\n";
  write_points(work, nldyn::BogackiShampine32::name, "adaptive", bs3);
  write_points(work, nldyn::DormandPrince54::name, "adaptive", dp5);
  write_points(work, nldyn::Tsitouras54::name, "adaptive", tsit5);
  write_points(work, nldyn::DormandPrince853::name, "adaptive", dop853);
  write_points(work, nldyn::Verner76::name, "adaptive", verner76);
  write_points(work, nldyn::Verner98::name, "adaptive", verner98);
  write_points(work, nldyn::Rodas4::name, "adaptive", rodas4);
  write_points(work, nldyn::RungeKutta4::name, "fixed", rk4);

  // 2. Energy drift with the same step for the three fixed-step methods.
  constexpr double kDriftStep = 0.1;
  constexpr double kDriftEnd = 1e4;
  constexpr int kStride = 20;  // 5000 samples per method
  std::ofstream drift(directory + "/integrator_energy_drift.csv");
  drift.precision(10);
  drift << "method,t,energy_error\n";
  const double rk4_drift =
      energy_drift(drift, nldyn::RungeKutta4{}, kDriftStep, kDriftEnd, kStride);
  const double euler_drift =
      energy_drift(drift, nldyn::SemiImplicitEuler{}, kDriftStep, kDriftEnd, kStride);
  const double verlet_drift =
      energy_drift(drift, nldyn::StormerVerlet{}, kDriftStep, kDriftEnd, kStride);

  std::printf(
      "Pendulum theta0 = %.1f rad, t in [0, %g]: right-hand-side evaluations and largest "
      "global error (max over accepted steps) at rtol = atol =\n",
      kTheta0, kTEnd);
  std::printf("  %-32s %12s %12s %12s %12s\n", "method", "1e-6 evals", "1e-6 error", "1e-10 evals",
              "1e-10 error");
  for (const auto& [name, points] : {std::make_pair(nldyn::BogackiShampine32::name, &bs3),
                                     std::make_pair(nldyn::DormandPrince54::name, &dp5),
                                     std::make_pair(nldyn::Tsitouras54::name, &tsit5),
                                     std::make_pair(nldyn::DormandPrince853::name, &dop853),
                                     std::make_pair(nldyn::Verner76::name, &verner76),
                                     std::make_pair(nldyn::Verner98::name, &verner98),
                                     std::make_pair(nldyn::Rodas4::name, &rodas4)}) {
    const auto* loose = at_tolerance(*points, 1e-6);
    const auto* tight = at_tolerance(*points, 1e-10);
    std::printf("  %-32s %12lld %12.2e %12lld %12.2e\n", name,
                static_cast<long long>(loose->rhs_evaluations), loose->max_error,
                static_cast<long long>(tight->rhs_evaluations), tight->max_error);
  }
  std::printf("  (Rodas4 also evaluates the analytic Jacobian once per step.)\n");
  std::printf(
      "Fixed-step RK4 from dt = %g (%lld evaluations, error %.2e) to dt = %g (%lld "
      "evaluations, error %.2e).\n",
      rk4.front().tolerance_or_dt, static_cast<long long>(rk4.front().rhs_evaluations),
      rk4.front().max_error, rk4.back().tolerance_or_dt,
      static_cast<long long>(rk4.back().rhs_evaluations), rk4.back().max_error);
  std::printf(
      "Energy drift with dt = %g over t in [0, %g]: largest |E - E0| RK4 %.2e, "
      "semi-implicit Euler %.2e, Stormer-Verlet %.2e (E0 = %.6f). Wrote "
      "%s/integrator_work_precision.csv and %s/integrator_energy_drift.csv.\n",
      kDriftStep, kDriftEnd, rk4_drift, euler_drift, verlet_drift, energy(State(kTheta0, 0.0)),
      directory.c_str(), directory.c_str());
  return 0;
}
