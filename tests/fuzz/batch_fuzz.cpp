// SPDX-License-Identifier: MIT
// Fuzz: the SIMD batch layer (nldyn/batch.hpp). From the bytes: N systems (1 to 69, now and
// then 200 to 399; any remainder modulo the lane width) of one smooth model with per-system
// parameters, the test ranges or anything at all, states and inputs (moderate, or NaN, inf, 1e300,
// denormal ...), statuses (some systems already failed, or an empty vector), an active mask, then
// up to three calls of BatchStepper<Method>::step or batch::step_and_jacobians (with and without P)
// with any dt, steps and substeps, one of the seven batch methods, and now and then an argument of
// the wrong size. Properties:
//   - A call with an invalid argument (dt not finite and > 0, steps or substeps < 1, a
//     vector or matrix set not of N) throws std::invalid_argument naming the value and rule
//     and changes nothing: states, statuses, A, B, P bit for bit.
//   - Any other call throws nothing; it returns the number of systems it failed. `step` on a
//     ThreadPool of 2 or 3 threads gives the same states, statuses and return value, bit for
//     bit (a batch of 200 or more systems is split into tasks when the steps are many).
//   - A system not stepped (inactive, or its status not ok) keeps x, status, A, B and P bit
//     for bit. A stepped system that ends ok has a finite x (and A, B, P); one that fails
//     keeps its last finite state (step: x finite, or the start state if the first step
//     failed; step_and_jacobians: the start state, A, B and P unchanged); one that left the
//     model's domain (domain_left, the softening spring's |a y| < 1) keeps its last state
//     inside it (or the start state), and one still ok lies inside it.
//   - Each stepped system equals the scalar path on its own system (batch_test.cpp's
//     reference: the scalar stepper step by step, stopped at the first non-finite state or
//     the first outside the domain, as DiscretizedModel stops; for step_and_jacobians the
//     scalar DiscretizedModel): bit for bit, statuses (non_finite or domain_left) included,
//     for the models without transcendental functions (Duffing, the hardening spring with
//     viscous friction: the pack arithmetic rounds as the scalar one, and neither build
//     contracts a * b + c); for the others, whose packs' sin, cos, exp and tanh differ from
//     glibc's by a few ulp, within the batch tests' bounds (kOneStepUlpBound, kLaneUlpBound,
//     kStepJacobianUlpBound) when the system, state, input, dt and steps lie in the envelope
//     those bounds were measured in, and with the same status after a single step anywhere
//     else (a few ulp decide an overflow only within a few ulp of it). Out of the envelope
//     over several steps the distance is not bounded (the steps amplify it), so it is not
//     compared.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <nldyn/batch.hpp>
#include <nldyn/discrete/discretized_model.hpp>

#include "fuzz/fuzz_input.hpp"
#include "support/batch_random_models.hpp"

namespace {

using nldyn::batch::BatchMatrices;
using nldyn::batch::BatchModel;
using nldyn::batch::BatchStates;
using nldyn::batch::LaneStatus;

/// The test ranges of batch_random_models.hpp (uniform(lo, hi) from the bytes) or, when
/// `wild`, now and then any number or any positive scale.
struct FuzzDraw {
  nldyn::fuzz::FuzzInput& in;
  bool wild;
  double uniform(double lo, double hi) {
    if (wild) {
      switch (in.byte() % 8) {
        case 0:
          return in.any_number();
        case 1:
        case 2:
          return in.positive_scale(-4, 4);
        default:
          break;
      }
    }
    return in.in_range(lo, hi);
  }
};

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <int Dim>
bool same_lane(const BatchStates<Dim>& a, const BatchStates<Dim>& b, int i) {
  for (int c = 0; c < Dim; ++c) {
    if (!same_bits(a(i, c), b(i, c))) return false;
  }
  return true;
}

template <int Rows, int Cols>
bool same_lane(const BatchMatrices<Rows, Cols>& a, const BatchMatrices<Rows, Cols>& b, int i) {
  for (int c = 0; c < Cols; ++c) {
    for (int r = 0; r < Rows; ++r) {
      if (!same_bits(a.entry(r, c)[i], b.entry(r, c)[i])) return false;
    }
  }
  return true;
}

template <class Matrix>
bool finite_matrix(const Matrix& a) {
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    for (Eigen::Index r = 0; r < a.rows(); ++r) {
      if (!nldyn::fuzz::finite_bits(a(r, c))) return false;
    }
  }
  return true;
}

