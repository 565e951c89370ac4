// SPDX-License-Identifier: MIT
// BatchSystems: N systems of one model class, each with its own parameters, stepped at once in
// SIMD lanes (nldyn::batch). The states, inputs and statuses live in the C++ structure-of-arrays
// storage and are handed to numpy as writable views, so stepping copies nothing.
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "batch_systems.hpp"
#include "bound_model.hpp"
#include "method_list.hpp"
#include "nldyn/batch.hpp"
#include "nldyn/models/cart_pole.hpp"
#include "nldyn/models/cart_pole_reduced.hpp"
#include "nldyn/models/duffing.hpp"
#include "nldyn/models/pendulum.hpp"

namespace nldyn::python {

namespace py = pybind11;

namespace {

constexpr const char* kWhere = "nldyn.BatchSystems";

template <class Method>
struct BatchMethod {
  static constexpr bool supported = std::is_same_v<Method, SemiImplicitEuler>;
  using type = Method;
};
template <class Tableau>
struct BatchMethod<ExplicitRungeKutta<Tableau>> {
  static constexpr bool supported = !ExplicitRungeKutta<Tableau>::has_error_estimate;
  using type = Tableau;
};

/// The batch of one model class, behind a virtual interface.
class AnyBatch {
 public:
  AnyBatch() = default;
  AnyBatch(const AnyBatch&) = delete;
  AnyBatch& operator=(const AnyBatch&) = delete;
  virtual ~AnyBatch() = default;
  virtual int step(double dt, int steps) = 0;
  virtual py::array states(const py::handle& owner) = 0;
  virtual py::array inputs(const py::handle& owner) = 0;
  virtual py::array status(const py::handle& owner) = 0;
  virtual int size() const = 0;
  virtual int state_dim() const = 0;
  virtual const std::string& method() const = 0;
};

// A (rows, N) view of component-major storage.
template <int Rows>
py::array component_view(batch::BatchStates<Rows>& values, const py::handle& owner) {
  const auto n = static_cast<py::ssize_t>(values.size());
  return py::array(py::dtype::of<double>(), {static_cast<py::ssize_t>(Rows), n},
                   {static_cast<py::ssize_t>(n * static_cast<py::ssize_t>(sizeof(double))),
                    static_cast<py::ssize_t>(sizeof(double))},
                   values.component(0), owner);
}

template <class Model>
class BatchOf final : public AnyBatch {
 public:
  BatchOf(const std::vector<Model>& models, std::string method)
      : model_(models),
        x_(model_.size()),
        u_(model_.size()),
        status_(static_cast<std::size_t>(model_.size()), batch::LaneStatus::ok),
        method_(std::move(method)) {
    (void)dispatch(method_, [](auto) { return 0; });  // refuses an unsupported method now
  }

  int step(double dt, int steps) override {
    return dispatch(method_, [&](auto method) {
      using Method = typename BatchMethod<decltype(method)>::type;
      return batch::BatchStepper<Method>::step(model_, x_, u_, dt, steps, status_);
    });
  }
  py::array states(const py::handle& owner) override { return component_view(x_, owner); }
  py::array inputs(const py::handle& owner) override { return component_view(u_, owner); }
  py::array status(const py::handle& owner) override {
    static_assert(sizeof(batch::LaneStatus) == 1, "LaneStatus is one byte");
    return py::array(py::dtype::of<std::uint8_t>(), {static_cast<py::ssize_t>(status_.size())},
                     {static_cast<py::ssize_t>(1)}, reinterpret_cast<std::uint8_t*>(status_.data()),
                     owner);
  }
  int size() const override { return model_.size(); }
  int state_dim() const override { return Model::state_dim; }
  const std::string& method() const override { return method_; }

 private:
  template <class Visitor>
  static int dispatch(const std::string& name, Visitor&& visitor) {
    return visit_method(
        name,
        [&](auto method) -> int {
          if constexpr (BatchMethod<decltype(method)>::supported) {
            return visitor(method);
          } else {
            throw std::invalid_argument(
                std::string(kWhere) + ": method '" + name +
                "' cannot step a batch; the batch methods are the explicit fixed-step ones "
                "(ExplicitEuler, Heun, ExplicitMidpoint, Ralston3, RungeKutta4, "
                "ThreeEighthsRule) and SemiImplicitEuler");
          }
        },
        kWhere);
  }

