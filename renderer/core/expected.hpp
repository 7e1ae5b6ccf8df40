#pragma once
// Errors as values at the boundaries. An ErrorCode maps onto an HTTP status and an
// exit code in one place (api/status_map), so producers only say what went wrong.
#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace pem {

enum class ErrorCode {
  InvalidArgument,  // the caller's input is malformed or out of range
  SizeMismatch,     // two images compared pixel for pixel differ in size
  NotFound,         // a named file or resource does not exist
  Unsupported,      // valid input using a feature pemrender does not implement
  LimitExceeded,    // input larger than a configured limit
  Io,               // reading or writing failed
  Gpu,              // a Vulkan call failed
  DeviceLost,       // VK_ERROR_DEVICE_LOST
  OutOfMemory,      // host or device memory exhausted
  Timeout,          // GPU work did not finish in time
  Internal,         // a bug: an invariant did not hold
};

const char* to_string(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::Internal;
  std::string message;
};

inline Error make_error(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : state_(std::move(value)) {}
  Expected(Error error) : state_(std::move(error)) {}

  bool ok() const { return state_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { assert(ok()); return std::get<0>(state_); }
  const T& value() const& { assert(ok()); return std::get<0>(state_); }
  T&& value() && { assert(ok()); return std::get<0>(std::move(state_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { assert(!ok()); return std::get<1>(state_); }

 private:
  std::variant<T, Error> state_;
};

struct Ok {};

// For operations that return nothing on success.
using Status = Expected<Ok>;
inline Status ok_status() { return Ok{}; }

}  // namespace pem

// Propagates an Error out of a function returning Expected<U> or Status.
#define PEM_TRY(var, expr)                              \
  auto var##_result = (expr);                           \
  if (!var##_result.ok()) return var##_result.error();  \
  auto var = std::move(var##_result).value()

#define PEM_CHECK(expr)                                  \
  do {                                                   \
    auto pem_check_result_ = (expr);                     \
    if (!pem_check_result_.ok()) return pem_check_result_.error(); \
  } while (0)
