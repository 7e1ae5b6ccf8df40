#pragma once
// The one place error codes become HTTP statuses and process exit codes; the diff
// gate's exit codes (diff_exit_code, declared in image_diff.hpp) are mapped here too.
#include "core/expected.hpp"

namespace pem::api {

struct BatchCounts;

int http_status(ErrorCode code);
int exit_code(ErrorCode code);

// `pemrender batch` answers for the batch as a whole: 0 when every item was rendered or
// up to date, 1 when some failed (the rest written), 2 (batch_usage_exit_code) for a bad
// manifest or command line, before anything is rendered.
int batch_exit_code(const BatchCounts& counts);
int batch_usage_exit_code();

}  // namespace pem::api
