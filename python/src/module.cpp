// SPDX-License-Identifier: MIT
// The nldyn Python module: enums, results, events, signals, and the integrate,
// integrate_ensemble and integrate_switched functions over the models of models.cpp or a
// Python right-hand side.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bound_model.hpp"
#include "conversions.hpp"
#include "nldyn/ensemble/thread_pool.hpp"
#include "switched_result.hpp"

namespace nldyn::python {

namespace py = pybind11;

namespace {

/// A user's own F(t, x) (and optionally dF/dx(t, x)) written in Python.
class PythonSystem final : public SystemInterface<Eigen::Dynamic> {
 public:
  PythonSystem(py::object f, py::object jacobian, Eigen::Index n)
      : f_(std::move(f)), jacobian_(std::move(jacobian)), n_(n) {}

  Eigen::VectorXd f(double t, const Eigen::VectorXd& x) const override {
    const auto value = py::array_t<double, py::array::forcecast>::ensure(f_(t, x));
    if (!value || value.ndim() != 1 || value.shape(0) != n_) {
      throw std::invalid_argument(
          "nldyn.integrate: the right-hand side F(t, x) must return a "
          "1-d array of " +
          std::to_string(n_) + " floats");
    }
    return Eigen::Map<const Eigen::VectorXd>(value.data(), n_);
  }
  Eigen::MatrixXd jacobian(double t, const Eigen::VectorXd& x) const override {
    const auto value = py::array_t<double, py::array::forcecast>::ensure(jacobian_(t, x));
    if (!value || value.ndim() != 2 || value.shape(0) != n_ || value.shape(1) != n_) {
      throw std::invalid_argument("nldyn.integrate: the Jacobian dF/dx(t, x) must return a " +
                                  std::to_string(n_) + " x " + std::to_string(n_) + " array");
    }
    Eigen::MatrixXd jac(n_, n_);
    for (Eigen::Index i = 0; i < n_; ++i) {
      for (Eigen::Index j = 0; j < n_; ++j) jac(i, j) = *value.data(i, j);
    }
    return jac;
  }
  Eigen::VectorXd time_derivative(double /*t*/, const Eigen::VectorXd& x) const override {
    return Eigen::VectorXd::Zero(x.size());  // never called: the capability is at most jacobian
  }
  bool in_domain(const Eigen::VectorXd& /*x*/) const override { return true; }
  Capability capability() const override {
    return jacobian_ ? Capability::jacobian : Capability::none;
  }
  Eigen::Index dimension() const override { return n_; }

