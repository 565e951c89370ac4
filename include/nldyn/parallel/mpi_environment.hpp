// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// MPI started and finished around a program's sweeps, with the thread support they need.

#include <mpi.h>

#include <stdexcept>
#include <string>

namespace nldyn {

/// Initialises MPI unless it already is (then it only queries it) and finalises it on
/// destruction if it initialised it. Asks for MPI_THREAD_FUNNELED: the sweeps run threads,
/// and only the thread that initialised MPI calls it. Works under mpirun and for a plain
/// binary (MPI's singleton init: one rank).
///
///     int main(int argc, char** argv) {
///       nldyn::MpiEnvironment mpi(argc, argv);
///       ... nldyn::integrate_ensemble_mpi(...) ...
///     }
///
class MpiEnvironment {
 public:
  /// MPI_Init_thread with `argc`/`argv` and the `required` level.
  MpiEnvironment(int& argc, char**& argv, int required = MPI_THREAD_FUNNELED) {
    start(&argc, &argv, required);
  }
  /// MPI_Init_thread without the command line.
  explicit MpiEnvironment(int required = MPI_THREAD_FUNNELED) { start(nullptr, nullptr, required); }
  MpiEnvironment(const MpiEnvironment&) = delete;
  MpiEnvironment& operator=(const MpiEnvironment&) = delete;
  ~MpiEnvironment() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owner_ && !finalized) MPI_Finalize();
  }

  /// The thread support MPI provides (MPI_THREAD_SINGLE ... MPI_THREAD_MULTIPLE).
  int thread_support() const { return provided_; }
  /// This process's rank in MPI_COMM_WORLD.
  int rank() const { return rank_; }
  /// The number of ranks in MPI_COMM_WORLD.
  int size() const { return size_; }
  /// Whether this is rank 0, which holds a sweep's results.
  bool root() const { return rank_ == 0; }

 private:
  void start(int* argc, char*** argv, int required) {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      MPI_Init_thread(argc, argv, required, &provided_);
      owner_ = true;
    } else {
      MPI_Query_thread(&provided_);
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }

  bool owner_ = false;
  int provided_ = MPI_THREAD_SINGLE;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace nldyn
