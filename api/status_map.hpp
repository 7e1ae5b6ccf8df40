#pragma once
// The one place error codes become HTTP statuses and process exit codes.
#include "core/expected.hpp"

namespace pem::api {

int http_status(ErrorCode code);
int exit_code(ErrorCode code);

}  // namespace pem::api
