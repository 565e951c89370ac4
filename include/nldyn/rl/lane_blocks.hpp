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

/// Calls body(first, count) for consecutive blocks [first, first + count) that cover [0, n),
/// in order: count is a `FullBlock` for every full block and a std::size_t below
/// block_length for the last one, if [0, n) does not end on a full block.
template <class Body>
NLDYN_ALWAYS_INLINE void for_each_block(std::size_t n, Body&& body) {
  std::size_t first = 0;
  for (; n - first >= block_length; first += block_length) body(first, FullBlock{});
  if (first < n) body(first, n - first);
}

/// Calls visit(j) for every j < count with flags[j] nonzero, in increasing j. Eight flags are
/// tested at once (as one word), so that a block with few set flags costs few branches.
template <class Count, class Visit>
NLDYN_ALWAYS_INLINE void for_each_set_flag(Count count, const unsigned char* flags, Visit&& visit) {
  std::size_t j = 0;
  for (; count - j >= 8; j += 8) {
    std::uint64_t word;
    std::memcpy(&word, flags + j, sizeof word);
    if (word == 0) continue;
#if defined(__GNUC__) && defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    // Flag j + k is byte k of the word, bits 8k to 8k + 7: the lowest set bit is the first set
    // flag's; clearing that flag's byte leaves the later ones.
    do {
      const int bit = __builtin_ctzll(word);
      visit(j + static_cast<std::size_t>(bit / 8));
      word &= ~(std::uint64_t{0xff} << (bit / 8 * 8));
    } while (word != 0);
#else
    for (std::size_t k = 0; k < 8; ++k) {
      if (flags[j + k] != 0) visit(j + k);
    }
#endif
  }
  for (; j < count; ++j) {
    if (flags[j] != 0) visit(j);
  }
}

}  // namespace nldyn::rl::detail