template <class Matrix>
bool same_matrix(const Matrix& a, const Matrix& b) {
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    for (Eigen::Index r = 0; r < a.rows(); ++r) {
      if (!same_bits(a(r, c), b(r, c))) return false;
    }
  }
  return true;
}

// The worst ulps() of a against b; column c in ulps of at least column_scale(c) (P's columns:
// parameter_term_scale), or of max(|b|, 1) without a scale.
template <class Matrix, class Scale>
double worst_ulps(const Matrix& a, const Matrix& b, const Scale& column_scale) {
  double worst = 0;
  for (Eigen::Index c = 0; c < a.cols(); ++c) {
    for (Eigen::Index r = 0; r < a.rows(); ++r) {
      const double d = nldyn::test::ulps(a(r, c), b(r, c), column_scale(c));
      worst = d > worst || std::isnan(d) ? d : worst;
    }
  }
  return worst;
}

template <class Matrix>
double worst_ulps(const Matrix& a, const Matrix& b) {
  return worst_ulps(a, b, [](Eigen::Index) { return 0.0; });
}

template <class Vector>
bool all_within(const Vector& v, double bound) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!(std::abs(v(i)) <= bound)) return false;
  }
  return true;
}

// The models whose f has no transcendental function: their lanes round as the scalar path.
template <class Model>
constexpr bool exact_model() {
  return std::is_same_v<Model, nldyn::Duffing<double>> ||
         std::is_same_v<Model, nldyn::test::HardeningViscous>;
}

template <class Model>
struct Batch {
  static constexpr int nx = Model::state_dim;
  static constexpr int nu = Model::input_dim;
  static constexpr int np = Model::parameter_dim;
  std::vector<Model> models;
  BatchModel<Model> model;
  BatchStates<nx> x;
  BatchStates<nu> u;
  std::vector<LaneStatus> status;
  std::vector<unsigned char> active;
  bool masked;
  BatchMatrices<nx, nx> a;
  BatchMatrices<nx, nu> b;
  BatchMatrices<nx, np> p;
};

// The envelope the tests' bounds were measured in: the test ranges of the parameters, states
// in [-1.5, 1.5], inputs in [-1, 1], dt <= 0.05 (one step; step_and_jacobians: up to 3
// substeps). kLaneUlpBound holds for every model and method over 50 steps of 0.01 (the tests'
// check_model); over longer times the unstable systems (the upright cart-poles) amplify the
// lanes' few ulp exponentially (300 ulps after 42 steps of 0.05 were seen), so compare_step
// takes dt <= 0.01 for more than one step.
template <class Model>
bool in_envelope(bool tame_parameters, const typename Model::State& x,
                 const typename Model::Input& u, double dt) {
  return tame_parameters && all_within(x, 1.5) && all_within(u, 1.0) && dt <= 0.05;
}

// What a call is handed: a size that is not N for one argument (misuse), dt, steps.
struct Call {
  int kind;  // 0 step, 1 step_and_jacobians, 2 with P
  double dt;
  int steps;
  int misuse;   // 0 none; 1 x, 2 u, 3 status, 4 active, 5 A, 6 B, 7 P
  int threads;  // step only: 0, or the same call on a pool of 2 or 3 threads as well
};

