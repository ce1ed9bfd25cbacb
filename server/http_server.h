#pragma once
// HttpServer: `tpps serve` as an object — binds, serves the route table on cpp-httplib
// (through GuardedServer's connection limits, one thread per connection), starts the GL context in the background, and stops gracefully (stop
// accepting, finish in-flight and queued jobs, then release the context). The CLI and the
// in-process tests both use it.
#include <chrono>
#include <memory>
#include <thread>

#include <httplib.h>

#include "server/guarded_server.h"
#include "server/service.h"

namespace tpps::server {

class HttpServer {
 public:
  explicit HttpServer(ServerOptions options);
  ~HttpServer();  // stop()
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Binds options.host:options.port and returns the port (the chosen one for port 0).
  /// Throws tpps::InternalError when the address cannot be bound.
  int bind();
  /// Starts accepting (on a thread of its own) and creating the GL context (on another).
  void start();
  /// Blocks until the GL context is up or has failed, at most `timeout`; true when ready.
  bool wait_ready(std::chrono::milliseconds timeout) const;
  /// Stops accepting, lets in-flight requests and queued jobs finish, releases the
  /// context. Idempotent; safe from any thread but a request handler.
  void stop();

  /// Writes `text` and a newline to the request log's stream (options.log; nothing without
  /// one) as one piece, under the lock the request lines take: a message of the process
  /// (ready, stopping) never lands inside a request's JSON line, which log readers parse.
  void log_message(const std::string& text);

  int port() const { return port_; }
  Service& service() { return *service_; }
  /// The connection layer (the HTTP fuzz target and raw-protocol tests feed it bytes).
  GuardedServer& connections() { return http_; }

 private:
  void install_routes();
  void log_request(const httplib::Request& req, const httplib::Response& res);
  void log_violation(const Violation& v, const std::string& remote);

  std::unique_ptr<Service> service_;
  GuardedServer http_;
  int port_ = -1;
  std::thread listener_, device_starter_;
  std::mutex stop_mutex_;
  bool stopped_ = false;
};

}  // namespace tpps::server
