// SPDX-License-Identifier: MIT
// Fuzz: discretised models and forward sensitivities, on the pendulum, the cart-poles and
// Duffing with arbitrary parameters (model_zoo.hpp's smooth models).
//   - DiscretizedModel under every fixed-step method, with any h and substeps, stepped from
//     any state and input (NaN, inf, 1e300 among them): `step` and `step_and_jacobians` (with
//     and without P) agree on whether the step stands (a step that stands may still have
//     a tangent that overflows: non_finite_sensitivity) and on x+; a step that stands has
//     finite x+, A, B (and P); a refused one returns the start x with A = I, B = 0, P = 0.
//   - integrate_sensitivities with one method per tangent engine (explicit fixed and adaptive,
//     Rosenbrock, Radau IIA), from arbitrary intervals, tolerances and t_eval: the result is
//     honest (check_result), its sensitivities are finite whatever the status, and a
//     successful run has one set per t_eval sample.
// Misuse must be std::invalid_argument naming the value and rule.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <nldyn/nldyn.hpp>

#include "fuzz/fuzz_input.hpp"
#include "fuzz/fuzz_systems.hpp"
#include "fuzz/methods.hpp"
#include "fuzz/model_zoo.hpp"

namespace {

template <class Vector>
bool close(const Vector& a, const Vector& b) {
  return ((a - b).array().abs() <= 1e-9 * (1.0 + b.array().abs())).all();
}

template <class Jacobians, class State>
void check_refused_step(const Jacobians& j, const State& x) {
  NLDYN_FUZZ_CHECK((j.x.array() == x.array()).all() || !nldyn::fuzz::finite_vector(x),
                   "a refused step did not return its start state");
  NLDYN_FUZZ_CHECK(j.A.isIdentity(0.0) && j.B.isZero(0.0),
                   "a refused step did not return A = I and B = 0");
}

template <class Method, class Model>
void step_discretized(const Method& /*method*/, const Model& model, nldyn::fuzz::FuzzInput& in) {
  const double h = in.boolean() ? in.positive_scale(-6, 1) : in.any_number();
  const int substeps = static_cast<int>(in.index(12)) - 1;
  const nldyn::DiscretizedModel<Method, Model> plant(model, h, substeps);
  using State = typename Model::State;
  using Input = typename Model::Input;
  const auto x = nldyn::fuzz::make_state<State>(in, 3.0);
  const auto u = nldyn::fuzz::make_state<Input>(in, 5.0);
  const auto plain = plant.step(x, u);
  const auto with_jacobians = plant.step_and_jacobians(x, u);
  const auto with_parameters = plant.step_and_jacobians(x, u, nldyn::parameter_jacobian);
  const bool stands = plain.status == nldyn::IntegrationStatus::success;
  // Both refuse or both stand. The reason may differ: the tangent may overflow before the
  // state does (non_finite_sensitivity), and an implicit stage iterated on dual numbers may
  // fail to converge where the plain one met a non-finite value first.
  for (const auto status : {with_jacobians.status, with_parameters.status}) {
    const bool refused = status != nldyn::IntegrationStatus::success;
    NLDYN_FUZZ_CHECK(
        stands ? (!refused || status == nldyn::IntegrationStatus::non_finite_sensitivity) : refused,
        std::string("step and step_and_jacobians disagree: ") + nldyn::to_string(plain.status) +
            " vs " + nldyn::to_string(status));
  }
  if (stands) {
    NLDYN_FUZZ_CHECK(nldyn::fuzz::finite_vector(plain.x), "a step that stands is not finite");
  } else {
    NLDYN_FUZZ_CHECK((plain.x.array() == x.array()).all() || !nldyn::fuzz::finite_vector(x),
                     "a refused step did not return its start state");
  }
  if (with_jacobians.status == nldyn::IntegrationStatus::success) {
    NLDYN_FUZZ_CHECK(close(with_jacobians.x, plain.x), "step_and_jacobians' x+ is not step's");
    NLDYN_FUZZ_CHECK(nldyn::fuzz::finite_vector(with_jacobians.A) &&
                         nldyn::fuzz::finite_vector(with_jacobians.B),
                     "a step that stands has non-finite A or B");
  } else {
    check_refused_step(with_jacobians, x);
  }
  if (with_parameters.status == nldyn::IntegrationStatus::success) {
    NLDYN_FUZZ_CHECK(nldyn::fuzz::finite_vector(with_parameters.P),
                     "a step that stands has a non-finite P");
  } else {
    check_refused_step(with_parameters, x);
    NLDYN_FUZZ_CHECK(with_parameters.P.isZero(0.0), "a refused step did not return P = 0");
  }
}

template <class Result>
void check_sensitivities(const Result& run, const nldyn::IntegrateOptions<double>& options) {
  auto finite = [](const auto& s) {
    return nldyn::fuzz::finite_vector(s.S_x) && nldyn::fuzz::finite_vector(s.S_u);
  };
  const std::string status = nldyn::to_string(run.status);
  NLDYN_FUZZ_CHECK(finite(run.sensitivities),
                   "the sensitivities at the last point are not finite (" + status + ")");
  for (const auto& s : run.sample_sensitivities) {
    NLDYN_FUZZ_CHECK(finite(s), "sample sensitivities are not finite (" + status + ")");
  }
  if (run.status == nldyn::IntegrationStatus::success) {
    NLDYN_FUZZ_CHECK(run.sample_sensitivities.size() == options.t_eval.size(),
                     "a successful run has not one set of sensitivities per t_eval sample");
  }
}

template <class Method, class Model>
void integrate_with_sensitivities(const Method& method, const Model& model,
                                  nldyn::fuzz::FuzzInput& in) {
  const nldyn::fuzz::Interval interval = nldyn::fuzz::make_interval(in);
  nldyn::IntegrateOptions<double> options = nldyn::fuzz::make_options(in, interval);
  options.record_steps = false;  // the sensitivities follow t_eval only
  using State = typename Model::State;
  using Input = typename Model::Input;
  const auto x0 = nldyn::fuzz::make_state<State>(in, 3.0);
  const auto u = nldyn::fuzz::make_state<Input>(in, 5.0);
  nldyn::SensitivityOptions sensitivity_options;
  sensitivity_options.error_control = in.boolean();
  if (in.boolean()) {
    const auto run = nldyn::integrate_sensitivities(method, model, u, x0, interval.t0, interval.t1,
                                                    options, sensitivity_options);
    nldyn::fuzz::check_result(run, interval.t0, interval.t1, options.max_steps);
    check_sensitivities(run, options);
  } else {
    const auto run =
        nldyn::integrate_sensitivities(method, model, u, x0, interval.t0, interval.t1, options,
                                       sensitivity_options, nldyn::parameter_jacobian);
    nldyn::fuzz::check_result(run, interval.t0, interval.t1, options.max_steps);
    check_sensitivities(run, options);
    NLDYN_FUZZ_CHECK(nldyn::fuzz::finite_vector(run.sensitivities.S_p),
                     "the parameter sensitivities are not finite");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nldyn::fuzz::FuzzInput in(data, size);
  const bool sensitivities = in.boolean();
  const std::size_t method = in.index(sensitivities ? 6 : nldyn::fuzz::kFixedStepMethods);
  const std::size_t kind = in.index(nldyn::fuzz::kOtherModels);
  nldyn::fuzz::input_trace() = std::string(sensitivities ? "sensitivities" : "discretised") +
                               ", method " + std::to_string(method) + ", model kind " +
                               std::to_string(kind) + ": ";
  // Parameters mostly plausible, now and then anything at all.
  auto next = [&in] { return in.byte() % 8 != 0 ? in.positive_scale(-2, 2) : in.any_number(); };
  try {
    nldyn::fuzz::visit_smooth_model(kind, next, [&](const auto& model) {
      if (sensitivities) {
        nldyn::fuzz::visit_sensitivity_method(
            method, [&](auto m) { integrate_with_sensitivities(m, model, in); });
      } else {
        nldyn::fuzz::visit_fixed_step_method(method,
                                             [&](auto m) { step_discretized(m, model, in); });
      }
    });
  } catch (const std::invalid_argument& error) {
    // From a model's constructor ("parameter") or from nldyn::DiscretizedModel or
    // nldyn::integrate_sensitivities.
    const bool from_library = std::string(error.what()).find("nldyn::") != std::string::npos;
    nldyn::fuzz::check_refusal(error, from_library ? "nldyn::" : "parameter");
  }
  return 0;
}
