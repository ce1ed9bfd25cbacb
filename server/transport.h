#pragma once
// Transport: the bytes of one client connection, under the HTTP layer. A socket in
// production (SocketTransport); a byte string in the HTTP fuzz target and the raw-protocol
// tests (MemoryTransport), so the same request handling runs without a network.
#include <sys/types.h>

#include <chrono>
#include <string>

namespace tpps::server {

class Transport {
 public:
  virtual ~Transport() = default;
  /// Waits until bytes can be read (or the peer closed), at most `timeout`; false on timeout.
  virtual bool wait_readable(std::chrono::milliseconds timeout) = 0;
  /// Reads what is there, at most `size` bytes; 0 at end of stream, < 0 on error.
  virtual ssize_t receive(char* data, std::size_t size) = 0;
  /// Waits until a write would not block, at most `timeout`; false on timeout.
  virtual bool wait_writable(std::chrono::milliseconds timeout) = 0;
  /// Writes some of `data`; the count written, < 0 on error.
  virtual ssize_t send(const char* data, std::size_t size) = 0;
  /// The peer's and our own address and port ("" and 0 when there is none).
  virtual void remote(std::string& ip, int& port) const = 0;
  virtual void local(std::string& ip, int& port) const = 0;
  /// The socket descriptor, or -1.
  virtual int descriptor() const = 0;
};

/// A connected TCP socket (owned by the caller).
class SocketTransport final : public Transport {
 public:
  explicit SocketTransport(int fd) : fd_(fd) {}
  bool wait_readable(std::chrono::milliseconds timeout) override;
  ssize_t receive(char* data, std::size_t size) override;
  bool wait_writable(std::chrono::milliseconds timeout) override;
  ssize_t send(const char* data, std::size_t size) override;
  void remote(std::string& ip, int& port) const override;
  void local(std::string& ip, int& port) const override;
  int descriptor() const override { return fd_; }

 private:
  int fd_;
};

/// A request stream held in memory; what the server writes is collected in `written`.
class MemoryTransport final : public Transport {
 public:
  explicit MemoryTransport(std::string input) : input_(std::move(input)) {}
  bool wait_readable(std::chrono::milliseconds) override { return true; }
  ssize_t receive(char* data, std::size_t size) override;
  bool wait_writable(std::chrono::milliseconds) override { return true; }
  ssize_t send(const char* data, std::size_t size) override;
  void remote(std::string& ip, int& port) const override { ip = "192.0.2.1", port = 40000; }
  void local(std::string& ip, int& port) const override { ip = "192.0.2.2", port = 8080; }
  int descriptor() const override { return -1; }

  std::string written;

 private:
  std::string input_;
  std::size_t offset_ = 0;
};

}  // namespace tpps::server
