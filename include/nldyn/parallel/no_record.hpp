// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The record callable of a sweep that keeps only each member's FinalOutcome.

namespace nldyn {

/// An empty record: nothing is stored or sent beyond the FinalOutcome.
struct NoRecord {};

/// The record callable that keeps nothing: pass `nldyn::no_record` to
/// `integrate_ensemble_mpi` to keep each member's FinalOutcome alone.
struct NoRecordFn {
  template <class Result>
  NoRecord operator()(const Result& /*result*/) const {
    return {};
  }
};

/// See NoRecordFn.
inline constexpr NoRecordFn no_record{};

}  // namespace nldyn