template <class Method, class Model>
int call_batch(Batch<Model>& s, const Call& call) {
  using nldyn::batch::step_and_jacobians;
  const int n = s.model.size();
  const int wrong = n + 1;
  BatchStates<Model::state_dim> x_wrong(wrong);
  BatchStates<Model::input_dim> u_wrong(wrong);
  std::vector<LaneStatus> status_wrong(static_cast<std::size_t>(wrong));
  std::vector<unsigned char> active_wrong(static_cast<std::size_t>(wrong), 1);
  BatchMatrices<Model::state_dim, Model::state_dim> a_wrong(wrong);
  BatchMatrices<Model::state_dim, Model::input_dim> b_wrong(wrong);
  BatchMatrices<Model::state_dim, Model::parameter_dim> p_wrong(wrong);
  auto& x = call.misuse == 1 ? x_wrong : s.x;
  const auto& u = call.misuse == 2 ? u_wrong : s.u;
  auto& status = call.misuse == 3 ? status_wrong : s.status;
  const std::vector<unsigned char>* active =
      call.misuse == 4 ? &active_wrong : (s.masked ? &s.active : nullptr);
  auto& a = call.misuse == 5 ? a_wrong : s.a;
  auto& b = call.misuse == 6 ? b_wrong : s.b;
  auto& p = call.misuse == 7 ? p_wrong : s.p;
  switch (call.kind) {
    case 0:
      return nldyn::batch::BatchStepper<Method>::step(s.model, x, u, call.dt, call.steps, status,
                                                      active);
    case 1:
      return step_and_jacobians<Method>(s.model, x, u, call.dt, a, b, status, active, call.steps);
    default:
      return step_and_jacobians<Method>(s.model, x, u, call.dt, a, b, p, status, active,
                                        call.steps);
  }
}

// False when the model declares a domain and x lies outside it.
template <class Model>
bool inside(const Model& model, const typename Model::State& x) {
  if constexpr (nldyn::has_domain_v<Model>) {
    return model.in_domain(x);
  } else {
    (void)model;
    (void)x;
    return true;
  }
}

// The lane status DiscretizedModel's status stands for.
LaneStatus lane_status(nldyn::IntegrationStatus status) {
  switch (status) {
    case nldyn::IntegrationStatus::success:
      return LaneStatus::ok;
    case nldyn::IntegrationStatus::domain_left:
      return LaneStatus::domain_left;
    default:
      return LaneStatus::non_finite;
  }
}

std::string status_name(LaneStatus status) {
  return status == LaneStatus::ok           ? "ok"
         : status == LaneStatus::non_finite ? "non_finite"
                                            : "domain_left";
}

// One stepped system of a `step` call against the scalar path.
template <class Method, class Model>
void compare_step(const Batch<Model>& s, int i, const typename Model::State& x0, const Call& call,
                  bool envelope) {
  using State = typename Model::State;
  const auto& model = s.models[static_cast<std::size_t>(i)];
  const auto u = s.u.get(i);
  State reference = x0;
  LaneStatus expected = LaneStatus::ok;
  for (int k = 0; k < call.steps; ++k) {
    const State next = nldyn::test::scalar_steps<Method>(model, reference, u, call.dt, 1);
    if (!nldyn::fuzz::finite_vector(next)) {
      expected = LaneStatus::non_finite;
      break;
    }
    if (!inside(model, next)) {
      expected = LaneStatus::domain_left;
      break;
    }
    reference = next;
  }
  const LaneStatus status = s.status[static_cast<std::size_t>(i)];
  const State x = s.x.get(i);
  const std::string lane = "system " + std::to_string(i) + ": ";
  const std::string statuses =
      " (batch " + status_name(status) + ", scalar path " + status_name(expected) + ")";
  if (exact_model<Model>()) {
    NLDYN_FUZZ_CHECK(status == expected, lane +
                                             "the batch and the scalar path disagree on "
                                             "the failure (exact model)" +
                                             statuses);
    NLDYN_FUZZ_CHECK(same_matrix(x, reference),
                     lane + "the state differs from the scalar path's (exact model)");
  } else if (envelope && (call.steps == 1 || (call.dt <= 0.01 && call.steps <= 50))) {
    // Leaving the domain is no failure of the arithmetic: both paths stop at the same step.
    NLDYN_FUZZ_CHECK(expected != LaneStatus::non_finite && status != LaneStatus::non_finite,
                     lane + "a failure inside the tests' envelope" + statuses);
    NLDYN_FUZZ_CHECK(
        status == expected,
        lane + "the batch and the scalar path disagree on leaving the domain" + statuses);
    const double bound =
        call.steps == 1 ? nldyn::test::kOneStepUlpBound : nldyn::test::kLaneUlpBound;
    const double distance = worst_ulps(x, reference);
    NLDYN_FUZZ_CHECK(distance <= bound, lane + "the state is " + std::to_string(distance) +
                                            " ulps from the scalar path's");
  } else if (call.steps == 1) {
    NLDYN_FUZZ_CHECK(status == expected, lane +
                                             "the batch and the scalar path disagree on the "
                                             "failure of one step" +
                                             statuses);
  }
}

