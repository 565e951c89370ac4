// SPDX-License-Identifier: MIT
// BatchSystems of SmoothMassSpring models: one batch per spring x friction law type (its own
// translation unit: 21 pack model types).
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "batch_of.hpp"
#include "mass_spring_family.hpp"

namespace nldyn::python::detail {

std::unique_ptr<AnyBatch> make_mass_spring_batch(const pybind11::list& models,
                                                 const std::string& method) {
  std::vector<SmoothMassSpringHolder> holders;
  if (!batch_models_of(models, holders)) return nullptr;
  return std::visit(
      [&](const auto& first) -> std::unique_ptr<AnyBatch> {
        using Model = std::decay_t<decltype(first)>;
        std::vector<Model> list;
        list.reserve(holders.size());
        for (const auto& holder : holders) {
          const Model* model = std::get_if<Model>(&holder.model);
          if (model == nullptr) {
            throw std::invalid_argument(
                std::string(kWhere) +
                ": every SmoothMassSpring of a batch must have the spring and friction law "
                "types of the first (their parameters may differ)");
          }
          list.push_back(*model);
        }
        return std::make_unique<BatchOf<Model>>(list, method);
      },
      holders.front().model);
}

}  // namespace nldyn::python::detail
