// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// How a distributed sweep runs: the communicator, the members per request, the threads in
/// each rank, the results file and its restart. None of these changes any member's result.

#include <mpi.h>

#include <cstdint>
#include <string>

#include "nldyn/ensemble/ensemble_options.hpp"

namespace nldyn {

/// Options of `integrate_ensemble_mpi` (integrate_ensemble_mpi.hpp).
struct MpiEnsembleOptions {
  /// The ranks taking part (the sweep communicates on a duplicate of it, so its messages
  /// never meet the program's own). Every rank of it must call the sweep.
  MPI_Comm communicator = MPI_COMM_WORLD;
  /// Members per request to rank 0; 0 chooses it per request, shrinking as the sweep ends
  /// (mpi_chunk_size).
  std::int64_t chunk_size = 0;
  /// The threads inside each rank: `local.threads` per rank (0: the node's hardware threads
  /// divided among the ranks on that node; the launcher must give each rank that many cores:
  /// Open MPI binds a rank to one core unless told `--map-by slot:PE=n` or `--bind-to none`),
  /// `local.chunk_size` members per thread task within a request. `local.progress` is called on
  /// rank 0 with the members done across all ranks in this run (restored members not counted).
  EnsembleOptions local;
  /// Where rank 0 writes each member's entry as it arrives (sweep_file.hpp); empty: no file.
  std::string results_file;
  /// Read `results_file`, when it exists, and compute only the members it lacks. A file of
  /// another sweep (member count, record or state layout, sweep_id) is rejected.
  bool resume = false;
  /// Written into the file's header and required to match on resume: e.g. a hash of the
  /// sweep's parameters, so that a file of the same shape from another sweep is rejected.
  std::uint64_t sweep_id = 0;
  /// Hand out at most this many requests in this run, then return with the rest not_run
  /// (< 0: no limit): for job time limits, and to test restarts.
  std::int64_t max_chunks = -1;
};

}  // namespace nldyn