 private:
  py::object f_;
  py::object jacobian_;
  Eigen::Index n_;
};

// None becomes the null object, so that a run without Python callables copies no references
// (it runs without the GIL).
py::object null_if_none(const py::object& value) { return value.is_none() ? py::object() : value; }

EventDirection direction_from(const py::handle& value) {
  if (py::isinstance<EventDirection>(value)) return value.cast<EventDirection>();
  const double d = value.cast<double>();  // SciPy's convention: > 0 rising, < 0 falling
  return d > 0 ? EventDirection::rising : d < 0 ? EventDirection::falling : EventDirection::both;
}

// An Event, or any callable g(t, x) with SciPy's optional `terminal` and `direction`.
EventSpec event_from(const py::handle& item) {
  if (py::isinstance<EventSpec>(item)) return item.cast<EventSpec>();
  if (!PyCallable_Check(item.ptr())) {
    throw std::invalid_argument(
        "nldyn.integrate: each event must be an nldyn.Event or a "
        "callable g(t, x)");
  }
  EventSpec spec;
  spec.g = py::reinterpret_borrow<py::object>(item);
  if (py::hasattr(item, "direction")) spec.direction = direction_from(item.attr("direction"));
  if (py::hasattr(item, "terminal")) {
    const py::object terminal = item.attr("terminal");
    spec.stop_after = py::isinstance<py::bool_>(terminal) ? (terminal.cast<bool>() ? 1 : 0)
                                                          : terminal.cast<int>();
  }
  return spec;
}

struct Arguments {
  RunRequest request;
  InputSpec input;
};

void set_tolerance(const py::object& value, double& scalar, std::vector<double>& components) {
  if (value.is_none()) return;
  if (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) {
    scalar = value.cast<double>();
  } else {
    components = value.cast<std::vector<double>>();
  }
}

Arguments arguments(const std::string& method, const Eigen::VectorXd& x0,
                    const std::pair<double, double>& t_span, const py::object& dt,
                    const py::object& rtol, const py::object& atol, const py::object& t_eval,
                    const py::object& u, const py::object& signal, const py::object& feedback,
                    const py::object& feedback_gain, const py::iterable& events,
                    const py::object& max_step, const py::object& max_steps, bool record_steps) {
  Arguments a;
  RunRequest& r = a.request;
  r.method = method;
  r.x0 = x0;
  r.t0 = t_span.first;
  r.t1 = t_span.second;
  if (!dt.is_none()) r.options.dt = dt.cast<double>();
  set_tolerance(rtol, r.options.rtol, r.options.rtol_components);
  set_tolerance(atol, r.options.atol, r.options.atol_components);
  if (!t_eval.is_none()) r.options.t_eval = t_eval.cast<std::vector<double>>();
  if (!max_step.is_none()) r.options.max_step = max_step.cast<double>();
  if (!max_steps.is_none()) r.options.max_steps = max_steps.cast<std::int64_t>();
  r.options.record_steps = record_steps;
  for (const auto item : events) r.events.push_back(event_from(item));

  const int given = int(!u.is_none()) + int(!signal.is_none()) + int(!feedback.is_none());
  if (given > 1) {
    throw std::invalid_argument(
        "nldyn.integrate: give at most one of u (constant or CosineSignal), signal (u(t)) and "
        "feedback (u(t, x))");
  }
  if (!feedback_gain.is_none() && feedback.is_none()) {
    throw std::invalid_argument("nldyn.integrate: feedback_gain needs a feedback law");
  }
  InputSpec& in = a.input;
  if (!signal.is_none()) {
    in.kind = InputSpec::Kind::signal;
    in.function = signal;
  } else if (!feedback.is_none()) {
    in.kind = InputSpec::Kind::feedback;
    in.function = feedback;
    in.gain = null_if_none(feedback_gain);
  } else if (py::isinstance<CosineSignal<double>>(u)) {
    in.kind = InputSpec::Kind::cosine;
    in.cosine = u.cast<CosineSignal<double>>();
  } else if (!u.is_none()) {
    in.kind = InputSpec::Kind::constant;
    if (py::isinstance<py::float_>(u) || py::isinstance<py::int_>(u)) {
      in.value = Eigen::VectorXd::Constant(1, u.cast<double>());
    } else {
      in.value = u.cast<Eigen::VectorXd>();
    }
  }
  return a;
}

// Runs without the GIL when nothing calls back into Python.
template <class Function>
auto maybe_without_gil(bool calls_python, Function&& function) {
  if (calls_python) return function();
  py::gil_scoped_release release;
  return function();
}

const char* const kIntegrateDoc =
    R"doc(Integrate a model or a Python right-hand side from t_span[0] to t_span[1].

method: the C++ name of the method ("DormandPrince54", "RungeKutta4", "Rodas4", ...;
    nldyn.methods() lists them). "StiffnessSwitching" starts with DormandPrince54 and
    hands over to Bdf at the step where the stiffness test reports the problem stiff
    (result.probably_stiff_at; a Python F then needs `jacobian` or has it differenced).
system: an nldyn model (Pendulum, Duffing, CartPole, ...) or a callable F(t, x) -> array
    (then `jacobian` may give dF/dx(t, x) for the stiff methods).
x0: the initial state; t_span: (t0, t1), forward or backward.
dt: the step of a fixed-step method, or the first step of an adaptive one (default: chosen).
rtol, atol: tolerances of the adaptive methods (floats or one value per component).
t_eval: times at which to sample the solution from the dense output.
u: a constant input (float or array) or nldyn.CosineSignal(A, w, phase) (no Python calls);
signal: u(t) as a Python callable; feedback: u(t, x) as a Python callable, with
    feedback_gain du/dx(t, x) for an exact closed-loop Jacobian.
events: up to 4 nldyn.Event objects or callables g(t, x) (SciPy's `terminal` and
    `direction` attributes are honoured). An Event with reset(t, x) -> new state restarts
    the run from the state it returns (nldyn.reset_event); with one in the run, every
    located event ends its step there.
max_step, max_steps: limits of the adaptive step and of the number of steps.
record_steps: record every accepted step in result.times / result.states.

Returns an IntegrationResult; a numerical failure is a status (result.ok is False) with
the last good point in result.t, result.x. Bad arguments raise ValueError.)doc";

RunResult integrate(const std::string& method, const py::object& system, const Eigen::VectorXd& x0,
                    const std::pair<double, double>& t_span, const py::object& dt,
                    const py::object& rtol, const py::object& atol, const py::object& t_eval,
                    const py::object& u, const py::object& signal, const py::object& feedback,
                    const py::object& feedback_gain, const py::object& jacobian,
                    const py::iterable& events, const py::object& max_step,
                    const py::object& max_steps, bool record_steps) {
  const Arguments a = arguments(method, x0, t_span, dt, rtol, atol, t_eval, u, signal, feedback,
                                feedback_gain, events, max_step, max_steps, record_steps);
  if (py::isinstance<AnyModel>(system)) {
    if (!jacobian.is_none()) {
      throw std::invalid_argument(
          "nldyn.integrate: jacobian is for a Python right-hand side; a model has its own");
    }
    const AnyModel& model = system.cast<const AnyModel&>();
    const bool calls_python = a.input.calls_python() || !a.request.events.empty();
    return maybe_without_gil(calls_python, [&] { return model.integrate(a.request, a.input); });
  }
  if (!PyCallable_Check(system.ptr())) {
    throw std::invalid_argument(
        "nldyn.integrate: system must be an nldyn model or a callable F(t, x)");
  }
  if (a.input.kind != InputSpec::Kind::constant || a.input.value.size() != 0) {
    throw std::invalid_argument(
        "nldyn.integrate: u, signal and feedback close a model's input; a Python F(t, x) has "
        "none");
  }
  const PythonSystem python_system(system, null_if_none(jacobian), x0.size());
  return run_integration_dynamic(python_system, a.request);
}

const char* const kIntegrateEnsembleDoc =
    R"doc(Integrate many members of built-in models on C++ threads, without the GIL.

method: as for integrate.
models: one nldyn model for every member, or a list with one model per member (each with
    its own parameters).
x0: one initial state for every member, or a 2-d array with one row per member.
t_span: one (t0, t1) for every member, or a list with one (t0, t1) per member.
u: a constant input or an nldyn.CosineSignal for every member, or a 2-d array with one row
    of constant inputs per member.
signal, feedback, feedback_gain, events: as for integrate, the same for every member. These
    Python callables run under the GIL, one call at a time, while the members' models run
    in parallel; each gets the member's own t and x.
dt, rtol, atol, t_eval, max_step, max_steps, record_steps: as for integrate, for every member.
threads: the threads that run the members, the caller's included (0: the hardware's).

