// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// How an ensemble runs: threads, chunk size, progress reporting. None of these changes any
/// member's result.

#include <cstdint>
#include <functional>

namespace nldyn {

/// Options of `integrate_ensemble` (integrate_ensemble.hpp).
struct EnsembleOptions {
  /// Threads, the caller included; 0 means std::thread::hardware_concurrency. Must be >= 0
  /// in every form: a negative value is refused (std::invalid_argument) even when the
  /// ensemble runs on a ThreadPool the caller passes, whose size is then used instead.
  int threads = 0;
  /// Members per task claimed from the shared counter; 0 chooses it (ensemble_chunk_size).
  std::int64_t chunk_size = 0;
  /// Called with (members done, members total), from one thread at a time, in increasing
  /// order of `done`, at most once per `progress_interval` seconds while the ensemble runs,
  /// and always once at the end with done == total (from the calling thread). Empty: none.
  std::function<void(std::int64_t done, std::int64_t total)> progress;
  double progress_interval = 0.1;  ///< seconds between progress calls, >= 0
};

}  // namespace nldyn
