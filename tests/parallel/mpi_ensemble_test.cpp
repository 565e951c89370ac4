// SPDX-License-Identifier: MIT
// The MPI layer (include/nldyn/parallel/): every member of a distributed sweep equals the
// single-process thread ensemble's bit for bit, whatever the rank count, threads per rank and
// chunk size; failed and throwing members are recorded and the sweep goes on; a sweep cut
// short (max_chunks, or a results file cut mid-entry) and resumed gives the uninterrupted
// sweep's results; files of other sweeps are rejected on every rank.
//
// ctest runs this program under `mpirun -np 1`, `mpirun -np 2` and as a plain binary (MPI's
// singleton init). Every rank runs every test case in the same order: the sweeps are
// collective. Only rank 0 holds results and touches files; its checks are the ones that
// compare, the other ranks check what they can see (no results, the same exceptions).

#define CATCH_CONFIG_RUNNER
#include <unistd.h>

#include <nldyn/ensemble/integrate_ensemble.hpp>
#include <nldyn/models/duffing.hpp>
#include <nldyn/models/pendulum.hpp>
#include <nldyn/mpi.hpp>
#include <nldyn/systems/closed_system.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/catch.hpp"

namespace {

using State = nldyn::Duffing<>::State;
using Result = nldyn::IntegrationResult<State>;

constexpr std::int64_t kMembers = 37;  // not a multiple of any chunk size, thread or rank count
constexpr int kSamples = 8;

const nldyn::Duffing<> kDuffing(nldyn::DuffingParameters<>{1.0, 0.15, 1.0, 1.0});

// Set by --mpi-thread-single: MPI initialised with MPI_THREAD_SINGLE, where the sweep runs one
// thread per rank and rank 0 of several ranks only serves.
bool thread_single = false;

int rank() {
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

// Member i: forcing amplitude and initial state vary with i (ensemble_test.cpp's members).
auto duffing_member(std::int64_t i) {
  const double s = static_cast<double>(i) / static_cast<double>(kMembers - 1);
  const nldyn::Duffing<>& model = kDuffing;
  return nldyn::ensemble_problem(nldyn::with_signal(model, nldyn::CosineSignal<>{0.2 + s, 1.2}),
                                 State(-1.0 + 2.0 * s, 0.5 - s));
}

// What the sweep keeps beyond the outcome: the t_eval samples and the event count.
struct Samples {
  std::array<double, 2 * kSamples> y{};
  std::int64_t events = 0;
  std::int64_t samples = 0;
};
Samples samples_of(const Result& r) {
  Samples s;
  s.samples = static_cast<std::int64_t>(r.trajectory.size());
  for (std::size_t j = 0; j < r.trajectory.size() && j < kSamples; ++j) {
    s.y[2 * j] = r.trajectory.states[j](0);
    s.y[2 * j + 1] = r.trajectory.states[j](1);
  }
  s.events = static_cast<std::int64_t>(r.events.size());
  return s;
}

template <class T>
bool same_bytes(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool same_outcome(const nldyn::FinalOutcome<State>& a, const nldyn::FinalOutcome<State>& b) {
  const auto& s = a.statistics;
  const auto& r = b.statistics;
  return a.status == b.status && same_bytes(a.t, b.t) &&
         same_bytes(a.failure_time, b.failure_time) &&
         std::memcmp(a.x.data(), b.x.data(), sizeof(double) * 2) == 0 &&
         s.accepted_steps == r.accepted_steps && s.rejected_steps == r.rejected_steps &&
         s.rhs_evaluations == r.rhs_evaluations &&
         s.jacobian_evaluations == r.jacobian_evaluations &&
         s.finite_difference_jacobians == r.finite_difference_jacobians &&
         s.finite_difference_time_derivatives == r.finite_difference_time_derivatives &&
         s.lu_factorizations == r.lu_factorizations && s.newton_iterations == r.newton_iterations;
}

template <class Record>
bool same_member(const nldyn::SweepMember<State, Record>& a,
                 const nldyn::SweepMember<State, Record>& b) {
  return a.fate == b.fate && same_outcome(a.outcome, b.outcome) && same_bytes(a.record, b.record) &&
         a.error == b.error;
}

nldyn::IntegrateOptions<> sampled_options() {
  nldyn::IntegrateOptions<> options;
  options.rtol = 1e-8;
  options.atol = 1e-10;
  for (int k = 1; k <= kSamples; ++k) options.t_eval.push_back(1.5 * k);
  return options;
}

// Zero crossings of the position recorded; a terminal event stops some members early.
const auto kCrossings =
    nldyn::events(nldyn::record_event([](double, const State& x) { return x(0); }),
                  nldyn::terminal_event([](double, const State& x) { return x(1) - 0.3; },
                                        nldyn::EventDirection::rising, 4));

// A directory for this run's files, named by rank 0's process id (ctest may run the -np 1,
// -np 2 and plain runs at once).
std::string scratch(const std::string& name) {
  long long id = rank() == 0 ? static_cast<long long>(getpid()) : 0;
  MPI_Bcast(&id, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  const auto dir =
      std::filesystem::temp_directory_path() / ("nldyn_mpi_test_" + std::to_string(id));
  if (rank() == 0) std::filesystem::create_directories(dir);
  return (dir / name).string();
}

}  // namespace

TEST_CASE(
    "Sweep members equal the thread ensemble's bit for bit for any rank, thread and chunk count",
    "[mpi]") {
  const auto options = sampled_options();
  std::vector<Result> reference;
  std::vector<nldyn::FinalOutcome<State>> finals;
  if (rank() == 0) {
    nldyn::EnsembleOptions threads;
    threads.threads = 2;
    reference = nldyn::integrate_ensemble(nldyn::DormandPrince54{}, kMembers, duffing_member, 0.0,
                                          15.0, options, threads, kCrossings);
    finals = nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, kMembers, duffing_member,
                                             0.0, 15.0, options, threads, kCrossings);
    int stopped = 0;
    for (const auto& r : reference)
      stopped += r.status == nldyn::IntegrationStatus::stopped_by_event;
    REQUIRE(stopped > 0);         // the terminal event is exercised ...
    REQUIRE(stopped < kMembers);  // ... and so is the full horizon
  }
  for (const int threads : {1, 2}) {
    for (const std::int64_t chunk : {std::int64_t{0}, std::int64_t{1}, std::int64_t{5}}) {
      nldyn::MpiEnsembleOptions mpi;
      mpi.local.threads = threads;
      mpi.chunk_size = chunk;
      const auto sweep =
          nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, kMembers, duffing_member, 0.0,
                                        15.0, options, samples_of, mpi, kCrossings);
      int ranks = 1;
      MPI_Comm_size(MPI_COMM_WORLD, &ranks);
      CHECK(sweep.ranks == ranks);
      CHECK(sweep.rank == rank());
      if (!sweep.root()) {
        CHECK(sweep.members.empty());
        continue;
      }
      REQUIRE(sweep.members.size() == static_cast<std::size_t>(kMembers));
      CHECK(sweep.complete());
      CHECK(sweep.threads == (thread_single ? 1 : threads));
      if (thread_single && ranks > 1) CHECK(sweep.members_per_rank[0] == 0);
      CHECK(sweep.computed == kMembers);
      CHECK(sweep.restored == 0);
      std::int64_t total = 0;
      for (const std::int64_t n : sweep.members_per_rank) total += n;
      CHECK(total == kMembers);
      for (std::int64_t i = 0; i < kMembers; ++i) {
        const auto& m = sweep.members[static_cast<std::size_t>(i)];
        const auto& r = reference[static_cast<std::size_t>(i)];
        INFO("threads " << threads << ", chunk " << chunk << ", member " << i);
        CHECK(m.fate == nldyn::MemberFate::computed);
        CHECK(same_outcome(m.outcome, nldyn::final_outcome(r)));
        CHECK(same_outcome(m.outcome, finals[static_cast<std::size_t>(i)]));
        const Samples expected = samples_of(r);
        CHECK(same_bytes(m.record, expected));
        CHECK(m.record.samples == static_cast<std::int64_t>(r.trajectory.size()));
      }
    }
  }
}

TEST_CASE("Failed and throwing members are recorded and the sweep goes on", "[mpi]") {
  // Members divisible by 3 return NaN from t = 2 + i / 10 on; members 5 and 29 throw from
  // build, member 11 from the record callable, member 17 something not derived from
  // std::exception.
  const nldyn::Pendulum<> pendulum(nldyn::PendulumParameters<>{1.0, 0.1, 1.0});
  auto build = [&](std::int64_t i) {
    if (i == 5 || i == 29) throw std::runtime_error("member " + std::to_string(i) + " refused");
    if (i == 17) throw 17;
    const double t_bad = 2.0 + 0.1 * static_cast<double>(i);
    const bool fails = i % 3 == 0;
    auto system = [pendulum, t_bad, fails](double t, const State& x) -> State {
      if (fails && t >= t_bad) return State::Constant(std::numeric_limits<double>::quiet_NaN());
      return pendulum.f(x, nldyn::Pendulum<>::Input::Zero());
    };
    return nldyn::ensemble_problem(system, State(0.5 + 0.01 * static_cast<double>(i), 0.0));
  };
  // The record throws for the member that ends where member 11 ends: found from a serial run.
  auto problem11 = build(11);
  const nldyn::IntegrateOptions<> options;
  const auto end11 = nldyn::integrate(nldyn::DormandPrince54{}, problem11.system, problem11.x0, 0.0,
                                      10.0, options);
  auto keep_steps = [end11](const Result& r) {
    if (r.x == end11.x) throw std::domain_error("record refused member 11");
    return r.statistics.accepted_steps;
  };
  for (const std::int64_t chunk : {std::int64_t{1}, std::int64_t{4}}) {
    nldyn::MpiEnsembleOptions mpi;
    mpi.local.threads = 2;
    mpi.chunk_size = chunk;
    const auto sweep = nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, kMembers, build, 0.0,
                                                     10.0, options, keep_steps, mpi);
    if (!sweep.root()) continue;
    CHECK(sweep.complete());
    for (std::int64_t i = 0; i < kMembers; ++i) {
      const auto& m = sweep.members[static_cast<std::size_t>(i)];
      INFO("chunk " << chunk << ", member " << i);
      if (i == 5 || i == 29) {
        CHECK(m.fate == nldyn::MemberFate::threw);
        CHECK(m.error == "member " + std::to_string(i) + " refused");
      } else if (i == 17) {
        CHECK(m.fate == nldyn::MemberFate::threw);
        CHECK(m.error == "an exception not derived from std::exception");
      } else if (i == 11) {
        CHECK(m.fate == nldyn::MemberFate::threw);
        CHECK(m.error == "record refused member 11");
        CHECK(m.record == 0);
      } else {
        auto p = build(i);
        const auto serial =
            nldyn::integrate(nldyn::DormandPrince54{}, p.system, p.x0, 0.0, 10.0, options);
        REQUIRE(m.fate == nldyn::MemberFate::computed);
        CHECK(same_outcome(m.outcome, nldyn::final_outcome(serial)));
        CHECK(m.record == serial.statistics.accepted_steps);
        if (i % 3 == 0) {
          CHECK(m.outcome.status == nldyn::IntegrationStatus::non_finite_state);
          CHECK(m.outcome.t < 2.0 + 0.1 * static_cast<double>(i));
        } else {
          CHECK(m.outcome.status == nldyn::IntegrationStatus::success);
          CHECK(m.outcome.t == 10.0);
        }
      }
    }
  }
}