Returns a list of IntegrationResult, member i's at index i: bit for bit what integrate
returns for member i alone, whatever the thread count (given callables that depend on
their arguments only). A member that fails numerically has its status; the others go on.
A Python F(t, x) is not taken: it would hold the GIL for every evaluation. Bad arguments
raise ValueError; for a member's, the lowest-indexed such member is named. An exception
raised by a callable ends the ensemble with that exception.)doc";

// The per-member values of an ensemble argument: `value` repeated, or its rows.
struct PerMember {
  std::vector<py::object> items;  // one per member, or one shared
  bool per_member = false;
};

PerMember models_of(const py::object& models) {
  PerMember out;
  if (py::isinstance<AnyModel>(models)) {
    out.items.push_back(models);
    return out;
  }
  if (!py::isinstance<py::list>(models) && !py::isinstance<py::tuple>(models)) {
    throw std::invalid_argument(
        "nldyn.integrate_ensemble: models must be an nldyn model or a list of them");
  }
  out.per_member = true;
  for (const auto item : models) {
    if (!py::isinstance<AnyModel>(item)) {
      throw std::invalid_argument(
          "nldyn.integrate_ensemble: every entry of models must be an nldyn model (a Python "
          "F(t, x) would need the GIL)");
    }
    out.items.push_back(py::reinterpret_borrow<py::object>(item));
  }
  return out;
}

