// A multipart/form-data body as POST /v1/scenes and POST /v1/render read it: cpp-httplib
// parses the whole HTTP request from memory, then the service's own part handling runs on
// what it found (scene files by URI into the scene store, the probe part into the probe
// store, the request part as JSON). The input's first line is the boundary, the rest the body.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include <httplib.h>

#include "core/json_text.hpp"
#include "probe_store.hpp"
#include "render_request.hpp"
#include "routes.hpp"
#include "scene_store.hpp"

namespace {

// Request bytes in, response bytes discarded: the socket-free stream httplib reads from.
class MemoryStream : public httplib::Stream {
 public:
  explicit MemoryStream(std::string bytes) : bytes_(std::move(bytes)) {}
  bool is_readable() const override { return true; }
  bool is_writable() const override { return true; }
  ssize_t read(char* ptr, size_t size) override {
    const size_t n = std::min(size, bytes_.size() - offset_);
    std::copy_n(bytes_.data() + offset_, n, ptr);
    offset_ += n;
    return ssize_t(n);
  }
  ssize_t write(const char*, size_t size) override { return ssize_t(size); }
  void get_remote_ip_and_port(std::string& ip, int& port) const override { ip = "127.0.0.1", port = 1; }
  void get_local_ip_and_port(std::string& ip, int& port) const override { ip = "127.0.0.1", port = 2; }
  socket_t socket() const override { return INVALID_SOCKET; }

 private:
  std::string bytes_;
  size_t offset_ = 0;
};

// httplib keeps its request loop protected; one request through it is all this needs.
class OneRequestServer : public httplib::Server {
 public:
  void serve(httplib::Stream& stream) {
    bool closed = false;
    (void)process_request(stream, true, closed, [](httplib::Request&) {});
  }
};

struct Stores {
  std::unique_ptr<pem::server::SceneStore> scenes;
  std::unique_ptr<pem::server::ProbeStore> probes;
};

Stores& stores() {
  static Stores s = [] {
    const auto dir = std::filesystem::temp_directory_path() / ("pem-fuzz-multipart-" + std::to_string(::getpid()));
    Stores made;
    made.scenes = pem::server::SceneStore::open(dir / "scenes").value();
    made.probes = pem::server::ProbeStore::open(dir / "probes").value();
    return made;
  }();
  return s;
}

pem::server::ServiceLimits small_limits() {
  pem::server::ServiceLimits limits;
  limits.body_bytes = 1 << 22;
  limits.probe_pixels = 1 << 20;
  limits.scene_triangles = 1 << 16;
  limits.texture_pixels = 1 << 20;
  return limits;
}

void read_parts(const httplib::Request& req) {
  const auto limits = small_limits();
  if (req.has_file("request")) {
    auto json = pem::parse_json(req.get_file_value("request").content, "part \"request\"");
    if (json.ok() && json->is_object()) (void)pem::api::parse_render_request(*json);
  }
  if (req.has_file("probe")) {
    const std::string& bytes = req.get_file_value("probe").content;
    auto stored = stores().probes->put(std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), limits);
    if (stored.ok()) stores().probes->remove(stored->record->id);
  }
  auto parts = pem::server::multipart_scene_parts(req, {"probe", "request"});
  if (!parts.ok()) return;
  auto stored = stores().scenes->put(*parts, limits);
  if (stored.ok()) stores().scenes->remove(stored->record->id);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t eol = input.find('\n');
  if (eol == std::string::npos || eol > 70) return 0;
  const std::string boundary = input.substr(0, eol), body = input.substr(eol + 1);
  static OneRequestServer& server = []() -> OneRequestServer& {
    static OneRequestServer s;
    s.Post("/v1/scenes", [](const httplib::Request& req, httplib::Response& res) {
      read_parts(req);
      res.status = 204;
    });
    return s;
  }();
  MemoryStream stream("POST /v1/scenes HTTP/1.1\r\nHost: fuzz\r\nContent-Type: multipart/form-data; boundary=" +
                      boundary + "\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body);
  server.serve(stream);
  return 0;
}