TEST_CASE("A sweep cut short and resumed gives the uninterrupted sweep's results and file",
          "[mpi]") {
  const auto options = sampled_options();
  const std::string whole = scratch("whole.bin");
  const std::string cut = scratch("cut.bin");
  const std::string torn = scratch("torn.bin");
  nldyn::MpiEnsembleOptions mpi;
  mpi.local.threads = 1;
  mpi.chunk_size = 3;
  mpi.sweep_id = 0x5eed;
  const auto sweep = [&](const nldyn::MpiEnsembleOptions& o) {
    return nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, kMembers, duffing_member, 0.0,
                                         15.0, options, samples_of, o, kCrossings);
  };
  mpi.results_file = whole;
  const auto reference = sweep(mpi);
  const auto header = nldyn::SweepFileHeader::of<State, Samples>(kMembers, 0x5eed);
  if (reference.root()) {
    // The file holds every member once, as computed.
    std::vector<nldyn::SweepMember<State, Samples>> read;
    const auto contents = nldyn::read_sweep_file(whole, header, read);
    CHECK(contents.entries == kMembers);
    CHECK_FALSE(contents.truncated);
    CHECK(contents.valid_bytes ==
          nldyn::SweepFileHeader::bytes + static_cast<std::uint64_t>(kMembers) *
                                              nldyn::SweepEntryCodec<State, Samples>::fixed_bytes);
    for (std::int64_t i = 0; i < kMembers; ++i) {
      CHECK(same_member(read[static_cast<std::size_t>(i)],
                        reference.members[static_cast<std::size_t>(i)]));
    }
  }

  SECTION("limited to the first 4 chunks, then resumed") {
    mpi.results_file = cut;
    mpi.resume = true;  // the file does not exist yet: a fresh start
    mpi.max_chunks = 4;
    const auto first = sweep(mpi);
    if (first.root()) {
      CHECK(first.computed == 4 * 3);
      CHECK(first.not_run == kMembers - 12);
      CHECK_FALSE(first.complete());
      std::int64_t not_run = 0;
      for (const auto& m : first.members) not_run += m.fate == nldyn::MemberFate::not_run;
      CHECK(not_run == kMembers - 12);
    }
    mpi.max_chunks = -1;
    const auto second = sweep(mpi);
    if (second.root()) {
      CHECK(second.restored == 12);
      CHECK(second.computed == kMembers - 12);
      CHECK(second.complete());
      for (std::int64_t i = 0; i < kMembers; ++i) {
        INFO("member " << i);
        CHECK(same_member(second.members[static_cast<std::size_t>(i)],
                          reference.members[static_cast<std::size_t>(i)]));
      }
      std::vector<nldyn::SweepMember<State, Samples>> read;
      CHECK(nldyn::read_sweep_file(cut, header, read).entries == kMembers);
      for (std::int64_t i = 0; i < kMembers; ++i) {
        CHECK(same_member(read[static_cast<std::size_t>(i)],
                          reference.members[static_cast<std::size_t>(i)]));
      }
    }
    // A third run finds nothing left to do.
    const auto third = sweep(mpi);
    if (third.root()) {
      CHECK(third.restored == kMembers);
      CHECK(third.computed == 0);
    }
  }

  SECTION("a file cut in the middle of an entry") {
    // Rank 0 died while writing the third entry: the header, two entries and half of one.
    const std::size_t entry = nldyn::SweepEntryCodec<State, Samples>::fixed_bytes;
    if (rank() == 0) {
      std::filesystem::copy_file(whole, torn, std::filesystem::copy_options::overwrite_existing);
      std::filesystem::resize_file(torn, nldyn::SweepFileHeader::bytes + 2 * entry + entry / 2);
      std::vector<nldyn::SweepMember<State, Samples>> read;
      const auto contents = nldyn::read_sweep_file(torn, header, read);
      CHECK(contents.entries == 2);
      CHECK(contents.truncated);
    }
    mpi.results_file = torn;
    mpi.resume = true;
    const auto resumed = sweep(mpi);
    if (resumed.root()) {
      CHECK(resumed.restored == 2);
      CHECK(resumed.computed == kMembers - 2);
      for (std::int64_t i = 0; i < kMembers; ++i) {
        INFO("member " << i);
        CHECK(same_member(resumed.members[static_cast<std::size_t>(i)],
                          reference.members[static_cast<std::size_t>(i)]));
      }
      // The partial entry was dropped: the file now reads whole, every member once.
      std::vector<nldyn::SweepMember<State, Samples>> read;
      const auto contents = nldyn::read_sweep_file(torn, header, read);
      CHECK(contents.entries == kMembers);
      CHECK_FALSE(contents.truncated);
      CHECK(std::filesystem::file_size(torn) == std::filesystem::file_size(whole));
    }
  }
}

