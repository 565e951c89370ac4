// SPDX-License-Identifier: MIT
// Thread ensembles (include/nldyn/ensemble/): every member equals the serial nldyn::integrate
// of its problem bit for bit, whatever the thread count and chunk size; failures are
// recorded per member, exceptions from user code are rethrown for the lowest member that
// threw; progress is monotone; the final-state form allocates nothing per member.

#include <nldyn/ensemble/integrate_ensemble.hpp>
#include <nldyn/models/duffing.hpp>
#include <nldyn/models/pendulum.hpp>
#include <nldyn/systems/closed_system.hpp>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/catch.hpp"
#include "support/same_result.hpp"

namespace {

using State = nldyn::Duffing<>::State;
using nldyn::test::same_result;

constexpr std::int64_t kMembers = 37;  // not a multiple of any chunk size or thread count
const int kThreadCounts[] = {1, 2, 3, 7};

const nldyn::Duffing<> kDuffing(nldyn::DuffingParameters<>{1.0, 0.15, 1.0, 1.0});

// Member i: a forced Duffing oscillator whose forcing amplitude and initial state depend on
// i (parameters and initial states both vary, as in domain randomisation). Shared const
// model: building a model validates its parameters, which may allocate.
auto duffing_member(std::int64_t i) {
  const double s = static_cast<double>(i) / static_cast<double>(kMembers - 1);
  const nldyn::Duffing<>& model = kDuffing;
  return nldyn::ensemble_problem(nldyn::with_signal(model, nldyn::CosineSignal<>{0.2 + s, 1.2}),
                                 State(-1.0 + 2.0 * s, 0.5 - s));
}

// The serial reference: nldyn::integrate, member by member.
template <class Method, class... Events>
std::vector<nldyn::IntegrationResult<State>> serial(const Method& method, double t1,
                                                    const nldyn::IntegrateOptions<>& options,
                                                    const Events&... events) {
  std::vector<nldyn::IntegrationResult<State>> results;
  for (std::int64_t i = 0; i < kMembers; ++i) {
    auto problem = duffing_member(i);
    results.push_back(nldyn::integrate(method, problem.system, problem.x0, 0.0, t1, options,
                                       std::decay_t<Events>(events)...));
  }
  return results;
}

template <class Method, class... Events>
void check_equals_serial(const Method& method, double t1, const nldyn::IntegrateOptions<>& options,
                         const Events&... events) {
  const auto reference = serial(method, t1, options, events...);
  for (const int threads : kThreadCounts) {
    for (const std::int64_t chunk : {std::int64_t{0}, std::int64_t{1}, std::int64_t{5}}) {
      nldyn::EnsembleOptions ensemble;
      ensemble.threads = threads;
      ensemble.chunk_size = chunk;
      const auto results = nldyn::integrate_ensemble(method, kMembers, duffing_member, 0.0, t1,
                                                     options, ensemble, events...);
      REQUIRE(results.size() == static_cast<std::size_t>(kMembers));
      for (std::int64_t i = 0; i < kMembers; ++i) {
        INFO("threads " << threads << ", chunk " << chunk << ", member " << i);
        CHECK(same_result(results[static_cast<std::size_t>(i)],
                          reference[static_cast<std::size_t>(i)]));
      }
      const auto ends = nldyn::integrate_ensemble_final(method, kMembers, duffing_member, 0.0, t1,
                                                        options, ensemble, events...);
      for (std::int64_t i = 0; i < kMembers; ++i) {
        const auto& r = reference[static_cast<std::size_t>(i)];
        const auto& e = ends[static_cast<std::size_t>(i)];
        INFO("final state, threads " << threads << ", chunk " << chunk << ", member " << i);
        CHECK((e.status == r.status && e.t == r.t && e.x == r.x &&
               e.failure_time == r.failure_time &&
               nldyn::test::same_statistics(e.statistics, r.statistics)));
      }
    }
  }
}

}  // namespace

TEST_CASE("Ensemble members equal serial RK4 runs bit for bit for 1, 2, 3 and 7 threads",
          "[ensemble]") {
  nldyn::IntegrateOptions<> options;
  options.dt = 0.01;
  options.record_steps = true;
  check_equals_serial(nldyn::RungeKutta4{}, 15.0, options);
}

