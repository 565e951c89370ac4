// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Forward sensitivities of an integration: with the input u held constant, the run also
/// returns S_x = dx(t)/dx0, S_u = dx(t)/du and, on request, S_p = dx(t)/dp (the model's
/// parameter vector) at the final time and at every `t_eval` sample:
///
///     auto run = nldyn::integrate_sensitivities(nldyn::DormandPrince54{}, pendulum, u, x0,
///                                               0.0, 10.0, options);
///     run.x, run.sensitivities.S_x, run.sample_sensitivities[i].S_u
///
/// The sensitivities are the derivatives of the discrete solution on the accepted step
/// sequence (internal differentiation through each step's stages, with the model's analytic
/// Jacobians; at samples, the derivative of the method's interpolant), so they agree with
/// the derivative of the same computation to rounding, and with the exact flow's
/// sensitivities to the accuracy of the run. The steps are those of the run without
/// sensitivities unless `SensitivityOptions::error_control` puts the sensitivities' error in
/// the error test (CVODES's errconS). For the explicit Runge-Kutta methods, adaptive and
/// fixed-step, and for the Rosenbrock methods (Rodas4, Rodas5P), whose step contains df/dx and
/// is differentiated on dual numbers (rosenbrock_sensitivity_stepper.hpp; the model must be
/// templated on its scalar, `cast<AD>()`), and for RadauIIA5, whose converged collocation
/// system is differentiated by the implicit-function theorem (radau_sensitivity_stepper.hpp). A
/// step whose sensitivities are not finite is refused like a non-finite state; a run that ends for
/// that reason has status `non_finite_sensitivity` and the last point where state and sensitivities
/// were finite.

#include <vector>

#include "nldyn/discrete/detail/radau_sensitivity_stepper.hpp"
#include "nldyn/discrete/detail/rosenbrock_sensitivity_stepper.hpp"
#include "nldyn/discrete/detail/sensitivity_stepper.hpp"
#include "nldyn/discrete/discretized_model.hpp"
#include "nldyn/discrete/tangent.hpp"
#include "nldyn/integrators/detail/step_loop.hpp"
#include "nldyn/integrators/detail/validation.hpp"
#include "nldyn/integrators/integrate_options.hpp"
#include "nldyn/integrators/integration_result.hpp"
#include "nldyn/integrators/output/events.hpp"
#include "nldyn/integrators/output/observer.hpp"
#include "nldyn/systems/closed_system.hpp"

namespace nldyn {

/// How the sensitivities take part in the run.
struct SensitivityOptions {
  /// Include the sensitivities' embedded error in the step's error test, with the
  /// tolerances of their state component (CVODES's errconS = true). Off: the step sequence is
  /// that of the run without sensitivities.
  bool error_control = false;
};

namespace detail {
template <class Model, bool WithParameters>
struct ParameterSensitivityMember {};
template <class Model>
struct ParameterSensitivityMember<Model, true> {
  /// S_p = dx/dp, in the order of the model's parameter vector.
  Eigen::Matrix<typename Model::Scalar, Model::state_dim, ModelParameterDim<Model>::value> S_p;
};
}  // namespace detail

/// S_x = dx/dx0, S_u = dx/du and, when `WithParameters`, S_p = dx/dp at one time.
template <class Model, bool WithParameters>
struct Sensitivities : detail::ParameterSensitivityMember<Model, WithParameters> {
  typename Model::StateJacobian S_x;
  typename Model::InputJacobian S_u;