TEST_CASE("Results files of other sweeps are rejected on every rank", "[mpi]") {
  const auto options = sampled_options();
  const std::string good = scratch("good.bin");
  const std::string bad = scratch("bad.bin");
  nldyn::MpiEnsembleOptions mpi;
  mpi.local.threads = 1;
  mpi.results_file = good;
  mpi.sweep_id = 7;
  nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, kMembers, duffing_member, 0.0, 15.0,
                                options, samples_of, mpi);
  mpi.resume = true;
  using nldyn::test::ContainsText;
  const auto resume = [&](std::int64_t members, std::uint64_t id) {
    mpi.sweep_id = id;
    nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, members, duffing_member, 0.0, 15.0,
                                  options, samples_of, mpi);
  };
  // Rank 0 names the field; the other ranks learn that rank 0 could not start, and why.
  CHECK_THROWS_WITH(resume(kMembers - 1, 7),
                    ContainsText("member count = 37 is invalid: it must be 36"));
  CHECK_THROWS_AS(resume(kMembers - 1, 7), std::invalid_argument);
  CHECK_THROWS_WITH(resume(kMembers, 8), ContainsText("sweep id = 7 is invalid: it must be 8"));
  // Another record type: the record size differs.
  const auto other_record = [&] {
    nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, kMembers, duffing_member, 0.0, 15.0,
                                  options, nldyn::no_record, mpi);
  };
  mpi.sweep_id = 7;
  CHECK_THROWS_WITH(other_record(), ContainsText("record bytes = ") && ContainsText("must be 0"));
  CHECK_THROWS_AS(other_record(), std::invalid_argument);

  mpi.results_file = bad;
  const auto write = [&](const std::vector<char>& bytes) {
    if (rank() == 0) {
      std::ofstream(bad, std::ios::binary | std::ios::trunc)
          .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    MPI_Barrier(MPI_COMM_WORLD);
  };
  const auto header = nldyn::SweepFileHeader::of<State, Samples>(kMembers, 7);
  std::vector<char> bytes = header.encode();
  bytes[0] = 'X';  // not a results file
  write(bytes);
  CHECK_THROWS_WITH(resume(kMembers, 7), ContainsText("magic NLDYNSWP"));
  write(std::vector<char>(10, 'N'));  // shorter than a header
  CHECK_THROWS_AS(resume(kMembers, 7), std::invalid_argument);
  bytes = header.encode();
  bytes[8] = 9;  // version 9
  write(bytes);
  CHECK_THROWS_WITH(resume(kMembers, 7), ContainsText("version = 9 is invalid"));
  // A complete entry whose member index is out of range.
  bytes = header.encode();
  nldyn::SweepMember<State, Samples> member;
  member.fate = nldyn::MemberFate::computed;
  nldyn::SweepEntryCodec<State, Samples>::append(bytes, kMembers + 3, member);
  write(bytes);
  CHECK_THROWS_WITH(resume(kMembers, 7), ContainsText("member index = 40"));
  // An unknown fate.
  bytes = header.encode();
  nldyn::SweepEntryCodec<State, Samples>::append(bytes, 4, member);
  bytes[nldyn::SweepFileHeader::bytes + 8] = 7;
  write(bytes);
  CHECK_THROWS_WITH(resume(kMembers, 7), ContainsText("fate = 7"));
}