TEST_CASE(
    "Ensemble members equal serial Dormand-Prince 5(4) runs with events and t_eval bit for "
    "bit",
    "[ensemble]") {
  nldyn::IntegrateOptions<> options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  for (int k = 0; k <= 60; ++k) options.t_eval.push_back(0.25 * k);
  // Zero crossings of the position recorded; the run stops at the fourth upward crossing of
  // the velocity through 0.3 (some members reach it, some do not).
  const auto crossings =
      nldyn::events(nldyn::record_event([](double, const State& x) { return x(0); }),
                    nldyn::terminal_event([](double, const State& x) { return x(1) - 0.3; },
                                          nldyn::EventDirection::rising, 4));
  check_equals_serial(nldyn::DormandPrince54{}, 15.0, options, crossings);
  const auto reference = serial(nldyn::DormandPrince54{}, 15.0, options, crossings);
  int stopped = 0;
  for (const auto& r : reference) {
    stopped += r.status == nldyn::IntegrationStatus::stopped_by_event;
    CHECK(!r.events.empty());
  }
  CHECK(stopped > 0);  // the terminal event is exercised
  CHECK(stopped < kMembers);
}

TEST_CASE("Ensemble members equal serial Rodas4 runs bit for bit", "[ensemble]") {
  nldyn::IntegrateOptions<> options;
  options.rtol = 1e-7;
  options.atol = 1e-9;
  for (int k = 0; k <= 20; ++k) options.t_eval.push_back(0.5 * k);
  check_equals_serial(nldyn::Rodas4{}, 10.0, options);
}

TEST_CASE("Members with their own options equal serial runs with those options", "[ensemble]") {
  // Member i has rtol 10^-(4 + i % 5): its work differs from its neighbours'.
  auto build = [](std::int64_t i) {
    auto problem = duffing_member(i);
    nldyn::IntegrateOptions<> own;
    own.rtol = std::pow(10.0, -4.0 - static_cast<double>(i % 5));
    own.atol = own.rtol;
    return nldyn::ensemble_problem(problem.system, problem.x0, own);
  };
  nldyn::IntegrateOptions<> shared;  // unused: every member brings its own
  shared.rtol = 1e-3;
  for (const int threads : kThreadCounts) {
    nldyn::EnsembleOptions ensemble;
    ensemble.threads = threads;
    const auto results = nldyn::integrate_ensemble(nldyn::DormandPrince54{}, kMembers, build, 0.0,
                                                   12.0, shared, ensemble);
    for (std::int64_t i = 0; i < kMembers; ++i) {
      auto problem = build(i);
      const auto reference = nldyn::integrate(nldyn::DormandPrince54{}, problem.system, problem.x0,
                                              0.0, 12.0, *problem.options);
      INFO("threads " << threads << ", member " << i);
      CHECK(same_result(results[static_cast<std::size_t>(i)], reference));
    }
    // Tighter tolerances take more steps: the members' own options were used.
    CHECK(results[4].statistics.accepted_steps > results[0].statistics.accepted_steps);
  }
}

