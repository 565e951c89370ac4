// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The batch of one model type behind a virtual interface, for BatchSystems
/// (batch_systems.cpp; the smooth mass-spring family in batch_mass_spring.cpp): the states,
/// inputs and statuses live in the C++ structure-of-arrays storage and are handed to numpy as
/// writable views.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bound_model.hpp"
#include "method_list.hpp"
#include "nldyn/batch.hpp"

namespace nldyn::python::detail {

namespace py = pybind11;

inline constexpr const char* kWhere = "nldyn.BatchSystems";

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

/// N systems of `Model` (one entry of `models` each) stepped with the batch method `method`;
/// throws std::invalid_argument for a method the batch cannot step.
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

/// The models of `models` as `Model`s when each is a `BoundModel<Model>`; false when the first
/// is not one, std::invalid_argument when a later one is not.
template <class Model>
bool batch_models_of(const pybind11::list& models, std::vector<Model>& out) {
  using Bound = BoundModel<Model>;
  if (!pybind11::isinstance<Bound>(models[0])) return false;
  for (const auto item : models) {
    if (!pybind11::isinstance<Bound>(item)) {
      throw std::invalid_argument(std::string(kWhere) +
                                  ": every model must be of the same class as the first");
    }
    out.push_back(item.cast<const Bound&>().holder());
  }
  return true;
}

/// The batch of SmoothMassSpring models (batch_mass_spring.cpp): null when the first model is
/// not a SmoothMassSpring; std::invalid_argument unless every model is one with the same spring
/// and friction laws as the first (one pack model type per batch).
std::unique_ptr<AnyBatch> make_mass_spring_batch(const pybind11::list& models,
                                                 const std::string& method);

}  // namespace nldyn::python::detail
