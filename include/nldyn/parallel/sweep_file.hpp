// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The results file of a distributed sweep: what rank 0 writes as members finish, and what a
/// restarted sweep reads to skip the members already done.
///
/// Layout, in the machine's byte order: a 64-byte header
///
///     char     magic[8]          "NLDYNSWP"
///     uint32   version           1
///     uint32   byte order mark   0x01020304 (a file from a machine of the other order fails)
///     uint64   member count      of the sweep
///     uint64   record bytes      sizeof(Record), 0 for an empty Record
///     uint64   entry bytes       an entry's size without its message (sweep_entry.hpp)
///     uint32   state dimension
///     uint32   scalar bytes      sizeof(Scalar)
///     uint64   sweep id          chosen by the user (MpiEnsembleOptions::sweep_id), else 0
///     uint64   reserved          0
///
/// then one entry per finished member (sweep_entry.hpp), in the order they finished. A file
/// cut mid-entry (the job died while rank 0 wrote) is valid up to its last complete entry; a
/// restart drops the partial entry and appends after it. Entries are flushed to the
/// operating system after each chunk, so they survive the death of the process (not of the
/// machine: no fsync).

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "nldyn/parallel/sweep_entry.hpp"
#include "nldyn/parallel/sweep_member.hpp"

namespace nldyn {

/// The header of a results file (see the file comment).
struct SweepFileHeader {
  static constexpr std::uint32_t current_version = 1;
  static constexpr std::uint32_t byte_order_mark = 0x01020304;
  static constexpr std::size_t bytes = 64;

  std::uint32_t version = current_version;
  std::uint32_t byte_order = byte_order_mark;
  std::uint64_t members = 0;
  std::uint64_t record_bytes = 0;
  std::uint64_t entry_bytes = 0;
  std::uint32_t state_dimension = 0;
  std::uint32_t scalar_bytes = 0;
  std::uint64_t sweep_id = 0;

  /// The header of a sweep of `members` members keeping `Record`, states `State`.
  template <class State, class Record>
  static SweepFileHeader of(std::int64_t members, std::uint64_t sweep_id) {
    using Codec = SweepEntryCodec<State, Record>;
    SweepFileHeader h;
    h.members = static_cast<std::uint64_t>(members);
    h.record_bytes = Codec::record_bytes;
    h.entry_bytes = Codec::fixed_bytes;
    h.state_dimension = static_cast<std::uint32_t>(Codec::dimension);
    h.scalar_bytes = static_cast<std::uint32_t>(sizeof(typename Codec::Scalar));
    h.sweep_id = sweep_id;
    return h;
  }

  /// The 64 bytes written at the start of the file.
  std::vector<char> encode() const {
    std::vector<char> out(bytes, 0);
    char* p = out.data();
    std::memcpy(p, "NLDYNSWP", 8);
    std::memcpy(p + 8, &version, 4);
    std::memcpy(p + 12, &byte_order, 4);
    std::memcpy(p + 16, &members, 8);
    std::memcpy(p + 24, &record_bytes, 8);
    std::memcpy(p + 32, &entry_bytes, 8);
    std::memcpy(p + 40, &state_dimension, 4);
    std::memcpy(p + 44, &scalar_bytes, 4);
    std::memcpy(p + 48, &sweep_id, 8);
    return out;
  }

  /// Reads a header; throws std::invalid_argument naming `path` when the bytes are not a
  /// results file (too short, wrong magic, unknown version or byte order).
  static SweepFileHeader decode(const std::vector<char>& in, const std::string& path) {
    if (in.size() < bytes || std::memcmp(in.data(), "NLDYNSWP", 8) != 0) {
      throw std::invalid_argument("nldyn sweep file '" + path +
                                  "' is invalid: it must start with the 64-byte header of an "
                                  "nldyn results file (magic NLDYNSWP)");
    }
    SweepFileHeader h;
    const char* p = in.data();
    std::memcpy(&h.version, p + 8, 4);
    std::memcpy(&h.byte_order, p + 12, 4);
    std::memcpy(&h.members, p + 16, 8);
    std::memcpy(&h.record_bytes, p + 24, 8);
    std::memcpy(&h.entry_bytes, p + 32, 8);
    std::memcpy(&h.state_dimension, p + 40, 4);
    std::memcpy(&h.scalar_bytes, p + 44, 4);
    std::memcpy(&h.sweep_id, p + 48, 8);
    if (h.byte_order != byte_order_mark) {
      throw std::invalid_argument("nldyn sweep file '" + path +
                                  "' is invalid: it was written on a machine of the other byte "
                                  "order");
    }
    if (h.version != current_version) {
      throw std::invalid_argument("nldyn sweep file '" + path +
                                  "': version = " + std::to_string(h.version) +
                                  " is invalid: it must be " + std::to_string(current_version));
    }
    return h;
  }