// Rows of a 2-d array per member, or the value itself shared.
PerMember rows_of(const py::object& value) {
  PerMember out;
  const auto array = py::array_t<double, py::array::forcecast>::ensure(value);
  if (array && array.ndim() == 2) {
    out.per_member = true;
    for (py::ssize_t i = 0; i < array.shape(0); ++i) {
      out.items.push_back(py::object(array[py::int_(i)]));
    }
    return out;
  }
  out.items.push_back(value);
  return out;
}

PerMember spans_of(const py::object& t_span) {
  PerMember out;
  const auto array = py::array_t<double, py::array::forcecast>::ensure(t_span);
  if (array && array.ndim() == 1 && array.shape(0) == 2) {
    out.items.push_back(t_span);
  } else if (array && array.ndim() == 2 && array.shape(1) == 2) {
    out.per_member = true;
    for (py::ssize_t i = 0; i < array.shape(0); ++i) {
      out.items.push_back(py::object(array[py::int_(i)]));
    }
  } else {
    throw std::invalid_argument(
        "nldyn.integrate_ensemble: t_span must be (t0, t1) or a list of (t0, t1), one per "
        "member");
  }
  return out;
}

std::vector<RunResult> integrate_ensemble(
    const std::string& method, const py::object& models, const py::object& x0,
    const py::object& t_span, const py::object& dt, const py::object& rtol, const py::object& atol,
    const py::object& t_eval, const py::object& u, const py::object& signal,
    const py::object& feedback, const py::object& feedback_gain, const py::iterable& events,
    const py::object& max_step, const py::object& max_steps, bool record_steps, int threads) {
  const PerMember model_items = models_of(models);
  const PerMember x0_items = rows_of(x0);
  const PerMember span_items = spans_of(t_span);
  const PerMember u_items =
      u.is_none() || py::isinstance<CosineSignal<double>>(u) ? PerMember{{u}, false} : rows_of(u);
  std::size_t members = 0;
  bool any_per_member = false;
  for (const auto* arg : {&model_items, &x0_items, &span_items, &u_items}) {
    if (!arg->per_member) continue;
    if (any_per_member && arg->items.size() != members) {
      throw std::invalid_argument(
          "nldyn.integrate_ensemble: the per-member arguments disagree on the number of "
          "members (" +
          std::to_string(members) + " and " + std::to_string(arg->items.size()) + ")");
    }
    members = arg->items.size();
    any_per_member = true;
  }
  if (!any_per_member) {
    throw std::invalid_argument(
        "nldyn.integrate_ensemble: give the members as a list of models, a 2-d x0, a list of "
        "t_span or a 2-d u");
  }
  auto item = [](const PerMember& arg, std::size_t i) -> const py::object& {
    return arg.per_member ? arg.items[i] : arg.items.front();
  };
  const py::tuple shared_events(events);  // read once: every member gets the same events
  std::vector<const AnyModel*> member_models(members);
  std::vector<Arguments> member_arguments;
  member_arguments.reserve(members);
  for (std::size_t i = 0; i < members; ++i) {
    member_models[i] = &item(model_items, i).cast<const AnyModel&>();
    member_arguments.push_back(arguments(method, item(x0_items, i).cast<Eigen::VectorXd>(),
                                         item(span_items, i).cast<std::pair<double, double>>(), dt,
                                         rtol, atol, t_eval, item(u_items, i), signal, feedback,
                                         feedback_gain, shared_events, max_step, max_steps,
                                         record_steps));
  }
  std::vector<RunResult> results(members);
  py::gil_scoped_release release;
  ThreadPool pool(threads);
  // One member per chunk: the pool rethrows the lowest-numbered chunk's exception.
  pool.parallel_for(static_cast<std::int64_t>(members), [&](std::int64_t chunk, int /*worker*/) {
    const auto i = static_cast<std::size_t>(chunk);
    try {
      results[i] =
          member_models[i]->integrate(member_arguments[i].request, member_arguments[i].input);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("nldyn.integrate_ensemble: member " + std::to_string(i) + ": " +
                                  e.what());
    }
  });
  return results;
}

