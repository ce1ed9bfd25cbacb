// Raw HTTP/1.1 bytes through the real connection layer (GuardedServer + httplib + routes),
// without a socket: framing (RFC 9112), header and body caps, decoded-size limits,
// pipelining, and hostile JSON. The GL device is not started: renders stop at validation
// (4xx) or answer 503 not_ready, which is all these tests need.
#include <gtest/gtest.h>
#include <zlib.h>

#include <regex>
#include <string>
#include <vector>

#include "server/http_server.h"
#include "server/transport.h"

namespace tpps::server::test {
namespace {

ServerOptions raw_options() {
  ServerOptions o;
  o.port = 0;
  o.max_body = 64 * 1024;
  return o;
}

struct Answer {
  int status = 0;
  std::string head, body;
};

class RawProtocol : public ::testing::Test {
 protected:
  // Feeds `input` as one connection; returns every answer written, in order.
  std::vector<Answer> exchange(const std::string& input) {
    MemoryTransport t(input);
    server_.connections().serve_connection(t);
    std::vector<Answer> answers;
    std::size_t at = 0;
    const std::string& w = t.written;
    while (at < w.size()) {
      const std::size_t end_of_head = w.find("\r\n\r\n", at);
      if (end_of_head == std::string::npos) break;
      Answer a;
      a.head = w.substr(at, end_of_head - at);
      a.status = std::stoi(a.head.substr(9, 3));
      std::smatch m;
      std::size_t length = 0;
      if (std::regex_search(a.head, m, std::regex("Content-Length: (\\d+)"))) length = std::stoul(m[1]);
      a.body = w.substr(end_of_head + 4, length);
      at = end_of_head + 4 + length;
      answers.push_back(a);
    }
    return answers;
  }
  Answer one(const std::string& input) {
    auto all = exchange(input);
    EXPECT_EQ(all.size(), 1u) << input.substr(0, 200);
    return all.empty() ? Answer{} : all[0];
  }
  static std::string post(const std::string& path, const std::string& body, const std::string& extra = "") {
    return "POST " + path + " HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n" + extra +
           "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  }
  static std::string code_of(const Answer& a) {
    std::smatch m;
    return std::regex_search(a.body, m, std::regex("\"code\":\"([a-z_]+)\"")) ? m[1].str() : "";
  }

  HttpServer server_{raw_options()};
};

const std::string kHealth = "GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n";
const std::string kSolids =
    R"({"solids":[{"preset":"tetrahedron","points":{"A":[0,0,0],"B":[1,0,0],"C":[0,1,0],"D":[0,0,1]}}])";

TEST_F(RawProtocol, PipelinedRequestsAreAnsweredInOrder) {
  const auto answers = exchange(kHealth + "GET /v1/presets HTTP/1.1\r\nHost: x\r\n\r\n" + kHealth);
  ASSERT_EQ(answers.size(), 3u);
  EXPECT_EQ(answers[0].status, 503);  // not started
  EXPECT_EQ(answers[1].status, 200);
  EXPECT_NE(answers[1].body.find("tetrahedron"), std::string::npos);
  EXPECT_EQ(answers[2].status, 503);
}

TEST_F(RawProtocol, ConflictingFramingIsRefusedAndTheConnectionClosed) {
  const std::string both = "POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: 4\r\nTransfer-Encoding: chunked\r\n\r\n";
  const auto answers = exchange(both + "0\r\n\r\n" + kHealth);
  ASSERT_EQ(answers.size(), 1u);  // the smuggled request after it is never read
  EXPECT_EQ(answers[0].status, 400);
  EXPECT_EQ(code_of(answers[0]), "bad_framing");
  EXPECT_NE(answers[0].head.find("Connection: close"), std::string::npos);

  EXPECT_EQ(one("POST /v1/render HTTP/1.1\r\nContent-Length: 2\r\nContent-Length: 3\r\n\r\n{}" + kHealth).status, 400);
  EXPECT_EQ(one("POST /v1/render HTTP/1.1\r\nContent-Length: -1\r\n\r\n").status, 400);
  EXPECT_EQ(one("POST /v1/render HTTP/1.1\r\nContent-Length: 99999999999999999999\r\n\r\n").status, 413);
  EXPECT_EQ(one("POST /v1/render HTTP/1.1\r\nContent-Length: 1000000\r\n\r\n{").status, 413);
  const Answer te = one("POST /v1/render HTTP/1.1\r\nTransfer-Encoding: gzip, chunked\r\n\r\n0\r\n\r\n");
  EXPECT_EQ(te.status, 501);
  EXPECT_EQ(code_of(te), "unsupported_transfer_encoding");
  EXPECT_EQ(one("POST /v1/render HTTP/1.1\r\nHost: x\r\n\r\n").status, 411);
}

TEST_F(RawProtocol, HeaderBytesAndLinesAreCapped) {
  std::string many = "GET /healthz HTTP/1.1\r\n";
  for (int i = 0; i < 60; ++i) many += "X-" + std::to_string(i) + ": " + std::string(2000, 'a') + "\r\n";
  const Answer big = one(many + "\r\n");
  EXPECT_EQ(big.status, 431);
  EXPECT_EQ(code_of(big), "header_too_large");
  std::string lines = "GET /healthz HTTP/1.1\r\n";
  for (int i = 0; i < 200; ++i) lines += "X: 1\r\n";
  const Answer count = one(lines + "\r\n");
  EXPECT_EQ(count.status, 431);
  EXPECT_EQ(code_of(count), "too_many_headers");
  // A very long request line counts too (httplib would grow its line buffer without end).
  EXPECT_EQ(one("GET /" + std::string(200000, 'a') + " HTTP/1.1\r\n\r\n").status, 431);
}

TEST_F(RawProtocol, ChunkedBodiesCountTowardsMaxBody) {
  std::string chunked = "POST /v1/render HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n";
  const std::string chunk(16384, ' ');
  for (int i = 0; i < 8; ++i) chunked += "4000\r\n" + chunk + "\r\n";  // 128 KiB > 64 KiB
  const Answer a = one(chunked + "0\r\n\r\n");
  EXPECT_EQ(a.status, 413);
  EXPECT_NE(a.body.find("once decoded"), std::string::npos) << a.body;
  // Under the limit, a chunked body is read whole and validated.
  const std::string ok = "POST /v1/render HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n" + std::string("5\r\n") +
                         "{\"x\":\r\n2\r\n1}\r\n0\r\n\r\n";
  const Answer bad_field = one(ok);
  EXPECT_EQ(bad_field.status, 400);
  EXPECT_NE(bad_field.body.find("\"path\":\"x\""), std::string::npos) << bad_field.body;
}

std::string gzip(const std::string& data) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 9, Z_DEFLATED, 31, 9, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, data.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

TEST_F(RawProtocol, AGzipBombStopsAtMaxBodyOfDecodedBytes) {
  const std::string bomb = gzip(kSolids + "," + R"("pad":")" + std::string(50 << 20, 'a') + "\"}");  // 50 MB inflated
  ASSERT_LT(bomb.size(), 64u * 1024);
  const Answer a = one(post("/v1/render", bomb, "Content-Encoding: gzip\r\n"));
  EXPECT_EQ(a.status, 413);
  EXPECT_EQ(code_of(a), "payload_too_large");
  // A small gzip body decodes and is validated as usual.
  const Answer ok = one(post("/v1/render", gzip(kSolids + R"(,"camera":{"eye":"x"}})"), "Content-Encoding: gzip\r\n"));
  EXPECT_EQ(ok.status, 400);
  EXPECT_NE(ok.body.find("camera.eye"), std::string::npos) << ok.body;
}

TEST_F(RawProtocol, HostileJsonGetsA400NeverACrash) {
  const Answer deep = one(post("/v1/render", kSolids + R"(,"golden":)" + std::string(20000, '[') + std::string(20000, ']') + "}"));  // 40 KB
  EXPECT_EQ(deep.status, 400);
  EXPECT_EQ(code_of(deep), "invalid_json");
  const Answer utf8 = one(post("/v1/render", kSolids + ",\"method\":\"\xff\"}"));
  EXPECT_EQ(utf8.status, 400);
  EXPECT_EQ(code_of(utf8), "invalid_json");
  const Answer key = one(post("/v1/render", R"({"solids":[],"solids":[]})"));
  EXPECT_EQ(key.status, 400);
  EXPECT_NE(key.body.find("\"path\":\"solids\""), std::string::npos) << key.body;
  const Answer golden = one(post("/v1/render", kSolids + R"(,"golden":[[[]]]})"));
  EXPECT_EQ(golden.status, 400);
  EXPECT_NE(golden.body.find("\"path\":\"golden\""), std::string::npos) << golden.body;
  const Answer intersect = one(post("/v1/intersect", std::string(100000, '[')));
  EXPECT_EQ(intersect.status, 413);  // 100 KB > 64 KiB here
}

}  // namespace
}  // namespace tpps::server::test
