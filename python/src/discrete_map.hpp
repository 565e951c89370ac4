// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// A discretised model as Python holds it: `DiscreteMap` is `nldyn::DiscretizedModel` of a
/// (method, model) pair chosen at run time, with dynamic-size results. The methods with an
/// analytic step tangent run on `ErasedModel<N>` (one instantiation per method and state
/// dimension: discrete_2.cpp, discrete_4.cpp); StormerVerlet and SymplecticEuler, whose
/// tangent is autodiff through the stepper and needs the model on an autodiff scalar, run on
/// the concrete model (discrete_models.cpp).

#include <memory>
#include <string>

#include <Eigen/Core>

#include "erased_model.hpp"
#include "nldyn/integrators/integration_result.hpp"

namespace nldyn::python {

/// What `step_and_jacobians` returns: x+, A = dx+/dx, B = dx+/du and, when asked for,
/// P = dx+/dp (empty otherwise); a refused step returns x, A = I, B = 0 (P = 0).
struct DiscreteStepResult {
  Eigen::VectorXd x;
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
  Eigen::MatrixXd P;
  IntegrationStatus status = IntegrationStatus::success;
};

/// x_{k+1} = Phi_h(x_k, u_k) of one model under one fixed-step method.
class DiscreteMap {
 public:
  DiscreteMap() = default;
  DiscreteMap(const DiscreteMap&) = delete;
  DiscreteMap& operator=(const DiscreteMap&) = delete;
  virtual ~DiscreteMap() = default;

  /// x+ (or x when the step was refused) and the status. Throws std::invalid_argument for a
  /// wrong size of x or u.
  virtual DiscreteStepResult step(const Eigen::VectorXd& x, const Eigen::VectorXd& u) const = 0;
  /// x+ with A and B, and P when `parameters`.
  virtual DiscreteStepResult step_and_jacobians(const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                                                bool parameters) const = 0;
  virtual int state_dim() const = 0;
  virtual int input_dim() const = 0;
  virtual int parameter_dim() const = 0;
  virtual double step_size() const = 0;
  virtual int substeps() const = 0;
  virtual const std::string& method() const = 0;
};

/// The map of `method` (a fixed-step method's C++ name) on an erased model. Throws
/// std::invalid_argument for an unknown or adaptive method, a method without an analytic
/// tangent (those take the concrete model), h not finite and > 0, or substeps < 1.
std::unique_ptr<DiscreteMap> discretize_erased_2(const std::string& method,
                                                 std::shared_ptr<const ModelInterface<2>> model,
                                                 double h, int substeps);
std::unique_ptr<DiscreteMap> discretize_erased_4(const std::string& method,
                                                 std::shared_ptr<const ModelInterface<4>> model,
                                                 double h, int substeps);

/// The map of `method` on the model held by `holder` (a model, or the mass-spring family's
/// variant); defined and instantiated for the bound holders in discrete_models.cpp.
template <class Holder>
std::unique_ptr<DiscreteMap> discretize_holder(const Holder& holder, const std::string& method,
                                               double h, int substeps);

}  // namespace nldyn::python
