// The bad-input matrix, the bounded queue under concurrency, deadlines, cancellation and
// graceful stop.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "renderer/scene/methods.h"
#include "server_fixture.h"

namespace tpps::server::test {

namespace {
const std::string kSolid = R"({"preset":"tetrahedron","points":{"A":[0,0,0],"B":[3,5,0],"C":[8,3,0],"D":[4,2,7]}})";
const std::string kUnit = R"("points":{"A":[0,0,0],"B":[1,0,0],"C":[0,1,0],"D":[0,0,1]})";

struct BadInput {
  const char* name;
  std::string body;
  int status;
  const char* code;
  const char* path;  // the field the error must name
  const char* content_type = "application/json";
};

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// "P0":[0,0,0],"P1":[1,0,0],... (n points, the first four spanning 3D).
std::string many_points(int n) {
  std::string out;
  for (int i = 0; i < n; ++i)
    out += (i ? "," : "") + std::string("\"P") + std::to_string(i) + "\":[" + std::to_string(i % 4 == 1) + "," +
           std::to_string(i % 4 == 2) + "," + std::to_string(i % 4 == 3) + "]";
  return out;
}

std::string unavailable_method() {
  for (const MethodInfo& m : methods())
    if (!m.available) return m.name;
  return "";
}
}  // namespace

TEST_F(ServerTest, BadInputMatrix) {
  static const std::string deep_path = "solids" + repeat("[0]", 255);  // where depth 257 starts
  std::vector<BadInput> cases = {
      {"malformed JSON", R"({"solids": [)", 400, "invalid_json", ""},
      {"not an object", "[1, 2]", 400, "invalid_scene", ""},
      {"wrong type", R"({"solids": 3})", 400, "invalid_scene", "solids"},
      {"missing field", R"({"camera": {}})", 400, "invalid_scene", "solids"},
      {"missing point", R"({"solids":[{"preset":"tetrahedron","points":{"A":[0,0,0],"B":[3,5,0],"C":[8,3,0]}}]})", 400,
       "invalid_scene", "solids[0].points.D"},
      {"unknown field", R"({"solids":[)" + kSolid + R"(],"camra":{}})", 400, "invalid_scene", "camra"},
      {"point of wrong type", R"({"solids":[{"preset":"tetrahedron","points":{"A":[0,0,0],"B":[3,5,0],"C":[8,3,0],"D":"x"}}]})",
       400, "invalid_scene", "solids[0].points.D"},
      {"NaN", R"({"solids":[)" + kSolid + R"(],"image":{"width":NaN}})", 400, "invalid_json", ""},
      {"huge number", R"({"solids":[{"preset":"tetrahedron","points":{"A":[0,0,0],"B":[3,5,1e400],"C":[8,3,0],"D":[4,2,7]}}]})",
       400, "invalid_json", ""},
      {"degenerate points", R"({"solids":[{"preset":"tetrahedron","points":{"A":[0,0,0],"B":[3,5,0],"C":[8,3,0],"D":[4,2,0]}}]})",
       400, "invalid_scene", "solids[0].points"},
      {"weights not summing to 1", R"({"solids":[{)" + kUnit + R"(,"weights":{"A":"u","B":"v","C":"w","D":"u"}}]})", 400,
       "invalid_scene", "solids[0].weights"},
      {"bad expression", R"({"solids":[{)" + kUnit + R"(,"weights":{"A":"u*","B":"v","C":"w"}}]})", 400,
       "invalid_expression", "solids[0].weights.A"},
      {"image beyond the schema", R"({"solids":[)" + kSolid + R"(],"image":{"width":100000}})", 400, "invalid_scene",
       "image.width"},
      {"image beyond --max-pixels", R"({"solids":[)" + kSolid + R"(],"image":{"width":2048,"height":2048}})", 422,
       "image_too_large", "image"},
      {"oversize body", R"({"solids":[)" + kSolid + R"(],"pad":")" + std::string(70 * 1024, 'x') + "\"}", 413,
       "payload_too_large", ""},
      {"wrong content type", R"({"solids":[)" + kSolid + "]}", 415, "unsupported_media_type", "Content-Type",
       "text/plain"},
      // Hostile input meant to exhaust the renderer: refused by limits before any GL work.
      {"expression nested too deep", R"({"solids":[{)" + kUnit + R"(,"weights":{"A":")" + std::string(100, '(') + "u" +
       std::string(100, ')') + R"(","B":"v","C":"w"}}]})", 400, "invalid_expression", "solids[0].weights.A"},
      {"expression too long", R"({"solids":[{)" + kUnit + R"(,"weights":{"A":"u)" + repeat("+0*u", 1100) +
       R"(","B":"v","C":"w"}}]})", 400, "invalid_expression", "solids[0].weights.A"},
      {"GLSL in an expression", R"({"solids":[{)" + kUnit + R"(,"weights":{"A":"u; discard;","B":"v","C":"w"}}]})", 400,
       "invalid_expression", "solids[0].weights.A"},
      {"enormous max_iterations", R"({"solids":[)" + kSolid + R"(],"method_options":{"max_iterations":1000000000}})", 400,
       "invalid_scene", "method_options.max_iterations"},
      {"giant image within the schema", R"({"solids":[)" + kSolid + R"(],"image":{"width":4096,"height":4096}})", 422,
       "image_too_large", "image"},
      {"giant image beyond the schema", R"({"solids":[)" + kSolid + R"(],"image":{"width":8192,"height":8192}})", 400,
       "invalid_scene", "image.width"},
      {"thousands of solids", R"({"solids":[)" + repeat(kSolid + ",", 499) + kSolid + "]}", 400, "invalid_scene", "solids"},
      {"too many points", R"({"solids":[{"points":{)" + many_points(33) + R"(},"weights":{"P1":"u","P2":"v","P3":"w"}}]})", 400, "invalid_scene",
       "solids[0].points"},
      {"deeply nested JSON", R"({"solids":[)" + std::string(20000, '[') + std::string(20000, ']') + "]}", 400,
       "invalid_json", deep_path.c_str()},
      {"a path for a preset", R"({"solids":[{"preset":"../../../etc/passwd",)" + kUnit + "}]}", 400, "invalid_scene",
       "solids[0].preset"},
  };
  if (std::string m = unavailable_method(); !m.empty())
    cases.push_back({"method not built", R"({"solids":[)" + kSolid + R"(],"method":")" + m + "\"}", 422,
                     "not_renderable", "method"});
  for (const BadInput& c : cases) {
    SCOPED_TRACE(c.name);
    auto r = post("/v1/render", c.body, {}, c.content_type);
    ASSERT_TRUE(r) << httplib::to_string(r.error());
    EXPECT_EQ(r->status, c.status) << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
    json e = error_of(r);
    ASSERT_TRUE(e.is_object()) << r->body;
    EXPECT_EQ(e["code"], c.code) << r->body;
    EXPECT_EQ(e["path"], c.path) << r->body;
    EXPECT_FALSE(e["message"].get<std::string>().empty());
  }
  // None of it reached the render thread: no job ran, no program was compiled.
  const std::string before = get("/metrics")->body;
  EXPECT_EQ(before.find("tpps_renders_total{"), std::string::npos) << before;
  EXPECT_NE(before.find("tpps_program_cache_misses_total 0"), std::string::npos);
  // The intersect endpoint shares the schema and the error form.
  auto r = post("/v1/intersect", R"({"solid":)" + kSolid + R"(,"segments":[[[0,0],[1,1,1]]]})");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(error_of(r)["path"].get<std::string>().rfind("segments[0]", 0), 0u) << r->body;
  // A bad deadline header names the header.
  r = post("/v1/render", small_scene(16, 16).dump(), {{"X-Deadline-Ms", "soon"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(error_of(r)["path"], "X-Deadline-Ms");
  // Unknown endpoints and wrong methods answer JSON too.
  r = get("/v2/render");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(error_of(r)["code"], "not_found");
  r = get("/v1/intersect");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 405);
  EXPECT_EQ(r->get_header_value("Allow"), "POST, OPTIONS");
  // None of it hurt the service.
  EXPECT_EQ(get("/healthz")->status, 200);
  EXPECT_EQ(post("/v1/render", small_scene(16, 16).dump())->status, 200);
}

TEST_F(ServerTest, OversizeContentLengthIsRefusedBeforeTheBody) {
  // Headers that announce 100 MB, then nothing: the 413 comes at once (not after the read
  // timeout spent discarding a body that never arrives) and the connection closes.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port_));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  timeval timeout{5, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  const std::string head =
      "POST /v1/render HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 100000000\r\n\r\n{";
  ASSERT_EQ(::send(fd, head.data(), head.size(), 0), static_cast<ssize_t>(head.size()));
  const auto start = std::chrono::steady_clock::now();
  std::string answer;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) answer.append(buf, static_cast<std::size_t>(n));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ::close(fd);
  EXPECT_EQ(answer.rfind("HTTP/1.1 413", 0), 0u) << answer;
  EXPECT_NE(answer.find("payload_too_large"), std::string::npos) << answer;
  EXPECT_LT(seconds, 3.0) << "the answer (and the close) waited for the body";
  EXPECT_EQ(get("/healthz")->status, 200);
}

