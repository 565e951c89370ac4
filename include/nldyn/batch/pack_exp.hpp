// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// exp of double packs without undefined behaviour for large or non-finite arguments.
/// xsimd's exp (and its tanh, which calls exp(2|x|)) converts the argument's multiple of
/// log 2 to a 64-bit integer before it selects 0 or inf for the lanes out of range; without a
/// vector conversion instruction (SSE2 to AVX2) that conversion is a scalar cast, undefined
/// for |x| > 6.4e18, inf and NaN (UBSan's float-cast-overflow reports it). The models reach
/// such arguments with fast or non-finite states (a regularised friction's tanh(v / v_eps), a
/// Stribeck law's exp). This overload hands xsimd's kernel only the arguments it reduces
/// exactly and gives the others' result itself: the same values, lane for lane, as xsimd's.
///
/// How: as libmvec_math.hpp's sin and cos, an overload of xsimd::exp for `batch<double, A>`
/// more specialised than xsimd's template, found by argument-dependent lookup from the models
/// and from xsimd's own tanh.

#include <xsimd/xsimd.hpp>

namespace xsimd {

/// exp of each lane: xsimd's kernel where |x| <= 746, beyond that 0 (x < 0) or inf (x > 0)
/// as xsimd gives them (exp(-746) is below half the least denormal, exp(710) overflows), and
/// NaN for NaN.
template <class Arch>
batch<double, Arch> exp(const batch<double, Arch>& x) noexcept {
  using Pack = batch<double, Arch>;
  const auto reduced_exactly = abs(x) <= Pack(746.0);  // false for NaN
  const Pack inside = kernel::exp<Arch>(select(reduced_exactly, x, Pack(0.0)), Arch{});
  const Pack outside = select(x > Pack(0.0), constants::infinity<Pack>(), Pack(0.0));
  return select(reduced_exactly, inside, select(x != x, x, outside));
}

}  // namespace xsimd
