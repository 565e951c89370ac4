// SPDX-License-Identifier: MIT
// The round trip of a sweep's chunk request between two ranks (an input to the scaling model
// of BENCHMARKS.md section 10): rank 1 sends a request carrying a chunk's results, rank 0
// answers with the next chunk's member indices, as integrate_ensemble_mpi does. Rank 0 waits
// either in a blocking probe ("polling": the transport's own latency) or as the sweep's
// dispatcher does, probing without blocking between sleeps of 50 us doubling to 1 ms
// ("sleeping": the delay a worker would see without requests in flight).
//
// Usage: mpirun -np 2 mpi_chunk_latency [round-trips] (default 2000). Prints, for results
// messages of 0, 1 KiB, 16 KiB and 64 KiB, the median and 90th-percentile round trip.

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0;
  int size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int trips = argc > 1 ? std::max(10, std::atoi(argv[1])) : 2000;
  if (size != 2) {
    if (rank == 0) std::fprintf(stderr, "mpi_chunk_latency: run it on 2 ranks\n");
    MPI_Finalize();
    return 2;
  }
  const int kChunk = 64;  // member indices per reply
  std::vector<std::int64_t> indices(kChunk, 1);
  for (const bool sleeping : {false, true}) {
    for (const int bytes : {0, 1024, 16 * 1024, 64 * 1024}) {
      std::vector<char> results(static_cast<std::size_t>(bytes), 'r');
      std::vector<double> times;
      MPI_Barrier(MPI_COMM_WORLD);
      for (int k = 0; k < trips; ++k) {
        if (rank == 1) {
          const auto start = std::chrono::steady_clock::now();
          MPI_Send(results.data(), bytes, MPI_CHAR, 0, 1, MPI_COMM_WORLD);
          MPI_Recv(indices.data(), kChunk, MPI_INT64_T, 0, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          times.push_back(
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        } else {
          MPI_Status status;
          if (sleeping) {
            int arrived = 0;
            auto pause = std::chrono::microseconds(50);
            for (;;) {
              MPI_Iprobe(1, 1, MPI_COMM_WORLD, &arrived, &status);
              if (arrived) break;
              std::this_thread::sleep_for(pause);
              pause = std::min(2 * pause, std::chrono::microseconds(1000));
            }
          } else {
            MPI_Probe(1, 1, MPI_COMM_WORLD, &status);
          }
          MPI_Recv(results.data(), bytes, MPI_CHAR, 1, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          MPI_Send(indices.data(), kChunk, MPI_INT64_T, 1, 2, MPI_COMM_WORLD);
        }
      }
      if (rank == 1) {
        std::printf("%-8s results %6d B: round trip median %7.2f us, 90%% %7.2f us\n",
                    sleeping ? "sleeping" : "polling", bytes, 1e6 * percentile(times, 0.5),
                    1e6 * percentile(times, 0.9));
        std::fflush(stdout);
      }
    }
  }
  MPI_Finalize();
  return 0;
}
