// SPDX-License-Identifier: MIT
// integrate_switched from Python: the stick-slip models behind one type-erased switched
// model (core/switched_model.hpp's contract through virtual calls), so that the hybrid
// loop is compiled once per method and input law, not once per spring x dry friction law.
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "mass_spring_family.hpp"
#include "method_list.hpp"
#include "nldyn/integrators/switched_integration.hpp"
#include "python_events.hpp"
#include "switched_result.hpp"

namespace nldyn::python {

namespace py = pybind11;

namespace {

using Types = ModelTypes<double, 2, 1>;
using State = Types::State;
using Input = Types::Input;

/// The switched-model contract, virtually.
class SwitchedInterface {
 public:
  SwitchedInterface() = default;
  SwitchedInterface(const SwitchedInterface&) = delete;
  SwitchedInterface& operator=(const SwitchedInterface&) = delete;
  virtual ~SwitchedInterface() = default;
  virtual Types::Evaluation evaluate(const State& x, const Input& u, FrictionMode mode) const = 0;
  virtual Types::Evaluation evaluate(const State& x, const Input& u) const = 0;
  virtual FrictionMode mode_at(const State& x, const Input& u) const = 0;
  virtual double mode_guard(const State& x, const Input& u, FrictionMode mode) const = 0;
  virtual FrictionMode breakaway_mode(const State& x, const Input& u) const = 0;
  virtual bool in_domain(const State& x) const = 0;
};

template <class Model>
class SwitchedAdapter final : public SwitchedInterface {
 public:
  explicit SwitchedAdapter(const Model& model) : model_(model) {}
  Types::Evaluation evaluate(const State& x, const Input& u, FrictionMode mode) const override {
    return model_.f_and_jacobians(x, u, mode);
  }
  Types::Evaluation evaluate(const State& x, const Input& u) const override {
    return model_.f_and_jacobians(x, u);
  }
  FrictionMode mode_at(const State& x, const Input& u) const override {
    return model_.mode_at(x, u);
  }
  double mode_guard(const State& x, const Input& u, FrictionMode mode) const override {
    return model_.mode_guard(x, u, mode);
  }
  FrictionMode breakaway_mode(const State& x, const Input& u) const override {
    return model_.breakaway_mode(x, u);
  }
  bool in_domain(const State& x) const override {
    if constexpr (has_domain_v<Model>) {
      return model_.in_domain(x);
    } else {
      (void)x;
      return true;
    }
  }

 private:
  Model model_;
};

/// A switched model that forwards to a SwitchedInterface: what integrate_switched sees.
class ErasedSwitchedModel : public Types, public OneDegreeOfFreedom {
 public:
  using Mode = FrictionMode;
  explicit ErasedSwitchedModel(const SwitchedInterface& model) : model_(&model) {}

  State f(const State& x, const Input& u) const { return model_->evaluate(x, u).f; }
  StateJacobian jacobian_x(const State& x, const Input& u) const {
    return model_->evaluate(x, u).jacobian_x;
  }
  InputJacobian jacobian_u(const State& x, const Input& u) const {
    return model_->evaluate(x, u).jacobian_u;
  }
  Evaluation f_and_jacobians(const State& x, const Input& u) const {
    return model_->evaluate(x, u);
  }
  State f(const State& x, const Input& u, Mode mode) const {
    return model_->evaluate(x, u, mode).f;
  }
  StateJacobian jacobian_x(const State& x, const Input& u, Mode mode) const {
    return model_->evaluate(x, u, mode).jacobian_x;
  }
  InputJacobian jacobian_u(const State& x, const Input& u, Mode mode) const {
    return model_->evaluate(x, u, mode).jacobian_u;
  }
  Evaluation f_and_jacobians(const State& x, const Input& u, Mode mode) const {
    return model_->evaluate(x, u, mode);
  }
  Mode mode_at(const State& x, const Input& u) const { return model_->mode_at(x, u); }
  double mode_guard(const State& x, const Input& u, Mode mode) const {
    return model_->mode_guard(x, u, mode);
  }
  Mode breakaway_mode(const State& x, const Input& u) const { return model_->breakaway_mode(x, u); }
  bool in_domain(const State& x) const { return model_->in_domain(x); }

 private:
  const SwitchedInterface* model_;
};

static_assert(is_switched_model_v<ErasedSwitchedModel>);

/// u(t) of a Python signal or a C++ cosine, for the time-varying hybrid runs.
struct RuntimeSignal {
  const InputSpec* spec;
  double operator()(double t) const {
    if (spec->kind == InputSpec::Kind::cosine) return spec->cosine(t);
    return input_from_python<Input>(spec->function(t), "the signal u(t)")(0);
  }
};

template <class Method, class System>
SwitchedRunResult run_switched(const System& system, const RunRequest& request) {
  const State x0 = to_fixed<State>(request.x0, "x0");
  auto run = [&](auto&&... events) {
    return integrate_switched(Method{}, system, x0, request.t0, request.t1, request.options,
                              events...);
  };
  const auto result = request.events.empty()
                          ? run()
                          : run(detail::make_event_set<State, false>(
                                request.events, std::make_index_sequence<kMaxEvents>{}));
  SwitchedRunResult out;
  out.result = to_run_result(result);
  out.mode = result.mode;
  out.modes = result.modes;
  for (const auto& s : result.switches) {
    out.switches.push_back(SwitchRecord{s.t, Eigen::VectorXd(s.x), s.from, s.to});
  }
  return out;
}

}  // namespace

SwitchedRunResult integrate_switched_model(const BoundModel<StickSlipMassSpringHolder>& bound,
                                           const RunRequest& request, const InputSpec& input) {
  detail::require_event_count(request.events, "nldyn.integrate_switched");
  if (std::any_of(request.events.begin(), request.events.end(),
                  [](const EventSpec& e) { return bool(e.reset); })) {
    throw std::invalid_argument(
        "nldyn.integrate_switched: an event with a reset is not supported (a reset would change "
        "the state under a fixed friction mode); events record or stop the run");
  }
  if (input.kind == InputSpec::Kind::feedback) {
    throw std::invalid_argument(
        "nldyn.integrate_switched: the input is a constant u or a signal (a feedback law "
        "is not supported by the hybrid integration)");
  }
  const std::unique_ptr<SwitchedInterface> model =
      with_model(bound.holder(), [](const auto& m) -> std::unique_ptr<SwitchedInterface> {
        return std::make_unique<SwitchedAdapter<std::decay_t<decltype(m)>>>(m);
      });
  const ErasedSwitchedModel erased(*model);
  return visit_method(request.method, [&](auto method) -> SwitchedRunResult {
    using Method = decltype(method);
    if (input.kind == InputSpec::Kind::constant) {
      const Input u = input.value.size() == 0 ? Input::Zero().eval()
                                              : to_fixed<Input>(input.value, "the input u");
      return run_switched<Method>(with_input(erased, u), request);
    }
    return run_switched<Method>(with_signal(erased, RuntimeSignal{&input}), request);
  });
}

}  // namespace nldyn::python