TEST_CASE("A member whose right-hand side turns NaN is recorded with its status; others succeed",
          "[ensemble]") {
  // Members divisible by 3 return NaN from t = 2 + i / 10 on.
  const nldyn::Pendulum<> pendulum(nldyn::PendulumParameters<>{1.0, 0.1, 1.0});
  auto build = [&](std::int64_t i) {
    const double t_bad = 2.0 + 0.1 * static_cast<double>(i);
    const bool fails = i % 3 == 0;
    auto system = [pendulum, t_bad, fails](double t, const State& x) -> State {
      if (fails && t >= t_bad) return State::Constant(std::numeric_limits<double>::quiet_NaN());
      return pendulum.f(x, nldyn::Pendulum<>::Input::Zero());
    };
    return nldyn::ensemble_problem(system, State(0.5 + 0.01 * static_cast<double>(i), 0.0));
  };
  nldyn::IntegrateOptions<> options;
  for (const int threads : kThreadCounts) {
    nldyn::EnsembleOptions ensemble;
    ensemble.threads = threads;
    const auto ends = nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, kMembers, build,
                                                      0.0, 10.0, options, ensemble);
    for (std::int64_t i = 0; i < kMembers; ++i) {
      const auto& e = ends[static_cast<std::size_t>(i)];
      const double t_bad = 2.0 + 0.1 * static_cast<double>(i);
      INFO("threads " << threads << ", member " << i);
      if (i % 3 == 0) {
        CHECK(e.status == nldyn::IntegrationStatus::non_finite_state);
        CHECK(!e.ok());
        // The last good point lies before the NaN region; the retried steps shrank onto
        // its start, where the failure is reported.
        CHECK(e.t < t_bad);
        CHECK_THAT(e.t, WithinAbs(t_bad, 1e-9));
        CHECK_THAT(e.failure_time, WithinAbs(t_bad, 1e-9));
        CHECK(e.failure_time > e.t);
        CHECK(std::isfinite(e.x(0)));
        CHECK(std::isfinite(e.x(1)));
      } else {
        CHECK(e.status == nldyn::IntegrationStatus::success);
        CHECK(e.t == 10.0);
      }
      auto problem = build(i);
      const auto reference = nldyn::integrate(nldyn::DormandPrince54{}, problem.system, problem.x0,
                                              0.0, 10.0, options);
      CHECK((e.status == reference.status && e.t == reference.t && e.x == reference.x &&
             e.failure_time == reference.failure_time));
    }
  }
}

TEST_CASE("An exception from user code is rethrown for the lowest member that threw",
          "[ensemble]") {
  // The builder throws for members 29 and 11, the right-hand side of member 17 at t > 1.
  auto build = [](std::int64_t i) {
    if (i == 29 || i == 11) throw std::runtime_error("builder failed for " + std::to_string(i));
    auto problem = duffing_member(i);
    auto inner = problem.system;
    auto system = [inner, i](double t, const State& x) {
      if (i == 17 && t > 1.0) throw std::domain_error("rhs failed");
      return inner(t, x);
    };
    return nldyn::ensemble_problem(system, problem.x0);
  };
  auto only_rhs = [&](std::int64_t i) { return build(i == 11 || i == 29 ? 0 : i); };
  nldyn::IntegrateOptions<> options;
  nldyn::ThreadPool pool(3);
  for (const int threads : kThreadCounts) {
    nldyn::EnsembleOptions ensemble;
    ensemble.threads = threads;
    ensemble.chunk_size = 2;
    for (int repeat = 0; repeat < 3; ++repeat) {
      try {
        (void)nldyn::integrate_ensemble(nldyn::DormandPrince54{}, kMembers, build, 0.0, 5.0,
                                        options, ensemble);
        FAIL("no exception");
      } catch (const nldyn::EnsembleMemberError& e) {
        CHECK(e.member() == 11);
        CHECK(std::string(e.what()).find("member 11") != std::string::npos);
        CHECK(std::string(e.what()).find("builder failed for 11") != std::string::npos);
        // The original exception is nested.
        CHECK_THROWS_AS(std::rethrow_if_nested(e), std::runtime_error);
      }
      CHECK_THROWS_WITH(nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, kMembers,
                                                        only_rhs, 0.0, 5.0, options, ensemble),
                        nldyn::test::ContainsText("member 17 threw: rhs failed"));
    }
  }
  // The pool that saw the exceptions still runs ensembles correctly.
  CHECK_THROWS_AS(
      nldyn::integrate_ensemble(pool, nldyn::DormandPrince54{}, kMembers, build, 0.0, 5.0, options),
      nldyn::EnsembleMemberError);
  const auto after = nldyn::integrate_ensemble(pool, nldyn::DormandPrince54{}, kMembers,
                                               duffing_member, 0.0, 5.0, options);
  const auto reference = serial(nldyn::DormandPrince54{}, 5.0, options);
  for (std::size_t i = 0; i < after.size(); ++i) CHECK(same_result(after[i], reference[i]));
}

