// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Closing a model's input turns it into an ODE dx/dt = F(t, x) that integrators advance:
///   - `with_input(model, u)`: a constant input;
///   - `with_signal(model, u_of_t)`: an open-loop signal u(t), e.g. Duffing's A cos(w t);
///   - `with_feedback(model, law)`: a feedback law u(t, x), optionally with its gain
///     du/dx so that the closed system's Jacobian is exact.
/// The closed system offers `jacobian(t, x)` = df/dx + df/du du/dx whenever du/dx is known
/// (always for constant inputs and signals), for implicit and Rosenbrock methods, and
/// forwards the model's domain predicate `in_domain(x)` when the model has one. For
/// Rosenbrock methods it also says whether it is autonomous (`is_autonomous`: constant
/// input) and gives dF/dt as `time_derivative(t, x)` = df/du du/dt when the input is
/// constant or a signal with `derivative(t)`; and it forwards a mechanical model's
/// `position_indices` and `velocity_indices`, and its Lagrangian form when it has one
/// (`generalized_momenta(x)`, `velocities_from_momenta(x, p)` and `generalized_force(t, x)`
/// with the closed input), for the structure-preserving integrators. A model may have no
/// inputs (input_dim = 0): `unforced(model)` closes it with the empty input.

#include <array>
#include <type_traits>
#include <utility>

#include "nldyn/core/always_inline.hpp"
#include "nldyn/core/model_traits.hpp"

namespace nldyn {

namespace detail {
// Lets a single-input model take a plain scalar where it expects an Input vector.
template <class Input, class Value>
NLDYN_ALWAYS_INLINE Input as_input(Value&& value) {
  if constexpr (std::is_convertible_v<Value, typename Input::Scalar>) {
    static_assert(Input::RowsAtCompileTime == 1,
                  "a scalar input value is only accepted by a model with one input");
    Input u;
    u(0) = std::forward<Value>(value);
    return u;
  } else {
    return Input(std::forward<Value>(value));
  }
}
}  // namespace detail

/// Input held constant at `u`.
template <class Input>
struct ConstantInput {
  Input u;
  template <class Scalar, class State>
  NLDYN_ALWAYS_INLINE const Input& operator()(const Scalar& /*t*/, const State& /*x*/) const {
    return u;
  }
  static constexpr bool depends_on_state = false;
  static constexpr bool depends_on_time = false;
};

/// Open-loop input u = signal(t); `signal` returns an Input or, for one input, a scalar.
template <class Input, class Signal>
struct SignalInput {
  Signal signal;
  template <class Scalar, class State>
  NLDYN_ALWAYS_INLINE Input operator()(const Scalar& t, const State& /*x*/) const {
    return detail::as_input<Input>(signal(t));
  }
  /// du/dt, when the signal offers `derivative(t)` (e.g. CosineSignal).
  template <class Scalar, class S = Signal,
            class = decltype(std::declval<const S&>().derivative(std::declval<const Scalar&>()))>
  Input time_derivative(const Scalar& t) const {
    return detail::as_input<Input>(signal.derivative(t));
  }
  static constexpr bool depends_on_state = false;
  static constexpr bool depends_on_time = true;
};

/// Feedback u = law(t, x); `law` returns an Input or, for one input, a scalar.
template <class Input, class Law>
struct FeedbackInput {
  Law law;
  template <class Scalar, class State>
  NLDYN_ALWAYS_INLINE Input operator()(const Scalar& t, const State& x) const {
    return detail::as_input<Input>(law(t, x));
  }
  static constexpr bool depends_on_state = true;
};
/// Feedback u = law(t, x) whose gain du/dx is `gain(t, x)`.
template <class Input, class Law, class Gain>
struct FeedbackInputWithGain : FeedbackInput<Input, Law> {
  Gain gain;
};

namespace detail {
template <class InputLaw, class = void>
struct HasGain : std::false_type {};
template <class InputLaw>
struct HasGain<InputLaw, std::void_t<decltype(&InputLaw::gain)>> : std::true_type {};

// An input law that does not say otherwise may depend on time.
template <class InputLaw, class = void>
struct InputDependsOnTime : std::true_type {};
template <class InputLaw>
struct InputDependsOnTime<InputLaw, std::void_t<decltype(InputLaw::depends_on_time)>>
    : std::bool_constant<InputLaw::depends_on_time> {};

template <class InputLaw, class Scalar, class = void>
struct HasInputTimeDerivative : std::false_type {};
template <class InputLaw, class Scalar>
struct HasInputTimeDerivative<InputLaw, Scalar,
                              std::void_t<decltype(std::declval<const InputLaw&>().time_derivative(
                                  std::declval<const Scalar&>()))>> : std::true_type {};

// A model's mechanical structure (which state components are positions, which velocities),
// forwarded by ClosedSystem when the model declares it; nothing otherwise.
template <class Model, class = void>
struct MechanicalStructureOf {};
template <class Model>
struct MechanicalStructureOf<
    Model, std::void_t<decltype(Model::position_indices), decltype(Model::velocity_indices)>> {
  static constexpr auto position_indices = Model::position_indices;
  static constexpr auto velocity_indices = Model::velocity_indices;
};
}  // namespace detail

/// A model with its input closed by `InputLaw`: the ODE dx/dt = f(x, u(t, x)).
template <class Model, class InputLaw>
class ClosedSystem : public detail::MechanicalStructureOf<Model> {
 public:
  using Scalar = typename Model::Scalar;
  using State = typename Model::State;
  using Input = typename Model::Input;
  using StateJacobian = typename Model::StateJacobian;

