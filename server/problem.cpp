#include "problem.hpp"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "status_map.hpp"

namespace pem::server {
namespace {

const char* title_of(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 406: return "Not Acceptable";
    case 411: return "Length Required";
    case 413: return "Content Too Large";
    case 415: return "Unsupported Media Type";
    case 422: return "Unprocessable Content";
    case 429: return "Too Many Requests";
    case 503: return "Service Unavailable";
    case 504: return "Gateway Timeout";
    default: return status >= 500 ? "Internal Server Error" : "Error";
  }
}

// "request.camera.position: reason" names the field "camera.position".
std::string field_of(const std::string& message) {
  const std::string prefix = "request.";
  if (message.rfind(prefix, 0) != 0) return {};
  const auto colon = message.find(": ");
  if (colon == std::string::npos) return {};
  return message.substr(prefix.size(), colon - prefix.size());
}

}  // namespace

Problem problem(int status, std::string detail, std::string field) {
  return Problem{status, title_of(status), std::move(detail), std::move(field)};
}

Problem problem_from_error(const Error& error) {
  return problem(api::http_status(error.code), error.message, field_of(error.message));
}

Problem problem_from_input_error(const Error& error, const std::string& what) {
  switch (error.code) {
    case ErrorCode::LimitExceeded: return problem(413, what + ": " + error.message);
    case ErrorCode::InvalidArgument:
    case ErrorCode::NotFound:
    case ErrorCode::Unsupported: return problem(422, what + ": " + error.message);
    default: return problem_from_error(error);
  }
}

void send_problem(httplib::Response& response, const Problem& p) {
  nlohmann::json body = {{"type", "about:blank"}, {"title", p.title}, {"status", p.status}, {"detail", p.detail}};
  if (!p.field.empty()) body["field"] = p.field;
  response.status = p.status;
  // Details may quote a client's bytes, which need not be UTF-8.
  response.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/problem+json");
}

}  // namespace pem::server
