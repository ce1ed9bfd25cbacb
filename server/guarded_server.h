#pragma once
// GuardedServer: cpp-httplib's Server with its connection loop replaced (the one virtual it
// offers), so every byte of a request goes through a GuardedStream: deadlines for headers
// and body, header and body caps, pipelined requests kept, and a cap on the connections one
// client may hold while they wait for request headers (past it, that client's oldest waiting
// connection is closed, so probes and other clients still get in).
#include <chrono>
#include <functional>
#include <list>
#include <map>
#include <mutex>
#include <string>

#include <httplib.h>

#include "server/guarded_stream.h"
#include "server/transport.h"

namespace tpps::server {

/// Connections per client address that are waiting for a request (idle or in its headers).
class ClientRegistry {
 public:
  explicit ClientRegistry(std::size_t cap) : cap_(cap) {}
  struct Entry {
    std::string ip;
    int fd;
    bool waiting = true;
    std::chrono::steady_clock::time_point since;
  };
  using Handle = std::list<Entry>::iterator;

  /// Registers a new connection (waiting); past the cap, shuts down this client's oldest
  /// waiting connection (its owner reads end-of-stream and closes it).
  Handle add(const std::string& ip, int fd);
  void set_waiting(Handle h, bool waiting);
  /// Unregisters before the descriptor is closed (so a shutdown never hits a reused fd).
  void remove(Handle h);
  /// Connections closed for the cap since start.
  std::size_t evictions() const;

 private:
  const std::size_t cap_;
  mutable std::mutex mutex_;
  std::list<Entry> entries_;
  std::size_t evictions_ = 0;
};

class GuardedServer final : public httplib::Server {
 public:
  GuardedServer(ConnectionLimits limits, std::size_t connections_per_client)
      : limits_(limits), clients_(connections_per_client) {}

  /// Serves one connection's requests in order until it closes, breaks a limit, or the
  /// server stops. Public so the HTTP fuzz target and raw-protocol tests can feed bytes.
  /// True when the server ends the connection with request bytes perhaps still unread.
  bool serve_connection(Transport& transport, const std::function<void(bool waiting)>& on_waiting = {});

  /// Called after the guard itself answered a violation (for metrics and the log).
  std::function<void(const Violation& violation, const std::string& remote_addr)> on_violation;

  /// The stream of the connection this thread is serving, or nullptr.
  static GuardedStream* current();

  const ConnectionLimits& limits() const { return limits_; }
  const ClientRegistry& clients() const { return clients_; }

 private:
  bool process_and_close_socket(socket_t sock) override;
  void answer(GuardedStream& stream, const Violation& v, Transport& transport);

  const ConnectionLimits limits_;
  ClientRegistry clients_;
};

}  // namespace tpps::server