  ClosedSystem(Model model, InputLaw input) : model_(std::move(model)), input_(std::move(input)) {}

  /// F(t, x) = f(x, u(t, x)); inline wherever a stage calls it (core/always_inline.hpp).
  NLDYN_ALWAYS_INLINE State operator()(const Scalar& t, const State& x) const {
    return model_.f(x, input_(t, x));
  }

  /// The input u(t, x) that the closed system applies.
  Input input(const Scalar& t, const State& x) const { return input_(t, x); }

  /// True when `jacobian(t, x)` is available: the input does not depend on the state, or
  /// the feedback law came with its gain du/dx.
  static constexpr bool provides_jacobian =
      !InputLaw::depends_on_state || detail::HasGain<InputLaw>::value;

  /// dF/dx = df/dx + df/du du/dx (the second term only for feedback laws).
  template <bool Enabled = provides_jacobian, std::enable_if_t<Enabled, int> = 0>
  StateJacobian jacobian(const Scalar& t, const State& x) const {
    const Input u = input_(t, x);
    if constexpr (InputLaw::depends_on_state) {
      const auto evaluation = model_.f_and_jacobians(x, u);
      return evaluation.jacobian_x + evaluation.jacobian_u * input_.gain(t, x);
    } else {
      return model_.jacobian_x(x, u);
    }
  }

  /// True when F does not depend on t: the input is constant.
  static constexpr bool is_autonomous = !detail::InputDependsOnTime<InputLaw>::value;

  /// True when `time_derivative(t, x)` is available: the system is autonomous, or its input
  /// is a state-independent signal that offers du/dt.
  static constexpr bool provides_time_derivative =
      is_autonomous ||
      (!InputLaw::depends_on_state && detail::HasInputTimeDerivative<InputLaw, Scalar>::value);

  /// dF/dt = df/du du/dt (zero for an autonomous system).
  template <bool Enabled = provides_time_derivative, std::enable_if_t<Enabled, int> = 0>
  State time_derivative(const Scalar& t, const State& x) const {
    if constexpr (is_autonomous) {
      (void)t, (void)x;
      return State::Zero();
    } else {
      return model_.jacobian_u(x, input_(t, x)) * input_.time_derivative(t);
    }
  }