// One stepped system of a step_and_jacobians call against the scalar DiscretizedModel.
template <class Method, class Model>
void compare_jacobians(const Batch<Model>& s, int i, const typename Model::State& x0,
                       const Call& call, bool envelope) {
  using Scalar = typename nldyn::batch::detail::TangentMethod<Method>::type;
  const nldyn::DiscretizedModel<Scalar, Model> plant(s.models[static_cast<std::size_t>(i)], call.dt,
                                                     call.steps);
  // With P only when the call asked for it: P may overflow where A and B do not.
  const bool with_p = call.kind == 2;
  auto reference = plant.step_and_jacobians(x0, s.u.get(i), nldyn::parameter_jacobian);
  if (!with_p) {
    const auto without_p = plant.step_and_jacobians(x0, s.u.get(i));
    reference.status = without_p.status;
    reference.x = without_p.x;
    reference.A = without_p.A;
    reference.B = without_p.B;
  }
  const LaneStatus status = s.status[static_cast<std::size_t>(i)];
  const LaneStatus expected = lane_status(reference.status);
  const bool batch_ok = status == LaneStatus::ok;
  const std::string lane = "system " + std::to_string(i) + ": ";
  const std::string statuses = " (batch " + status_name(status) + ", DiscretizedModel " +
                               nldyn::to_string(reference.status) + ")";
  const auto x = s.x.get(i);
  const auto a = s.a.get(i);
  const auto b = s.b.get(i);
  const auto p = s.p.get(i);
  if (exact_model<Model>()) {
    NLDYN_FUZZ_CHECK(
        status == expected,
        lane + "the batch and DiscretizedModel disagree on the failure (exact model)" + statuses);
    if (batch_ok) {
      NLDYN_FUZZ_CHECK(same_matrix(x, reference.x) && same_matrix(a, reference.A) &&
                           same_matrix(b, reference.B) && (!with_p || same_matrix(p, reference.P)),
                       lane + "x+, A, B or P differ from DiscretizedModel's (exact model)");
    }
  } else if (envelope && call.steps <= 3) {
    // Leaving the domain is no failure of the arithmetic: both stop at the same substep.
    NLDYN_FUZZ_CHECK(status != LaneStatus::non_finite && expected != LaneStatus::non_finite,
                     lane + "a failure inside the tests' envelope" + statuses);
    NLDYN_FUZZ_CHECK(
        status == expected,
        lane + "the batch and DiscretizedModel disagree on leaving the domain" + statuses);
    if (!batch_ok) return;  // x, A, B and P kept: checked by run_call
    double distance = std::max(
        {worst_ulps(x, reference.x), worst_ulps(a, reference.A), worst_ulps(b, reference.B)});
    if (with_p) {
      const auto& model = s.models[static_cast<std::size_t>(i)];
      const auto scale =
          nldyn::test::parameter_term_scale(model, x0, reference.x, s.u.get(i), call.dt);
      distance = std::max(distance, worst_ulps(p, reference.P, scale));
    }
    NLDYN_FUZZ_CHECK(
        distance <= nldyn::test::kStepJacobianUlpBound,
        lane + "x+, A, B or P are " + std::to_string(distance) + " ulps from DiscretizedModel's");
  } else if (call.steps == 1) {
    NLDYN_FUZZ_CHECK(
        status == expected,
        lane + "the batch and DiscretizedModel disagree on the failure of one step" + statuses);
  }
}

