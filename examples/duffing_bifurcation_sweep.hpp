// SPDX-License-Identifier: MIT
#pragma once

// The Duffing bifurcation sweep shared by duffing_bifurcation (threads) and
// duffing_bifurcation_mpi (MPI ranks): the model, member i's problem, the integration options,
// the period detection and the CSV files, so that both examples compute and write the same
// members. duffing_bifurcation.cpp explains the physics.

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nldyn/ensemble/ensemble_problem.hpp>
#include <nldyn/integrators/integrate_options.hpp>
#include <nldyn/integrators/integration_result.hpp>
#include <nldyn/models/duffing.hpp>
#include <nldyn/systems/closed_system.hpp>

namespace duffing_sweep {

using State = nldyn::Duffing<>::State;

constexpr double kPi = 3.14159265358979323846;
constexpr double kOmega = 1.0;             // rad/s
constexpr double kMinAmplitude = 0.02;     // N
constexpr double kMaxAmplitude = 15.0;     // N
constexpr int kTransient = 60;             // forcing periods before the first sample
constexpr int kSamples = 32;               // forcing periods sampled
constexpr int kMaxPeriod = 8;              // longest period detected
constexpr double kPeriodTolerance = 1e-5;  // samples this close (in y and y') repeat

// Khalil (A.5) with m = 1 kg, c = 0.2 N s/m, k = 0.01 N/m, k a^2 = 1 N/m^3: near Ueda's regime.
inline nldyn::DuffingParameters<> parameters() { return {1.0, 0.2, 1e-2, 10.0}; }

// Member i's forcing amplitude, i in [0, members): evenly spaced over [kMinAmplitude,
// kMaxAmplitude].
inline double amplitude(std::int64_t i, std::int64_t members) {
  return kMinAmplitude + (kMaxAmplitude - kMinAmplitude) * static_cast<double>(i) /
                             static_cast<double>(members - 1);
}

// build(i) of both ensembles: the oscillator forced at amplitude(i), from rest.
class Members {
 public:
  explicit Members(std::int64_t members) : model_(parameters()), members_(members) {}
  auto operator()(std::int64_t i) const {
    return nldyn::ensemble_problem(
        nldyn::with_signal(model_, nldyn::CosineSignal<>{amplitude(i, members_), kOmega}),
        State(0.0, 0.0));
  }

 private:
  nldyn::Duffing<> model_;
  std::int64_t members_;
};

// Dormand-Prince tolerances and one t_eval sample per forcing period after the transient.
inline nldyn::IntegrateOptions<> options() {
  const double period = 2 * kPi / kOmega;
  nldyn::IntegrateOptions<> o;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  for (int j = 0; j < kSamples; ++j) o.t_eval.push_back((kTransient + j) * period);
  return o;
}

// The smallest p <= kMaxPeriod with sample j + p equal to sample j for all j, else 0.
inline int detect_period(const std::vector<State>& samples) {
  for (int p = 1; p <= kMaxPeriod; ++p) {
    bool repeats = true;
    for (std::size_t j = 0; j + static_cast<std::size_t>(p) < samples.size() && repeats; ++j) {
      repeats = (samples[j] - samples[j + static_cast<std::size_t>(p)]).cwiseAbs().maxCoeff() <
                kPeriodTolerance;
    }
    if (repeats) return p;
  }
  return 0;
}

struct Summary {
  double period1_end = -1;  // the largest amplitude up to which every member is period-1
  std::int64_t chaotic = 0;
  std::int64_t failed = 0;
};

// Writes <stem>.csv (amplitude, sample, y, v) and <stem>_period.csv (amplitude, detected
// period, status, the model's parameters) in `directory`. status(i) is member i's status text
// ("success" when it succeeded), samples(i) its Poincare samples.
template <class Status, class Samples>
Summary write(const std::string& directory, const std::string& stem, std::int64_t members,
              const Status& status, const Samples& samples) {
  const nldyn::DuffingParameters<> p = parameters();
  std::ofstream csv(directory + "/" + stem + ".csv");
  csv.precision(12);
  csv << "amplitude,sample,y,v\n";
  std::ofstream periods(directory + "/" + stem + "_period.csv");
  periods.precision(12);
  periods << "amplitude,period,status,mass,damping,stiffness,nonlinearity,frequency\n";
  Summary summary;
  bool period1_so_far = true;
  for (std::int64_t i = 0; i < members; ++i) {
    const std::string s = status(i);
    const bool ok = s == "success";
    const std::vector<State> points = samples(i);
    const int period = ok ? detect_period(points) : 0;
    summary.failed += !ok;
    summary.chaotic += ok && period == 0;
    period1_so_far = period1_so_far && period == 1;
    if (period1_so_far) summary.period1_end = amplitude(i, members);
    periods << amplitude(i, members) << ',' << period << ',' << s << ',' << p.mass << ','
            << p.damping << ',' << p.stiffness << ',' << p.nonlinearity << ',' << kOmega << '\n';
    for (std::size_t j = 0; j < points.size(); ++j) {
      csv << amplitude(i, members) << ',' << j << ',' << points[j](0) << ',' << points[j](1)
          << '\n';
    }
  }
  return summary;
}

// The examples' report: the sweep, what it found, and how fast (`where`: e.g. "on 2 threads").
inline void print_summary(const std::string& stem, std::int64_t members, const Summary& s,
                          const std::string& where, double wall, const std::string& directory) {
  const nldyn::DuffingParameters<> p = parameters();
  const double t1 = options().t_eval.back();
  std::printf(
      "Duffing oscillator y'' + %g y' + %g y + %g y^3 = A cos(%g t), A in [%g, %g] N "
      "on %lld amplitudes, from rest, %d transient periods then %d Poincare samples per "
      "amplitude: period-1 response up to A = %.3f N; %lld amplitudes with no period <= %d "
      "(chaotic or long-period); %lld failed. %lld Dormand-Prince 5(4) integrations over %.0f s "
      "%s in %.3f s: %.1f integrations/s. Wrote %s.csv and %s_period.csv in %s.\n",
      p.damping, p.stiffness, p.stiffness * p.nonlinearity * p.nonlinearity, kOmega, kMinAmplitude,
      kMaxAmplitude, static_cast<long long>(members), kTransient, kSamples, s.period1_end,
      static_cast<long long>(s.chaotic), kMaxPeriod, static_cast<long long>(s.failed),
      static_cast<long long>(members), t1, where.c_str(), wall, static_cast<double>(members) / wall,
      stem.c_str(), stem.c_str(), directory.c_str());
}

}  // namespace duffing_sweep
