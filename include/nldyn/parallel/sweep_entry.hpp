// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The bytes of one sweep member, as ranks send them to rank 0 and as the results file
/// stores them (sweep_file.hpp): one layout for both, so rank 0 appends a worker's message to
/// the file unchanged.
///
/// Layout of an entry, every field in the machine's byte order, no padding:
///
///     int64    member index
///     uint32   fate (MemberFate: 1 computed, 2 threw)
///     int32    status (IntegrationStatus)
///     Scalar   t, failure_time
///     Scalar   x[N]                      (N = the state's fixed dimension)
///     int64    statistics[8]             (IntegrationStatistics, in declaration order)
///     byte     record[sizeof(Record)]    (nothing for an empty Record such as NoRecord)
///     uint32   message length L (<= 1024)
///     char     message[L]                (the exception's what(), for fate == threw)
///
/// The record is copied byte for byte, so `Record` must be trivially copyable; states must
/// have a fixed size.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "nldyn/parallel/sweep_member.hpp"

namespace nldyn {

/// Encodes and decodes the entries of one sweep's members (see the file comment for the
/// layout).
template <class State, class Record>
class SweepEntryCodec {
 public:
  using Scalar = typename State::Scalar;
  static_assert(State::SizeAtCompileTime > 0,
                "a distributed sweep needs a fixed-size state (its entries have a fixed layout)");
  static_assert(std::is_floating_point_v<Scalar>,
                "a distributed sweep needs a floating-point scalar (sent byte for byte)");
  static_assert(std::is_trivially_copyable_v<Record>,
                "the record a sweep keeps per member must be trivially copyable: it is sent "
                "and written byte for byte");

  static constexpr std::size_t dimension = static_cast<std::size_t>(State::SizeAtCompileTime);
  static constexpr std::size_t record_bytes = std::is_empty_v<Record> ? 0 : sizeof(Record);
  static constexpr std::size_t statistics_count = 8;
  static_assert(sizeof(IntegrationStatistics) == statistics_count * sizeof(std::int64_t),
                "IntegrationStatistics changed: update the entry layout and the file version");
  /// The bytes of an entry without its message.
  static constexpr std::size_t fixed_bytes =
      8 + 4 + 4 + (2 + dimension) * sizeof(Scalar) + 8 * statistics_count + record_bytes + 4;
  static constexpr std::uint32_t max_message_bytes = 1024;

  /// Appends member `index`'s entry to `out`. A message longer than max_message_bytes is cut.
  static void append(std::vector<char>& out, std::int64_t index,
                     const SweepMember<State, Record>& member) {
    const std::size_t length = member.fate == MemberFate::threw
                                   ? std::min<std::size_t>(member.error.size(), max_message_bytes)
                                   : 0;
    const std::size_t start = out.size();
    out.resize(start + fixed_bytes + length);
    char* p = out.data() + start;
    put(p, index);
    put(p, static_cast<std::uint32_t>(member.fate));
    put(p, static_cast<std::int32_t>(member.outcome.status));
    put(p, member.outcome.t);
    put(p, member.outcome.failure_time);
    for (std::size_t k = 0; k < dimension; ++k) {
      put(p, member.outcome.x(static_cast<Eigen::Index>(k)));
    }
    for (const std::int64_t count : statistics(member.outcome.statistics)) put(p, count);
    if constexpr (record_bytes > 0) {
      std::memcpy(p, &member.record, record_bytes);
      p += record_bytes;
    }
    put(p, static_cast<std::uint32_t>(length));
    if (length > 0) std::memcpy(p, member.error.data(), length);
  }

  /// Decodes the entry at data[pos] into `index` and `member` and advances `pos`. Returns
  /// false, leaving `pos`, when fewer bytes than the whole entry remain (a file cut
  /// mid-entry). Throws std::invalid_argument for an entry no sweep of `members` members
  /// writes (index out of range, unknown fate or status, overlong message); `where` names the
  /// source in the message.
  static bool read(const char* data, std::size_t size, std::size_t& pos, std::int64_t members,
                   std::int64_t& index, SweepMember<State, Record>& member,
                   const std::string& where) {
    if (size - pos < fixed_bytes) return false;
    const char* p = data + pos;
    index = get<std::int64_t>(p);
    const auto fate = get<std::uint32_t>(p);
    const auto status = get<std::int32_t>(p);
    if (index < 0 || index >= members) corrupt(where, pos, "member index", index);
    if (fate != 1 && fate != 2) corrupt(where, pos, "fate", fate);
    if (status < 0 ||
        status > static_cast<std::int32_t>(IntegrationStatus::non_finite_sensitivity)) {
      corrupt(where, pos, "status", status);
    }
    member.fate = static_cast<MemberFate>(fate);
    member.outcome.status = static_cast<IntegrationStatus>(status);
    member.outcome.t = get<Scalar>(p);
    member.outcome.failure_time = get<Scalar>(p);
    for (std::size_t k = 0; k < dimension; ++k) {
      member.outcome.x(static_cast<Eigen::Index>(k)) = get<Scalar>(p);
    }
    IntegrationStatistics& s = member.outcome.statistics;
    for (std::int64_t* count :
         {&s.accepted_steps, &s.rejected_steps, &s.rhs_evaluations, &s.jacobian_evaluations,
          &s.finite_difference_jacobians, &s.finite_difference_time_derivatives,
          &s.lu_factorizations, &s.newton_iterations}) {
      *count = get<std::int64_t>(p);
    }
    if constexpr (record_bytes > 0) {
      std::memcpy(&member.record, p, record_bytes);
      p += record_bytes;
    }
    const auto length = get<std::uint32_t>(p);
    if (length > max_message_bytes) corrupt(where, pos, "message length", length);
    if (size - pos < fixed_bytes + length) return false;
    member.error.assign(p, length);
    pos += fixed_bytes + length;
    return true;
  }

 private:
  template <class T>
  static void put(char*& p, const T& value) {
    std::memcpy(p, &value, sizeof(T));
    p += sizeof(T);
  }
  template <class T>
  static T get(const char*& p) {
    T value;
    std::memcpy(&value, p, sizeof(T));
    p += sizeof(T);
    return value;
  }
  static std::array<std::int64_t, statistics_count> statistics(const IntegrationStatistics& s) {
    return {s.accepted_steps,
            s.rejected_steps,
            s.rhs_evaluations,
            s.jacobian_evaluations,
            s.finite_difference_jacobians,
            s.finite_difference_time_derivatives,
            s.lu_factorizations,
            s.newton_iterations};
  }
  template <class T>
  [[noreturn]] static void corrupt(const std::string& where, std::size_t pos, const char* field,
                                   T value) {
    throw std::invalid_argument(where + ": the entry at byte " + std::to_string(pos) + " has " +
                                field + " = " + std::to_string(value) +
                                ", which no sweep of these members writes: the data is corrupt "
                                "or from another sweep");
  }
};

}  // namespace nldyn