  batch::BatchModel<Model> model_;
  batch::BatchStates<Model::state_dim> x_;
  batch::BatchStates<Model::input_dim> u_;
  std::vector<batch::LaneStatus> status_;
  std::string method_;
};

template <class Model>
bool try_make(const py::list& models, const std::string& method, std::unique_ptr<AnyBatch>& out) {
  using Bound = BoundModel<Model>;
  if (!py::isinstance<Bound>(models[0])) return false;
  std::vector<Model> list;
  for (const auto item : models) {
    if (!py::isinstance<Bound>(item)) {
      throw std::invalid_argument(std::string(kWhere) +
                                  ": every model must be of the same class as the first");
    }
    list.push_back(item.cast<const Bound&>().holder());
  }
  out = std::make_unique<BatchOf<Model>>(list, method);
  return true;
}

std::unique_ptr<AnyBatch> make_batch(const py::object& models, const py::object& num_systems,
                                     const std::string& method) {
  py::list list;
  if (py::isinstance<py::list>(models) || py::isinstance<py::tuple>(models)) {
    if (!num_systems.is_none()) {
      throw std::invalid_argument(std::string(kWhere) +
                                  ": num_systems is for one model repeated; a list gives one "
                                  "model per system");
    }
    list = py::list(models);
  } else {
    if (num_systems.is_none()) {
      throw std::invalid_argument(std::string(kWhere) +
                                  ": give num_systems with one model, or a list of models");
    }
    const int n = num_systems.cast<int>();
    if (n < 1) {
      throw std::invalid_argument(std::string(kWhere) + ": num_systems = " + std::to_string(n) +
                                  " is invalid: it must be >= 1");
    }
    for (int i = 0; i < n; ++i) list.append(models);
  }
  if (list.empty()) {
    throw std::invalid_argument(std::string(kWhere) + ": the list of models is empty");
  }
  std::unique_ptr<AnyBatch> batch;
  if (try_make<Pendulum<>>(list, method, batch) || try_make<Duffing<>>(list, method, batch) ||
      try_make<CartPole<>>(list, method, batch) ||
      try_make<CartPoleReduced<>>(list, method, batch)) {
    return batch;
  }
  throw std::invalid_argument(std::string(kWhere) +
                              ": the models must be Pendulum, Duffing, CartPole or "
                              "CartPoleReduced");
}

}  // namespace

void bind_batch_systems(py::module_& m) {
  py::class_<AnyBatch>(
      m, "BatchSystems",
      "N systems of one model class (Pendulum, Duffing, CartPole, CartPoleReduced), each with\n"
      "its own parameters, stepped at once in SIMD lanes with their inputs held.\n\n"
      "BatchSystems(model, num_systems=N, method=...) repeats one model; BatchSystems([m0, m1,\n"
      "...], method=...) takes one model per system. method: an explicit fixed-step method or\n"
      "SemiImplicitEuler. `states` (state_dim, N), `inputs` (input_dim, N) and `status` (N,)\n"
      "are writable numpy views of the C++ storage: write them in place, step, read them.")
      .def(py::init(&make_batch), py::arg("models"), py::arg("num_systems") = py::none(),
           py::arg("method") = "RungeKutta4")
      .def(
          "step",
          [](AnyBatch& b, double dt, int steps) {
            py::gil_scoped_release release;
            return b.step(dt, steps);
          },
          py::arg("dt"), py::arg("steps") = 1,
          "Advances every system whose status is 0 (ok) by `steps` steps of dt; a step that\n"
          "would give a non-finite state leaves the system at its last finite state with status\n"
          "1. Returns the number of systems that failed in this call. Raises ValueError unless\n"
          "dt is finite and > 0 and steps >= 1.")
      .def_property_readonly(
          "states", [](py::object self) { return self.cast<AnyBatch&>().states(self); },
          "The states, (state_dim, N): a writable view (component c of system i at [c, i]).")
      .def_property_readonly(
          "inputs", [](py::object self) { return self.cast<AnyBatch&>().inputs(self); },
          "The held inputs, (input_dim, N): a writable view.")
      .def_property_readonly(
          "status", [](py::object self) { return self.cast<AnyBatch&>().status(self); },
          "Per system: 0 ok, 1 non-finite, 2 left the model's domain (write 0 to step it again).")
      .def_property_readonly("num_systems", &AnyBatch::size)
      .def_property_readonly("state_dim", &AnyBatch::state_dim)
      .def_property_readonly("method", &AnyBatch::method);
}

}  // namespace nldyn::python