const char* const kIntegrateSensitivitiesDoc =
    R"doc(Integrate a model under a constant input with its forward sensitivities.

method: an explicit Runge-Kutta method, adaptive ("DormandPrince54", "Tsitouras54",
    "DormandPrince853", "Verner76", "Verner98", "BogackiShampine32") or fixed-step with dt
    ("RungeKutta4", "Heun", ...), "RadauIIA5", or a Rosenbrock method ("Rodas4",
    "Rodas5P", whose step is differentiated on dual numbers, second derivatives of f
    included).
model: a smooth nldyn model; x0, t_span, dt, rtol, atol, t_eval, max_step, max_steps as for
    integrate; u: the constant input (float or array; default zero).
parameters: also S_p = dx/dp for the model's parameter_vector().
error_control: put the sensitivities' error in the step's error test (CVODES's errconS);
    off, the steps are those of the same run without sensitivities.

Returns a SensitivityResult: the run (status, t, x, times, states, statistics) with
S_x = dx(t)/dx0, S_u = dx(t)/du (and S_p) at t and, stacked one per sample,
sample_S_x, sample_S_u (sample_S_p) at the t_eval times. They are the derivatives of the
discrete solution on the accepted steps (internal differentiation through the stages).)doc";

SensitivityRun integrate_sensitivities(
    const std::string& method, const AnyModel& model, const Eigen::VectorXd& x0,
    const std::pair<double, double>& t_span, const py::object& dt, const py::object& rtol,
    const py::object& atol, const py::object& t_eval, const py::object& u,
    const py::object& max_step, const py::object& max_steps, bool parameters, bool error_control) {
  if (py::isinstance<CosineSignal<double>>(u)) {
    throw std::invalid_argument(
        "nldyn.integrate_sensitivities: u must be a constant input (float or array)");
  }
  const Arguments a = arguments(method, x0, t_span, dt, rtol, atol, t_eval, u, py::none(),
                                py::none(), py::none(), py::tuple(), max_step, max_steps, false);
  SensitivityRequest request{a.request, a.input.value, parameters, error_control};
  py::gil_scoped_release release;
  return model.sensitivities(request);
}

// Samples of k n x m matrices as one (k, n, m) array.
py::array_t<double> stacked(const std::vector<Eigen::MatrixXd>& matrices, Eigen::Index rows,
                            Eigen::Index cols) {
  py::array_t<double> out({static_cast<py::ssize_t>(matrices.size()),
                           static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
  auto view = out.mutable_unchecked<3>();
  for (std::size_t k = 0; k < matrices.size(); ++k) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      for (Eigen::Index j = 0; j < cols; ++j) {
        view(static_cast<py::ssize_t>(k), i, j) = matrices[k](i, j);
      }
    }
  }
  return out;
}

void bind_sensitivity_result(py::module_& m) {
  using R = SensitivityRun;
  py::class_<R>(m, "SensitivityResult",
                "What integrate_sensitivities returns: the run and its sensitivities.")
      .def_property_readonly("status", [](const R& r) { return r.result.status; })
      .def_property_readonly("ok", [](const R& r) { return r.result.ok(); })
      .def_property_readonly("t", [](const R& r) { return r.result.t; })
      .def_property_readonly("x", [](const R& r) { return r.result.x; })
      .def_property_readonly("times", [](const R& r) { return r.result.times; })
      .def_property_readonly("states", [](const R& r) { return r.result.states; })
      .def_property_readonly("statistics", [](const R& r) { return r.result.statistics; })
      .def_readonly("S_x", &R::S_x, "dx(t)/dx0 at t.")
      .def_readonly("S_u", &R::S_u, "dx(t)/du at t.")
      .def_property_readonly(
          "S_p",
          [](const R& r) -> py::object {
            if (r.S_p.size() == 0) return py::none();
            return py::cast(r.S_p);
          },
          "dx(t)/dp at t (None unless parameters=True).")
      .def_property_readonly(
          "sample_S_x",
          [](const R& r) { return stacked(r.sample_S_x, r.S_x.rows(), r.S_x.cols()); },
          "dx/dx0 at each t_eval time, shape (samples, n, n).")
      .def_property_readonly(
          "sample_S_u",
          [](const R& r) { return stacked(r.sample_S_u, r.S_u.rows(), r.S_u.cols()); },
          "dx/du at each t_eval time, shape (samples, n, m).")
      .def_property_readonly(
          "sample_S_p",
          [](const R& r) -> py::object {
            if (r.S_p.size() == 0) return py::none();
            return stacked(r.sample_S_p, r.S_p.rows(), r.S_p.cols());
          },
          "dx/dp at each t_eval time, shape (samples, n, p) (None unless parameters=True).");
}

