#include "status_map.hpp"

#include "batch_runner.hpp"
#include "image_diff.hpp"

namespace pem::api {

int http_status(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return 400;
    case ErrorCode::NotFound: return 404;
    case ErrorCode::SizeMismatch:
    case ErrorCode::Unsupported: return 422;
    case ErrorCode::LimitExceeded: return 413;
    case ErrorCode::Timeout: return 504;
    case ErrorCode::OutOfMemory: return 503;
    case ErrorCode::Io:
    case ErrorCode::Gpu:
    case ErrorCode::DeviceLost:
    case ErrorCode::Internal: return 500;
  }
  return 500;
}

// Exit codes follow sysexits.h where one fits.
int exit_code(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return 64;  // EX_USAGE
    case ErrorCode::NotFound: return 66;         // EX_NOINPUT
    case ErrorCode::SizeMismatch:
    case ErrorCode::Unsupported: return 65;      // EX_DATAERR
    case ErrorCode::LimitExceeded: return 65;
    case ErrorCode::Io: return 74;               // EX_IOERR
    case ErrorCode::OutOfMemory: return 71;      // EX_OSERR
    case ErrorCode::Gpu:
    case ErrorCode::DeviceLost:
    case ErrorCode::Timeout: return 69;          // EX_UNAVAILABLE
    case ErrorCode::Internal: return 70;         // EX_SOFTWARE
  }
  return 70;
}

// The diff gate's codes are idiff's (OpenImageIO), which CI scripts already read.
int diff_exit_code(DiffVerdict verdict) {
  switch (verdict) {
    case DiffVerdict::Pass: return 0;
    case DiffVerdict::Warn: return 1;
    case DiffVerdict::Fail: return 2;
  }
  return 2;
}

int diff_exit_code(const Error& error) {
  switch (error.code) {
    case ErrorCode::SizeMismatch: return 3;
    case ErrorCode::NotFound:
    case ErrorCode::Io: return 4;
    default: return exit_code(error.code);
  }
}

int diff_exit_code(const Expected<DiffReport>& result) {
  return result ? diff_exit_code(result->verdict) : diff_exit_code(result.error());
}
int batch_exit_code(const BatchCounts& counts) { return counts.failed > 0 ? 1 : 0; }

// 2, as shells give a usage error, beside 1 for failed items: a wrapper tells "fix the
// manifest" from "retry some items" without a table of sysexits.
int batch_usage_exit_code() { return 2; }

}  // namespace pem::api
