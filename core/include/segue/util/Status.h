#pragma once
// Errors that come from data (bad files, bad parameters) travel as values, never as crashes.
// A Status names what went wrong and where: file, line or frame, and what was expected.

#include <cassert>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace segue {

enum class StatusCode : std::uint8_t {
  Ok,
  NotFound,         // a file or named item does not exist
  Malformed,        // content does not follow the format
  Truncated,        // content ends early
  Unsupported,      // valid but not something Segue reads (format version, bit depth)
  IoError,          // the operating system refused a read or write
  InvalidArgument,  // a caller-supplied parameter is out of range
  Cancelled,        // the user or a newer job stopped the work
  Internal,         // a defect in Segue, reported rather than hidden (a failure with no reason)
};

const char* toString(StatusCode code);

// Where a problem is. Unset members are omitted from the message.
struct Location {
  std::string file;
  std::int64_t line = -1;   // 1-based text line
  std::int64_t frame = -1;  // 0-based frame index
  std::string field;        // column, key or joint name
};

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message, Location where = {})
      : code_(code), message_(std::move(message)), where_(std::move(where)) {}

  static Status ok() { return {}; }

  bool isOk() const { return code_ == StatusCode::Ok; }
  explicit operator bool() const { return isOk(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  const Location& where() const { return where_; }

  // "file.csv, line 12, joint Head: malformed: expected 81 numbers, found 80"
  std::string describe() const;

  // Adds location parts that the inner code did not know (e.g. the file name).
  Status& within(const Location& outer);

 private:
  StatusCode code_ = StatusCode::Ok;
  std::string message_;
  Location where_;
};

// A value or the Status that says why there is none.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  // An OK status carries no value: the Result is then an Internal error (as Abseil's StatusOr
  // does), so a release build never reports "not ok" with an OK status().
  Result(Status error)  // NOLINT(google-explicit-constructor)
      : state_(error.isOk() ? Status(StatusCode::Internal,
                                     "a result was made from an OK status without a value")
                            : std::move(error)) {}

  bool isOk() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return isOk(); }

  const T& value() const& {
    assert(isOk());
    return std::get<T>(state_);
  }
  T& value() & {
    assert(isOk());
    return std::get<T>(state_);
  }
  T&& value() && {
    assert(isOk());
    return std::get<T>(std::move(state_));
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  const Status& status() const {
    static const Status okStatus;
    return isOk() ? okStatus : std::get<Status>(state_);
  }

 private:
  std::variant<T, Status> state_;
};

}  // namespace segue

// Returns the Status of an expression from the enclosing function when it is not Ok.
#define SEGUE_RETURN_IF_ERROR(expr)                \
  do {                                             \
    ::segue::Status segueStatus_ = (expr);         \
    if (!segueStatus_.isOk()) return segueStatus_; \
  } while (false)