TEST_F(ServerTest, ConcurrentRequestsGetAnImageOr503) {
  // References rendered one at a time; every concurrent 200 must equal its reference byte
  // for byte (no mixed-up or partial images).
  constexpr int kScenes = 3, kClients = 12;
  std::vector<std::string> bodies, reference;
  for (int i = 0; i < kScenes; ++i) {
    json scene = small_scene(160, 120, 1.0 + 0.7 * i);
    scene["method"] = "newton-fd";  // tens of ms per frame, so 12 clients do meet a full queue
    bodies.push_back(scene.dump());
    auto r = post("/v1/render", bodies.back());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200);
    reference.push_back(r->body);
  }
  std::atomic<int> ok{0}, busy{0}, bad{0};
  std::atomic<bool> go{false};
  std::vector<std::thread> threads;
  for (int i = 0; i < kClients; ++i) {
    threads.emplace_back([&, i] {
      while (!go) std::this_thread::yield();
      auto r = post("/v1/render", bodies[i % kScenes]);
      if (r && r->status == 200 && r->body == reference[i % kScenes]) ++ok;
      else if (r && r->status == 503 && r->has_header("Retry-After") && error_of(r)["code"] == "queue_full") ++busy;
      else ++bad;
    });
  }
  go = true;
  for (auto& t : threads) t.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_EQ(ok + busy, kClients);
  EXPECT_GE(ok.load(), 1);
  EXPECT_GE(busy.load(), 1) << "12 simultaneous clients should overflow a queue of 2";
  auto h = get("/healthz");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
  EXPECT_EQ(post("/v1/render", bodies[0])->body, reference[0]);
}

