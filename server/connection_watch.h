#pragma once
// ConnectionWatch: tells whether the client of a request has hung up, so its render can be
// cancelled. cpp-httplib 0.11 does not expose the connection to handlers (no
// Request::is_connection_closed), so this finds the accepted socket by its address pair
// (Request::local_addr/local_port/remote_addr/remote_port) among this process's open file
// descriptors (Linux /proc/self/fd), then peeks it without blocking: a readable socket with
// no data means the peer closed. The handler's thread owns that socket for the whole call,
// so the descriptor cannot be reused under us. Where nothing matches, closed() stays false
// and the job's deadline is the bound.
#include <string>

namespace tpps::server {

class ConnectionWatch {
 public:
  ConnectionWatch(const std::string& local_addr, int local_port, const std::string& remote_addr, int remote_port);
  /// True once the peer has closed (or reset) the connection.
  bool closed() const;
  /// Whether the socket was found at all.
  bool watching() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace tpps::server
