// SPDX-License-Identifier: MIT
// BatchSystems: N systems of one model class, each with its own parameters, stepped at once in
// SIMD lanes (nldyn::batch). The states, inputs and statuses live in the C++ structure-of-arrays
// storage and are handed to numpy as writable views, so stepping copies nothing. The smooth
// mass-spring family's 21 model types are batch_mass_spring.cpp's.
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "batch_of.hpp"
#include "batch_systems.hpp"
#include "nldyn/models/cart_pole.hpp"
#include "nldyn/models/cart_pole_reduced.hpp"
#include "nldyn/models/duffing.hpp"
#include "nldyn/models/pendulum.hpp"

namespace nldyn::python {

namespace py = pybind11;

namespace {

using detail::AnyBatch;
using detail::kWhere;

template <class Model>
bool try_make(const py::list& models, const std::string& method, std::unique_ptr<AnyBatch>& out) {
  std::vector<Model> list;
  if (!detail::batch_models_of(models, list)) return false;
  out = std::make_unique<detail::BatchOf<Model>>(list, method);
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
  if (auto mass_spring = detail::make_mass_spring_batch(list, method)) return mass_spring;
  throw std::invalid_argument(std::string(kWhere) +
                              ": the models must be Pendulum, Duffing, CartPole, "
                              "CartPoleReduced or SmoothMassSpring");
}

}  // namespace

void bind_batch_systems(py::module_& m) {
  py::class_<AnyBatch>(
      m, "BatchSystems",
      "N systems of one model class (Pendulum, Duffing, CartPole, CartPoleReduced, or\n"
      "SmoothMassSpring with the same spring and friction laws throughout), each with its own\n"
      "parameters, stepped at once in SIMD lanes with their inputs held.\n\n"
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
          "1, and one that would leave the model's domain (a softening spring's |a x1| < 1) at\n"
          "its last state inside with status 2. Returns the number of systems that failed in\n"
          "this call. Raises ValueError unless dt is finite and > 0 and steps >= 1.")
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
