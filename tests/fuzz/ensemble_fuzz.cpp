// SPDX-License-Identifier: MIT
// Fuzz: integrate_ensemble (nldyn/ensemble/). From the bytes: up to 12 members (now and then
// 0 or -1) of one smooth model of the zoo (model_zoo.hpp), unforced, each with parameters of
// its own (mostly plausible, now and then anything: construction may refuse them, inside the
// member's builder), its own x0 (NaN, inf, 1e300 ...) and, for some, options of its own;
// shared t0, t1 and options (fuzz_systems.hpp: any interval, step size, tolerances, t_eval;
// at most 100 steps); one of four methods (fixed-step, explicit adaptive, Rosenbrock,
// implicit); ensemble options with 2 or 3 threads, any chunk size, a progress callback, and
// now and then an invalid one. The ensemble runs three times: on a pool of one thread, on 2-3
// threads, and in its final-state form on 2-3 threads (pools kept across inputs; one input in
// eight through the forms that start their own). What integrate_ensemble.hpp promises,
// checked:
//   - members < 0 or an invalid ensemble option (threads, chunk_size, progress_interval):
//     std::invalid_argument naming the value and rule, from every form, before any progress
//     call.
//   - Otherwise, when the builder (an invalid parameter) or `integrate` (an invalid x0, t0,
//     t1 or option) throws for some member: EnsembleMemberError naming the lowest such member,
//     whatever the thread count, that is also a std::invalid_argument
//     (EnsembleMemberInvalidArgument), with that member's exception nested (same message as
//     the member alone gives).
//   - Otherwise every member's result is, bit for bit, what `integrate` returns for that
//     member alone (same_result: status, end, failure time, samples, events, work), on one
//     thread and on several; the final-state form keeps the same end; a member that failed
//     numerically carries its status and an honest last good point (check_result) and the
//     members after it still run.
//   - progress: done increases, never exceeds the total, and the last call is (total, total).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <nldyn/nldyn.hpp>

#include "fuzz/fuzz_input.hpp"
#include "fuzz/fuzz_systems.hpp"
#include "fuzz/model_zoo.hpp"
#include "support/same_result.hpp"

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <class Visitor>
void visit_ensemble_method(std::size_t index, Visitor&& visitor) {
  switch (index % 4) {
    case 0:
      return visitor(nldyn::RungeKutta4{});
    case 1:
      return visitor(nldyn::DormandPrince54{});
    case 2:
      return visitor(nldyn::Rodas4{});
    default:
      return visitor(nldyn::BackwardEuler{});
  }
}

template <class Model>
struct Member {
  std::optional<Model> model;  // empty: its parameters were refused, with `error`
  std::string error;
  typename Model::State x0;
  std::optional<nldyn::IntegrateOptions<double>> options;
};

// The options of the harness: make_options' with at most 100 steps (the per-input time).
nldyn::IntegrateOptions<double> bounded_options(nldyn::fuzz::FuzzInput& in,
                                                const nldyn::fuzz::Interval& interval) {
  nldyn::IntegrateOptions<double> options = nldyn::fuzz::make_options(in, interval);
  if (options.max_steps > 100) options.max_steps = 100;
  return options;
}

// What the member alone gives: its result, or the message of what it threw.
template <class Result>
struct Alone {
  std::optional<Result> result;
  std::string error;
};

struct Progress {
  std::vector<std::int64_t> done;
  std::int64_t total = -1;
  bool valid = true;
  void operator()(std::int64_t d, std::int64_t t) {
    if (total >= 0 && t != total) valid = false;
    total = t;
    if (!done.empty() && d <= done.back()) valid = false;
    if (d > t || d < 0) valid = false;
    done.push_back(d);
  }
};

void check_progress(const Progress& progress, std::int64_t members) {
  NLDYN_FUZZ_CHECK(progress.valid,
                   "progress: done not increasing, above the total, or the "
                   "total changed");
  NLDYN_FUZZ_CHECK(
      !progress.done.empty() && progress.done.back() == members && progress.total == members,
      "progress: the last call is not (total, total)");
}

