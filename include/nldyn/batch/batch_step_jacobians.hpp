// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Step Jacobians per lane: for every system of a batch, one step of the discrete-time map
/// x+ = Phi_dt(x; u, p) of a fixed-step method (a DiscretizedModel's `step_and_jacobians`,
/// in SIMD lanes) with A = dx+/dx, B = dx+/du and, on request, P = dx+/dp for the system's own
/// parameters (domain randomisation). The derivatives are the discrete tangents'
/// (discrete/tangents/: internal differentiation through the stages with the model's analytic
/// Jacobians) computed on packs, so each lane equals the scalar `step_and_jacobians` on its
/// system up to the packs' sin/cos (batch_stepper.hpp states the bound).

#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nldyn/batch/batch_matrices.hpp"
#include "nldyn/batch/batch_model.hpp"
#include "nldyn/batch/batch_states.hpp"
#include "nldyn/batch/batch_stepper.hpp"
#include "nldyn/batch/lane_chunk.hpp"
#include "nldyn/batch/lane_status.hpp"
#include "nldyn/core/always_inline.hpp"
#include "nldyn/core/model_traits.hpp"
#include "nldyn/discrete/tangents/explicit_runge_kutta.hpp"
#include "nldyn/discrete/tangents/structure_preserving.hpp"