void bind_results(py::module_& m) {
  py::enum_<IntegrationStatus>(m, "IntegrationStatus", "How an integration ended.")
      .value("success", IntegrationStatus::success)
      .value("non_finite_state", IntegrationStatus::non_finite_state)
      .value("step_size_underflow", IntegrationStatus::step_size_underflow)
      .value("step_limit_reached", IntegrationStatus::step_limit_reached)
      .value("domain_left", IntegrationStatus::domain_left)
      .value("solver_failure", IntegrationStatus::solver_failure)
      .value("stopped_by_observer", IntegrationStatus::stopped_by_observer)
      .value("stopped_by_event", IntegrationStatus::stopped_by_event)
      .value("non_finite_sensitivity", IntegrationStatus::non_finite_sensitivity);
  py::enum_<EventDirection>(m, "EventDirection", "Which zero crossings of g count.")
      .value("rising", EventDirection::rising)
      .value("falling", EventDirection::falling)
      .value("both", EventDirection::both);
  py::enum_<FrictionMode>(m, "FrictionMode", "The smooth pieces of a stick-slip model.")
      .value("slipping_forward", FrictionMode::slipping_forward)
      .value("slipping_backward", FrictionMode::slipping_backward)
      .value("stuck", FrictionMode::stuck);

  py::class_<IntegrationStatistics>(m, "IntegrationStatistics",
                                    "Work counts of one integration (deterministic).")
      .def_readonly("accepted_steps", &IntegrationStatistics::accepted_steps)
      .def_readonly("rejected_steps", &IntegrationStatistics::rejected_steps)
      .def_readonly("rhs_evaluations", &IntegrationStatistics::rhs_evaluations)
      .def_readonly("jacobian_evaluations", &IntegrationStatistics::jacobian_evaluations)
      .def_readonly("finite_difference_jacobians",
                    &IntegrationStatistics::finite_difference_jacobians)
      .def_readonly("lu_factorizations", &IntegrationStatistics::lu_factorizations)
      .def_readonly("newton_iterations", &IntegrationStatistics::newton_iterations);

  py::class_<EventHit>(m, "EventRecord", "One located event: its index, time and state.")
      .def_readonly("index", &EventHit::index)
      .def_readonly("t", &EventHit::t)
      .def_readonly("x", &EventHit::x)
      .def_readonly("rising", &EventHit::rising);

  py::class_<RunResult>(m, "IntegrationResult",
                        "What integrate returns. On failure t and x are the last good point.")
      .def_readonly("status", &RunResult::status)
      .def_property_readonly("ok", &RunResult::ok,
                             "False only for numerical failures (events and stops are normal).")
      .def_readonly("t", &RunResult::t, "The time reached (t1 on success).")
      .def_readonly("x", &RunResult::x, "The state at t.")
      .def_readonly("failure_time", &RunResult::failure_time)
      .def_readonly("times", &RunResult::times, "Sample times (t_eval or record_steps).")
      .def_readonly("states", &RunResult::states, "Samples, one row per time in `times`.")
      .def_readonly("events", &RunResult::events)
      .def_readonly("statistics", &RunResult::statistics)
      .def_readonly("probably_stiff_at", &RunResult::probably_stiff_at,
                    "DormandPrince54 and StiffnessSwitching: the time at which the stiffness "
                    "test first judged the problem stiff (StiffnessSwitching's switch to Bdf), "
                    "or None.")
      .def("__repr__", [](const RunResult& r) {
        return "<IntegrationResult " + std::string(to_string(r.status)) +
               " at t = " + std::to_string(r.t) + ", " + std::to_string(r.times.size()) +
               " samples>";
      });

  py::class_<SwitchRecord>(m, "ModeSwitch", "A switch between friction modes at (t, x).")
      .def_readonly("t", &SwitchRecord::t)
      .def_readonly("x", &SwitchRecord::x)
      .def_readonly("from_mode", &SwitchRecord::from)
      .def_readonly("to_mode", &SwitchRecord::to);
  py::class_<SwitchedRunResult>(m, "SwitchedIntegrationResult",
                                "What integrate_switched returns: the result and the modes.")
      .def_property_readonly("status", [](const SwitchedRunResult& r) { return r.result.status; })
      .def_property_readonly("ok", [](const SwitchedRunResult& r) { return r.result.ok(); })
      .def_property_readonly("t", [](const SwitchedRunResult& r) { return r.result.t; })
      .def_property_readonly("x", [](const SwitchedRunResult& r) { return r.result.x; })
      .def_property_readonly("times", [](const SwitchedRunResult& r) { return r.result.times; })
      .def_property_readonly("states", [](const SwitchedRunResult& r) { return r.result.states; })
      .def_property_readonly("statistics",
                             [](const SwitchedRunResult& r) { return r.result.statistics; })
      .def_property_readonly("failure_time",
                             [](const SwitchedRunResult& r) { return r.result.failure_time; })
      .def_property_readonly("events", [](const SwitchedRunResult& r) { return r.result.events; })
      .def_readonly("mode", &SwitchedRunResult::mode, "The mode at the end.")
      .def_readonly("modes", &SwitchedRunResult::modes, "The mode of each sample.")
      .def_readonly("switches", &SwitchedRunResult::switches);
}