// The message `integrate` alone gives for `problem`, which must throw std::invalid_argument.
template <class Problem>
std::string refusal_alone(const Problem& problem, double t1,
                          const nldyn::IntegrateOptions<>& options) {
  try {
    (void)nldyn::integrate(nldyn::DormandPrince54{}, problem.system, problem.x0, 0.0, t1,
                           problem.options ? *problem.options : options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("A member's invalid argument is a std::invalid_argument and an EnsembleMemberError",
          "[ensemble]") {
  // Member 21 has a NaN x0, member 9 a negative rtol of its own: both refused by `integrate`.
  auto build = [](std::int64_t i) {
    auto problem = duffing_member(i);
    nldyn::IntegrateOptions<> own;
    own.rtol = i == 9 ? -1.0 : 1e-6;
    State x0 = problem.x0;
    if (i == 21) x0[0] = std::numeric_limits<double>::quiet_NaN();
    return nldyn::ensemble_problem(problem.system, x0, own);
  };
  const nldyn::IntegrateOptions<> options;
  const std::string original = refusal_alone(build(9), 5.0, options);
  REQUIRE(original.find("rtol") != std::string::npos);
  REQUIRE(!refusal_alone(build(21), 5.0, options).empty());
  nldyn::ThreadPool pool(3);
  for (const int threads : kThreadCounts) {
    nldyn::EnsembleOptions ensemble;
    ensemble.threads = threads;
    ensemble.chunk_size = 2;
    INFO("threads " << threads);
    const auto run_full = [&] {
      (void)nldyn::integrate_ensemble(nldyn::DormandPrince54{}, kMembers, build, 0.0, 5.0, options,
                                      ensemble);
    };
    const auto run_final = [&] {
      (void)nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, kMembers, build, 0.0, 5.0,
                                            options, ensemble);
    };
    for (const auto& run : {std::function<void()>(run_full), std::function<void()>(run_final)}) {
      // Caught as bad input, the message naming the member and the original rule.
      try {
        run();
        FAIL("no exception");
      } catch (const std::invalid_argument& e) {
        CHECK(std::string(e.what()) == "nldyn::integrate_ensemble: member 9 threw: " + original);
        const auto* member_error = dynamic_cast<const nldyn::EnsembleMemberError*>(&e);
        REQUIRE(member_error != nullptr);
        CHECK(member_error->member() == 9);
      }
      // Caught as a member failure, the original nested.
      try {
        run();
        FAIL("no exception");
      } catch (const nldyn::EnsembleMemberError& e) {
        CHECK(e.member() == 9);
        CHECK(std::string(e.what()).find("member 9 threw: " + original) != std::string::npos);
        CHECK(dynamic_cast<const nldyn::EnsembleMemberInvalidArgument*>(&e) != nullptr);
        CHECK(dynamic_cast<const std::runtime_error*>(&e) == nullptr);
        try {
          std::rethrow_if_nested(e);
          FAIL("nothing nested");
        } catch (const std::invalid_argument& nested) {
          CHECK(nested.what() == original);
          CHECK(dynamic_cast<const nldyn::EnsembleMemberError*>(&nested) == nullptr);
        }
      }
    }
    // On a pool the caller passes: the same member.
    CHECK_THROWS_WITH(nldyn::integrate_ensemble_final(pool, nldyn::DormandPrince54{}, kMembers,
                                                      build, 0.0, 5.0, options, ensemble),
                      nldyn::test::ContainsText("member 9 threw: " + original));
  }
  // An exception that is not an invalid argument stays a std::runtime_error only.
  auto throwing = [&](std::int64_t i) {
    auto problem = duffing_member(i);
    auto inner = problem.system;
    auto system = [inner, i](double t, const State& x) {
      if (i == 4) throw std::domain_error("rhs failed");
      return inner(t, x);
    };
    return nldyn::ensemble_problem(system, problem.x0);
  };
  try {
    (void)nldyn::integrate_ensemble(pool, nldyn::DormandPrince54{}, kMembers, throwing, 0.0, 5.0,
                                    options);
    FAIL("no exception");
  } catch (const nldyn::EnsembleMemberError& e) {
    CHECK(e.member() == 4);
    CHECK(dynamic_cast<const nldyn::EnsembleMemberRuntimeError*>(&e) != nullptr);
    CHECK(dynamic_cast<const std::invalid_argument*>(&e) == nullptr);
    CHECK(dynamic_cast<const std::runtime_error*>(&e) != nullptr);
    CHECK_THROWS_AS(std::rethrow_if_nested(e), std::domain_error);
  }
}

TEST_CASE("Progress is reported from one thread at a time, increasing, ending at N", "[ensemble]") {
  for (const int threads : kThreadCounts) {
    std::vector<std::pair<std::int64_t, std::int64_t>> calls;
    std::atomic<int> inside{0};
    bool overlapped = false;
    nldyn::EnsembleOptions ensemble;
    ensemble.threads = threads;
    ensemble.chunk_size = 1;
    ensemble.progress_interval = 0.0;  // report as often as the ensemble can
    ensemble.progress = [&](std::int64_t done, std::int64_t total) {
      if (inside.fetch_add(1) != 0) overlapped = true;
      calls.emplace_back(done, total);
      inside.fetch_sub(1);
    };
    nldyn::IntegrateOptions<> options;
    (void)nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, kMembers, duffing_member, 0.0,
                                          5.0, options, ensemble);
    INFO("threads " << threads);
    CHECK(!overlapped);
    REQUIRE(!calls.empty());
    CHECK(calls.back() == std::make_pair(kMembers, kMembers));
    for (std::size_t k = 1; k < calls.size(); ++k) {
      CHECK(calls[k].first > calls[k - 1].first);
      CHECK(calls[k].second == kMembers);
    }
    CHECK(calls.front().first >= 1);
    if (threads == 1) CHECK(calls.size() == static_cast<std::size_t>(kMembers));
  }
  // A long interval: only the final call.
  std::vector<std::int64_t> done_values;
  nldyn::EnsembleOptions rare;
  rare.threads = 2;
  rare.progress_interval = 3600.0;
  rare.progress = [&](std::int64_t done, std::int64_t) { done_values.push_back(done); };
  nldyn::IntegrateOptions<> options;
  (void)nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, kMembers, duffing_member, 0.0,
                                        5.0, options, rare);
  CHECK(done_values == std::vector<std::int64_t>{kMembers});
}

