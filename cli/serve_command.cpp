#include <csignal>
#include <cstdio>
#include <thread>

#include <pthread.h>

#include "device.hpp"
#include "service.hpp"
#include "shell.hpp"

namespace pem::cli {
namespace {

// Every limit and budget as a flag with a PEMRENDER_* environment variable behind it, so
// containers and units configure the service without a command line.
void add_options(CLI::App& app, server::ServiceOptions& o, std::string& listen, std::string& cache_dir,
                 std::string& token_file, int64_t& deadline_ms) {
  auto& l = o.limits;
  auto& b = o.budgets;
  app.add_option("--listen", listen, "address:port to listen on (port 0: any free port)")
      ->envname("PEMRENDER_LISTEN")->capture_default_str();
  app.add_option("--cache-dir", cache_dir,
                 "folder for the PEM stacks' disk tier and the uploaded probes and scenes; survives restarts")
      ->envname("PEMRENDER_CACHE_DIR");
  app.add_option("--token-file", token_file, "bearer tokens, one a line: every /v1 route then needs one")
      ->envname("PEMRENDER_TOKEN_FILE");
  app.add_option("--device", o.device_filter, "Vulkan device name substring (default: PEM_DEVICE, else the best)");
  app.add_option("--queue-length", o.queue_length, "renders that may wait; one more gets 429")
      ->envname("PEMRENDER_QUEUE_LENGTH")->capture_default_str()->check(CLI::Range(size_t(1), size_t(100000)));
  app.add_option("--concurrent-renders", o.concurrent_renders, "renders run at once")
      ->envname("PEMRENDER_CONCURRENT_RENDERS")->capture_default_str()->check(CLI::Range(size_t(1), size_t(64)));
  app.add_option("--http-threads", o.http_threads, "connection workers")
      ->envname("PEMRENDER_HTTP_THREADS")->capture_default_str()->check(CLI::Range(size_t(2), size_t(1024)));
  app.add_option("--deadline-ms", deadline_ms, "a render not started within this gets 503")
      ->envname("PEMRENDER_DEADLINE_MS")->capture_default_str()->check(CLI::Range(int64_t(1), int64_t(3600000)));
  auto bytes = [&](const char* flag, size_t& value, const char* env, const char* help) {
    app.add_option(flag, value, help)->envname(env)->capture_default_str()->transform(CLI::AsSizeValue(false));
  };
  bytes("--max-body-bytes", l.body_bytes, "PEMRENDER_MAX_BODY_BYTES", "largest request body (e.g. 256MiB)");
  bytes("--probe-cache-bytes", b.probe_bytes, "PEMRENDER_PROBE_CACHE_BYTES", "decoded probes held");
  bytes("--lighting-cache-bytes", b.lighting_bytes, "PEMRENDER_LIGHTING_CACHE_BYTES", "lights and PEM stacks held");
  bytes("--scene-cache-bytes", b.scene_bytes, "PEMRENDER_SCENE_CACHE_BYTES", "scenes on the device held");
  bytes("--shadow-cache-bytes", b.shadow_bytes, "PEMRENDER_SHADOW_CACHE_BYTES", "shadow maps held");
  bytes("--result-cache-bytes", b.result_bytes, "PEMRENDER_RESULT_CACHE_BYTES", "encoded recent renders held");
  app.add_option("--max-probe-pixels", l.probe_pixels, "texels of an uploaded probe")
      ->envname("PEMRENDER_MAX_PROBE_PIXELS")->capture_default_str();
  app.add_option("--max-scene-triangles", l.scene_triangles, "triangles of an uploaded scene")
      ->envname("PEMRENDER_MAX_SCENE_TRIANGLES")->capture_default_str();
  app.add_option("--max-texture-pixels", l.texture_pixels, "decoded texture texels of a scene")
      ->envname("PEMRENDER_MAX_TEXTURE_PIXELS")->capture_default_str();
  app.add_option("--max-output-pixels", l.output_pixels, "width x height of a render")
      ->envname("PEMRENDER_MAX_OUTPUT_PIXELS")->capture_default_str();
  app.add_option("--max-lights", l.lights, "lights of a render")->envname("PEMRENDER_MAX_LIGHTS")->capture_default_str();
  app.add_option("--max-shadow-map-size", l.shadow_map_size, "shadow-map side in texels")
      ->envname("PEMRENDER_MAX_SHADOW_MAP_SIZE")->capture_default_str();
  app.add_option("--max-reference-samples", l.reference_samples, "samples per pixel of quality reference")
      ->envname("PEMRENDER_MAX_REFERENCE_SAMPLES")->capture_default_str();
  app.add_option("--max-work-units", l.work_units,
                 "predicted work of one render: pixels x lights + lights x map texels, or pixels x samples")
      ->envname("PEMRENDER_MAX_WORK_UNITS")->capture_default_str();
}

Expected<std::pair<std::string, int>> host_and_port(const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos) return make_error(ErrorCode::InvalidArgument, "--listen takes address:port, not " + listen);
  std::string host = listen.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  try {
    size_t used = 0;
    const int port = std::stoi(listen.substr(colon + 1), &used);
    if (used != listen.size() - colon - 1 || port < 0 || port > 65535) throw std::out_of_range(listen);
    return std::pair{host, port};
  } catch (const std::exception&) {
    return make_error(ErrorCode::InvalidArgument, "--listen: \"" + listen.substr(colon + 1) + "\" is not a port");
  }
}

}  // namespace

int serve_command(const Args& args) {
  CLI::App app{"pemrender serve: the HTTP rendering service (api/openapi.yaml). The built-in scene and probe "
               "are served under the id \"default\". SIGTERM or SIGINT: stop accepting, finish the requests in "
               "flight, exit 0.",
               "pemrender serve"};
  server::ServiceOptions options;
  std::string listen = "127.0.0.1:8080", cache_dir, token_file;
  int64_t deadline_ms = options.deadline.count();
  add_options(app, options, listen, cache_dir, token_file, deadline_ms);
  if (auto done = parse_command_line(app, args)) return *done;
  auto address = host_and_port(listen);
  if (!address.ok()) return fail(address.error());
  std::tie(options.host, options.port) = *address;
  options.deadline = std::chrono::milliseconds(deadline_ms);
  if (!cache_dir.empty()) options.cache_dir = cache_dir;
  if (!token_file.empty()) options.token_file = token_file;

  // Signals are taken by one thread with sigwait; every other thread inherits the mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  // Called again whenever the device is lost, on the service's own recovery thread.
  const server::DeviceOpener open_device = [filter = options.device_filter]() -> Expected<std::shared_ptr<gpu::Context>> {
    PEM_TRY(ctx, api::open_device({filter, stderr_log()}));
    return std::shared_ptr<gpu::Context>(std::move(ctx));
  };
  auto service = server::Service::create(open_device, options);
  if (!service.ok()) return fail(service.error());
  auto port = (*service)->bind();
  if (!port.ok()) return fail(port.error());
  std::fprintf(stdout, "pemrender: serving on http://%s:%d/ (device %s); try curl http://%s:%d/healthz\n",
               options.host.c_str(), *port, (*service)->device_name().c_str(), options.host.c_str(), *port);
  std::fflush(stdout);

  std::thread waiter([&] {
    int signal = 0;
    sigwait(&signals, &signal);
    if (signal != SIGUSR1) (*service)->stop();
  });
  const Status served = (*service)->serve();
  pthread_kill(waiter.native_handle(), SIGUSR1);  // wakes the waiter if no signal came
  waiter.join();
  if (!served.ok()) return fail(served.error());
  return 0;
}

}  // namespace pem::cli
