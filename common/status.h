#ifndef TAGFLEET_COMMON_STATUS_H_
#define TAGFLEET_COMMON_STATUS_H_

#include <cassert>
#include <optional>
#include <string>
#include <utility>

namespace tagfleet {

// Codes say whether retrying can help: kUnavailable may succeed later, the rest will not.
enum class StatusCode {
  kOk = 0,
  kInvalidArgument,   // Bad input: malformed file, sample or option.
  kNotFound,          // A named file, robot, tag or key does not exist.
  kFailedPrecondition,  // State does not allow the call (e.g. store not open).
  kDataLoss,          // Stored data is corrupt.
  kUnavailable,       // Transient: network, peer, resource; retry may help.
  kInternal,          // Solver or library failure that is not the caller's fault.
  kUnimplemented,
};

const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  std::string ToString() const;

  // Prepends context ("reading odometry.csv: ...") without changing the code.
  Status WithContext(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

inline Status InvalidArgumentError(std::string m) {
  return Status(StatusCode::kInvalidArgument, std::move(m));
}
inline Status NotFoundError(std::string m) { return Status(StatusCode::kNotFound, std::move(m)); }
inline Status FailedPreconditionError(std::string m) {
  return Status(StatusCode::kFailedPrecondition, std::move(m));
}
inline Status DataLossError(std::string m) { return Status(StatusCode::kDataLoss, std::move(m)); }
inline Status UnavailableError(std::string m) {
  return Status(StatusCode::kUnavailable, std::move(m));
}
inline Status InternalError(std::string m) { return Status(StatusCode::kInternal, std::move(m)); }

namespace internal {
// Prints the status to stderr and aborts: the value of an error StatusOr was taken. In every
// build type, since reading an empty optional would be undefined behaviour.
[[noreturn]] void DieOnBadStatusOrAccess(const Status& status);
}  // namespace internal

// A value or an error status. Accessing the value of an error is a programmer error: it aborts
// with the status on stderr.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design.
  StatusOr(Status status) : status_(std::move(status)) {  // NOLINT: implicit by design.
    assert(!status_.ok() && "StatusOr constructed from an OK status without a value");
    if (status_.ok()) status_ = InternalError("StatusOr constructed from OK status");
  }

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }

  T& value() & {
    CheckHasValue();
    return *value_;
  }
  const T& value() const& {
    CheckHasValue();
    return *value_;
  }
  T&& value() && {
    CheckHasValue();
    return std::move(*value_);
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

 private:
  void CheckHasValue() const {
    if (!value_.has_value()) internal::DieOnBadStatusOrAccess(status_);
  }

  Status status_;
  std::optional<T> value_;
};

}  // namespace tagfleet

#define TAGFLEET_RETURN_IF_ERROR(expr)             \
  do {                                             \
    ::tagfleet::Status tagfleet_status_ = (expr);  \
    if (!tagfleet_status_.ok()) return tagfleet_status_; \
  } while (0)

// TAGFLEET_ASSIGN_OR_RETURN(auto x, ReadThing()); declares x as the value of a StatusOr, or
// returns its error status from the enclosing function (which returns Status or StatusOr).
#define TAGFLEET_ASSIGN_OR_RETURN(lhs, ...)                                                   \
  TAGFLEET_ASSIGN_OR_RETURN_IMPL_(TAGFLEET_STATUS_CONCAT_(tagfleet_statusor_, __LINE__), lhs, \
                                  __VA_ARGS__)
#define TAGFLEET_ASSIGN_OR_RETURN_IMPL_(statusor, lhs, ...) \
  auto statusor = (__VA_ARGS__);                            \
  if (!statusor.ok()) return statusor.status();             \
  lhs = std::move(statusor).value()
#define TAGFLEET_STATUS_CONCAT_(a, b) TAGFLEET_STATUS_CONCAT_INNER_(a, b)
#define TAGFLEET_STATUS_CONCAT_INNER_(a, b) a##b

#endif  // TAGFLEET_COMMON_STATUS_H_