void bind_inputs_and_events(py::module_& m) {
  py::class_<CosineSignal<double>>(m, "CosineSignal",
                                   "u(t) = amplitude cos(frequency t + phase), evaluated in C++.")
      .def(py::init([](double a, double w, double phi) {
             return CosineSignal<double>{a, w, phi};
           }),
           py::arg("amplitude") = 1.0, py::arg("frequency") = 1.0, py::arg("phase") = 0.0)
      .def_readonly("amplitude", &CosineSignal<double>::amplitude)
      .def_readonly("frequency", &CosineSignal<double>::frequency)
      .def_readonly("phase", &CosineSignal<double>::phase)
      .def("__call__", &CosineSignal<double>::operator(), py::arg("t"));
  py::class_<EventSpec>(m, "Event",
                        "A zero crossing of g(t, x) to locate: its direction, after how many "
                        "occurrences it stops the run (0: never), and reset(t, x), which returns "
                        "the state the run continues from at each crossing (None: stop there), "
                        "as for a bouncing ball's impact law.")
      .def(py::init([](py::object g, EventDirection direction, int stop_after, py::object reset) {
             if (!PyCallable_Check(g.ptr())) {
               throw std::invalid_argument("nldyn.Event: g must be a callable g(t, x)");
             }
             if (stop_after < 0) {
               throw std::invalid_argument(
                   "nldyn.Event: stop_after = " + std::to_string(stop_after) +
                   " is invalid: it must be >= 0");
             }
             if (!reset.is_none() && !PyCallable_Check(reset.ptr())) {
               throw std::invalid_argument(
                   "nldyn.Event: reset must be None or a callable reset(t, x) -> new state");
             }
             return EventSpec{std::move(g), direction, stop_after, null_if_none(reset)};
           }),
           py::arg("g"), py::arg("direction") = EventDirection::both, py::arg("stop_after") = 0,
           py::arg("reset") = py::none())
      .def_readonly("g", &EventSpec::g)
      .def_readonly("direction", &EventSpec::direction)
      .def_readonly("stop_after", &EventSpec::stop_after)
      .def_property_readonly(
          "reset", [](const EventSpec& e) { return e.reset ? e.reset : py::object(py::none()); },
          "reset(t, x) -> the state to continue from (None: stop), or None.");
}

}  // namespace

}  // namespace nldyn::python