// Runs `run()`, which must throw EnsembleMemberError for member `member`, a
// std::invalid_argument, with a nested std::invalid_argument whose message is `message`.
template <class Run>
void expect_member_error(Run&& run, std::int64_t member, const std::string& message) {
  try {
    run();
  } catch (const nldyn::EnsembleMemberError& error) {
    NLDYN_FUZZ_CHECK(error.member() == member,
                     "EnsembleMemberError names member " + std::to_string(error.member()) +
                         ", the lowest that threw is " + std::to_string(member));
    NLDYN_FUZZ_CHECK(
        std::string(error.what()).find("member " + std::to_string(member)) != std::string::npos,
        std::string("EnsembleMemberError's message names no member: ") + error.what());
    NLDYN_FUZZ_CHECK(
        dynamic_cast<const std::invalid_argument*>(&error) != nullptr,
        std::string("a member's invalid argument is no std::invalid_argument: ") + error.what());
    try {
      std::rethrow_if_nested(error);
    } catch (const std::invalid_argument& nested) {
      NLDYN_FUZZ_CHECK(nested.what() == message,
                       std::string("the nested exception is not the member's: ") + nested.what() +
                           " vs " + message);
      return;
    } catch (...) {
    }
    nldyn::fuzz::fail(__FILE__, __LINE__, "no nested std::invalid_argument");
  } catch (const std::exception& error) {
    nldyn::fuzz::fail(__FILE__, __LINE__,
                      std::string("not an EnsembleMemberError: ") + error.what());
  }
  nldyn::fuzz::fail(__FILE__, __LINE__,
                    "no exception, member " + std::to_string(member) + " threw alone");
}

template <class Run>
void expect_refusal(Run&& run) {
  try {
    run();
  } catch (const std::invalid_argument& error) {
    NLDYN_FUZZ_CHECK(dynamic_cast<const nldyn::EnsembleMemberError*>(&error) == nullptr,
                     std::string("an invalid ensemble argument blamed a member: ") + error.what());
    nldyn::fuzz::check_refusal(error, "nldyn");
    return;
  }
  nldyn::fuzz::fail(__FILE__, __LINE__, "an invalid ensemble argument did not throw");
}

