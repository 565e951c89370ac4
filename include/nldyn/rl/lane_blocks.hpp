// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The loops of the vectorised environments over their sub-environments, split into blocks of
/// a fixed length, so that compilers vectorise them: g++ -O2 (its "very cheap" cost model)
/// vectorises a loop only when its trip count is a known multiple of the vector length and no
/// run-time alias check is needed, hence blocks of a constant length over restrict-qualified
/// pointers.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "nldyn/core/always_inline.hpp"

#if defined(__GNUC__) || defined(__clang__) || defined(_MSC_VER)
#define NLDYN_RESTRICT __restrict
#else
#define NLDYN_RESTRICT
#endif

namespace nldyn::rl::detail {

/// The length of a full block.
inline constexpr std::size_t block_length = 64;

/// A full block's length as a constant of the type.
using FullBlock = std::integral_constant<std::size_t, block_length>;

/// How many resets ahead an environment's memory is asked for (VectorEpisodes::end_step).
inline constexpr std::size_t prefetch_distance = 16;

/// Asks for the cache line at `address` to be loaded (a hint; nothing where the compiler has
/// no such builtin).
inline void prefetch(const void* address) {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(address);
#else
  (void)address;
#endif
}

/// Calls body(first, count) for consecutive blocks [first, first + count) that cover [0, n),
/// in order: count is a `FullBlock` for every full block and a std::size_t below
/// block_length for the last one, if [0, n) does not end on a full block.
template <class Body>
NLDYN_ALWAYS_INLINE void for_each_block(std::size_t n, Body&& body) {
  std::size_t first = 0;
  for (; n - first >= block_length; first += block_length) body(first, FullBlock{});
  if (first < n) body(first, n - first);
}

/// The flags [0, count) of a block (each 0 or 1) as the bits of a word, flag j in bit j.
template <class Count>
NLDYN_ALWAYS_INLINE std::uint64_t flag_bits(Count count, const unsigned char* flags) {
  static_assert(block_length == 64, "a block's flags fill one 64-bit word");
  std::uint64_t bits = 0;
  std::size_t j = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  // Eight flags at a time: flag k is bit 8k of the word read, and the product moves bit 8k to
  // bit 56 + k without carries (its partial products fall on distinct bits).
  for (; count - j >= 8; j += 8) {
    std::uint64_t word;
    std::memcpy(&word, flags + j, sizeof word);
    bits |= ((word * 0x0102040810204080ull) >> 56) << j;
  }
#endif
  for (; j < count; ++j) bits |= static_cast<std::uint64_t>(flags[j] != 0) << j;
  return bits;
}

/// Calls visit(j) for every set bit j of `word`, lowest first.
template <class Visit>
NLDYN_ALWAYS_INLINE void for_each_set_bit(std::uint64_t word, Visit&& visit) {
  while (word != 0) {
#if defined(__GNUC__) || defined(__clang__)
    const int j = __builtin_ctzll(word);
#else
    int j = 0;
    while (((word >> j) & 1u) == 0) ++j;
#endif
    visit(static_cast<std::size_t>(j));
    word &= word - 1;
  }
}

}  // namespace nldyn::rl::detail