TEST_CASE("The final-state ensemble allocates nothing per member", "[ensemble][allocation]") {
  nldyn::IntegrateOptions<> options;
  options.rtol = 1e-8;
  for (const int threads : {1, 2}) {
    nldyn::ThreadPool pool(threads);
    for (const std::int64_t members : {std::int64_t{10}, std::int64_t{400}}) {
      std::vector<nldyn::FinalOutcome<State>> ends;
      const long long allocations = nldyn::test::allocations_during([&] {
        ends = nldyn::integrate_ensemble_final(pool, nldyn::DormandPrince54{}, members,
                                               duffing_member, 0.0, 20.0, options);
      });
      INFO("threads " << threads << ", members " << members);
      CHECK(allocations == 1);  // the results, whatever the number of members
      REQUIRE(ends.size() == static_cast<std::size_t>(members));
      for (const auto& e : ends) CHECK(e.ok());
    }
  }
}

TEST_CASE("Ensemble arguments are validated", "[ensemble]") {
  nldyn::IntegrateOptions<> options;
  nldyn::EnsembleOptions ensemble;
  auto run = [&](std::int64_t members) {
    return nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, members, duffing_member, 0.0,
                                           1.0, options, ensemble);
  };
  CHECK_THROWS_WITH(run(-3),
                    nldyn::test::ContainsText("members = -3") && nldyn::test::ContainsText(">= 0"));
  ensemble.threads = -2;
  CHECK_THROWS_WITH(
      run(5), nldyn::test::ContainsText("thread count = -2") && nldyn::test::ContainsText(">= 0"));
  CHECK_THROWS_AS(nldyn::ThreadPool(-1), std::invalid_argument);
  // Refused in the forms that take a pool too (whose size is used instead).
  nldyn::ThreadPool pool(2);
  CHECK_THROWS_WITH(nldyn::integrate_ensemble_final(pool, nldyn::DormandPrince54{}, 5,
                                                    duffing_member, 0.0, 1.0, options, ensemble),
                    nldyn::test::ContainsText("thread count = -2"));
  CHECK_THROWS_WITH(nldyn::integrate_ensemble(pool, nldyn::DormandPrince54{}, 5, duffing_member,
                                              0.0, 1.0, options, ensemble),
                    nldyn::test::ContainsText("thread count = -2"));
  ensemble.threads = 1;
  ensemble.chunk_size = -1;
  CHECK_THROWS_WITH(run(5), nldyn::test::ContainsText("chunk_size = -1"));
  ensemble.chunk_size = 0;
  ensemble.progress_interval = -0.5;
  CHECK_THROWS_WITH(
      run(5), nldyn::test::ContainsText("progress_interval") && nldyn::test::ContainsText("-0.5"));
  ensemble.progress_interval = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(run(5), std::invalid_argument);
  ensemble.progress_interval = 0.1;
  // No members: an empty result, and progress still ends with (0, 0).
  std::vector<std::int64_t> calls;
  ensemble.progress = [&](std::int64_t done, std::int64_t total) {
    calls.push_back(done);
    calls.push_back(total);
  };
  CHECK(run(0).empty());
  CHECK(calls == std::vector<std::int64_t>{0, 0});
  // A member's own invalid options are a member error naming the member and the rule.
  auto bad = [](std::int64_t i) {
    auto problem = duffing_member(i);
    nldyn::IntegrateOptions<> own;
    own.rtol = i == 3 ? -1.0 : 1e-6;
    return nldyn::ensemble_problem(problem.system, problem.x0, own);
  };
  CHECK_THROWS_WITH(nldyn::integrate_ensemble(nldyn::DormandPrince54{}, 8, bad, 0.0, 1.0, options),
                    nldyn::test::ContainsText("member 3") && nldyn::test::ContainsText("rtol"));
  // 0 threads: hardware concurrency, at least one.
  CHECK(nldyn::resolve_thread_count(0) >= 1);
  CHECK(nldyn::resolve_thread_count(0) ==
        static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  CHECK(nldyn::ThreadPool(0).size() == nldyn::resolve_thread_count(0));
}