  /// Throws std::invalid_argument naming the first field in which `found` (read from `path`)
  /// differs from this header: the file belongs to another sweep.
  void require_same(const SweepFileHeader& found, const std::string& path) const {
    const auto check = [&](const char* field, std::uint64_t value, std::uint64_t expected) {
      if (value != expected) {
        throw std::invalid_argument("nldyn sweep file '" + path + "': " + field + " = " +
                                    std::to_string(value) + " is invalid: it must be " +
                                    std::to_string(expected) +
                                    " (the file belongs to another sweep)");
      }
    };
    check("member count", found.members, members);
    check("record bytes", found.record_bytes, record_bytes);
    check("entry bytes", found.entry_bytes, entry_bytes);
    check("state dimension", found.state_dimension, state_dimension);
    check("scalar bytes", found.scalar_bytes, scalar_bytes);
    check("sweep id", found.sweep_id, sweep_id);
  }
};

/// What reading a results file found.
struct SweepFileContents {
  std::int64_t entries = 0;       ///< complete entries read (a member written twice counts twice)
  std::uint64_t valid_bytes = 0;  ///< bytes up to the end of the last complete entry
  bool truncated = false;         ///< the file ends inside an entry
};

/// Reads the results file `path` of a sweep whose header is `expected` into `members` (by
/// index; a later entry of the same member replaces an earlier one). Throws
/// std::invalid_argument when the file cannot be read, belongs to another sweep (header) or
/// holds an entry no such sweep writes; a file cut mid-entry is read up to its last complete
/// entry (SweepFileContents::truncated).
template <class State, class Record>
SweepFileContents read_sweep_file(const std::string& path, const SweepFileHeader& expected,
                                  std::vector<SweepMember<State, Record>>& members) {
  using Codec = SweepEntryCodec<State, Record>;
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) {
    throw std::invalid_argument("nldyn sweep file '" + path +
                                "' cannot be opened: " + std::strerror(errno));
  }
  std::vector<char> bytes;
  char buffer[1 << 16];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, file)) > 0;) {
    bytes.insert(bytes.end(), buffer, buffer + n);
  }
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) throw std::invalid_argument("nldyn sweep file '" + path + "' cannot be read");
  expected.require_same(SweepFileHeader::decode(bytes, path), path);
  const auto count = static_cast<std::int64_t>(expected.members);
  members.resize(static_cast<std::size_t>(count));
  SweepFileContents contents;
  std::size_t pos = SweepFileHeader::bytes;
  std::int64_t index = 0;
  SweepMember<State, Record> member;
  while (Codec::read(bytes.data(), bytes.size(), pos, count, index, member,
                     "nldyn sweep file '" + path + "'")) {
    members[static_cast<std::size_t>(index)] = member;
    ++contents.entries;
  }
  contents.valid_bytes = pos;
  contents.truncated = pos != bytes.size();
  return contents;
}

/// Appends entries to a results file, flushing after each append. Opening either creates the
/// file with `header` (replacing any file there) or, to resume, cuts an existing file to its
/// `valid_bytes` and appends after them.
class SweepFileWriter {
 public:
  /// A new file holding `header` alone.
  SweepFileWriter(const std::string& path, const SweepFileHeader& header)
      : path_(path), file_(open(path, "wb")) {
    append(header.encode());
  }
  /// An existing file, cut to `valid_bytes` (read_sweep_file's), appended to.
  SweepFileWriter(const std::string& path, std::uint64_t valid_bytes) : path_(path) {
    std::error_code error;
    std::filesystem::resize_file(path, valid_bytes, error);
    if (error) fail("cannot be cut to its last complete entry: " + error.message());
    file_ = open(path, "ab");
  }
  SweepFileWriter(const SweepFileWriter&) = delete;
  SweepFileWriter& operator=(const SweepFileWriter&) = delete;
  ~SweepFileWriter() {
    if (file_ != nullptr) std::fclose(file_);
  }

  /// Writes `bytes` and flushes them; throws std::runtime_error when the write fails.
  void append(const std::vector<char>& bytes) { append(bytes.data(), bytes.size()); }
  /// Writes `size` bytes from `data` and flushes them.
  void append(const char* data, std::size_t size) {
    if (size == 0) return;
    if (std::fwrite(data, 1, size, file_) != size || std::fflush(file_) != 0) {
      fail(std::string("cannot be written: ") + std::strerror(errno));
    }
  }

 private:
  std::FILE* open(const std::string& path, const char* mode) const {
    std::FILE* file = std::fopen(path.c_str(), mode);
    if (file == nullptr) fail(std::string("cannot be opened: ") + std::strerror(errno));
    return file;
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("nldyn sweep file '" + path_ + "' " + why);
  }

  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace nldyn
