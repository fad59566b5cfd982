// Status and StatusOr, in the manner of Draco's: bad data is a value, not an exception.
//
// A Status names what went wrong in the terms of the library's own calls: its message names the fields and
// values involved ("voxel_size must be > 0, got -1"), and field() names the option a caller set wrong, when
// one did, so that a command line, a batch configuration or a binding can point at its own spelling of it
// (the CLI maps "voxel_size" to --voxel-size). Tests assert on code() and field(), not on message().
#pragma once
#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace voxshell {

enum class Code {
  kOk = 0,
  kNotFound,
  kInvalidInput,
  kUnsupported,
  kIoError,
  kTooLarge,
  kCancelled,
  kInternal
};

class Status {
 public:
  Status() = default;
  Status(Code code, std::string message, std::string field = {})
      : code_(code), message_(std::move(message)), field_(std::move(field)) {}
  static Status Ok() { return {}; }
  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }
  // The option (a field of the call's options struct) the error is about; empty when none is.
  const std::string& field() const { return field_; }
  // The same status with "prefix: " before its message (say, the file it concerns).
  Status prefixed(const std::string& prefix) const {
    return ok() ? *this : Status{code_, prefix + ": " + message_, field_};
  }

 private:
  Code code_ = Code::kOk;
  std::string message_;
  std::string field_;
};

template <class T>
class StatusOr {
 public:
  StatusOr(T value) : v_(std::move(value)) {}  // NOLINT: implicit on purpose, like absl::StatusOr
  StatusOr(Status status) : v_(std::move(status)) { assert(!std::get<Status>(v_).ok()); }
  bool ok() const { return std::holds_alternative<T>(v_); }
  const Status& status() const& {
    static const Status kOk;
    return ok() ? kOk : std::get<Status>(v_);
  }
  // Of a temporary, a copy: a reference into it would dangle past the full expression (RETURN_IF_ERROR).
  Status status() && { return ok() ? Status() : std::get<Status>(std::move(v_)); }
  T& value() & { return std::get<T>(v_); }
  const T& value() const& { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Status> v_;
};

namespace detail {
inline const Status& status_of(const Status& s) {
  return s;
}
template <class T>
const Status& status_of(const StatusOr<T>& s) {
  return s.status();
}
}  // namespace detail

}  // namespace voxshell

#define VOXSHELL_STATUS_CONCAT_(a, b) a##b
#define VOXSHELL_STATUS_CONCAT(a, b) VOXSHELL_STATUS_CONCAT_(a, b)

// Returns the status of `expr` (a Status or a StatusOr) from the enclosing function when it is not ok.
#define RETURN_IF_ERROR(expr)                                                     \
  do {                                                                            \
    const auto& voxshell_status_ = (expr);                                        \
    if (!::voxshell::detail::status_of(voxshell_status_).ok())                    \
      return ::voxshell::Status(::voxshell::detail::status_of(voxshell_status_)); \
  } while (0)

// `lhs = value of expr` (a StatusOr), or returns its status from the enclosing function: for example
// ASSIGN_OR_RETURN(TriangleMesh mesh, load_mesh(path)); Several statements: give it braces under an if.
#define ASSIGN_OR_RETURN(lhs, expr) \
  ASSIGN_OR_RETURN_IMPL_(VOXSHELL_STATUS_CONCAT(voxshell_status_or_, __LINE__), lhs, expr)
#define ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr)            \
  auto tmp = (expr);                                      \
  if (!tmp.ok()) return ::voxshell::Status(tmp.status()); \
  lhs = std::move(tmp).value()
