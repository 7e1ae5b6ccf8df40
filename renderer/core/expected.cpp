#include "core/expected.hpp"

namespace pem {

const char* to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return "invalid argument";
    case ErrorCode::SizeMismatch: return "size mismatch";
    case ErrorCode::NotFound: return "not found";
    case ErrorCode::Unsupported: return "unsupported";
    case ErrorCode::LimitExceeded: return "limit exceeded";
    case ErrorCode::Io: return "i/o error";
    case ErrorCode::Gpu: return "gpu error";
    case ErrorCode::DeviceLost: return "device lost";
    case ErrorCode::OutOfMemory: return "out of memory";
    case ErrorCode::Timeout: return "timeout";
    case ErrorCode::Internal: return "internal error";
  }
  return "unknown error";
}

}  // namespace pem