PYBIND11_MODULE(_nldyn, m) {
  namespace py = pybind11;
  using namespace nldyn::python;
  m.doc() =
      "nldyn: nonlinear dynamics models (Khalil, Nonlinear Systems, Appendix A) with "
      "analytic Jacobians, and their integrators, from Python.";
  bind_results(m);
  bind_inputs_and_events(m);
  bind_models(m);
  bind_discrete(m);
#if NLDYN_PYTHON_ENVIRONMENTS
  bind_environments(m);
#endif
  m.def("methods", &method_names, "The C++ names of every integration method.");
  m.def("integrate", &integrate, py::arg("method"), py::arg("system"), py::arg("x0"),
        py::arg("t_span"), py::kw_only(), py::arg("dt") = py::none(), py::arg("rtol") = py::none(),
        py::arg("atol") = py::none(), py::arg("t_eval") = py::none(), py::arg("u") = py::none(),
        py::arg("signal") = py::none(), py::arg("feedback") = py::none(),
        py::arg("feedback_gain") = py::none(), py::arg("jacobian") = py::none(),
        py::arg("events") = py::tuple(), py::arg("max_step") = py::none(),
        py::arg("max_steps") = py::none(), py::arg("record_steps") = false, kIntegrateDoc);
  m.def("integrate_ensemble", &integrate_ensemble, py::arg("method"), py::arg("models"),
        py::arg("x0"), py::arg("t_span"), py::kw_only(), py::arg("dt") = py::none(),
        py::arg("rtol") = py::none(), py::arg("atol") = py::none(), py::arg("t_eval") = py::none(),
        py::arg("u") = py::none(), py::arg("signal") = py::none(), py::arg("feedback") = py::none(),
        py::arg("feedback_gain") = py::none(), py::arg("events") = py::tuple(),
        py::arg("max_step") = py::none(), py::arg("max_steps") = py::none(),
        py::arg("record_steps") = false, py::arg("threads") = 0, kIntegrateEnsembleDoc);
  bind_sensitivity_result(m);
  m.def("integrate_sensitivities", &integrate_sensitivities, py::arg("method"), py::arg("model"),
        py::arg("x0"), py::arg("t_span"), py::kw_only(), py::arg("dt") = py::none(),
        py::arg("rtol") = py::none(), py::arg("atol") = py::none(), py::arg("t_eval") = py::none(),
        py::arg("u") = py::none(), py::arg("max_step") = py::none(),
        py::arg("max_steps") = py::none(), py::arg("parameters") = false,
        py::arg("error_control") = false, kIntegrateSensitivitiesDoc);
  m.def(
      "integrate_switched",
      [](const std::string& method, const BoundModel<StickSlipMassSpringHolder>& model,
         const Eigen::VectorXd& x0, const std::pair<double, double>& t_span, const py::object& dt,
         const py::object& rtol, const py::object& atol, const py::object& t_eval,
         const py::object& u, const py::object& signal, const py::iterable& events,
         const py::object& max_step, const py::object& max_steps, bool record_steps) {
        const Arguments a =
            arguments(method, x0, t_span, dt, rtol, atol, t_eval, u, signal, py::none(), py::none(),
                      events, max_step, max_steps, record_steps);
        return maybe_without_gil(a.input.calls_python() || !a.request.events.empty(), [&] {
          return integrate_switched_model(model, a.request, a.input);
        });
      },
      py::arg("method"), py::arg("model"), py::arg("x0"), py::arg("t_span"), py::kw_only(),
      py::arg("dt") = py::none(), py::arg("rtol") = py::none(), py::arg("atol") = py::none(),
      py::arg("t_eval") = py::none(), py::arg("u") = py::none(), py::arg("signal") = py::none(),
      py::arg("events") = py::tuple(), py::arg("max_step") = py::none(),
      py::arg("max_steps") = py::none(), py::arg("record_steps") = false,
      "Integrate a StickSlipMassSpring exactly as a hybrid system (stick, slip, break away):\n"
      "one smooth run per mode, switches located as events. Arguments as for integrate;\n"
      "events record or stop the run (stop_after counts across the modes' pieces), and an\n"
      "event with a reset raises ValueError.");
}
