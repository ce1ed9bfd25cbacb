// libFuzzer target: raw bytes of one HTTP/1.1 connection -> the real connection layer
// (GuardedServer's stream and limits, cpp-httplib's parser, the pre-routing framing checks,
// the route table, JSON and scene validation). The GL device is never started, so renders
// end at validation or 503 not_ready; everything before the render thread is exercised.
// A crash, a hang past -timeout, or a sanitizer report is a finding; any answer is fine.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "server/http_server.h"
#include "server/transport.h"

namespace {

tpps::server::HttpServer& server() {
  static std::ofstream log("/dev/null");  // the log line code runs too
  static tpps::server::HttpServer* s = [] {
    tpps::server::ServerOptions o;
    o.port = 0;
    o.max_body = 64 * 1024;  // small limits: the fuzzer reaches them
    o.limits.max_header_bytes = 8 * 1024;
    o.limits.max_header_lines = 32;
    o.log = &log;
    return new tpps::server::HttpServer(o);
  }();
  return *s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tpps::server::MemoryTransport connection(std::string(reinterpret_cast<const char*>(data), size));
  server().connections().serve_connection(connection);
  return 0;
}
