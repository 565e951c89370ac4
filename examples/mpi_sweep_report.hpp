// SPDX-License-Identifier: MIT
#pragma once

// What the MPI examples report beyond their physics: ranks, threads, how many members each
// rank computed (the dynamic load balance at work) and the CPU time spent per member, summed
// over the ranks (wall time hides how loaded a shared machine was).

#include <ctime>
#include <string>
#include <vector>

#include <mpi.h>

namespace mpi_example {

// This process's CPU time in seconds, all its threads.
inline double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The CPU seconds of every rank since `start` (this rank's), summed on rank 0.
inline double total_cpu_seconds(double start) {
  double mine = process_cpu_seconds() - start;
  double total = 0;
  MPI_Reduce(&mine, &total, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
  return total;
}

// "on 2 ranks x 1 thread (members per rank: 20, 21; 1.23 ms CPU per member)".
inline std::string where(int ranks, int threads, const std::vector<std::int64_t>& per_rank,
                         double cpu_seconds, std::int64_t members) {
  std::string text = "on " + std::to_string(ranks) + (ranks == 1 ? " rank x " : " ranks x ") +
                     std::to_string(threads) + (threads == 1 ? " thread" : " threads") +
                     " (members per rank:";
  for (std::size_t r = 0; r < per_rank.size(); ++r) {
    text += (r == 0 ? " " : ", ") + std::to_string(per_rank[r]);
  }
  char cpu[64];
  std::snprintf(cpu, sizeof cpu, "; %.4g ms CPU per member)",
                1e3 * cpu_seconds / static_cast<double>(members > 0 ? members : 1));
  return text + cpu;
}

}  // namespace mpi_example
