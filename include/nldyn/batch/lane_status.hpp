// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The per-system outcome of batch stepping.

namespace nldyn::batch {

/// What became of one system of a batch.
enum class LaneStatus : unsigned char {
  ok = 0,           ///< every step so far gave a finite state
  non_finite = 1,   ///< a step gave a non-finite state: the system kept the last finite state
                    ///< and is not stepped again until its status is reset to `ok`
  domain_left = 2,  ///< a step gave a state outside the model's domain (`in_domain`, e.g. the
                    ///< softening spring's |a y| < 1): the system kept the last state inside
                    ///< and is not stepped again until its status is reset to `ok`
};

}  // namespace nldyn::batch
