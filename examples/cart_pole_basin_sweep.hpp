// SPDX-License-Identifier: MIT
#pragma once

// The cart-pole LQR basin sweep shared by cart_pole_basin (threads) and cart_pole_basin_mpi
// (MPI ranks): the grid of initial (theta0, omega0), member i's problem, the options, the
// terminal "fallen" event, the classification of a member's end and the CSV file, so that both
// examples compute and write the same members. cart_pole_basin.cpp explains the setup.

#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nldyn/ensemble/ensemble_problem.hpp>
#include <nldyn/ensemble/final_outcome.hpp>
#include <nldyn/integrators/integrate_options.hpp>
#include <nldyn/integrators/output/events.hpp>

#include "cart_pole_lqr_design.hpp"

namespace cart_pole_basin {

using namespace cart_pole_lqr;

constexpr double kThetaMax = 1.5;  // rad: the grid spans [-kThetaMax, kThetaMax]
constexpr double kOmegaMax = 6.0;  // rad/s
constexpr double kHorizon = 12.0;  // s
constexpr double kSettled = 1e-3;  // every |x_i| below this at the horizon: stabilised

// Grid coordinate k of n on [-max, max], exactly antisymmetric: value(n-1-k) == -value(k).
inline double grid_value(std::int64_t k, std::int64_t n, double max) {
  return max * static_cast<double>(2 * k - (n - 1)) / static_cast<double>(n - 1);
}

// The benchmark cart-pole (0.1 kg uniform rod of 1 m on a 1 kg cart, 0.5 m half-length).
inline CartPole cart_pole() {
  return CartPole(nldyn::CartPoleParameters<>::uniform_rod(0.1, 1.0, 0.5));
}

// build(i) of both ensembles: one n x n grid per force setting, in order. Member
// i = s n^2 + r n + c starts at (theta0, omega0) = (grid column c, grid row r), cart at rest,
// under the LQR with the force limit `saturate[s]`.
class Members {
 public:
  Members(const CartPole& model, const Gain& K, std::int64_t n, const std::vector<bool>& saturate)
      : n_(n) {
    for (const bool s : saturate) loops_.push_back(closed_loop(model, K, s));
  }
  std::int64_t size() const { return static_cast<std::int64_t>(loops_.size()) * n_ * n_; }
  State x0(std::int64_t i) const {
    const std::int64_t cell = i % (n_ * n_);
    return State(grid_value(cell % n_, n_, kThetaMax), grid_value(cell / n_, n_, kOmegaMax), 0.0,
                 0.0);
  }
  auto operator()(std::int64_t i) const {
    return nldyn::ensemble_problem(loops_[static_cast<std::size_t>(i / (n_ * n_))], x0(i));
  }

 private:
  using Loop =
      decltype(closed_loop(std::declval<const CartPole&>(), std::declval<const Gain&>(), true));
  std::int64_t n_;
  std::vector<Loop> loops_;
};

inline nldyn::IntegrateOptions<> options() {
  nldyn::IntegrateOptions<> o;
  o.rtol = 1e-8;
  o.atol = 1e-10;
  o.max_step = 0.05;  // resolve the onset and end of saturation
  o.max_steps = 100'000;
  return o;
}

// Stops a member when the pole falls below the horizontal (cos(theta) = 0).
inline auto fallen() {
  return nldyn::events(nldyn::terminal_event([](double, const State& x) { return std::cos(x(0)); },
                                             nldyn::EventDirection::falling));
}

struct Counts {
  std::int64_t stabilised = 0;
  std::int64_t fell = 0;
  std::int64_t steps = 0;
};

// Writes `path`: one row per grid point, members [first, first + n^2) of `members`, whose ends
// end(i) (a FinalOutcome) and status text status(i) are given.
template <class End, class Status>
Counts write(const std::string& path, const Members& members, std::int64_t first, std::int64_t n,
             const End& end, const Status& status) {
  std::ofstream csv(path);
  csv.precision(10);
  csv << "theta0,omega0,outcome,stabilised,t_end,final_norm,accepted_steps\n";
  Counts counts;
  for (std::int64_t i = first; i < first + n * n; ++i) {
    const nldyn::FinalOutcome<State>& e = end(i);
    const double norm = e.x.cwiseAbs().maxCoeff();
    const bool computed = status(i) == "computed";
    const bool settled =
        computed && e.status == nldyn::IntegrationStatus::success && norm < kSettled;
    const char* outcome = settled ? "stabilised"
                          : computed && e.status == nldyn::IntegrationStatus::stopped_by_event
                              ? "fell"
                          : computed && e.status == nldyn::IntegrationStatus::success ? "unsettled"
                                                                                      : "failed";
    counts.stabilised += settled;
    counts.fell += computed && e.status == nldyn::IntegrationStatus::stopped_by_event;
    counts.steps += e.statistics.accepted_steps;
    const State x0 = members.x0(i);
    csv << x0(0) << ',' << x0(1) << ',' << outcome << ',' << settled << ',' << e.t << ',' << norm
        << ',' << e.statistics.accepted_steps << '\n';
  }
  return counts;
}

}  // namespace cart_pole_basin