  /// The model's domain of validity, when it declares one; always true otherwise.
  bool in_domain(const State& x) const {
    if constexpr (has_domain_v<Model>) {
      return model_.in_domain(x);
    } else {
      return true;
    }
  }
  static constexpr bool has_domain = has_domain_v<Model>;

  /// True when the model offers its Lagrangian form, forwarded by the three members below.
  static constexpr bool has_lagrangian_form = has_lagrangian_form_v<Model>;

  /// p = dL/dq' at x, the model's `generalized_momenta(x)` (models with a Lagrangian form).
  template <class M = Model, std::enable_if_t<has_lagrangian_form_v<M>, int> = 0>
  detail::lagrangian_coordinates_t<M> generalized_momenta(const State& x) const {
    return model_.generalized_momenta(x);
  }

  /// q' = M(q)^-1 p at the positions of x, the model's `velocities_from_momenta(x, p)`.
  template <class M = Model, std::enable_if_t<has_lagrangian_form_v<M>, int> = 0>
  detail::lagrangian_coordinates_t<M> velocities_from_momenta(
      const State& x, const detail::lagrangian_coordinates_t<M>& p) const {
    return model_.velocities_from_momenta(x, p);
  }

  /// dp/dt = dL/dq + Q at (t, x) with the closed input: model.generalized_force(x, u(t, x)).
  template <class M = Model, std::enable_if_t<has_lagrangian_form_v<M>, int> = 0>
  detail::lagrangian_coordinates_t<M> generalized_force(const Scalar& t, const State& x) const {
    return model_.generalized_force(x, input_(t, x));
  }

  const Model& model() const { return model_; }
  const InputLaw& input_law() const { return input_; }
  /// The input law, to change (a ClosedLoopStepper holds a new input each step).
  InputLaw& input_law() { return input_; }

 private:
  Model model_;
  InputLaw input_;
};

/// `model` with the constant input `u` (an Input vector, or a scalar for one input).
template <class Model, class Value>
auto with_input(const Model& model, const Value& u) {
  assert_model<Model>();
  using Input = typename Model::Input;
  return ClosedSystem<Model, ConstantInput<Input>>(
      model, ConstantInput<Input>{detail::as_input<Input>(u)});
}

/// `model` with zero input: its autonomous, unforced dynamics (for a model without inputs,
/// input_dim = 0, simply its dynamics).
template <class Model>
auto unforced(const Model& model) {
  return with_input(model, Model::Input::Zero().eval());
}

/// `model` driven by the open-loop signal u(t).
template <class Model, class Signal>
auto with_signal(const Model& model, Signal signal) {
  assert_model<Model>();
  using Law = SignalInput<typename Model::Input, Signal>;
  return ClosedSystem<Model, Law>(model, Law{std::move(signal)});
}

/// `model` under the feedback law u(t, x); its closed-loop Jacobian is not known, so
/// Jacobian-using integrators fall back to finite differences.
template <class Model, class Law>
auto with_feedback(const Model& model, Law law) {
  assert_model<Model>();
  using InputLaw = FeedbackInput<typename Model::Input, Law>;
  return ClosedSystem<Model, InputLaw>(model, InputLaw{std::move(law)});
}

/// `model` under the feedback law u(t, x) whose gain du/dx (an input_dim x state_dim
/// matrix) is `gain(t, x)`, so the closed system's Jacobian is exact.
template <class Model, class Law, class Gain>
auto with_feedback(const Model& model, Law law, Gain gain) {
  assert_model<Model>();
  using InputLaw = FeedbackInputWithGain<typename Model::Input, Law, Gain>;
  InputLaw input{{std::move(law)}, std::move(gain)};
  return ClosedSystem<Model, InputLaw>(model, std::move(input));
}

}  // namespace nldyn
