#include "server/guarded_server.h"

#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace tpps::server {

namespace {
thread_local GuardedStream* t_current = nullptr;

struct CurrentStream {
  explicit CurrentStream(GuardedStream* s) { t_current = s; }
  ~CurrentStream() { t_current = nullptr; }
};

const char* reason(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 408: return "Request Timeout";
    case 411: return "Length Required";
    case 413: return "Content Too Large";
    case 431: return "Request Header Fields Too Large";
    case 501: return "Not Implemented";
    default: return "Error";
  }
}
}  // namespace

ClientRegistry::Handle ClientRegistry::add(const std::string& ip, int fd) {
  std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  Handle h = entries_.insert(entries_.end(), Entry{ip, fd, true, now});
  std::size_t waiting = 0;
  Handle oldest = entries_.end();
  for (Handle e = entries_.begin(); e != entries_.end(); ++e) {
    if (e->ip != ip || !e->waiting) continue;
    ++waiting;
    if (oldest == entries_.end() || e->since < oldest->since) oldest = e;
  }
  if (waiting > cap_ && oldest != entries_.end() && oldest != h) {
    if (oldest->fd >= 0) ::shutdown(oldest->fd, SHUT_RDWR);
    oldest->waiting = false;  // closing now; not a candidate again
    ++evictions_;
  }
  return h;
}

void ClientRegistry::set_waiting(Handle h, bool waiting) {
  std::lock_guard lock(mutex_);
  h->waiting = waiting;
  if (waiting) h->since = std::chrono::steady_clock::now();
}

void ClientRegistry::remove(Handle h) {
  std::lock_guard lock(mutex_);
  entries_.erase(h);
}

std::size_t ClientRegistry::evictions() const {
  std::lock_guard lock(mutex_);
  return evictions_;
}

GuardedStream* GuardedServer::current() { return t_current; }

bool GuardedServer::serve_connection(Transport& transport, const std::function<void(bool)>& on_waiting) {
  GuardedStream stream(transport, limits_);
  CurrentStream current(&stream);
  auto running = [&] { return transport.descriptor() < 0 || svr_sock_ != INVALID_SOCKET; };
  for (std::size_t left = keep_alive_max_count_; left > 0; --left) {
    if (on_waiting) on_waiting(true);
    if (!stream.wait_for_request(running)) break;
    stream.begin_request();
    bool closed_by_client = false;
    const bool ok = process_request(stream, left == 1 || !running(), closed_by_client, [&](httplib::Request&) {
      stream.begin_body();
      if (on_waiting) on_waiting(false);
    });
    if (stream.violation()) {
      answer(stream, *stream.violation(), transport);
      return true;
    }
    if (!ok || closed_by_client) return false;
    if (stream.must_close()) return true;
  }
  return false;
}

namespace {
// Closing a socket with unread input sends a reset, and the client may lose the answer it
// has not read yet (a 413 or 431 for a request it is still sending). So: end our side,
// read and drop what still comes for a moment, then close.
void lingering_close(int fd) {
  ::shutdown(fd, SHUT_WR);
  SocketTransport t(fd);
  char sink[16384];
  std::size_t dropped = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (dropped < (64u << 20) && std::chrono::steady_clock::now() < until &&
         t.wait_readable(std::chrono::milliseconds(200))) {
    const ssize_t n = t.receive(sink, sizeof sink);
    if (n <= 0) break;
    dropped += static_cast<std::size_t>(n);
  }
}
}  // namespace

void GuardedServer::answer(GuardedStream& stream, const Violation& v, Transport& transport) {
  const std::string body =
      nlohmann::json{{"error", {{"code", v.code}, {"message", v.message}, {"path", ""}}}}.dump();
  const std::string head = "HTTP/1.1 " + std::to_string(v.status) + " " + reason(v.status) +
                           "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
                           "\r\nConnection: close\r\n\r\n";
  stream.write_all(head + body);
  if (on_violation) {
    std::string ip;
    int port = 0;
    transport.remote(ip, port);
    on_violation(v, ip);
  }
}

bool GuardedServer::process_and_close_socket(socket_t sock) {
  SocketTransport transport(sock);
  std::string ip;
  int port = 0;
  transport.remote(ip, port);
  const ClientRegistry::Handle entry = clients_.add(ip, sock);
  const bool linger = serve_connection(transport, [&](bool waiting) { clients_.set_waiting(entry, waiting); });
  if (linger) lingering_close(sock);
  clients_.remove(entry);
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return true;
}

}  // namespace tpps::server
