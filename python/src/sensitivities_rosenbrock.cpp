// SPDX-License-Identifier: MIT
// Rodas4's and Rodas5P's forward sensitivities of the pendulum, Duffing and cart-pole models
// (their own translation unit).
#include "nldyn/models/cart_pole.hpp"
#include "nldyn/models/cart_pole_reduced.hpp"
#include "nldyn/models/duffing.hpp"
#include "nldyn/models/pendulum.hpp"
#include "sensitivities_rosenbrock_impl.hpp"

namespace nldyn::python {

#define NLDYN_PYTHON_ROSENBROCK_HOLDER(Holder)                                   \
  template SensitivityRun rosenbrock_sensitivities_holder<Holder>(const Holder&, \
                                                                  const SensitivityRequest&);
NLDYN_PYTHON_ROSENBROCK_HOLDER(Pendulum<>)
NLDYN_PYTHON_ROSENBROCK_HOLDER(Duffing<>)
NLDYN_PYTHON_ROSENBROCK_HOLDER(CartPole<>)
NLDYN_PYTHON_ROSENBROCK_HOLDER(CartPoleReduced<>)
#undef NLDYN_PYTHON_ROSENBROCK_HOLDER

}  // namespace nldyn::python