TEST_F(ServerTest, DeadlineGives504AndTheNextRequestIsServed) {
  auto slow = post("/v1/render", small_scene(1024, 1024).dump(), {{"X-Deadline-Ms", "1"}});
  ASSERT_TRUE(slow);
  EXPECT_EQ(slow->status, 504) << slow->body.substr(0, 200);
  EXPECT_EQ(error_of(slow)["code"], "deadline_exceeded");
  auto next = post("/v1/render", small_scene(32, 32).dump());
  ASSERT_TRUE(next);
  EXPECT_EQ(next->status, 200);
  EXPECT_EQ(decode(next->body, "x.png").width, 32);
  EXPECT_NE(get("/metrics")->body.find("tpps_jobs_rejected_total{reason=\"deadline\"} 1"), std::string::npos);
}

TEST_F(ServerTest, ClientDisconnectCancelsItsJob) {
  {
    auto c = client(/*read_timeout_ms=*/150);  // gives up early and closes the connection
    json slow = small_scene(2048, 512);
    slow["method"] = "newton-fd";  // many tiles, the slowest method: the cancel lands mid-render
    auto r = c->Post("/v1/render", slow.dump(), "application/json");
    EXPECT_FALSE(r);
  }
  std::string metrics;
  for (int i = 0; i < 200; ++i) {
    metrics = get("/metrics")->body;
    if (metrics.find("tpps_jobs_rejected_total{reason=\"cancelled\"} 1") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_NE(metrics.find("tpps_jobs_rejected_total{reason=\"cancelled\"} 1"), std::string::npos) << metrics;
  EXPECT_EQ(post("/v1/render", small_scene(16, 16).dump())->status, 200);
}

TEST_F(ServerTest, StopFinishesInFlightWork) {
  std::atomic<int> status{0};
  std::thread t([&] {
    auto r = post("/v1/render", small_scene(512, 256).dump());
    status = r ? r->status : -1;
  });
  for (int i = 0; i < 400 && server_->service().metrics.renders_in_flight == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  server_->stop();
  t.join();
  EXPECT_EQ(status.load(), 200);
  EXPECT_FALSE(get("/healthz")) << "no longer accepting";
}

}  // namespace tpps::server::test

namespace tpps::server::test {

// --max-pixels bounds both the image and the intersect segment list, before any GL work.
TEST(ServerLimits, PixelAndSegmentLimitsFollowTheOptions) {
  ServerOptions o = test_options();
  o.max_pixels = 100;
  HttpServer server(o);
  const int port = server.bind();
  server.start();
  ASSERT_TRUE(server.wait_ready(std::chrono::seconds(30))) << server.service().device_error();
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(60, 0);

  auto r = c.Post("/v1/render", R"({"solids":[)" + kSolid + R"(],"image":{"width":11,"height":10}})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_EQ(error_of(r)["code"], "image_too_large");

  std::string segments;
  for (int i = 0; i < 101; ++i) segments += std::string(i ? "," : "") + "[[7,5,4],[0,1," + std::to_string(i) + "]]";
  r = c.Post("/v1/intersect", R"({"solid":)" + kSolid + R"(,"segments":[)" + segments + "]}", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(error_of(r)["code"], "too_many_segments");
  EXPECT_EQ(error_of(r)["path"], "segments");

  const std::string metrics = c.Get("/metrics")->body;
  EXPECT_EQ(metrics.find("tpps_renders_total{"), std::string::npos) << "nothing reached the render thread";
  r = c.Post("/v1/render", R"({"solids":[)" + kSolid + R"(],"image":{"width":10,"height":10}})", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

}  // namespace tpps::server::test
