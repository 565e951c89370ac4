// SPDX-License-Identifier: MIT
// The discrete-time part of the Python module: DiscretizedModel (x+ = Phi_h(x, u) of a
// fixed-step method with its exact Jacobians) and exact_discretization (Van Loan).
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "bound_model.hpp"
#include "discrete_map.hpp"
#include "nldyn/discrete/exact_discretization.hpp"

namespace nldyn::python {

namespace py = pybind11;

namespace {

// The largest state and input dimensions exact_discretization is compiled for.
constexpr int kMaxLinearStates = 6;
constexpr int kMaxLinearInputs = 3;

template <int N, int M>
py::tuple exact_discretization_fixed(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h) {
  const Eigen::Matrix<double, N, N> a = A;
  const Eigen::Matrix<double, N, M> b = B;
  const auto d = nldyn::exact_discretization(a, b, h);
  return py::make_tuple(Eigen::MatrixXd(d.A_d), Eigen::MatrixXd(d.B_d));
}

template <int N, int M>
py::tuple exact_discretization_dispatch(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        double h) {
  if (A.rows() == N && B.cols() == M) return exact_discretization_fixed<N, M>(A, B, h);
  if constexpr (M < kMaxLinearInputs) {
    if (A.rows() == N) return exact_discretization_dispatch<N, M + 1>(A, B, h);
  }
  if constexpr (N < kMaxLinearStates) {
    return exact_discretization_dispatch<N + 1, 1>(A, B, h);
  }
  throw std::logic_error("nldyn.exact_discretization: unreachable size");
}

py::tuple exact_discretization(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h) {
  const char* where = "nldyn.exact_discretization: ";
  if (A.rows() != A.cols() || A.rows() < 1 || A.rows() > kMaxLinearStates) {
    throw std::invalid_argument(
        std::string(where) + "A is " + std::to_string(A.rows()) + " x " + std::to_string(A.cols()) +
        "; it must be square, n x n with 1 <= n <= " + std::to_string(kMaxLinearStates));
  }
  if (B.rows() != A.rows() || B.cols() < 1 || B.cols() > kMaxLinearInputs) {
    throw std::invalid_argument(std::string(where) + "B is " + std::to_string(B.rows()) + " x " +
                                std::to_string(B.cols()) +
                                "; it must be n x m with n = " + std::to_string(A.rows()) +
                                " (A's size) and 1 <= m <= " + std::to_string(kMaxLinearInputs));
  }
  return exact_discretization_dispatch<1, 1>(A, B, h);
}

// None: the zero input; a float: the one input; else an array.
Eigen::VectorXd input_vector(const py::object& u) {
  if (u.is_none()) return Eigen::VectorXd();
  if (py::isinstance<py::float_>(u) || py::isinstance<py::int_>(u)) {
    return Eigen::VectorXd::Constant(1, u.cast<double>());
  }
  return u.cast<Eigen::VectorXd>();
}

const char* const kDiscretizedModelDoc =
    R"doc(The discrete-time model x+ = Phi_h(x, u) of a model under a fixed-step method, with
the input held over the step (zero-order hold), and the exact Jacobians of that map.

DiscretizedModel(method, model, h, substeps=1): method is a fixed-step method's C++ name
("RungeKutta4", "Heun", "BackwardEuler", "SemiImplicitEuler", "StormerVerlet", ...); a step
of h is taken as `substeps` method steps of h / substeps. The Jacobians A = dx+/dx,
B = dx+/du (and P = dx+/dp for the model's parameter_vector()) are the derivatives of the
numerical map itself (internal differentiation through the method's stages with the model's
analytic Jacobians), not of the exact flow and not finite differences. The implicit
methods solve each step's equations to rounding. Raises ValueError for an unknown or adaptive
method, h not finite and > 0, substeps < 1, or a StickSlipMassSpring (not a smooth map).)doc";

}  // namespace

void bind_discrete(py::module_& m) {
  py::class_<DiscreteMap>(m, "DiscretizedModel", kDiscretizedModelDoc)
      .def(py::init([](const std::string& method, const AnyModel& model, double h, int substeps) {
             return model.discretize(method, h, substeps);
           }),
           py::arg("method"), py::arg("model"), py::arg("h"), py::arg("substeps") = 1)
      .def(
          "step",
          [](const DiscreteMap& map, const Eigen::VectorXd& x, const py::object& u) {
            const auto r = map.step(x, input_vector(u));
            return py::make_tuple(r.x, r.status);
          },
          py::arg("x"), py::arg("u") = py::none(),
          "(x+, status): one step from x with u held (None: zero). A refused step (a non-finite\n"
          "result, the model's domain left, an implicit step's equations not solved) returns x\n"
          "with its status.")
      .def(
          "step_and_jacobians",
          [](const DiscreteMap& map, const Eigen::VectorXd& x, const py::object& u,
             bool parameters) {
            const auto r = map.step_and_jacobians(x, input_vector(u), parameters);
            if (parameters) return py::make_tuple(r.x, r.A, r.B, r.P, r.status);
            return py::make_tuple(r.x, r.A, r.B, r.status);
          },
          py::arg("x"), py::arg("u") = py::none(), py::arg("parameters") = false,
          "(x+, A, B, status), or (x+, A, B, P, status) with parameters=True: the step and\n"
          "A = dx+/dx, B = dx+/du, P = dx+/dp (p = the model's parameter_vector()). A refused\n"
          "step returns x, A = I, B = 0 (P = 0) with its status.")
      .def_property_readonly("method", &DiscreteMap::method, "The method's C++ name.")
      .def_property_readonly("h", &DiscreteMap::step_size, "The step of the map.")
      .def_property_readonly("substeps", &DiscreteMap::substeps,
                             "Method steps per step (each of h / substeps).")
      .def_property_readonly("state_dim", &DiscreteMap::state_dim)
      .def_property_readonly("input_dim", &DiscreteMap::input_dim)
      .def_property_readonly("parameter_dim", &DiscreteMap::parameter_dim,
                             "The length of the model's parameter vector (P's columns).");
  m.def("exact_discretization", &exact_discretization, py::arg("A"), py::arg("B"), py::arg("h"),
        "(A_d, B_d) = (exp(A h), int_0^h exp(A s) ds B): the exact zero-order-hold\n"
        "discretisation of x' = A x + B u, from one exponential of [[A, B], [0, 0]] h (Van Loan\n"
        "1978). A is n x n (n <= 6), B n x m (m <= 3; a 1-d B is one column). Raises ValueError\n"
        "for h not finite and > 0, non-finite entries or wrong shapes.");
}

}  // namespace nldyn::python