template <class Method, class Model>
void run_call(Batch<Model>& s, const Call& call, bool tame_parameters) {
  const int n = s.model.size();
  const BatchStates<Model::state_dim> x0 = s.x;
  std::vector<LaneStatus> status0 = s.status;
  const std::vector<LaneStatus> status_before = s.status;
  const auto a0 = s.a;
  const auto b0 = s.b;
  const auto p0 = s.p;
  const bool invalid = !(call.dt > 0 && std::isfinite(call.dt)) || call.steps < 1 || call.misuse;
  const auto unchanged = [&](int i) {
    return same_lane(s.x, x0, i) && same_lane(s.a, a0, i) && same_lane(s.b, b0, i) &&
           same_lane(s.p, p0, i);
  };
  int failed = 0;
  try {
    failed = call_batch<Method>(s, call);
    NLDYN_FUZZ_CHECK(!invalid, "an invalid call did not throw (dt " + std::to_string(call.dt) +
                                   ", steps " + std::to_string(call.steps) + ", misuse " +
                                   std::to_string(call.misuse) + ")");
  } catch (const std::invalid_argument& error) {
    NLDYN_FUZZ_CHECK(invalid, std::string("a valid call threw: ") + error.what());
    nldyn::fuzz::check_refusal(error, "nldyn::batch::");
    NLDYN_FUZZ_CHECK(s.status == status0, std::string("a refused call changed the statuses (") +
                                              std::to_string(status0.size()) + " before, " +
                                              std::to_string(s.status.size()) +
                                              " after): " + error.what());
    for (int i = 0; i < n; ++i) {
      NLDYN_FUZZ_CHECK(unchanged(i), "a refused call changed system " + std::to_string(i));
    }
    return;
  }
  if (status0.empty()) status0.assign(static_cast<std::size_t>(n), LaneStatus::ok);
  NLDYN_FUZZ_CHECK(s.status.size() == static_cast<std::size_t>(n), "not one status per system");
  int newly_failed = 0;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const std::string lane = "system " + std::to_string(i) + ": ";
    const bool stepped = (!s.masked || s.active[k] != 0) && status0[k] == LaneStatus::ok;
    if (!stepped) {
      NLDYN_FUZZ_CHECK(s.status[k] == status0[k] && unchanged(i),
                       lane + "a system not stepped changed");
      continue;
    }
    const bool ok = s.status[k] == LaneStatus::ok;
    newly_failed += ok ? 0 : 1;
    // Every step's state is tested: a stepped system still ok lies inside the domain.
    NLDYN_FUZZ_CHECK(!ok || inside(s.models[k], s.x.get(i)),
                     lane + "ok, but outside the model's domain");
    if (s.status[k] == LaneStatus::domain_left) {
      NLDYN_FUZZ_CHECK(nldyn::has_domain_v<Model>,
                       lane + "domain_left for a model without a domain");
      NLDYN_FUZZ_CHECK(inside(s.models[k], s.x.get(i)) || same_lane(s.x, x0, i),
                       lane + "domain_left, but not the last state inside the domain");
    }
    if (call.kind == 0) {
      NLDYN_FUZZ_CHECK(same_lane(s.a, a0, i) && same_lane(s.b, b0, i) && same_lane(s.p, p0, i),
                       lane + "step changed A, B or P");
      NLDYN_FUZZ_CHECK(ok ? nldyn::fuzz::finite_vector(s.x.get(i))
                          : nldyn::fuzz::finite_vector(s.x.get(i)) || same_lane(s.x, x0, i),
                       lane + "not the last finite state");
    } else if (ok) {
      NLDYN_FUZZ_CHECK(nldyn::fuzz::finite_vector(s.x.get(i)) && finite_matrix(s.a.get(i)) &&
                           finite_matrix(s.b.get(i)) &&
                           (call.kind == 1 || finite_matrix(s.p.get(i))),
                       lane + "an ok system has a non-finite x, A, B or P");
      if (call.kind == 1) {
        NLDYN_FUZZ_CHECK(same_lane(s.p, p0, i), lane + "P changed without being asked for");
      }
    } else {
      NLDYN_FUZZ_CHECK(unchanged(i), lane + "a failed step changed x, A, B or P");
    }
    const auto start = x0.get(i);
    const bool envelope = in_envelope<Model>(tame_parameters, start, s.u.get(i), call.dt);
    if (call.kind == 0) {
      compare_step<Method>(s, i, start, call, envelope);
    } else {
      compare_jacobians<Method>(s, i, start, call, envelope);
    }
  }
  if (call.threads > 0) {
    // The same call on a pool: the same states, statuses and return value, bit for bit.
    static nldyn::ThreadPool two(2);
    static nldyn::ThreadPool three(3);
    BatchStates<Model::state_dim> x = x0;
    std::vector<LaneStatus> status = status_before;
    const int pool_failed = nldyn::batch::BatchStepper<Method>::step(
        call.threads == 2 ? two : three, s.model, x, s.u, call.dt, call.steps, status,
        s.masked ? &s.active : nullptr);
    NLDYN_FUZZ_CHECK(
        pool_failed == failed && status == s.status,
        "the call on a pool of " + std::to_string(call.threads) + " threads failed other systems");
    for (int i = 0; i < n; ++i) {
      NLDYN_FUZZ_CHECK(same_lane(x, s.x, i),
                       "the call on a pool of " + std::to_string(call.threads) +
                           " threads gave system " + std::to_string(i) + " another state");
    }
  }
  NLDYN_FUZZ_CHECK(failed == newly_failed, "the call returned " + std::to_string(failed) +
                                               " failures, " + std::to_string(newly_failed) +
                                               " systems failed");
}