TEST_CASE("Invalid sweep input is rejected on every rank before any message", "[mpi]") {
  const auto options = sampled_options();
  const auto run = [&](std::int64_t members, const nldyn::MpiEnsembleOptions& mpi) {
    nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, members, duffing_member, 0.0, 15.0,
                                  options, nldyn::no_record, mpi);
  };
  using nldyn::test::ContainsText;
  nldyn::MpiEnsembleOptions mpi;
  CHECK_THROWS_WITH(run(-1, mpi), ContainsText("members = -1 is invalid"));
  mpi.chunk_size = -2;
  CHECK_THROWS_WITH(run(5, mpi), ContainsText("chunk_size = -2 is invalid"));
  mpi.chunk_size = std::int64_t{1} << 40;
  CHECK_THROWS_WITH(run(5, mpi), ContainsText("one MPI message"));
  mpi.chunk_size = 0;
  mpi.resume = true;
  CHECK_THROWS_WITH(run(5, mpi), ContainsText("without a results_file"));
  mpi.resume = false;
  mpi.local.threads = -1;
  CHECK_THROWS_AS(run(5, mpi), std::invalid_argument);
  mpi.local.threads = 1;
  mpi.communicator = MPI_COMM_NULL;
  CHECK_THROWS_WITH(run(5, mpi), ContainsText("MPI_COMM_NULL"));
  // An empty sweep is valid and returns at once.
  mpi.communicator = MPI_COMM_WORLD;
  const auto empty = nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, 0, duffing_member, 0.0,
                                                   15.0, options, nldyn::no_record, mpi);
  CHECK(empty.members.empty());
  CHECK(empty.computed == 0);
}

