#pragma once
// Service: the state every route reads — options, metrics, the render queue and the
// RenderDevice (created in the background so /healthz can answer 503 while it starts).
#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <vector>

#include "renderer/gl/platform.h"
#include "renderer/gl/render_device.h"
#include "server/guarded_stream.h"
#include "server/metrics.h"
#include "server/render_queue.h"

namespace tpps::server {

/// What `tpps serve` flags configure.
struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                   // 0: an ephemeral port (HttpServer::bind returns it)
  std::size_t queue = 8;             // jobs that may wait for the render thread
  int deadline_ms = 10000;           // per job unless the request asks (X-Deadline-Ms)
  int max_deadline_ms = 60000;       // the most a request may ask for
  std::size_t max_body = 1u << 20;   // bytes; larger bodies get 413
  long long max_pixels = 1LL << 22;  // width*height; larger images get 422
  int threads = 512;                 // connections served at once (a thread each, started on demand)
  std::size_t connections_per_client = 64;  // waiting connections one address may hold
  ConnectionLimits limits;           // deadlines and header caps; the wire body cap follows max_body
  std::vector<std::string> cors_origins;  // origins allowed to call from a browser ("*": any); empty: CORS off
  gl::PlatformOptions platform;
  std::ostream* log = nullptr;       // one JSON line per request; nullptr: no log
};

/// An answer that is not a 2xx, thrown by handlers and turned into the error JSON.
struct HttpError {
  int status;
  std::string code, message, path;
  int retry_after_s = 0;  // > 0: a Retry-After header
  std::string pointer = {};  // RFC 6901 JSON Pointer when `path` names a body field
  std::vector<std::string> available = {};  // 406: the media types the route can answer with
};

/// Where the GL context stands. Recovering: a draw failed in the GL layer and the render
/// thread is rebuilding its context (requests still queue; /healthz answers 503).
enum class DeviceState { Starting, Ready, Recovering, Broken };

class Service {
 public:
  explicit Service(ServerOptions options);
  ~Service();

  /// Creates the RenderDevice and starts the queue worker (blocking; run it off the
  /// accept thread). On failure the state becomes Broken with the reason kept.
  void start_device();
  /// Drains the queue and destroys the device.
  void stop_device();

  DeviceState state() const;
  std::string device_error() const;
  /// Non-null once the device is up (Ready or Recovering) until stop_device().
  RenderDevice* device() const { return state_.load() == DeviceState::Ready ? device_.get() : nullptr; }

  const ServerOptions options;
  Metrics metrics;
  RenderQueue queue;

 private:
  std::atomic<DeviceState> state_{DeviceState::Starting};
  mutable std::mutex mutex_;
  std::string error_;
  std::unique_ptr<RenderDevice> device_;
};

}  // namespace tpps::server