TEST_CASE("README: an ensemble over a grid of initial states", "[ensemble][docs]") {
  const auto pendulum = nldyn::unforced(nldyn::Pendulum<>({1.0, 0.5, 1.0}));
  auto member = [&](std::int64_t i) {  // a 101 x 101 grid of initial states
    const double theta = -3.0 + 0.06 * static_cast<double>(i % 101);
    const double omega = -3.0 + 0.06 * static_cast<double>(i / 101);
    return nldyn::ensemble_problem(pendulum, nldyn::Pendulum<>::State(theta, omega));
  };
  nldyn::IntegrateOptions<> options;
  nldyn::EnsembleOptions ensemble;  // threads = 0: every core; .progress = (done, total) callback
  const auto ends = nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, 101 * 101, member,
                                                    0.0, 30.0, options, ensemble);
  // ends[i]: member i's status, t, x, failure time and work counts
  REQUIRE(ends.size() == 101u * 101u);
  // The damped pendulum settles in a well 2 pi k; the grid spans |theta| <= 3, |omega| <= 3,
  // so it ends near 0 or +-2 pi (energy at most 1 - cos 3 + 4.5 < 6: no more than one turn).
  for (std::size_t i = 0; i < ends.size(); i += 97) {
    REQUIRE(ends[i].ok());
    const double turns = ends[i].x(0) / (2 * 3.14159265358979323846);
    CHECK(std::abs(turns - std::round(turns)) < 0.01);
    CHECK(std::abs(std::round(turns)) <= 1);
    auto problem = member(static_cast<std::int64_t>(i));
    CHECK(nldyn::integrate(nldyn::DormandPrince54{}, problem.system, problem.x0, 0.0, 30.0, options)
              .x == ends[i].x);
  }
  // The origin's member stays at the origin.
  CHECK(ends[50 * 101 + 50].x.norm() < 1e-12);
}