template <class Method, class Model>
void fuzz_ensemble(const Method& method, const Model& first, std::size_t kind,
                   nldyn::fuzz::FuzzInput& in) {
  using State = typename Model::State;
  const std::uint8_t count = in.byte();
  const std::int64_t members = count % 16 == 0   ? -1
                               : count % 16 == 1 ? 0
                                                 : 1 + static_cast<std::int64_t>(in.index(12));
  const nldyn::fuzz::Interval interval = nldyn::fuzz::make_interval(in);
  const nldyn::IntegrateOptions<double> shared = bounded_options(in, interval);
  auto next = [&in] { return in.byte() % 8 != 0 ? in.positive_scale(-2, 2) : in.any_number(); };
  std::vector<Member<Model>> problem(static_cast<std::size_t>(members > 0 ? members : 0));
  for (std::size_t i = 0; i < problem.size(); ++i) {
    auto& member = problem[i];
    if (i == 0) {
      member.model = first;
    } else {
      try {
        nldyn::fuzz::visit_smooth_model(kind, next, [&](const auto& model) {
          if constexpr (std::is_same_v<std::decay_t<decltype(model)>, Model>) {
            member.model = model;
          }
        });
      } catch (const std::invalid_argument& error) {
        member.error = error.what();
      }
    }
    member.x0 = nldyn::fuzz::make_state<State>(in, 3.0);
    if (in.byte() % 4 == 0) member.options = bounded_options(in, interval);
  }
  nldyn::EnsembleOptions ensemble;
  ensemble.threads = 2 + static_cast<int>(in.index(2));
  ensemble.chunk_size = static_cast<std::int64_t>(in.index(5));
  Progress progress;
  const bool with_progress = in.boolean();
  if (with_progress) ensemble.progress = std::ref(progress);
  ensemble.progress_interval = in.boolean() ? 0.0 : 0.1;
  bool invalid = members < 0;
  if (in.byte() % 16 == 0) {
    invalid = true;
    switch (in.index(4)) {
      case 0:
        ensemble.threads = -1 - static_cast<int>(in.index(3));
        break;
      case 1:
        ensemble.chunk_size = -1;
        break;
      case 2:
        ensemble.progress_interval = -1e-3;
        break;
      default:
        ensemble.progress_interval = std::nan("");
    }
  }
  nldyn::fuzz::input_trace() += "| members " + std::to_string(members) + " threads " +
                                std::to_string(ensemble.threads) + " chunk " +
                                std::to_string(ensemble.chunk_size) + " | ";

  using Result = nldyn::IntegrationResult<State>;
  auto build = [&problem](std::int64_t i) {
    const auto& member = problem[static_cast<std::size_t>(i)];
    if (!member.model) throw std::invalid_argument(member.error);
    if (member.options) {
      return nldyn::ensemble_problem(nldyn::unforced(*member.model), member.x0, *member.options);
    }
    return nldyn::ensemble_problem(nldyn::unforced(*member.model), member.x0);
  };
  // Pools kept across inputs (starting threads for every input would dominate its time on a
  // loaded machine); one input in eight through the forms that start their own pool.
  static nldyn::ThreadPool one(1);
  static nldyn::ThreadPool two(2);
  static nldyn::ThreadPool three(3);
  nldyn::ThreadPool& several = ensemble.threads == 2 ? two : three;
  const bool own_pool = in.byte() % 8 == 7;
  auto serial = [&] {
    return nldyn::integrate_ensemble(one, method, members, build, interval.t0, interval.t1, shared,
                                     ensemble);
  };
  auto threaded = [&] {
    if (own_pool) {
      return nldyn::integrate_ensemble(method, members, build, interval.t0, interval.t1, shared,
                                       ensemble);
    }
    return nldyn::integrate_ensemble(several, method, members, build, interval.t0, interval.t1,
                                     shared, ensemble);
  };
  auto final_states = [&] {
    if (own_pool) {
      return nldyn::integrate_ensemble_final(method, members, build, interval.t0, interval.t1,
                                             shared, ensemble);
    }
    return nldyn::integrate_ensemble_final(several, method, members, build, interval.t0,
                                           interval.t1, shared, ensemble);
  };
  if (invalid) {
    expect_refusal(serial);
    expect_refusal(threaded);
    expect_refusal(final_states);
    NLDYN_FUZZ_CHECK(progress.done.empty(), "progress called for a refused ensemble");
    return;
  }

  // Each member alone, and the lowest that throws.
  std::vector<Alone<Result>> alone(problem.size());
  std::int64_t first_error = -1;
  for (std::size_t i = 0; i < problem.size(); ++i) {
    try {
      const auto p = build(static_cast<std::int64_t>(i));
      const auto& options = p.options ? *p.options : shared;
      alone[i].result = nldyn::integrate(method, p.system, p.x0, interval.t0, interval.t1, options);
      nldyn::fuzz::check_result(*alone[i].result, interval.t0, interval.t1, options.max_steps);
    } catch (const std::invalid_argument& error) {
      alone[i].error = error.what();
      if (first_error < 0) first_error = static_cast<std::int64_t>(i);
    }
  }
  if (first_error >= 0) {
    const std::string& message = alone[static_cast<std::size_t>(first_error)].error;
    expect_member_error(serial, first_error, message);
    expect_member_error(threaded, first_error, message);
    expect_member_error(final_states, first_error, message);
    return;
  }
  const auto on_one = serial();
  progress = Progress{};
  const auto on_several = threaded();
  if (with_progress) check_progress(progress, members);
  const auto ends = final_states();
  NLDYN_FUZZ_CHECK(on_one.size() == problem.size() && on_several.size() == problem.size() &&
                       ends.size() == problem.size(),
                   "not one result per member");
  for (std::size_t i = 0; i < problem.size(); ++i) {
    const Result& reference = *alone[i].result;
    const std::string member =
        "member " + std::to_string(i) + " (" + nldyn::to_string(reference.status) + "): ";
    NLDYN_FUZZ_CHECK(nldyn::test::same_result(on_one[i], reference),
                     member + "the ensemble on one thread differs from integrate alone");
    NLDYN_FUZZ_CHECK(nldyn::test::same_result(on_several[i], reference),
                     member + "the ensemble on " + std::to_string(ensemble.threads) +
                         " threads differs from integrate alone");
    const auto& end = ends[i];
    bool same_end = end.status == reference.status && same_bits(end.t, reference.t) &&
                    same_bits(end.failure_time, reference.failure_time) &&
                    nldyn::test::same_statistics(end.statistics, reference.statistics);
    for (Eigen::Index c = 0; c < end.x.size(); ++c) {
      same_end = same_end && same_bits(end.x(c), reference.x(c));
    }
    NLDYN_FUZZ_CHECK(same_end, member + "the final-state form differs from integrate alone");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nldyn::fuzz::FuzzInput in(data, size);
  const std::size_t method = in.index(4);
  const std::size_t kind = in.index(nldyn::fuzz::kOtherModels);
  nldyn::fuzz::input_trace() =
      "method " + std::to_string(method) + ", model kind " + std::to_string(kind) + ": ";
  auto next = [&in] { return in.byte() % 8 != 0 ? in.positive_scale(-2, 2) : in.any_number(); };
  bool constructed = false;
  try {
    // Member 0's model; its type is the ensemble's.
    nldyn::fuzz::visit_smooth_model(kind, next, [&](const auto& model) {
      constructed = true;
      visit_ensemble_method(method, [&](auto m) { fuzz_ensemble(m, model, kind, in); });
    });
  } catch (const std::invalid_argument& error) {
    // Member 0's parameters refused by its constructor; nothing else may escape.
    NLDYN_FUZZ_CHECK(!constructed, std::string("an unexpected invalid_argument: ") + error.what());
    nldyn::fuzz::check_refusal(error, "parameter");
  }
  return 0;
}
