#pragma once
// The HTTP rendering service: `pemrender serve`. It owns the render session (probes'
// lights and PEM stacks, scenes, shadow maps), the uploaded probes and scenes, the render
// queue and the routes, and runs until stop() (SIGTERM in `serve`), which stops accepting,
// lets in-flight requests finish and returns.
#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "device_slot.hpp"
#include "service_options.hpp"

namespace httplib {
class Server;
}

namespace pem::server {

struct ServiceState;

class Service {
 public:
  // `open_device` opens the device now, and again whenever it is lost (device_slot.hpp).
  static Expected<std::unique_ptr<Service>> create(DeviceOpener open_device, const ServiceOptions& options);
  ~Service();

  // Binds the listening socket; the port actually bound (options.port 0 picks a free one).
  Expected<int> bind();
  // Serves until stop(); then waits for the requests already accepted.
  Status serve();
  // Safe from any thread, once.
  void stop();
  // "METHOD /path/{param}" of every route, as api/openapi.yaml names them.
  const std::vector<std::string>& route_names() const { return route_names_; }
  std::string device_name() const;

 private:
  Service() = default;
  std::unique_ptr<ServiceState> state_;
  std::unique_ptr<httplib::Server> http_;
  std::filesystem::path temporary_uploads_;
  std::vector<std::string> route_names_;
  // stop() may come before serve() has started listening: it then waits for that.
  std::atomic<bool> serving_{false}, served_{false};  // removed at exit when no --cache-dir is given
};

}  // namespace pem::server
