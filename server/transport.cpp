#include "server/transport.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace tpps::server {

namespace {

bool wait_for(int fd, short events, std::chrono::milliseconds timeout) {
  pollfd p{fd, events, 0};
  const int ms = static_cast<int>(std::clamp<long long>(timeout.count(), 0, 1 << 30));
  for (;;) {
    const int n = ::poll(&p, 1, ms);
    if (n >= 0) return n > 0;
    if (errno != EINTR) return true;  // let the read/write report the error
  }
}

void address_of(const sockaddr_storage& a, std::string& ip, int& port) {
  char text[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET) {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(a);
    ::inet_ntop(AF_INET, &v4.sin_addr, text, sizeof text);
    port = ntohs(v4.sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(a);
    ::inet_ntop(AF_INET6, &v6.sin6_addr, text, sizeof text);
    port = ntohs(v6.sin6_port);
  } else {
    port = 0;
  }
  ip = text;
}

}  // namespace

bool SocketTransport::wait_readable(std::chrono::milliseconds timeout) { return wait_for(fd_, POLLIN, timeout); }
bool SocketTransport::wait_writable(std::chrono::milliseconds timeout) { return wait_for(fd_, POLLOUT, timeout); }

ssize_t SocketTransport::receive(char* data, std::size_t size) {
  for (;;) {
    const ssize_t n = ::recv(fd_, data, size, 0);
    if (n >= 0 || errno != EINTR) return n;
  }
}

ssize_t SocketTransport::send(const char* data, std::size_t size) {
  for (;;) {
    const ssize_t n = ::send(fd_, data, size, MSG_NOSIGNAL);
    if (n >= 0 || errno != EINTR) return n;
  }
}

void SocketTransport::remote(std::string& ip, int& port) const {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  if (::getpeername(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) a.ss_family = AF_UNSPEC;
  address_of(a, ip, port);
}

void SocketTransport::local(std::string& ip, int& port) const {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) a.ss_family = AF_UNSPEC;
  address_of(a, ip, port);
}

ssize_t MemoryTransport::receive(char* data, std::size_t size) {
  const std::size_t n = std::min(size, input_.size() - offset_);
  std::memcpy(data, input_.data() + offset_, n);
  offset_ += n;
  return static_cast<ssize_t>(n);
}

ssize_t MemoryTransport::send(const char* data, std::size_t size) {
  written.append(data, size);
  return static_cast<ssize_t>(size);
}

}  // namespace tpps::server
