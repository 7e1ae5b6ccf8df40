#pragma once
// How a route is registered: every handler is wrapped so that it checks the bearer token
// (on /v1), times the request, counts it in /metrics, writes its access-log line, turns an
// escaped exception into a 500 problem, and so that other methods on its path get 405.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "service_state.hpp"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace pem::server {

struct RequestContext {
  std::string id;                                    // X-Request-Id, given or made
  nlohmann::json log = nlohmann::json::object();     // fields the handler adds to its log line
};

using Handler = std::function<void(const httplib::Request&, httplib::Response&, RequestContext&)>;

struct Route {
  std::string method;   // GET, POST, DELETE
  std::string pattern;  // httplib's regular expression for the path
  std::string name;     // the label in logs and metrics, e.g. "GET /v1/probes/{id}"
  Handler handler;
};

// Registers the routes and, for each path, 405 with an Allow header for the other methods.
void add_routes(httplib::Server& server, ServiceState& state, const std::vector<Route>& routes);

// Content type without parameters, lower case ("application/json; charset=utf-8" → "application/json").
std::string media_type(const httplib::Request& request);
void send_json(httplib::Response& response, int status, const nlohmann::json& body);

}  // namespace pem::server