template <class Vector>
void fill(nldyn::fuzz::FuzzInput& in, Vector& v, bool tame, double tame_scale, double wild_scale) {
  for (Eigen::Index c = 0; c < v.size(); ++c) {
    if (tame) {
      v(c) = in.in_range(-tame_scale, tame_scale);
    } else {
      v(c) = in.byte() % 4 == 0 ? in.any_number() : in.in_range(-wild_scale, wild_scale);
    }
  }
}

template <class Method, class Model>
void fuzz_batch(nldyn::fuzz::FuzzInput& in, int n, bool tame) {
  std::vector<Model> models;
  FuzzDraw draw{in, !tame};
  try {
    for (int i = 0; i < n; ++i) {
      models.push_back(nldyn::test::random_model(draw, static_cast<const Model*>(nullptr)));
    }
  } catch (const std::invalid_argument& error) {
    nldyn::fuzz::check_refusal(error, "parameter");
    return;
  }
  Batch<Model> s{models,
                 BatchModel<Model>(models),
                 BatchStates<Model::state_dim>(n),
                 BatchStates<Model::input_dim>(n),
                 {},
                 {},
                 false,
                 BatchMatrices<Model::state_dim, Model::state_dim>(n),
                 BatchMatrices<Model::state_dim, Model::input_dim>(n),
                 BatchMatrices<Model::state_dim, Model::parameter_dim>(n)};
  for (int i = 0; i < n; ++i) {
    typename Model::State x;
    typename Model::Input u;
    fill(in, x, tame, 1.5, 3.0);
    fill(in, u, tame, 1.0, 5.0);
    s.x.set(i, x);
    s.u.set(i, u);
  }
  const std::uint8_t masks = in.byte();
  if (masks % 3 != 0) s.status.assign(static_cast<std::size_t>(n), LaneStatus::ok);
  if (masks % 3 == 2) {
    for (auto& status : s.status) {
      if (in.byte() % 8 == 0) status = LaneStatus::non_finite;
    }
  }
  s.masked = (masks / 3) % 2 == 1;
  if (s.masked) {
    s.active.resize(static_cast<std::size_t>(n));
    for (auto& flag : s.active) flag = in.byte() % 4 != 0 ? 1 : 0;
  }
  const int calls = 1 + static_cast<int>(in.index(3));
  for (int c = 0; c < calls; ++c) {
    Call call{};
    call.kind = static_cast<int>(in.index(3));
    const std::uint8_t form = in.byte();
    if (tame && form % 8 != 0) {
      call.dt = in.in_range(0.001, 0.05);
    } else {
      call.dt = form % 2 == 0 ? in.positive_scale(-6, 1) : in.any_number();
    }
    const std::uint8_t count = in.byte();
    if (count % 8 == 0) {
      call.steps = static_cast<int>(in.index(4)) - 2;  // -2 ... 1
    } else if (call.kind == 0) {
      call.steps = 1 + static_cast<int>(in.index(count % 2 == 0 ? 50 : 4));
    } else {
      call.steps = 1 + static_cast<int>(in.index(3));
    }
    call.misuse = in.byte() % 16 == 0 ? 1 + static_cast<int>(in.index(7)) : 0;
    if (call.kind != 2 && call.misuse == 7) call.misuse = 0;
    const int threads = in.byte() % 4;
    call.threads = call.kind == 0 && threads >= 2 ? threads : 0;
    if (call.kind == 0 && (call.misuse == 5 || call.misuse == 6)) call.misuse = 0;
    nldyn::fuzz::input_trace() += "| call " + std::to_string(c) + " kind " +
                                  std::to_string(call.kind) + " dt " + std::to_string(call.dt) +
                                  " steps " + std::to_string(call.steps) + " misuse " +
                                  std::to_string(call.misuse) + " | ";
    run_call<Method>(s, call, tame);
    // Between calls: now and then the failed systems are reset to ok (their state is the
    // last finite one, so they are stepped again from there).
    if (in.byte() % 4 == 0) {
      for (auto& status : s.status) status = LaneStatus::ok;
    }
  }
}

