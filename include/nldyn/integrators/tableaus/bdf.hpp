// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Coefficients of the variable-order backward differentiation formulas (BDF) and of the
/// numerical differentiation formulas (NDF) of Klopfenstein and Shampine, orders 1 to 5, in the
/// backward-difference form of Shampine and Reichelt (steppers/bdf.hpp).
///
/// With nabla^j the j-th backward difference of the solution at constant step h, the order-k
/// formula for x_(n+1) is (Shampine & Reichelt, eq. (2) and (3))
///
///     sum_(j=1..k) (1/j) nabla^j x_(n+1) - h F(t_(n+1), x_(n+1))
///         = kappa_k gamma_k (x_(n+1) - x_pred),   gamma_k = sum_(j=1..k) 1/j,
///
/// x_pred = sum_(j=0..k) nabla^j x_n the extrapolation of the interpolating polynomial. kappa = 0
/// is the BDF; a negative kappa_k trades a little stability angle for a smaller error constant
/// (the NDF). Written as a correction d = x_(n+1) - x_pred, the equation is
///
///     d - (h / alpha_k) F(t_(n+1), x_pred + d) + psi = 0,   alpha_k = (1 - kappa_k) gamma_k,
///     psi = (1 / alpha_k) sum_(j=1..k) gamma_j nabla^j x_n,
///
/// and the local error of x_(n+1) is error_constant_k d, error_constant_k = kappa_k gamma_k +
/// 1 / (k + 1).
///
/// L. F. Shampine, M. W. Reichelt, "The MATLAB ODE Suite", SIAM J. Sci. Comput. 18 (1997)
/// 1-22, section 2 (the NDF coefficients kappa_k, Table 1).

namespace nldyn::tableaus {

/// The BDFs (Gear's formulas), as in CVODE and LSODE: kappa = 0.
struct Bdf {
  static constexpr const char* name = "BDF";
  static constexpr int max_order = 5;
  static constexpr long double kappa[max_order + 1] = {0, 0, 0, 0, 0, 0};
};

/// The NDFs of orders 1 to 4 and the BDF of order 5 (MATLAB's ode15s and SciPy's BDF):
/// kappa_k = -37/200, -1/9, -0.0823, -0.0415, 0 (Shampine & Reichelt, Table 1).
struct Ndf {
  static constexpr const char* name = "NDF";
  static constexpr int max_order = 5;
  static constexpr long double kappa[max_order + 1] = {0,        -0.1850L, -1.0L / 9,
                                                       -0.0823L, -0.0415L, 0};
};

}  // namespace nldyn::tableaus
