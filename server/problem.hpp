#pragma once
// Errors as RFC 9457 problem details (application/problem+json): the one place a pem::Error
// or a refusal of the service becomes an HTTP status and a body a client can act on.
#include <string>

#include "core/expected.hpp"

namespace httplib {
struct Response;
}

namespace pem::server {

struct Problem {
  int status = 500;
  std::string title;   // short, the same for every instance of the status
  std::string detail;  // what was wrong with this request
  std::string field;   // JSON path of the request field at fault, when there is one
};

Problem problem(int status, std::string detail, std::string field = {});

// The status follows api::http_status; a request error's field path is taken from the
// parser's "request.<path>: reason" message.
Problem problem_from_error(const Error& error);

// Input the client sent that could not be used (a probe, a scene): 422 unless it is over a
// limit (413); never a 5xx, since the fault is the input's.
Problem problem_from_input_error(const Error& error, const std::string& what);

void send_problem(httplib::Response& response, const Problem& problem);

}  // namespace pem::server
