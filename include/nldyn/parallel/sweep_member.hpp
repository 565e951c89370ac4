// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// What a distributed sweep keeps of one member: whether it ran, how its integration ended
/// (FinalOutcome) and the user's record of it.

#include <cstdint>
#include <string>

#include "nldyn/ensemble/final_outcome.hpp"

namespace nldyn {

/// Whether a sweep member has a result. The values are those of the results file
/// (sweep_file.hpp), so they never change.
enum class MemberFate : std::uint32_t {
  not_run = 0,   ///< not computed: the sweep was limited (max_chunks) or ended before it
  computed = 1,  ///< integrated; `outcome` says how the integration ended (success or not)
  threw = 2,     ///< user code (build, system, event, record) threw; `error` holds its message
};

/// One member of a distributed sweep, as rank 0 returns it. `outcome` and `record` are
/// value-initialised unless fate == computed. A failed integration is `computed` with a
/// failure status in `outcome`: it is a result, not an error.
template <class State, class Record>
struct SweepMember {
  MemberFate fate = MemberFate::not_run;
  /// Zero state and counts until the member is computed (never uninitialised memory).
  FinalOutcome<State> outcome{IntegrationStatus::success, {}, State(State::Zero()), {}, {}};
  Record record{};
  std::string error;  ///< the exception's what(), for fate == threw
};

}  // namespace nldyn
