// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// A step's tangent by forward-mode automatic differentiation through the method's own
/// stepper: the state enters seeded with the rows of T, the held input and the parameter
/// vector with unit directions, and the step's result carries T+ in its derivatives. Exact
/// to rounding for explicit stages, to the iteration's convergence for implicit ones. It is
/// the tangent of the methods without an analytic one, and the reference the analytic
/// tangents are tested against.

#include <utility>

#include <Eigen/Core>

#include "nldyn/core/autodiff_jacobian.hpp"
#include "nldyn/discrete/tangent.hpp"
#include "nldyn/discrete/tangents/stepper_step.hpp"
#include "nldyn/integrators/integrate_options.hpp"

namespace nldyn::detail {

/// Forward-mode autodiff over the columns of a tangent of `Model`: the dual scalar, and the
/// model, input and options carried over to it, seeded with the tangent's directions (the
/// input's and the parameters' columns as unit directions).
template <class Model, TangentColumns Columns>
struct TangentDuals {
  using Layout = TangentLayout<Model, Columns>;
  using Real = typename Model::Scalar;
  using AD = AutoDiff<Real, Layout::columns>;
  using Derivatives = Eigen::Matrix<Real, Layout::columns, 1>;
  using ModelAD = decltype(std::declval<const Model&>().template cast<AD>());
  using StateAD = Eigen::Matrix<AD, Layout::n, 1>;
  using InputAD = Eigen::Matrix<AD, Layout::m, 1>;
  using Tangent = typename Layout::Matrix;

  /// The model on dual scalars, its parameters seeded when the tangent carries them.
  static ModelAD model(const Model& model) {
    if constexpr (Layout::p > 0) {
      const auto p = model.parameter_vector();
      typename ModelAD::ParameterVector p_ad;
      for (int k = 0; k < Layout::p; ++k) {
        p_ad(k) = AD(p(k), Layout::columns, Layout::n + Layout::m + k);
      }
      return ModelAD::from_parameter_vector(p_ad);
    } else {
      return model.template cast<AD>();
    }
  }

  static InputAD input(const typename Model::Input& u) {
    InputAD u_ad;
    for (int j = 0; j < Layout::m; ++j) u_ad(j) = AD(u(j), Layout::columns, Layout::n + j);
    return u_ad;
  }

  /// The state with the rows of T as its derivatives.
  static void seed(const typename Model::State& x, const Tangent& tangent, StateAD& x_ad) {
    for (int i = 0; i < Layout::n; ++i) {
      x_ad(i) = AD(x(i), Derivatives(tangent.row(i).transpose()));
    }
  }

  /// The derivatives of a dual state, row by row.
  static void derivatives(const StateAD& x_ad, Tangent& tangent) {
    for (int i = 0; i < Layout::n; ++i) tangent.row(i) = x_ad(i).derivatives().transpose();
  }

  static IntegrateOptions<AD> options(const IntegrateOptions<Real>& options) {
    IntegrateOptions<AD> options_ad;
    options_ad.rtol = AD(options.rtol);
    options_ad.atol = AD(options.atol);
    for (const Real& r : options.rtol_components) options_ad.rtol_components.push_back(AD(r));
    for (const Real& a : options.atol_components) options_ad.atol_components.push_back(AD(a));
    options_ad.newton.tolerance = AD(options.newton.tolerance);
    options_ad.newton.max_iterations = options.newton.max_iterations;
    options_ad.jacobian_differences.increment = options.jacobian_differences.increment;
    options_ad.jacobian_differences.factor = AD(options.jacobian_differences.factor);
    options_ad.dt = AD(options.dt);
    return options_ad;
  }
};

template <class Method>
struct AutodiffStepTangent {
  template <TangentColumns Columns, class Model, class Tangent>
  static IntegrationStatus advance(const Model& model, const typename Model::Input& u,
                                   const typename Model::Scalar& h, typename Model::State& x,
                                   Tangent& tangent,
                                   const IntegrateOptions<typename Model::Scalar>& options) {
    using Duals = TangentDuals<Model, Columns>;
    using AD = typename Duals::AD;
    typename Duals::StateAD x_ad;
    Duals::seed(x, tangent, x_ad);
    auto options_ad = Duals::options(options);
    options_ad.dt = AD(h);
    typename Duals::StateAD x_new;
    const IntegrationStatus status = stepper_step(Method{}, Duals::model(model), Duals::input(u),
                                                  AD(h), x_ad, x_new, options_ad);
    if (status != IntegrationStatus::success) return status;
    for (int i = 0; i < Duals::Layout::n; ++i) x(i) = x_new(i).value();
    Duals::derivatives(x_new, tangent);
    return IntegrationStatus::success;
  }
};

}  // namespace nldyn::detail
