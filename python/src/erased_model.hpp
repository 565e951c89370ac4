// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// A model of N states and one input seen through virtual calls, for the discretised models of
/// the bindings: `DiscretizedModel<Method, ErasedModel<N>>` is compiled once per method and
/// state dimension instead of once per method and model type (the mass-spring family alone has
/// 21 smooth model types). Each f and Jacobian evaluation costs one virtual call.
///
/// The parameter vector is padded to `kMaxParameterDim` entries with zero columns of df/dp,
/// so that one instantiation serves every model: the padded columns of a step's dx+/dp are
/// zero (the map does not depend on them) and the bindings drop them.

#include <array>
#include <memory>
#include <stdexcept>

#include <Eigen/Core>

#include "nldyn/core/model_traits.hpp"
#include "nldyn/core/model_types.hpp"

namespace nldyn::python {

/// The most parameters a bound model has (the mass-spring family's largest is 9).
inline constexpr int kMaxParameterDim = 10;

/// What the erased model forwards to: one implementation per model type.
template <int N>
class ModelInterface {
 public:
  using Types = ParameterizedModelTypes<double, N, 1, kMaxParameterDim>;
  using State = typename Types::State;
  using Input = typename Types::Input;
  using ParameterVector = typename Types::ParameterVector;
  using ParameterJacobian = typename Types::ParameterJacobian;

  ModelInterface() = default;
  ModelInterface(const ModelInterface&) = delete;
  ModelInterface& operator=(const ModelInterface&) = delete;
  virtual ~ModelInterface() = default;

  virtual State f(const State& x, const Input& u) const = 0;
  virtual typename Types::Evaluation f_and_jacobians(const State& x, const Input& u) const = 0;
  /// df/dp in the first `parameter_dim()` columns, zero in the rest.
  virtual ParameterJacobian jacobian_p(const State& x, const Input& u) const = 0;
  /// p in the first `parameter_dim()` entries, zero in the rest.
  virtual ParameterVector parameter_vector() const = 0;
  /// The model's own number of parameters.
  virtual int parameter_dim() const = 0;
  virtual bool in_domain(const State& x) const = 0;
};

/// `ModelInterface` over the model `Model` (held by value).
template <class Model>
class ModelInterfaceOf final : public ModelInterface<Model::state_dim> {
  static constexpr int N = Model::state_dim;
  using Base = ModelInterface<N>;
  static_assert(Model::input_dim == 1, "the bound models have one input");
  static_assert(Model::parameter_dim <= kMaxParameterDim,
                "raise kMaxParameterDim: a bound model has more parameters");

 public:
  explicit ModelInterfaceOf(const Model& model) : model_(model) {}

  typename Base::State f(const typename Base::State& x,
                         const typename Base::Input& u) const override {
    return model_.f(x, u);
  }
  typename Base::Types::Evaluation f_and_jacobians(const typename Base::State& x,
                                                   const typename Base::Input& u) const override {
    const auto e = model_.f_and_jacobians(x, u);
    return {e.f, e.jacobian_x, e.jacobian_u};
  }
  typename Base::ParameterJacobian jacobian_p(const typename Base::State& x,
                                              const typename Base::Input& u) const override {
    typename Base::ParameterJacobian padded = Base::ParameterJacobian::Zero();
    padded.template leftCols<Model::parameter_dim>() = model_.jacobian_p(x, u);
    return padded;
  }
  typename Base::ParameterVector parameter_vector() const override {
    typename Base::ParameterVector padded = Base::ParameterVector::Zero();
    padded.template head<Model::parameter_dim>() = model_.parameter_vector();
    return padded;
  }
  int parameter_dim() const override { return Model::parameter_dim; }
  bool in_domain(const typename Base::State& x) const override {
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

/// One degree of freedom (q, q') for N = 2; the cart-pole's (theta, theta', y, y') for N = 4.
template <int N>
struct ErasedMechanicalStructure;
template <>
struct ErasedMechanicalStructure<2> {
  static constexpr std::array<int, 1> position_indices{0};
  static constexpr std::array<int, 1> velocity_indices{1};
};
template <>
struct ErasedMechanicalStructure<4> {
  static constexpr std::array<int, 2> position_indices{0, 2};
  static constexpr std::array<int, 2> velocity_indices{1, 3};
};

/// The model contract (model_traits.hpp) over a shared `ModelInterface<N>`, with the
/// parameter contract for the analytic step tangents (which read only `jacobian_p`).
template <int N>
class ErasedModel : public ModelInterface<N>::Types, public ErasedMechanicalStructure<N> {
  using Interface = ModelInterface<N>;

 public:
  using Types = typename Interface::Types;
  using typename Types::Evaluation;
  using typename Types::Input;
  using typename Types::InputJacobian;
  using typename Types::ParameterJacobian;
  using typename Types::ParameterVector;
  using typename Types::State;
  using typename Types::StateJacobian;
  static constexpr std::array<const char*, kMaxParameterDim> parameter_names{};

  explicit ErasedModel(std::shared_ptr<const Interface> model) : model_(std::move(model)) {}

  State f(const State& x, const Input& u) const { return model_->f(x, u); }
  Evaluation f_and_jacobians(const State& x, const Input& u) const {
    return model_->f_and_jacobians(x, u);
  }
  StateJacobian jacobian_x(const State& x, const Input& u) const {
    return model_->f_and_jacobians(x, u).jacobian_x;
  }
  InputJacobian jacobian_u(const State& x, const Input& u) const {
    return model_->f_and_jacobians(x, u).jacobian_u;
  }
  ParameterJacobian jacobian_p(const State& x, const Input& u) const {
    return model_->jacobian_p(x, u);
  }
  ParameterVector parameter_vector() const { return model_->parameter_vector(); }
  bool in_domain(const State& x) const { return model_->in_domain(x); }
  int model_parameter_dim() const { return model_->parameter_dim(); }

  /// Part of the parameter contract only: the model type behind the interface is chosen at
  /// run time, so it cannot be rebuilt from a vector here. The tangents that would (the
  /// autodiff ones of StormerVerlet and SymplecticEuler) run on the concrete model instead.
  static ErasedModel from_parameter_vector(const ParameterVector& /*p*/) {
    throw std::logic_error(
        "nldyn (Python): an erased model cannot be rebuilt from a parameter vector");
  }

 private:
  std::shared_ptr<const Interface> model_;
};

}  // namespace nldyn::python
