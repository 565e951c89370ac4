// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// `integrate_ensemble_mpi`: the thread ensemble's description (member count, a `build(i)`
/// callable, method, t0, t1, options, events) distributed over MPI ranks, with threads inside
/// each rank, keeping per member its FinalOutcome and a user record:
///
///     nldyn::MpiEnvironment environment(argc, argv);
///     auto poincare = [](const nldyn::IntegrationResult<State>& r) {
///       std::array<double, 32> y{};
///       for (std::size_t j = 0; j < r.trajectory.size(); ++j) y[j] = r.trajectory.states[j](0);
///       return y;
///     };
///     nldyn::MpiEnsembleOptions mpi;
///     mpi.results_file = "sweep.bin";
///     mpi.resume = true;  // a restarted job computes only what the file lacks
///     const auto sweep = nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, members, build,
///                                                      0.0, t1, options, poincare, mpi);
///     if (sweep.root()) { ... sweep.members[i].outcome, sweep.members[i].record ... }
///
/// Promises.
/// - Member i's outcome is, bit for bit, `final_outcome(integrate(...))` of member i's
///   problem, as `integrate_ensemble_final` returns it, and its record is `record` of that
///   integration's result, whatever the number of ranks, threads and chunk sizes: each member
///   runs the serial engine with its own stepper (detail::integrate_member, shared with the
///   thread layer), and the schedule only decides where.
/// - A member whose integration fails numerically is `computed` with its failure status.
/// - A member whose user code (build, system, event, record) throws is recorded as `threw`
///   with the exception's message (cut to 1024 bytes) and the sweep goes on; the other ranks
///   never wait on it. (The thread layer instead throws for the lowest member that threw; a
///   cluster job should not lose every other rank's work to one member, and which members
///   threw is, like every result, independent of the schedule.)
/// - Results are gathered to rank 0, by index. With `results_file` set, rank 0 appends each
///   member's entry to the file as it arrives (format: sweep_file.hpp, flushed per chunk).
///
/// When a rank dies. MPI's default error handler (MPI_ERRORS_ARE_FATAL) aborts the whole job
/// when a rank dies or a message fails, and an error outside any member's user code in a
/// job of several ranks (the results file cannot be written, memory exhausted) calls
/// MPI_Abort: no rank waits forever. Everything rank 0 wrote before is in the results file;
/// running the same program again with `resume = true` reads it, drops an entry cut mid-write,
/// and computes only the members it lacks, on any number of ranks. The restarted sweep's
/// results are those of an uninterrupted one.
///
/// Work distribution and why rank 0 computes too. Adaptive members differ in cost by orders
/// of magnitude near separatrices, so ranks ask rank 0 for chunks of member indices on demand
/// (MPI point-to-point) instead of taking static blocks. Each worker keeps three requests in
/// flight, so the next chunk is already there when it finishes one: the round trip, and rank
/// 0's delay in answering on a loaded node, are hidden behind a chunk's work. A worker's results
/// travel with its next request; rank 0 answers a request as soon as it sees it and receives the
/// results without blocking, so neither side waits for the other's progress (a large message may
/// need the sender's next MPI call to finish, which comes only after its next chunk). On the small
/// rank counts of a workstation or a few nodes a rank 0 that only dispatched would waste a large
/// share of the machine (half of it on two ranks), so rank 0 computes as well: its chunks run on a
/// compute thread (with the rank's thread pool) while the thread that initialised MPI serves
/// requests, probing without blocking and sleeping between probes (50 to 1000 microseconds), so
/// that serving costs little CPU. Only that thread calls MPI, so MPI_THREAD_FUNNELED suffices and
/// is all that is asked for (MpiEnvironment); when MPI provides less, each rank runs one thread and
/// rank 0 of a job of several ranks only serves.

#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <exception>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "nldyn/ensemble/final_outcome.hpp"
#include "nldyn/ensemble/integrate_ensemble.hpp"
#include "nldyn/ensemble/thread_pool.hpp"
#include "nldyn/parallel/mpi_ensemble_options.hpp"
#include "nldyn/parallel/mpi_ensemble_result.hpp"
#include "nldyn/parallel/no_record.hpp"
#include "nldyn/parallel/sweep_entry.hpp"
#include "nldyn/parallel/sweep_file.hpp"
#include "nldyn/parallel/sweep_member.hpp"

