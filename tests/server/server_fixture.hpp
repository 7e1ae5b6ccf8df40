#pragma once
// The real service on an ephemeral loopback port, in this process, with a real HTTP client.
#include <memory>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "gpu_test.hpp"
#include "service.hpp"

namespace pem::testing {

class ServerTest : public GpuTest {
 protected:
  void TearDown() override {
    stop();
    GpuTest::TearDown();
  }

  // Starts the service with `options` (its port is replaced by a free one).
  void start(server::ServiceOptions options = {}) {
    options.port = 0;
    // The shared context, lent: a recreation after a device loss gets the same one back.
    const server::DeviceOpener lend = [ctx = &gpu()]() -> Expected<std::shared_ptr<gpu::Context>> {
      return std::shared_ptr<gpu::Context>(std::shared_ptr<void>(), ctx);
    };
    auto created = server::Service::create(lend, options);
    ASSERT_TRUE(created.ok()) << created.error().message;
    service_ = std::move(*created);
    auto port = service_->bind();
    ASSERT_TRUE(port.ok()) << port.error().message;
    port_ = *port;
    serving_ = std::thread([this] { (void)service_->serve(); });
  }

  void stop() {
    if (!service_) return;
    service_->stop();
    serving_.join();
    service_.reset();
  }

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(std::chrono::seconds(120));
    return c;
  }

  int port() const { return port_; }
  const std::vector<std::string>& route_names() const { return service_->route_names(); }

 private:
  std::unique_ptr<server::Service> service_;
  std::thread serving_;
  int port_ = 0;
};

inline nlohmann::json body_json(const httplib::Result& r) { return nlohmann::json::parse(r->body); }

}  // namespace pem::testing
