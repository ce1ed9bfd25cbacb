#include "server/guarded_stream.h"

#include <algorithm>
#include <cstring>

namespace tpps::server {

namespace {
std::string seconds(std::chrono::milliseconds ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", static_cast<double>(ms.count()) / 1e3);
  return buf;
}
}  // namespace

void GuardedStream::begin_request() {
  phase_ = Phase::Headers;
  deadline_ = Clock::now() + limits_.header_timeout;
  delivered_ = lines_ = 0;
}

void GuardedStream::begin_body() {
  phase_ = Phase::Body;
  deadline_ = Clock::now() + limits_.body_timeout;
  delivered_ = lines_ = 0;
}

void GuardedStream::violate(int status, std::string code, std::string message) {
  if (!violation_) violation_ = Violation{status, std::move(code), std::move(message)};
}

ssize_t GuardedStream::fill() {
  if (begin_ == end_) begin_ = end_ = 0;
  const ssize_t n = t_.receive(buffer_ + end_, sizeof buffer_ - end_);
  if (n > 0) end_ += static_cast<std::size_t>(n);
  return n;
}

bool GuardedStream::is_readable() const {
  return buffered() > 0 || (!violation_ && t_.wait_readable(limits_.io_timeout));
}

bool GuardedStream::is_writable() const { return t_.wait_writable(limits_.io_timeout); }

ssize_t GuardedStream::read(char* ptr, size_t size) {
  if (violation_) return -1;
  if (buffered() == 0) {
    const auto now = Clock::now();
    const bool headers = phase_ == Phase::Headers;
    const auto wait = std::min<Clock::duration>(deadline_ - now, limits_.io_timeout);
    if (wait <= Clock::duration::zero() ||
        !t_.wait_readable(std::chrono::duration_cast<std::chrono::milliseconds>(wait))) {
      violate(408, "request_timeout",
              headers ? "the request headers did not arrive within " + seconds(limits_.header_timeout)
                      : "the request body did not arrive within " + seconds(limits_.body_timeout));
      return -1;
    }
    const ssize_t n = fill();
    if (n <= 0) return n;
  }
  std::size_t n = std::min(size, buffered());
  if (phase_ == Phase::Headers) {
    if (delivered_ + n > limits_.max_header_bytes) {
      violate(431, "header_too_large",
              "the request line and headers exceed " + std::to_string(limits_.max_header_bytes) + " bytes");
      return -1;
    }
    lines_ += static_cast<std::size_t>(std::count(buffer_ + begin_, buffer_ + begin_ + n, '\n'));
    if (lines_ > limits_.max_header_lines + 2) {  // + the request line and the blank line
      violate(431, "too_many_headers", "more than " + std::to_string(limits_.max_header_lines) + " header lines");
      return -1;
    }
  } else if (delivered_ + n > limits_.max_wire_body) {
    violate(413, "payload_too_large",
            "the request body exceeds " + std::to_string(limits_.max_wire_body) + " bytes on the wire");
    return -1;
  }
  std::memcpy(ptr, buffer_ + begin_, n);
  begin_ += n;
  delivered_ += n;
  return static_cast<ssize_t>(n);
}

ssize_t GuardedStream::write(const char* ptr, size_t size) {
  if (violation_) return static_cast<ssize_t>(size);  // httplib's answer to a failed read: ours follows
  if (!t_.wait_writable(limits_.io_timeout)) return -1;
  return t_.send(ptr, size);
}

bool GuardedStream::write_all(const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    if (!t_.wait_writable(limits_.io_timeout)) return false;
    const ssize_t n = t_.send(bytes.data() + done, bytes.size() - done);
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace tpps::server
