// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// One chunk of a batch: the lanes of systems first, ..., first + count - 1 (count <= the lane
/// width) loaded into packs and stored back. A full chunk is one unaligned load or store per
/// component; the last, partial chunk goes through a lane buffer, so that nothing before
/// the first or past the last system is read or written. Also the lane-wise finiteness test
/// the steppers report failures with, the lanes' statuses read and written, and the mask of
/// the lanes that left the model's domain.

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <xsimd/xsimd.hpp>

#include "nldyn/batch/lane_status.hpp"
#include "nldyn/batch/simd_scalar.hpp"
#include "nldyn/core/always_inline.hpp"
#include "nldyn/core/model_traits.hpp"

namespace nldyn::batch::detail {

/// The lanes [0, count) of a pack from `source[0..count)`; the other lanes repeat
/// `source[0]` (a value of a real system, so that they compute nothing exceptional).
template <class Pack>
Pack load_lanes(const typename Pack::value_type* source, int count) {
  using Real = typename Pack::value_type;
  if (count == static_cast<int>(Pack::size)) return Pack::load_unaligned(source);
  alignas(Pack::arch_type::alignment()) std::array<Real, Pack::size> lanes;
  for (std::size_t lane = 0; lane < Pack::size; ++lane) {
    lanes[lane] = static_cast<int>(lane) < count ? source[lane] : source[0];
  }
  return Pack::load_aligned(lanes.data());
}

/// Writes lanes [0, count) of `value` to `target[0..count)`.
template <class Pack>
void store_lanes(const Pack& value, typename Pack::value_type* target, int count) {
  using Real = typename Pack::value_type;
  if (count == static_cast<int>(Pack::size)) {
    value.store_unaligned(target);
    return;
  }
  alignas(Pack::arch_type::alignment()) std::array<Real, Pack::size> lanes;
  value.store_aligned(lanes.data());
  for (int lane = 0; lane < count; ++lane) target[lane] = lanes[static_cast<std::size_t>(lane)];
}

/// The mask of the lanes [0, count) whose `flags` entry is nonzero (all of them when `flags`
/// is null). A full chunk whose flags are all set costs W byte tests and no stores.
template <class Pack>
NLDYN_ALWAYS_INLINE typename Pack::batch_bool_type active_lanes(const unsigned char* flags,
                                                                int count) {
  using Real = typename Pack::value_type;
  if (count == static_cast<int>(Pack::size)) {
    bool all = true;
    if (flags != nullptr) {
      for (std::size_t lane = 0; lane < Pack::size; ++lane) all = all & (flags[lane] != 0);
    }
    if (all) return typename Pack::batch_bool_type(true);
  }
  alignas(Pack::arch_type::alignment()) std::array<Real, Pack::size> lanes;
  for (std::size_t lane = 0; lane < Pack::size; ++lane) {
    const bool on = static_cast<int>(lane) < count && (flags == nullptr || flags[lane] != 0);
    lanes[lane] = on ? Real(1) : Real(0);
  }
  return Pack::load_aligned(lanes.data()) != Pack(Real(0));
}

/// The lanes of `x` that hold finite numbers, read from the exponent bits with integer
/// operations, so that no floating-point flag (-ffinite-math-only) can fold the test away.
/// One integer test when every lane is finite; lane by lane otherwise. Always inlined: g++
/// calls it out of line otherwise, once per state component and step, with the state in memory.
template <class Real, class Arch>
NLDYN_ALWAYS_INLINE xsimd::batch_bool<Real, Arch> finite_lanes(const xsimd::batch<Real, Arch>& x) {
  static_assert(sizeof(Real) == 8, "nldyn::batch: the finiteness test is written for double");
  using Bits = xsimd::batch<std::uint64_t, Arch>;
  using Pack = xsimd::batch<Real, Arch>;
  const Bits exponent(0x7ff0000000000000ull);
  const Bits bits = xsimd::bitwise_cast<Bits>(x);
  if (!xsimd::any((bits & exponent) == exponent)) return xsimd::batch_bool<Real, Arch>(true);
  alignas(Arch::alignment()) std::array<std::uint64_t, Pack::size> lane_bits;
  bits.store_aligned(lane_bits.data());
  alignas(Arch::alignment()) std::array<Real, Pack::size> flags;
  for (std::size_t lane = 0; lane < Pack::size; ++lane) {
    flags[lane] =
        (lane_bits[lane] & 0x7ff0000000000000ull) != 0x7ff0000000000000ull ? Real(1) : Real(0);
  }
  return Pack::load_aligned(flags.data()) != Pack(Real(0));
}

/// The mask of the lanes [0, count) whose status is ok; a full chunk of ok lanes costs W byte
/// tests.
template <class Pack>
NLDYN_ALWAYS_INLINE typename Pack::batch_bool_type ok_lanes(const LaneStatus* status, int count) {
  if (count == static_cast<int>(Pack::size)) {
    bool all = true;
    for (std::size_t lane = 0; lane < Pack::size; ++lane) {
      all = all & (status[lane] == LaneStatus::ok);
    }
    if (all) return typename Pack::batch_bool_type(true);
  }
  unsigned char flags[Pack::size] = {};
  for (int lane = 0; lane < count; ++lane) {
    flags[lane] = status[lane] == LaneStatus::ok ? 1 : 0;
  }
  return active_lanes<Pack>(flags, count);
}

/// What stands for the mask of the lanes that left the domain when the model has none.
struct NoLanes {
  explicit constexpr NoLanes(bool /*lanes*/) {}
};

/// The mask of the lanes that left the domain of `Model` (has_domain_v: `in_domain`, a mask
/// on packs), or NoLanes for a model without one, so that its step loops carry nothing more.
template <class Model, class Pack>
using DomainLanes =
    std::conditional_t<has_domain_v<Model>, typename Pack::batch_bool_type, NoLanes>;

/// Marks the `lost` lanes with `failure`; returns how many there are.
template <class Pack, LaneStatus failure>
int record_failures(const typename Pack::batch_bool_type& lost, LaneStatus* status, int count) {
  using Real = typename Pack::value_type;
  alignas(Pack::arch_type::alignment()) Real flags[Pack::size];
  xsimd::select(lost, Pack(Real(1)), Pack(Real(0))).store_aligned(flags);
  int failed = 0;
  for (int lane = 0; lane < count; ++lane) {
    if (flags[lane] != Real(0)) {
      status[lane] = failure;
      ++failed;
    }
  }
  return failed;
}

}  // namespace nldyn::batch::detail
