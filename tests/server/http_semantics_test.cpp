// What HTTP clients and proxies expect of every answer: RFC 9457 problems, request ids,
// CORS (off by default, preflight answered when on), liveness and readiness probes, and
// process facts in /metrics.
#include <gtest/gtest.h>

#include <regex>

#include "server/routes.h"
#include "server_fixture.h"

namespace tpps::server::test {
namespace {

TEST(JsonPointer, FollowsRfc6901) {
  EXPECT_EQ(json_pointer("solids[0].points.D"), "/solids/0/points/D");
  EXPECT_EQ(json_pointer("camera"), "/camera");
  EXPECT_EQ(json_pointer("solids[12]"), "/solids/12");
  EXPECT_EQ(json_pointer("a~b.c/d"), "/a~0b/c~1d");
}

TEST_F(ServerTest, ErrorsAreProblemDetailsWithPointerAndRequestId) {
  json scene = small_scene();
  scene["solids"][0]["points"]["D"] = "x";
  auto r = post("/v1/render", scene.dump(), {{"X-Request-Id", "abc-123"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_EQ(r->get_header_value("X-Request-Id"), "abc-123");
  const json p = json::parse(r->body);
  EXPECT_EQ(p["type"], "urn:tpps:error:invalid_scene");
  EXPECT_EQ(p["title"], "Bad Request");
  EXPECT_EQ(p["status"], 400);
  EXPECT_FALSE(p["detail"].get<std::string>().empty());
  EXPECT_EQ(p["code"], "invalid_scene");
  EXPECT_EQ(p["path"], "solids[0].points.D");
  EXPECT_EQ(p["pointer"], "/solids/0/points/D");
  EXPECT_EQ(p["request_id"], "abc-123");
  EXPECT_EQ(p["error"]["code"], "invalid_scene");  // the first API's member, kept
}

TEST_F(ServerTest, RequestIdsAreGeneratedWhenMissingOrUnacceptable) {
  auto plain = get("/v1/presets");
  ASSERT_TRUE(plain);
  EXPECT_TRUE(std::regex_match(plain->get_header_value("X-Request-Id"), std::regex("[0-9a-f]{16}")));
  auto hostile = client()->Get("/v1/presets", {{"X-Request-Id", "a b\"<script>"}});
  ASSERT_TRUE(hostile);
  EXPECT_TRUE(std::regex_match(hostile->get_header_value("X-Request-Id"), std::regex("[0-9a-f]{16}")));
  auto other = get("/v1/presets");
  EXPECT_NE(other->get_header_value("X-Request-Id"), plain->get_header_value("X-Request-Id"));
}

TEST_F(ServerTest, LivezAndReadyzAreSeparateProbes) {
  auto live = get("/livez");
  ASSERT_TRUE(live);
  EXPECT_EQ(live->status, 200);
  EXPECT_EQ(json::parse(live->body)["status"], "alive");
  auto ready = get("/readyz");
  ASSERT_TRUE(ready);
  EXPECT_EQ(ready->status, 200);
  EXPECT_EQ(json::parse(ready->body)["status"], "ok");
}

TEST_F(ServerTest, CorsIsOffByDefault) {
  auto r = client()->Get("/v1/presets", {{"Origin", "http://elsewhere.example"}});
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->has_header("Access-Control-Allow-Origin"));
  auto pre = client()->Options("/v1/render", {{"Origin", "http://elsewhere.example"},
                                               {"Access-Control-Request-Method", "POST"}});
  ASSERT_TRUE(pre);
  EXPECT_EQ(pre->status, 204);
  EXPECT_EQ(pre->get_header_value("Allow"), "GET, POST, OPTIONS");
  EXPECT_FALSE(pre->has_header("Access-Control-Allow-Origin"));
}

TEST(Cors, AllowedOriginsGetPreflightAndHeaders) {
  ServerOptions o = test_options();
  o.cors_origins = {"http://notebook.example"};
  HttpServer server(o);
  const int port = server.bind();
  server.start();
  httplib::Client c("127.0.0.1", port);
  auto pre = c.Options("/v1/render", {{"Origin", "http://notebook.example"},
                                      {"Access-Control-Request-Method", "POST"},
                                      {"Access-Control-Request-Headers", "content-type, x-deadline-ms"}});
  ASSERT_TRUE(pre);
  EXPECT_EQ(pre->status, 204);
  EXPECT_EQ(pre->get_header_value("Access-Control-Allow-Origin"), "http://notebook.example");
  EXPECT_NE(pre->get_header_value("Access-Control-Allow-Methods").find("POST"), std::string::npos);
  EXPECT_NE(pre->get_header_value("Access-Control-Allow-Headers").find("X-Deadline-Ms"), std::string::npos);
  auto get = c.Get("/v1/presets", {{"Origin", "http://notebook.example"}});
  ASSERT_TRUE(get);
  EXPECT_EQ(get->get_header_value("Access-Control-Allow-Origin"), "http://notebook.example");
  EXPECT_NE(get->get_header_value("Access-Control-Expose-Headers").find("X-Request-Id"), std::string::npos);
  EXPECT_NE(get->get_header_value("Vary").find("Origin"), std::string::npos);
  auto stranger = c.Get("/v1/presets", {{"Origin", "http://evil.example"}});
  ASSERT_TRUE(stranger);
  EXPECT_FALSE(stranger->has_header("Access-Control-Allow-Origin"));
}

TEST_F(ServerTest, MetricsHaveBuildInfoProcessFactsAndQueueCapacity) {
  auto m = get("/metrics");
  ASSERT_TRUE(m);
  for (const char* name : {"tpps_build_info{version=\"", "process_resident_memory_bytes ", "process_cpu_seconds_total ",
                           "process_open_fds ", "process_start_time_seconds ", "tpps_queue_capacity 2"})
    EXPECT_NE(m->body.find(name), std::string::npos) << name;
}

}  // namespace
}  // namespace tpps::server::test