TEST_CASE("Progress on rank 0 counts every rank's members, increasing, and ends at the total",
          "[mpi]") {
  std::vector<std::int64_t> done;
  nldyn::MpiEnsembleOptions mpi;
  mpi.local.threads = 1;
  mpi.chunk_size = 2;
  mpi.local.progress_interval = 0;
  mpi.local.progress = [&](std::int64_t d, std::int64_t total) {
    CHECK(total == kMembers);
    done.push_back(d);
  };
  nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, kMembers, duffing_member, 0.0, 15.0,
                                sampled_options(), nldyn::no_record, mpi);
  if (rank() == 0) {
    REQUIRE(!done.empty());
    CHECK(done.back() == kMembers);
    for (std::size_t k = 1; k < done.size(); ++k) CHECK(done[k] > done[k - 1]);
  } else {
    CHECK(done.empty());
  }
}

TEST_CASE("An entry reads back bit for bit, NaN payloads and the message included", "[mpi]") {
  using Codec = nldyn::SweepEntryCodec<State, Samples>;
  nldyn::SweepMember<State, Samples> a;
  a.fate = nldyn::MemberFate::threw;
  a.outcome.status = nldyn::IntegrationStatus::step_limit_reached;
  a.outcome.t = 1.0 / 3.0;
  a.outcome.failure_time = -0.0;
  std::uint64_t payload = 0x7ff8000000001234ULL;  // a quiet NaN with a payload
  std::memcpy(&a.outcome.x(0), &payload, sizeof payload);
  a.outcome.x(1) = std::numeric_limits<double>::denorm_min();
  a.outcome.statistics.accepted_steps = 123456789012345;
  a.outcome.statistics.newton_iterations = 7;
  a.record.y[3] = -2.5;
  a.record.events = 9;
  a.error = std::string(3000, 'e');  // cut to 1024 bytes
  std::vector<char> bytes;
  Codec::append(bytes, 31, a);
  CHECK(bytes.size() == Codec::fixed_bytes + 1024);
  std::size_t pos = 0;
  std::int64_t index = -1;
  nldyn::SweepMember<State, Samples> b;
  // One byte short: no entry yet.
  CHECK_FALSE(Codec::read(bytes.data(), bytes.size() - 1, pos, kMembers, index, b, "test"));
  CHECK(pos == 0);
  REQUIRE(Codec::read(bytes.data(), bytes.size(), pos, kMembers, index, b, "test"));
  CHECK(pos == bytes.size());
  CHECK(index == 31);
  a.error.resize(1024);
  CHECK(same_member(a, b));
  CHECK(std::signbit(b.outcome.failure_time));
}

