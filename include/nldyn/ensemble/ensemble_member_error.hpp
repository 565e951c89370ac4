// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The exceptions an ensemble throws when user code (the problem builder, the system, an
/// event, an observer) or the member's own `integrate` threw for a member.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace nldyn {

/// What every member failure has in common: the member's index and the message. Thrown by
/// `integrate_ensemble` for the lowest-indexed member that threw, once every member before
/// it has finished (members after it may be skipped), as one of the two concrete classes
/// below, with the original exception nested (std::rethrow_if_nested). Which member it names
/// does not depend on the thread count or the schedule. `catch (const EnsembleMemberError&)`
/// catches every member failure; the class is not a std::exception itself, so that the
/// concrete classes stay a std::runtime_error resp. a std::invalid_argument with one
/// std::exception base.
class EnsembleMemberError {
 public:
  EnsembleMemberError(const EnsembleMemberError&) = default;
  EnsembleMemberError& operator=(const EnsembleMemberError&) = default;
  virtual ~EnsembleMemberError() = default;
  /// The index of the member that threw.
  std::int64_t member() const { return member_; }
  /// "nldyn::integrate_ensemble: member <i> threw: <the original message>".
  virtual const char* what() const noexcept = 0;

 protected:
  explicit EnsembleMemberError(std::int64_t member) : member_(member) {}
  /// The message of a failure of member `member` whose own exception said `what`.
  static std::string message(std::int64_t member, const std::string& what) {
    return "nldyn::integrate_ensemble: member " + std::to_string(member) + " threw: " + what;
  }

 private:
  std::int64_t member_;
};

/// A member threw std::invalid_argument (a bad x0, t0, t1 or option given to its
/// `integrate`, a parameter its builder refused): the ensemble's input was invalid, so the
/// error is one too, and `catch (const std::invalid_argument&)` sees it.
class EnsembleMemberInvalidArgument : public std::invalid_argument, public EnsembleMemberError {
 public:
  EnsembleMemberInvalidArgument(std::int64_t member, const std::string& what)
      : std::invalid_argument(message(member, what)), EnsembleMemberError(member) {}
  const char* what() const noexcept override { return std::invalid_argument::what(); }
};

/// A member threw anything else (an exception from the system, an event or an observer).
class EnsembleMemberRuntimeError : public std::runtime_error, public EnsembleMemberError {
 public:
  EnsembleMemberRuntimeError(std::int64_t member, const std::string& what)
      : std::runtime_error(message(member, what)), EnsembleMemberError(member) {}
  const char* what() const noexcept override { return std::runtime_error::what(); }
};

}  // namespace nldyn
