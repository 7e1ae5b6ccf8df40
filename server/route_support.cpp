#include "route_support.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <set>

#include <httplib.h>

#include "problem.hpp"

namespace pem::server {
namespace {

std::string new_request_id() {
  static std::atomic<uint64_t> counter{0};
  static const uint64_t start = uint64_t(std::chrono::steady_clock::now().time_since_epoch().count());
  char text[40];
  std::snprintf(text, sizeof text, "%08llx-%06llx", static_cast<unsigned long long>(start & 0xffffffffull),
                static_cast<unsigned long long>(counter++));
  return text;
}

// A client's id is kept when it is short and plain, so it can be matched in logs.
std::string request_id(const httplib::Request& request) {
  const std::string given = request.get_header_value("X-Request-Id");
  const bool plain = !given.empty() && given.size() <= 64 && std::all_of(given.begin(), given.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '-' || c == '_' || c == '.';
  });
  return plain ? given : new_request_id();
}

Handler wrapped(ServiceState& state, const Route& route) {
  return [&state, route](const httplib::Request& req, httplib::Response& res, RequestContext& ctx) {
    const auto start = std::chrono::steady_clock::now();
    ctx.id = request_id(req);
    res.set_header("X-Request-Id", ctx.id);
    const bool guarded = req.path.rfind("/v1/", 0) == 0;
    if (guarded && !state.auth.allows(req.get_header_value("Authorization"))) {
      res.set_header("WWW-Authenticate", "Bearer");
      send_problem(res, problem(401, "this route needs an Authorization: Bearer token"));
    } else {
      try {
        route.handler(req, res, ctx);
      } catch (const std::exception& e) {
        send_problem(res, problem(500, std::string("internal error: ") + e.what()));
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.metrics.count_request(route.name, res.status, seconds);
    nlohmann::json line = ctx.log;
    line["id"] = ctx.id;
    line["route"] = route.name;
    line["path"] = req.path;
    line["status"] = res.status;
    line["ms"] = seconds * 1e3;
    state.log.write(std::move(line));
  };
}

void register_method(httplib::Server& server, const std::string& method, const std::string& pattern,
                     httplib::Server::Handler handler) {
  if (method == "GET") server.Get(pattern, std::move(handler));
  else if (method == "POST") server.Post(pattern, std::move(handler));
  else if (method == "PUT") server.Put(pattern, std::move(handler));
  else if (method == "PATCH") server.Patch(pattern, std::move(handler));
  else if (method == "DELETE") server.Delete(pattern, std::move(handler));
}

}  // namespace

void add_routes(httplib::Server& server, ServiceState& state, const std::vector<Route>& routes) {
  std::map<std::string, std::set<std::string>> methods;  // pattern → methods it answers
  std::map<std::string, std::string> paths;              // pattern → its path as logged
  for (const Route& route : routes) {
    methods[route.pattern].insert(route.method);
    paths[route.pattern] = route.name.substr(route.name.find(' ') + 1);
    Handler handler = wrapped(state, route);
    register_method(server, route.method, route.pattern, [handler](const httplib::Request& req, httplib::Response& res) {
      RequestContext ctx;
      handler(req, res, ctx);
    });
  }
  for (const auto& [pattern, allowed] : methods) {
    std::string allow;
    for (const std::string& m : allowed) allow += (allow.empty() ? "" : ", ") + m;
    for (const char* m : {"GET", "POST", "PUT", "PATCH", "DELETE"}) {
      if (allowed.contains(m)) continue;
      const Route refusal{m, pattern, std::string(m) + " " + paths[pattern],
                          [allow](const httplib::Request& req, httplib::Response& res, RequestContext&) {
                            res.set_header("Allow", allow);
                            send_problem(res, problem(405, req.method + " is not allowed here; allowed: " + allow));
                          }};
      Handler handler = wrapped(state, refusal);
      register_method(server, m, pattern, [handler](const httplib::Request& req, httplib::Response& res) {
        RequestContext ctx;
        handler(req, res, ctx);
      });
    }
  }
}

std::string media_type(const httplib::Request& request) {
  std::string type = request.get_header_value("Content-Type");
  type = type.substr(0, type.find(';'));
  type.erase(std::remove_if(type.begin(), type.end(), [](unsigned char c) { return std::isspace(c); }), type.end());
  std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return type;
}

void send_json(httplib::Response& response, int status, const nlohmann::json& body) {
  response.status = status;
  response.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json");
}

}  // namespace pem::server