template <class Visitor>
void visit_batch_method(std::size_t index, Visitor&& visitor) {
  namespace t = nldyn::tableaus;
  switch (index % 7) {
    case 0:
      return visitor(t::Euler{});
    case 1:
      return visitor(t::Heun{});
    case 2:
      return visitor(t::Midpoint{});
    case 3:
      return visitor(t::Ralston3{});
    case 4:
      return visitor(t::ClassicRungeKutta4{});
    case 5:
      return visitor(t::ThreeEighthsRule{});
    default:
      return visitor(nldyn::SemiImplicitEuler{});
  }
}

template <class Visitor>
void visit_batch_model(std::size_t index, Visitor&& visitor) {
  switch (index % 7) {
    case 0:
      return visitor(static_cast<const nldyn::Pendulum<double>*>(nullptr));
    case 1:
      return visitor(static_cast<const nldyn::CartPole<double>*>(nullptr));
    case 2:
      return visitor(static_cast<const nldyn::CartPoleReduced<double>*>(nullptr));
    case 3:
      return visitor(static_cast<const nldyn::Duffing<double>*>(nullptr));
    case 4:
      return visitor(static_cast<const nldyn::test::HardeningViscous*>(nullptr));
    case 5:
      return visitor(static_cast<const nldyn::test::SofteningRegularized*>(nullptr));
    default:
      return visitor(static_cast<const nldyn::test::LinearStribeck*>(nullptr));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nldyn::fuzz::FuzzInput in(data, size);
  const std::size_t kind = in.index(7);
  const std::size_t method = in.index(7);
  // N up to 69, or (index 69) 200 to 399: enough systems for a pool to split the batch.
  int n = 1 + static_cast<int>(in.index(70));
  if (n == 70) n = 200 + static_cast<int>(in.index(200));
  const bool tame = in.boolean();
  nldyn::fuzz::input_trace() = "model " + std::to_string(kind) + ", method " +
                               std::to_string(method) + ", N " + std::to_string(n) +
                               (tame ? ", test ranges: " : ", anything: ");
  visit_batch_model(kind, [&](auto model_tag) {
    using Model = std::remove_cv_t<std::remove_pointer_t<decltype(model_tag)>>;
    visit_batch_method(method, [&](auto m) { fuzz_batch<decltype(m), Model>(in, n, tame); });
  });
  return 0;
}