TEST_CASE("README: an ensemble over MPI", "[mpi][docs]") {
  // README's "Ensembles over MPI" code, on an 11 x 11 grid instead of 101 x 101.
  const auto pendulum = nldyn::unforced(nldyn::Pendulum<>({1.0, 0.5, 1.0}));
  auto member = [&](std::int64_t i) {
    const double theta = -3.0 + 0.6 * static_cast<double>(i % 11);
    const double omega = -3.0 + 0.6 * static_cast<double>(i / 11);
    return nldyn::ensemble_problem(pendulum, nldyn::Pendulum<>::State(theta, omega));
  };
  nldyn::IntegrateOptions<> options;
  auto steps = [](const nldyn::IntegrationResult<nldyn::Pendulum<>::State>& r) {
    return r.statistics.accepted_steps;
  };
  nldyn::MpiEnsembleOptions sweep;
  sweep.results_file = scratch("basin.bin");
  sweep.resume = true;
  const auto result = nldyn::integrate_ensemble_mpi(nldyn::DormandPrince54{}, 11 * 11, member, 0.0,
                                                    30.0, options, steps, sweep);
  if (result.root()) {
    const auto ends = nldyn::integrate_ensemble_final(nldyn::DormandPrince54{}, 11 * 11, member,
                                                      0.0, 30.0, options);
    for (std::size_t i = 0; i < ends.size(); ++i) {
      const auto& m = result.members[i];
      CHECK(m.fate == nldyn::MemberFate::computed);
      CHECK(m.record == ends[i].statistics.accepted_steps);
      CHECK((m.outcome.status == ends[i].status && m.outcome.t == ends[i].t &&
             m.outcome.x == ends[i].x));
    }
  }
}

int main(int argc, char** argv) {
  // --mpi-thread-single (consumed here, not passed to Catch): initialise MPI without thread
  // support, to test the sweep's single-threaded fallback.
  std::vector<char*> args(argv, argv + argc);
  for (auto it = args.begin(); it != args.end(); ++it) {
    if (std::string(*it) == "--mpi-thread-single") {
      thread_single = true;
      args.erase(it);
      break;
    }
  }
  argc = static_cast<int>(args.size());
  argv = args.data();
  const nldyn::MpiEnvironment mpi(argc, argv,
                                  thread_single ? MPI_THREAD_SINGLE : MPI_THREAD_FUNNELED);
  if (thread_single && mpi.thread_support() >= MPI_THREAD_FUNNELED) {
    if (mpi.root()) std::fprintf(stderr, "MPI provided threads though asked for none\n");
    return 1;
  }
  const int result = Catch::Session().run(argc, argv);
  // Every rank's verdict: a failure on any rank fails the program on rank 0 too.
  int failed = result != 0;
  int any = 0;
  MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (mpi.root()) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("nldyn_mpi_test_" + std::to_string(static_cast<long long>(getpid())));
    std::filesystem::remove_all(dir);
  }
  return any;
}