namespace nldyn::batch {

namespace detail {
/// The stepper whose tangent a batch method has: ExplicitRungeKutta<Tableau> for a tableau,
/// SemiImplicitEuler itself.
template <class Method>
struct TangentMethod {
  using type = ExplicitRungeKutta<Method>;
};
template <>
struct TangentMethod<SemiImplicitEuler> {
  using type = SemiImplicitEuler;
};

/// Throws std::invalid_argument unless a batch of matrices holds one per system.
inline void require_matrix_count(const char* where, const char* name, int matrices, int systems) {
  nldyn::detail::require(matrices == systems,
                         std::string(where) + "the number of " + name + " matrices",
                         static_cast<double>(matrices), "the number of systems of the model");
}

/// Loads entry (r, c) of the lanes of one chunk, selects `value` where `on`, and stores it.
template <class Pack, class Matrices>
void store_selected(const typename Pack::batch_bool_type& on, const Pack& value, Matrices& matrices,
                    int r, int c, int first, int count) {
  double* target = matrices.entry(r, c) + first;
  const Pack old = load_lanes<Pack>(target, count);
  store_lanes(xsimd::select(on, value, old), target, count);
}

/// Keeps, among `lanes`, those in which every entry of `values` (a state, a tangent) is finite.
template <class Mask, class Matrix>
NLDYN_ALWAYS_INLINE void keep_finite(Mask& lanes, const Matrix& values) {
  for (Eigen::Index c = 0; c < Matrix::ColsAtCompileTime; ++c) {
    for (Eigen::Index r = 0; r < Matrix::RowsAtCompileTime; ++r) {
      lanes = lanes & finite_lanes(values(r, c));
    }
  }
}

/// One step with its tangent for every active system whose status is ok; `parameters` is
/// null unless the tangent carries the parameter columns.
template <class Method, TangentColumns Columns, class Model, class ParameterMatrices>
int step_with_tangent(const BatchModel<Model>& model, BatchStates<Model::state_dim>& x,
                      const BatchStates<Model::input_dim>& u, double dt, int substeps,
                      BatchMatrices<Model::state_dim, Model::state_dim>& a,
                      BatchMatrices<Model::state_dim, Model::input_dim>& b,
                      ParameterMatrices* parameters, std::vector<LaneStatus>& status,
                      const std::vector<unsigned char>* active) {
  using PackModel = typename BatchModel<Model>::PackModel;
  using Pack = typename BatchModel<Model>::Pack;
  using Layout = TangentLayout<PackModel, Columns>;
  constexpr int n = Model::state_dim;
  constexpr int m = Model::input_dim;
  constexpr int width = BatchModel<Model>::lane_width;
  constexpr const char* where = "nldyn::batch::step_and_jacobians: ";
  // The matrices first: validate_batch_step resizes an empty status vector once it passes.
  require_matrix_count(where, "A", a.size(), model.size());
  require_matrix_count(where, "B", b.size(), model.size());
  if (parameters != nullptr) require_matrix_count(where, "P", parameters->size(), model.size());
  validate_batch_step(where, "substeps", model.size(), x.size(), u.size(), dt, substeps, status,
                      active);
  const Pack h(dt / substeps);
  const IntegrateOptions<Pack> options;
  int failed = 0;
  for (int chunk = 0; chunk < model.chunks(); ++chunk) {
    const int first = chunk * width;
    const int count = std::min(width, model.size() - first);
    auto on = active_lanes<Pack>(active != nullptr ? active->data() + first : nullptr, count);
    on = on & ok_lanes<Pack>(status.data() + first, count);
    if (!xsimd::any(on)) continue;
    typename PackModel::State xs;
    typename PackModel::Input us;
    for (int c = 0; c < n; ++c) xs(c) = load_lanes<Pack>(x.component(c) + first, count);
    for (int c = 0; c < m; ++c) us(c) = load_lanes<Pack>(u.component(c) + first, count);
    const PackModel& chunk_model = model.chunk(chunk);
    typename PackModel::State y = xs;
    typename Layout::Matrix tangent = Layout::initial();
    auto finite = on;
    DomainLanes<Model, Pack> left(false);
    if constexpr (has_domain_v<Model>) {
      for (int s = 0; s < substeps; ++s) {
        StepTangent<typename TangentMethod<Method>::type>::template advance<Columns>(
            chunk_model, us, h, y, tangent, options);
        // DiscretizedModel's order after each substep: a non-finite state, then a state
        // outside the domain, then a non-finite tangent ends the step.
        keep_finite(finite, y);
        const auto inside = finite & chunk_model.in_domain(y);
        left = left | (finite & ~inside);
        finite = inside;
        keep_finite(finite, tangent);
      }
    } else {
      for (int s = 0; s < substeps; ++s) {
        StepTangent<typename TangentMethod<Method>::type>::template advance<Columns>(
            chunk_model, us, h, y, tangent, options);
      }
      for (int c = 0; c < n; ++c) finite = finite & finite_lanes(y(c));
      for (int c = 0; c < Layout::columns; ++c) {
        for (int r = 0; r < n; ++r) finite = finite & finite_lanes(tangent(r, c));
      }
    }
    for (int c = 0; c < n; ++c) {
      store_lanes(xsimd::select(finite, y(c), xs(c)), x.component(c) + first, count);
      for (int r = 0; r < n; ++r) store_selected(finite, tangent(r, c), a, r, c, first, count);
    }
    for (int c = 0; c < m; ++c) {
      for (int r = 0; r < n; ++r) store_selected(finite, tangent(r, n + c), b, r, c, first, count);
    }
    if constexpr (Layout::p > 0) {
      for (int c = 0; c < Layout::p; ++c) {
        for (int r = 0; r < n; ++r) {
          store_selected(finite, tangent(r, n + m + c), *parameters, r, c, first, count);
        }
      }
    }
    auto lost = on & ~finite;
    if constexpr (has_domain_v<Model>) {
      lost = lost & ~left;
      if (xsimd::any(left)) {
        failed +=
            record_failures<Pack, LaneStatus::domain_left>(left, status.data() + first, count);
      }
    }
    if (xsimd::any(lost)) {
      failed += record_failures<Pack, LaneStatus::non_finite>(lost, status.data() + first, count);
    }
  }
  return failed;
}
}  // namespace detail

/// One step of dt (made of `substeps` method steps of dt / substeps, as a DiscretizedModel's)
/// of `Method` (an explicit tableau such as `tableaus::ClassicRungeKutta4`, or
/// `SemiImplicitEuler`) for every system, with its Jacobians: x_i <- Phi_dt(x_i; u_i, p_i),
/// A_i = dx+/dx, B_i = dx+/du at the step's start. Systems that are inactive (`active` entry
/// zero) or whose status is not `ok` keep their x, A and B; a system whose x+ or Jacobians
/// would not be finite keeps them too and gets `LaneStatus::non_finite`, and for a model with
/// a domain (`in_domain`) one whose state after a substep lies outside it keeps them and gets
/// `LaneStatus::domain_left`, as DiscretizedModel's step ends with `domain_left` (its order:
/// a non-finite state, a state outside, a non-finite tangent). Returns the number of systems
/// that failed in this call.
///
/// Throws std::invalid_argument on the conditions of `BatchStepper::step` (dt, substeps >= 1,
/// sizes of x, u, status and active) and unless A and B hold N matrices; a call that throws
/// changes nothing.
template <class Method, class Model>
int step_and_jacobians(const BatchModel<Model>& model, BatchStates<Model::state_dim>& x,
                       const BatchStates<Model::input_dim>& u, double dt,
                       BatchMatrices<Model::state_dim, Model::state_dim>& a,
                       BatchMatrices<Model::state_dim, Model::input_dim>& b,
                       std::vector<LaneStatus>& status,
                       const std::vector<unsigned char>* active = nullptr, int substeps = 1) {
  return detail::step_with_tangent<Method, TangentColumns::state_and_input>(
      model, x, u, dt, substeps, a, b, static_cast<BatchMatrices<Model::state_dim, 0>*>(nullptr),
      status, active);
}

/// The same with P_i = dx+/dp for each system's parameter vector (the model's documented
/// order, `Model::parameter_names`).
template <class Method, class Model>
int step_and_jacobians(const BatchModel<Model>& model, BatchStates<Model::state_dim>& x,
                       const BatchStates<Model::input_dim>& u, double dt,
                       BatchMatrices<Model::state_dim, Model::state_dim>& a,
                       BatchMatrices<Model::state_dim, Model::input_dim>& b,
                       BatchMatrices<Model::state_dim, Model::parameter_dim>& p,
                       std::vector<LaneStatus>& status,
                       const std::vector<unsigned char>* active = nullptr, int substeps = 1) {
  return detail::step_with_tangent<Method, TangentColumns::state_input_and_parameters>(
      model, x, u, dt, substeps, a, b, &p, status, active);
}

}  // namespace nldyn::batch