namespace nldyn {

/// The members per request when MpiEnsembleOptions::chunk_size is 0, recomputed at each
/// request from the members not yet handed out ("guided" self-scheduling): an eighth of an
/// even share per rank and thread, between 1 and 256 members per thread. Early requests are
/// large, so that a request of cheap members carries work worth its message; the last ones
/// hold one member per thread, so that the ranks finish together (BENCHMARKS.md section 10
/// derives both bounds).
inline std::int64_t mpi_chunk_size(std::int64_t remaining, int ranks, int threads) {
  const std::int64_t per_thread = remaining / (8 * std::int64_t{ranks} * threads);
  return threads * std::clamp<std::int64_t>(per_thread, 1, 256);
}

namespace detail {

constexpr int kSweepRequestTag = 1;  // worker -> 0: a finished chunk's entries (or none), a request
constexpr int kSweepWorkTag = 2;     // 0 -> worker: member indices; none means no more work
constexpr int kSweepPrefetch = 3;    // requests each worker keeps in flight

/// A duplicate of the user's communicator, freed on scope exit.
class SweepCommunicator {
 public:
  explicit SweepCommunicator(MPI_Comm comm) { MPI_Comm_dup(comm, &comm_); }
  SweepCommunicator(const SweepCommunicator&) = delete;
  SweepCommunicator& operator=(const SweepCommunicator&) = delete;
  ~SweepCommunicator() { MPI_Comm_free(&comm_); }
  MPI_Comm get() const { return comm_; }

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
};

template <class Codec>
void validate_mpi_ensemble(std::int64_t members, const MpiEnsembleOptions& mpi) {
  validate_ensemble(members, mpi.local);
  if (mpi.chunk_size < 0) {
    throw std::invalid_argument(
        "nldyn::integrate_ensemble_mpi: chunk_size = " + std::to_string(mpi.chunk_size) +
        " is invalid: it must be >= 0 (0: chosen by the sweep)");
  }
  constexpr std::int64_t most =
      std::numeric_limits<int>::max() /
      static_cast<std::int64_t>(Codec::fixed_bytes + Codec::max_message_bytes);
  if (mpi.chunk_size > most) {
    throw std::invalid_argument(
        "nldyn::integrate_ensemble_mpi: chunk_size = " + std::to_string(mpi.chunk_size) +
        " is invalid: it must be <= " + std::to_string(most) +
        " (a chunk's entries fit one MPI message)");
  }
  if (mpi.resume && mpi.results_file.empty()) {
    throw std::invalid_argument(
        "nldyn::integrate_ensemble_mpi: resume = true is invalid without a results_file: it "
        "must name the file to resume from");
  }
  if (mpi.communicator == MPI_COMM_NULL) {
    throw std::invalid_argument(
        "nldyn::integrate_ensemble_mpi: communicator = MPI_COMM_NULL is invalid: it must name "
        "the ranks of the sweep");
  }
  int initialized = 0;
  int finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (!initialized || finalized) {
    throw std::logic_error(
        "nldyn::integrate_ensemble_mpi: MPI is not running: initialise it first "
        "(nldyn::MpiEnvironment)");
  }
  int main_thread = 0;
  MPI_Is_thread_main(&main_thread);
  if (!main_thread) {
    throw std::logic_error(
        "nldyn::integrate_ensemble_mpi: must be called from the thread that initialised MPI "
        "(MPI_THREAD_FUNNELED)");
  }
}

/// Threads per rank: `threads`, or for 0 the node's hardware threads shared among the ranks
/// running on it (collective over `comm`).
inline int mpi_threads_per_rank(int threads, MPI_Comm comm) {
  if (threads > 0) return threads;
  MPI_Comm node = MPI_COMM_NULL;
  MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int on_node = 1;
  MPI_Comm_size(node, &on_node);
  MPI_Comm_free(&node);
  return std::max(1, resolve_thread_count(0) / on_node);
}

/// Rank 0's error before the sweep starts, raised on every rank: rank 0 rethrows its own
/// exception, the others an exception of the same kind with its message.
inline void share_setup_error(const std::exception_ptr& error, int rank, MPI_Comm comm) {
  int kind = 0;  // 0: none, 1: std::invalid_argument, 2: another exception
  std::string message;
  if (rank == 0 && error) {
    try {
      std::rethrow_exception(error);
    } catch (const std::invalid_argument& e) {
      kind = 1;
      message = e.what();
    } catch (const std::exception& e) {
      kind = 2;
      message = e.what();
    } catch (...) {
      kind = 2;
      message = "an exception not derived from std::exception";
    }
  }
  int length = static_cast<int>(message.size());
  int header[2] = {kind, length};
  MPI_Bcast(header, 2, MPI_INT, 0, comm);
  if (header[0] == 0) return;
  message.resize(static_cast<std::size_t>(header[1]));
  MPI_Bcast(message.data(), header[1], MPI_CHAR, 0, comm);
  if (rank == 0) std::rethrow_exception(error);
  const std::string what = "nldyn::integrate_ensemble_mpi: rank 0 could not start: " + message;
  if (header[0] == 1) throw std::invalid_argument(what);
  throw std::runtime_error(what);
}

/// Runs members indices[0, count) on the pool, `task` members per thread task, into
/// slot(0) ... slot(count - 1); user exceptions are recorded in the member.
template <class Member, class Slot, class Method, class Build, class Scalar, class RecordFn,
          class... Events>
void run_sweep_chunk(ThreadPool& pool, std::int64_t task, const std::int64_t* indices,
                     std::int64_t count, const Slot& slot, const Method& method, const Build& build,
                     const Scalar& t0, const Scalar& t1, const IntegrateOptions<Scalar>& options,
                     const RecordFn& record, const Events&... events) {
  const auto threw = [](Member& member, const char* what) {
    member = Member{};
    member.fate = MemberFate::threw;
    const std::string message(what);
    member.error = message.substr(0, std::min<std::size_t>(message.size(), 1024));
  };
  pool.parallel_for((count - 1) / task + 1, [&](std::int64_t c, int /*worker*/) {
    const std::int64_t end = std::min(count, (c + 1) * task);
    for (std::int64_t k = c * task; k < end; ++k) {
      Member& member = slot(k);
      try {
        const auto result = integrate_member(method, build, indices[k], t0, t1, options, events...);
        member.outcome = final_outcome(result);
        member.record = record(result);
        member.fate = MemberFate::computed;
      } catch (const std::exception& e) {
        threw(member, e.what());
      } catch (...) {
        threw(member, "an exception not derived from std::exception");
      }
    }
  });
}

/// Hands out chunks of rank 0's pending members, to rank 0's compute thread and to the
/// workers' requests, at most `max_chunks` (< 0: all): `chunk` members each, or for chunk 0
/// mpi_chunk_size of what is left.
class SweepDispatch {
 public:
  SweepDispatch(const std::vector<std::int64_t>& pending, std::int64_t chunk, int ranks,
                int threads, std::int64_t max_chunks)
      : pending_(pending),
        chunk_(chunk),
        ranks_(ranks),
        threads_(threads),
        max_chunks_(max_chunks) {}

