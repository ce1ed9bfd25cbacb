#pragma once
// GuardedStream: the httplib::Stream every request of a connection is read through, with
// the limits cpp-httplib 0.11 does not have: a total deadline for the request headers and
// one for the body (a client sending a byte a second cannot hold a worker), a cap on header
// bytes and header lines, a cap on the body bytes on the wire (chunk framing included), and
// one read buffer kept across the requests of a connection (pipelined requests are answered
// in order instead of being dropped with the buffer). A broken limit is a Violation: reads
// fail from then on, httplib's own error answer is swallowed and the connection's owner
// writes the 4xx the violation names, then closes.
#include <chrono>
#include <optional>
#include <string>

#include <httplib.h>

#include "server/transport.h"

namespace tpps::server {

/// What one connection may cost (ServerOptions sets them; `tpps serve --help` names them).
struct ConnectionLimits {
  std::size_t max_header_bytes = 64 * 1024;  // request line + header lines
  std::size_t max_header_lines = 100;
  std::size_t max_wire_body = 3u << 20;      // body bytes as sent, chunk framing included
  std::chrono::milliseconds idle_timeout{5000};    // for the first byte of a request
  std::chrono::milliseconds header_timeout{10000}; // first byte to the end of the headers
  std::chrono::milliseconds body_timeout{30000};   // end of headers to the end of the body
  std::chrono::milliseconds io_timeout{10000};     // any single wait to read or write
};

/// A broken limit: the answer the connection gets before it is closed.
struct Violation {
  int status;
  std::string code, message;
};

class GuardedStream final : public httplib::Stream {
 public:
  GuardedStream(Transport& transport, const ConnectionLimits& limits) : t_(transport), limits_(limits) {}

  /// Waits for the first byte of the next request (buffered or arriving) for at most the idle
  /// timeout, in slices so `keep_going` (false once the server stops) is honoured; false when
  /// the peer closed, went quiet or the server stops.
  template <class KeepGoing>
  bool wait_for_request(KeepGoing keep_going) {
    const auto until = Clock::now() + limits_.idle_timeout;
    while (buffered() == 0) {
      if (!keep_going() || Clock::now() >= until) return false;
      if (t_.wait_readable(std::chrono::milliseconds(100)) && fill() <= 0) return false;
    }
    return true;
  }
  /// A new request starts: header budget and deadline from now.
  void begin_request();
  /// The headers are parsed: body budget and deadline from now.
  void begin_body();

  const std::optional<Violation>& violation() const { return violation_; }
  /// Close the connection after the answer being written (a framing error, Connection: close).
  void close_after_response() { close_ = true; }
  bool must_close() const { return close_ || violation_.has_value(); }
  /// Writes `bytes` even after a violation (the violation's own answer); false on failure.
  bool write_all(const std::string& bytes);

  // httplib::Stream
  bool is_readable() const override;
  bool is_writable() const override;
  ssize_t read(char* ptr, size_t size) override;
  ssize_t write(const char* ptr, size_t size) override;
  void get_remote_ip_and_port(std::string& ip, int& port) const override { t_.remote(ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { t_.local(ip, port); }
  socket_t socket() const override { return t_.descriptor(); }

 private:
  using Clock = std::chrono::steady_clock;
  enum class Phase { Headers, Body };

  std::size_t buffered() const { return end_ - begin_; }
  ssize_t fill();
  void violate(int status, std::string code, std::string message);

  Transport& t_;
  const ConnectionLimits& limits_;
  char buffer_[16384];
  std::size_t begin_ = 0, end_ = 0;
  Phase phase_ = Phase::Headers;
  Clock::time_point deadline_ = Clock::time_point::max();
  std::size_t delivered_ = 0, lines_ = 0;  // of the current phase
  std::optional<Violation> violation_;
  bool close_ = false;
};

}  // namespace tpps::server