  template <class Tangent>
  static Sensitivities from(const Tangent& tangent) {
    constexpr int n = Model::state_dim;
    constexpr int m = Model::input_dim;
    Sensitivities s;
    s.S_x = tangent.template leftCols<n>();
    s.S_u = tangent.template middleCols<m>(n);
    if constexpr (WithParameters) {
      s.S_p = tangent.template rightCols<detail::ModelParameterDim<Model>::value>();
    }
    return s;
  }
};

/// An integration with its sensitivities at `t` and at each sample of `trajectory`.
template <class Model, bool WithParameters>
struct SensitivityResult : IntegrationResult<typename Model::State> {
  Sensitivities<Model, WithParameters> sensitivities;
  std::vector<Sensitivities<Model, WithParameters>> sample_sensitivities;
};

namespace detail {
/// The forward-sensitivity stepper of each method family that has one.
template <class Method, class Model, TangentColumns Columns>
struct SensitivityStepperOf {
  static_assert(sizeof(Method) == 0,
                "integrate_sensitivities supports the explicit Runge-Kutta methods, the "
                "Rosenbrock methods (Rodas4, Rodas5P) and RadauIIA5");
};
template <class Tableau, class Model, TangentColumns Columns>
struct SensitivityStepperOf<ExplicitRungeKutta<Tableau>, Model, Columns> {
  using type = SensitivityStepper<Tableau, Model, Columns>;
};
template <class Tableau, class Model, TangentColumns Columns>
struct SensitivityStepperOf<Rosenbrock<Tableau>, Model, Columns> {
  using type = RosenbrockSensitivityStepper<Tableau, Model, Columns>;
};
template <class Model, TangentColumns Columns>
struct SensitivityStepperOf<RadauIIA5, Model, Columns> {
  using type = RadauSensitivityStepper<Model, Columns>;
};

/// A t_eval sample whose interpolated tangent overflowed inside a finite step (finite T at
/// both ends, as RELIABILITY.md #14 for states): the run ends with non_finite_sensitivity at
/// that sample's time; the last good point is the sample before it (or t0), with the
/// trajectory and the sensitivities up to there. `result.sample_sensitivities` holds the
/// finite samples.
template <class Result, class Scalar, class State, class Initial>
void end_at_last_finite_sample(Result& result, const Scalar& t0, const State& x0,
                               const std::vector<Scalar>& t_eval, const Initial& initial) {
  const std::size_t good = result.sample_sensitivities.size();
  result.status = IntegrationStatus::non_finite_sensitivity;
  result.failure_time = t_eval[good];
  const Scalar t_good = good > 0 ? t_eval[good - 1] : t0;
  const bool forward = result.failure_time > t0;
  std::size_t kept = 0;
  while (kept < result.trajectory.size() && (forward ? result.trajectory.times[kept] <= t_good
                                                     : result.trajectory.times[kept] >= t_good)) {
    ++kept;
  }
  result.trajectory.times.resize(kept);
  result.trajectory.states.resize(kept, x0);
  result.t = t_good;
  if (good > 0) {
    result.x = result.trajectory.states[kept - 1];
    result.sensitivities = result.sample_sensitivities[good - 1];
  } else {
    result.x = x0;
    result.sensitivities = initial;
  }
}

template <TangentColumns Columns, class Method, class Model>
SensitivityResult<Model, Columns == TangentColumns::state_input_and_parameters>
integrate_sensitivities(const Method& /*method*/, const Model& model,
                        const typename Model::Input& u, const typename Model::State& x0,
                        const typename Model::Scalar& t0, const typename Model::Scalar& t1,
                        const IntegrateOptions<typename Model::Scalar>& options,
                        const SensitivityOptions& sensitivity_options) {
  constexpr bool with_parameters = Columns == TangentColumns::state_input_and_parameters;
  using State = typename Model::State;
  validate_interval(t0, t1, x0);
  validate_t_eval(options, t0, t1);
  const ClosedSystem<Model, ConstantInput<typename Model::Input>> system(
      model, ConstantInput<typename Model::Input>{u});
  typename SensitivityStepperOf<Method, Model, Columns>::type stepper(
      options, x0, model, u, t0, sensitivity_options.error_control);
  NoObserver no_observer;
  EventSet<> no_events;
  SensitivityResult<Model, with_parameters> result;
  static_cast<IntegrationResult<State>&>(result) =
      step_loop_with(stepper, system, x0, t0, t1, options, no_observer, no_events);
  const auto& record = stepper.record();
  if (result.status == IntegrationStatus::non_finite_state && record.tangent_refused()) {
    result.status = IntegrationStatus::non_finite_sensitivity;
  }
  result.sensitivities = Sensitivities<Model, with_parameters>::from(record.tangent());
  result.sample_sensitivities.reserve(record.samples().size());
  for (const auto& tangent : record.samples()) {
    if (!all_finite(tangent)) {
      end_at_last_finite_sample(
          result, t0, x0, options.t_eval,
          Sensitivities<Model, with_parameters>::from(TangentLayout<Model, Columns>::initial()));
      break;
    }
    result.sample_sensitivities.push_back(Sensitivities<Model, with_parameters>::from(tangent));
  }
  return result;
}
}  // namespace detail

/// Integrates `model` under the constant input u from (t0, x0) to t1 with an explicit
/// Runge-Kutta, a Rosenbrock or the Radau IIA `method`, returning S_x = dx/dx0 and S_u = dx/du with
/// the result.
template <class Method, class Model>
SensitivityResult<Model, false> integrate_sensitivities(
    const Method& method, const Model& model, const typename Model::Input& u,
    const typename Model::State& x0, const typename Model::Scalar& t0,
    const typename Model::Scalar& t1, const IntegrateOptions<typename Model::Scalar>& options,
    const SensitivityOptions& sensitivity_options = {}) {
  return detail::integrate_sensitivities<TangentColumns::state_and_input>(
      method, model, u, x0, t0, t1, options, sensitivity_options);
}

/// The same with S_p = dx/dp for the model's parameter vector as well.
template <class Method, class Model>
SensitivityResult<Model, true> integrate_sensitivities(
    const Method& method, const Model& model, const typename Model::Input& u,
    const typename Model::State& x0, const typename Model::Scalar& t0,
    const typename Model::Scalar& t1, const IntegrateOptions<typename Model::Scalar>& options,
    const SensitivityOptions& sensitivity_options, ParameterJacobianTag /*tag*/) {
  return detail::integrate_sensitivities<TangentColumns::state_input_and_parameters>(
      method, model, u, x0, t0, t1, options, sensitivity_options);
}

}  // namespace nldyn
