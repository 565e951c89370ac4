// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// What a distributed sweep returns: on rank 0 every member by index, elsewhere nothing but
/// the counts.

#include <cstdint>
#include <vector>

#include "nldyn/parallel/sweep_member.hpp"

namespace nldyn {

/// The result of `integrate_ensemble_mpi`. `members` is filled on rank 0 only (root); every
/// rank gets `rank` and `ranks`.
template <class State, class Record>
struct MpiEnsembleResult {
  int rank = 0;
  int ranks = 1;
  int threads = 1;  ///< threads per rank the sweep ran (MpiEnsembleOptions::local.threads resolved)
  /// Rank 0: member i's fate, outcome and record at index i. Other ranks: empty.
  std::vector<SweepMember<State, Record>> members;
  std::int64_t restored = 0;  ///< rank 0: members read from the results file
  std::int64_t computed = 0;  ///< rank 0: members computed in this run (threw included)
  std::int64_t not_run = 0;   ///< rank 0: members without a result (max_chunks reached)
  /// Rank 0: how many members each rank computed in this run (the load balance).
  std::vector<std::int64_t> members_per_rank;
  /// Whether this is rank 0, which holds the results.
  bool root() const { return rank == 0; }
  /// Rank 0: every member has a result (computed now or restored).
  bool complete() const { return not_run == 0; }
};

}  // namespace nldyn
