// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// xsimd's `batch` as an nldyn scalar: a pack of lanes that the models, written once on
/// their template Scalar, evaluate lane by lane in SIMD registers. This header tells nldyn
/// (LaneTraits, MaskTraits, real_scalar_t) and Eigen (NumTraits) what a pack is. Needs
/// xsimd 8 (Debian `libxsimd-dev`); the rest of nldyn does not.
///
/// Every arithmetic operation of a pack rounds lane by lane as the scalar operation does;
/// sin and cos of double packs are glibc's libmvec where the build found it
/// (nldyn/batch/libmvec_math.hpp), xsimd's elsewhere, and exp and tanh are xsimd's (exp
/// guarded against arguments its kernel cannot reduce, nldyn/batch/pack_exp.hpp): each
/// differs from glibc's scalar function by a few ulp (tests/batch/batch_test.cpp states the
/// bound on the integrated states).

#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <xsimd/xsimd.hpp>

#include "nldyn/batch/libmvec_math.hpp"
#include "nldyn/batch/pack_exp.hpp"
#include "nldyn/core/scalar_traits.hpp"

namespace nldyn {

/// The pack of `Real` of the widest instruction set the translation unit is compiled for
/// (AVX2 with -march=native on a recent x86: 4 doubles; SSE2 without: 2).
template <class Real = double>
using SimdScalar = xsimd::batch<Real>;

/// The number of lanes of `SimdScalar<Real>`.
template <class Real = double>
inline constexpr int simd_width = static_cast<int>(SimdScalar<Real>::size);

template <class Real, class Arch>
struct LaneTraits<xsimd::batch<Real, Arch>> {
  using Pack = xsimd::batch<Real, Arch>;
  static constexpr bool is_pack = true;
  static constexpr int size = static_cast<int>(Pack::size);
  /// The value of lane `lane` (0 <= lane < size).
  static Real lane(const Pack& pack, int lane) {
    alignas(Pack::arch_type::alignment()) std::array<Real, Pack::size> values;
    pack.store_aligned(values.data());
    return values[static_cast<std::size_t>(lane)];
  }
};

template <class Real, class Arch>
struct MaskTraits<xsimd::batch_bool<Real, Arch>> {
  using Mask = xsimd::batch_bool<Real, Arch>;
  static xsimd::batch<Real, Arch> select(const Mask& mask, const xsimd::batch<Real, Arch>& if_true,
                                         const xsimd::batch<Real, Arch>& if_false) {
    return xsimd::select(mask, if_true, if_false);
  }
  static bool all(const Mask& mask) { return xsimd::all(mask); }
};

namespace detail {
template <class Real, class Arch>
struct RealScalar<xsimd::batch<Real, Arch>> {
  using type = Real;
};
}  // namespace detail

}  // namespace nldyn

namespace Eigen {
/// A pack is a real scalar to Eigen, with the costs of one lane's operation.
template <class T, class Arch>
struct NumTraits<xsimd::batch<T, Arch>> : GenericNumTraits<T> {
  using Real = xsimd::batch<T, Arch>;
  using NonInteger = Real;
  using Nested = Real;
  using Literal = Real;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
};
}  // namespace Eigen
