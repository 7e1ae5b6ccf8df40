#pragma once
// The one place error codes become HTTP statuses and process exit codes; the diff
// gate's exit codes (diff_exit_code, declared in image_diff.hpp) are mapped here too.
#include "core/expected.hpp"

namespace pem::api {

int http_status(ErrorCode code);
int exit_code(ErrorCode code);

}  // namespace pem::api