  /// The next chunk as positions [begin, end) in the pending list; begin == end: none left.
  std::pair<std::size_t, std::size_t> claim() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (next_ >= pending_.size() || (max_chunks_ >= 0 && handed_ >= max_chunks_)) {
      return {0, 0};
    }
    const std::size_t begin = next_;
    const std::int64_t size =
        chunk_ > 0
            ? chunk_
            : mpi_chunk_size(static_cast<std::int64_t>(pending_.size() - begin), ranks_, threads_);
    next_ = std::min(pending_.size(), begin + static_cast<std::size_t>(size));
    ++handed_;
    return {begin, next_};
  }

 private:
  const std::vector<std::int64_t>& pending_;
  std::int64_t chunk_;
  int ranks_;
  int threads_;
  std::int64_t max_chunks_;
  std::mutex mutex_;
  std::size_t next_ = 0;
  std::int64_t handed_ = 0;
};

/// Prints `error` and aborts the job: called where throwing would leave other ranks waiting.
[[noreturn]] inline void abort_sweep(MPI_Comm comm, const char* error) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::fprintf(stderr, "nldyn::integrate_ensemble_mpi: rank %d: %s; aborting the job\n", rank,
               error);
  std::fflush(stderr);
  MPI_Abort(comm, 1);
  std::terminate();  // MPI_Abort does not return
}

}  // namespace detail

/// Integrates `members` problems `build(i)` from t0 to t1 with `method` and `options` (or a
/// member's own), `events` (an `nldyn::events(...)` set, copied per member) when given, over
/// the ranks of `mpi.communicator`, which must all call it with the same arguments from the
/// thread that initialised MPI. Keeps per member its FinalOutcome and `record(result)`, a
/// trivially copyable value computed from the member's IntegrationResult (`no_record` keeps
/// nothing more). Returns on rank 0 every member by index (see the file comment for the
/// promises, restarts and failures). Throws std::invalid_argument, on every rank, for
/// members < 0, bad options, or a results file of another sweep; std::logic_error when MPI
/// is not running or the caller is not MPI's main thread.
template <class Method, class Build, class Scalar, class RecordFn, class... Events>
auto integrate_ensemble_mpi(const Method& method, std::int64_t members, const Build& build,
                            const Scalar& t0, const Scalar& t1,
                            const IntegrateOptions<Scalar>& options, const RecordFn& record,
                            const MpiEnsembleOptions& mpi = {}, const Events&... events) {
  static_assert(sizeof...(Events) <= 1 && (... && is_event_set_v<Events>),
                "integrate_ensemble_mpi takes at most one nldyn::events(...) set after the "
                "sweep options");
  using State = decltype(detail::ensemble_problem_t<Build>::x0);
  using Result = IntegrationResult<State>;
  static_assert(std::is_invocable_v<const RecordFn&, const Result&>,
                "record must be callable as record(const nldyn::IntegrationResult<State>&)");
  using Record = std::decay_t<std::invoke_result_t<const RecordFn&, const Result&>>;
  static_assert(std::is_trivially_copyable_v<Record>,
                "the record a sweep keeps per member must be trivially copyable (it is sent "
                "and written byte for byte): e.g. a std::array of numbers or a plain struct");
  using Member = SweepMember<State, Record>;
  using Codec = SweepEntryCodec<State, Record>;

  detail::validate_mpi_ensemble<Codec>(members, mpi);
  const detail::SweepCommunicator communicator(mpi.communicator);
  const MPI_Comm comm = communicator.get();
  MpiEnsembleResult<State, Record> out;
  MPI_Comm_rank(comm, &out.rank);
  MPI_Comm_size(comm, &out.ranks);
  int provided = MPI_THREAD_SINGLE;
  MPI_Query_thread(&provided);
  const bool threads_allowed = provided >= MPI_THREAD_FUNNELED;
  const int threads = threads_allowed ? detail::mpi_threads_per_rank(mpi.local.threads, comm) : 1;
  out.threads = threads;
  const std::int64_t task =
      mpi.local.chunk_size > 0 ? mpi.local.chunk_size : ensemble_chunk_size(sizeof(Member));
  ThreadPool pool(threads);
  const auto run = [&](const std::int64_t* indices, std::int64_t count, const auto& slot) {
    detail::run_sweep_chunk<Member>(pool, task, indices, count, slot, method, build, t0, t1,
                                    options, record, events...);
  };

  // ---- a worker rank: request, compute, send back, until rank 0 has no more ----
  if (out.rank != 0) {
    detail::share_setup_error(nullptr, out.rank, comm);
    try {
      for (int k = 0; k < detail::kSweepPrefetch; ++k) {
        MPI_Send(nullptr, 0, MPI_CHAR, 0, detail::kSweepRequestTag, comm);
      }
      int outstanding = detail::kSweepPrefetch;  // every message to rank 0 gets one reply
      std::vector<std::int64_t> indices;
      std::vector<Member> slots;
      std::vector<char> buffers[2];
      MPI_Request sends[2] = {MPI_REQUEST_NULL, MPI_REQUEST_NULL};
      int which = 0;
      while (outstanding > 0) {
        MPI_Status status;
        MPI_Probe(0, detail::kSweepWorkTag, comm, &status);
        int count = 0;
        MPI_Get_count(&status, MPI_INT64_T, &count);
        indices.resize(static_cast<std::size_t>(count));
        MPI_Recv(indices.data(), count, MPI_INT64_T, 0, detail::kSweepWorkTag, comm,
                 MPI_STATUS_IGNORE);
        --outstanding;
        if (count == 0) continue;
        slots.assign(static_cast<std::size_t>(count), Member{});
        run(indices.data(), count,
            [&](std::int64_t k) -> Member& { return slots[static_cast<std::size_t>(k)]; });
        MPI_Wait(&sends[which], MPI_STATUS_IGNORE);  // its buffer is about to be reused
        std::vector<char>& bytes = buffers[which];
        bytes.clear();
        for (int k = 0; k < count; ++k) {
          Codec::append(bytes, indices[static_cast<std::size_t>(k)],
                        slots[static_cast<std::size_t>(k)]);
        }
        MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_CHAR, 0,
                  detail::kSweepRequestTag, comm, &sends[which]);
        ++outstanding;
        which ^= 1;
      }
      MPI_Waitall(2, sends, MPI_STATUSES_IGNORE);
    } catch (const std::exception& e) {
      detail::abort_sweep(comm, e.what());
    }
    return out;
  }

  // ---- rank 0: restore from the file, then serve and compute ----
  std::vector<std::int64_t> pending;
  std::optional<SweepFileWriter> writer;
  std::exception_ptr setup_error;
  try {
    out.members.resize(static_cast<std::size_t>(members));
    const SweepFileHeader header = SweepFileHeader::of<State, Record>(members, mpi.sweep_id);
    if (!mpi.results_file.empty()) {
      if (mpi.resume && std::filesystem::exists(mpi.results_file)) {
        const SweepFileContents contents = read_sweep_file(mpi.results_file, header, out.members);
        writer.emplace(mpi.results_file, contents.valid_bytes);
      } else {
        writer.emplace(mpi.results_file, header);
      }
    }
    for (std::int64_t i = 0; i < members; ++i) {
      if (out.members[static_cast<std::size_t>(i)].fate == MemberFate::not_run) {
        pending.push_back(i);
      }
    }
  } catch (...) {
    setup_error = std::current_exception();
  }
  detail::share_setup_error(setup_error, 0, comm);
  out.restored = members - static_cast<std::int64_t>(pending.size());
  out.members_per_rank.assign(static_cast<std::size_t>(out.ranks), 0);

  const auto pending_count = static_cast<std::int64_t>(pending.size());
  detail::SweepDispatch dispatch(pending, mpi.chunk_size, out.ranks, threads, mpi.max_chunks);
  detail::ProgressReporter progress(mpi.local, pending_count);
  const auto slot_of = [&](std::size_t begin) {
    return [&out, &pending, begin](std::int64_t k) -> Member& {
      return out.members[static_cast<std::size_t>(pending[begin + static_cast<std::size_t>(k)])];
    };
  };
  std::vector<char> bytes;
  // A chunk rank 0 computed: its entries to the file, its count to the totals.
  const auto finished_locally = [&](std::size_t begin, std::size_t end) {
    if (writer) {
      bytes.clear();
      for (std::size_t p = begin; p < end; ++p) {
        Codec::append(bytes, pending[p], out.members[static_cast<std::size_t>(pending[p])]);
      }
      writer->append(bytes);
    }
    out.members_per_rank[0] += static_cast<std::int64_t>(end - begin);
    progress.add(static_cast<std::int64_t>(end - begin));
  };

  if (out.ranks == 1) {
    for (;;) {
      const auto [begin, end] = dispatch.claim();
      if (begin == end) break;
      run(pending.data() + begin, static_cast<std::int64_t>(end - begin), slot_of(begin));
      finished_locally(begin, end);
    }
  } else {
    // Rank 0's own chunks, on a compute thread; the finished ones are queued for this thread.
    std::mutex queue_mutex;
    std::deque<std::pair<std::size_t, std::size_t>> finished;
    std::atomic<bool> computing{threads_allowed};
    std::exception_ptr compute_error;
    std::thread compute;
    if (threads_allowed) {
      compute = std::thread([&] {
        try {
          for (;;) {
            const auto [begin, end] = dispatch.claim();
            if (begin == end) break;
            run(pending.data() + begin, static_cast<std::int64_t>(end - begin), slot_of(begin));
            std::lock_guard<std::mutex> lock(queue_mutex);
            finished.emplace_back(begin, end);
          }
        } catch (...) {
          compute_error = std::current_exception();
        }
        computing.store(false, std::memory_order_release);
      });
    }
    try {
      std::vector<std::int64_t> received(static_cast<std::size_t>(out.ranks), 0);
      std::vector<std::int64_t> assigned(static_cast<std::size_t>(out.ranks), 0);
      // Results on their way in: a worker's message is answered with its next chunk as soon as
      // it is matched, and received without blocking (its data may need the sender's progress,
      // which comes when the sender next calls MPI, after its current chunk).
      struct Incoming {
        MPI_Request request = MPI_REQUEST_NULL;
        int source = 0;
        std::vector<char> bytes;
      };
      std::deque<Incoming> incoming;
      std::deque<std::pair<MPI_Request, std::vector<std::int64_t>>> replies;
      Member member;
      auto pause = std::chrono::microseconds(50);
      for (;;) {
        bool busy = false;
        int arrived = 0;
        MPI_Message matched = MPI_MESSAGE_NULL;
        MPI_Status status;
        MPI_Improbe(MPI_ANY_SOURCE, detail::kSweepRequestTag, comm, &arrived, &matched, &status);
        if (arrived) {
          busy = true;
          const int source = status.MPI_SOURCE;
          int size = 0;
          MPI_Get_count(&status, MPI_CHAR, &size);
          Incoming& in = incoming.emplace_back();
          in.source = source;
          in.bytes.resize(static_cast<std::size_t>(size));
          MPI_Imrecv(in.bytes.data(), size, MPI_CHAR, &matched, &in.request);
          const auto [begin, end] = dispatch.claim();
          auto& reply = replies.emplace_back(
              MPI_REQUEST_NULL,
              std::vector<std::int64_t>(pending.begin() + static_cast<std::ptrdiff_t>(begin),
                                        pending.begin() + static_cast<std::ptrdiff_t>(end)));
          MPI_Isend(reply.second.data(), static_cast<int>(reply.second.size()), MPI_INT64_T, source,
                    detail::kSweepWorkTag, comm, &reply.first);
          if (begin != end) ++assigned[static_cast<std::size_t>(source)];
        }
        for (auto in = incoming.begin(); in != incoming.end();) {
          int complete = 0;
          MPI_Test(&in->request, &complete, MPI_STATUS_IGNORE);
          if (!complete) {
            ++in;
            continue;
          }
          busy = true;
          const std::vector<char>& message = in->bytes;
          std::size_t pos = 0;
          std::int64_t index = 0;
          std::int64_t count = 0;
          while (pos < message.size()) {
            if (!Codec::read(message.data(), message.size(), pos, members, index, member,
                             "a message from rank " + std::to_string(in->source))) {
              throw std::runtime_error("a message from rank " + std::to_string(in->source) +
                                       " ends inside an entry");
            }
            out.members[static_cast<std::size_t>(index)] = std::move(member);
            ++count;
          }
          if (writer) writer->append(message);
          ++received[static_cast<std::size_t>(in->source)];
          out.members_per_rank[static_cast<std::size_t>(in->source)] += count;
          progress.add(count);
          in = incoming.erase(in);
        }
        for (;;) {
          std::pair<std::size_t, std::size_t> done;
          {
            std::lock_guard<std::mutex> lock(queue_mutex);
            if (finished.empty()) break;
            done = finished.front();
            finished.pop_front();
          }
          busy = true;
          finished_locally(done.first, done.second);
        }
        while (!replies.empty()) {
          int sent = 0;
          MPI_Test(&replies.front().first, &sent, MPI_STATUS_IGNORE);
          if (!sent) break;
          replies.pop_front();
        }
        // Done when every worker has sent all it will (its initial requests and one message
        // per chunk it was given) and rank 0's own chunks are written.
        bool workers_done = true;
        for (int w = 1; w < out.ranks; ++w) {
          const auto u = static_cast<std::size_t>(w);
          workers_done = workers_done && received[u] == detail::kSweepPrefetch + assigned[u];
        }
        if (workers_done && !computing.load(std::memory_order_acquire)) {
          std::lock_guard<std::mutex> lock(queue_mutex);
          if (finished.empty()) break;
          continue;
        }
        if (busy) {
          pause = std::chrono::microseconds(50);
        } else {
          std::this_thread::sleep_for(pause);
          pause = std::min(2 * pause, std::chrono::microseconds(1000));
        }
      }
      for (auto& reply : replies) MPI_Wait(&reply.first, MPI_STATUS_IGNORE);
    } catch (const std::exception& e) {
      detail::abort_sweep(comm, e.what());
    }
    if (compute.joinable()) compute.join();
    if (compute_error) std::rethrow_exception(compute_error);
  }

  out.computed = 0;
  for (const std::int64_t n : out.members_per_rank) out.computed += n;
  out.not_run = pending_count - out.computed;
  if (out.not_run == 0) progress.finish();
  return out;
}

}  // namespace nldyn
