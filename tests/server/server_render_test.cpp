// Render, intersect, ETag, health, metrics, presets: the happy paths of the HTTP service.
#include <algorithm>
#include <cmath>

#include "renderer/image/image_encode.h"
#include "server_fixture.h"

namespace tpps::server::test {

TEST_F(ServerTest, RenderPngDecodesAtTheRequestedSize) {
  auto r = post("/v1/render", small_scene(96, 64).dump());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/png");
  for (const char* h : {"X-Render-Ms", "X-Compile-Ms", "X-Renderer", "X-Queue-Ms", "X-Readback-Ms", "X-Encode-Ms", "ETag"})
    EXPECT_TRUE(r->has_header(h)) << h;
  Decoded d = decode(r->body, "x.png");
  ASSERT_EQ(d.width, 96);
  EXPECT_EQ(d.height, 64);
  EXPECT_EQ(d.channels, 4);
  double coverage = 0;
  for (std::size_t i = 3; i < d.pixels.size(); i += 4) coverage += d.pixels[i];
  EXPECT_GT(coverage, 96 * 64 * 0.02) << "the tetrahedron should cover part of the image";
  EXPECT_LT(coverage, 96 * 64 * 0.98);
}

TEST_F(ServerTest, ExrHasTheDocumentedChannels) {
  json scene = small_scene(32, 24);
  scene["image"]["format"] = "exr";
  auto r = post("/v1/render", scene.dump());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/x-exr");
  Decoded d = decode(r->body, "x.exr");
  ASSERT_EQ(d.width, 32);
  EXPECT_EQ(d.height, 24);
  std::vector<std::string> expected = exr_channel_names();  // EXR may store them in another order
  std::sort(d.channel_names.begin(), d.channel_names.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(d.channel_names, expected);
}

TEST_F(ServerTest, AcceptHeaderChoosesExrWhenTheBodyDoesNot) {
  json scene = small_scene(16, 16);
  scene["image"].erase("format");
  auto r = post("/v1/render", scene.dump(), {{"Accept", "image/x-exr"}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "image/x-exr");
  EXPECT_EQ(decode(r->body, "x.exr").channel_names.size(), exr_channel_names().size());
}

TEST_F(ServerTest, IntersectReturnsThePapersExample) {
  auto r = post("/v1/intersect", read_text(TPPS_SOURCE_DIR "/examples/paper-example.json"));
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  json answer = json::parse(r->body);
  ASSERT_EQ(answer["results"].size(), 1u);
  const json& hit = answer["results"][0];
  ASSERT_TRUE(hit["hit"].get<bool>());
  EXPECT_NEAR(hit["t_in"].get<double>(), 9.0 / 22.0, 1e-5);
  EXPECT_NEAR(hit["t_out"].get<double>(), 12.0 / 19.0, 1e-5);
  EXPECT_EQ(hit["entry"]["face"], "u=0");
  EXPECT_EQ(hit["exit"]["face"], "u=1");
}

TEST_F(ServerTest, EtagIgnoresKeyOrderAndSpacing) {
  const std::string body = small_scene(32, 32).dump();
  auto first = post("/v1/render", body);
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200);
  const std::string etag = first->get_header_value("ETag");
  ASSERT_FALSE(etag.empty());
  // The same request with keys in another order and other spacing is the same resource
  // (a POST with that tag in If-None-Match is 412: RFC 9110 allows 304 only for GET/HEAD).
  std::string pretty = json::parse(body).dump(4);
  auto again = post("/v1/render", pretty, {{"If-None-Match", etag}});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 412);
  EXPECT_EQ(again->get_header_value("ETag"), etag);
  auto other = post("/v1/render", small_scene(32, 32, 2.5).dump(), {{"If-None-Match", etag}});
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 200);
  EXPECT_NE(other->get_header_value("ETag"), etag);
}

TEST_F(ServerTest, CameraChangeReusesTheCompiledProgram) {
  auto a = post("/v1/render", small_scene(32, 32, 1.0).dump());
  auto b = post("/v1/render", small_scene(32, 32, 1.7).dump());
  ASSERT_TRUE(a && b);
  ASSERT_EQ(b->status, 200);
  EXPECT_EQ(b->get_header_value("X-Program-Cache"), "hit");
  EXPECT_EQ(b->get_header_value("X-Compile-Ms"), "0.000");
}

TEST_F(ServerTest, HealthzReportsTheBackend) {
  auto r = get("/healthz");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  json h = json::parse(r->body);
  EXPECT_EQ(h["status"], "ok");
  EXPECT_FALSE(h["backend"].get<std::string>().empty());
  EXPECT_FALSE(h["renderer"].get<std::string>().empty());
  EXPECT_EQ(h["version"], TPPS_VERSION);
}

TEST_F(ServerTest, MetricsArePrometheusText) {
  ASSERT_EQ(post("/v1/render", small_scene(16, 16).dump())->status, 200);
  ASSERT_EQ(post("/v1/render", "{")->status, 400);
  auto r = get("/metrics");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type").rfind("text/plain", 0), 0u);
  const std::string& m = r->body;
  for (const char* needle :
       {"# TYPE tpps_http_requests_total counter", "tpps_http_requests_total{route=\"render\",status=\"200\"} 1",
        "tpps_http_requests_total{route=\"render\",status=\"400\"} 1",
        "# TYPE tpps_http_request_duration_seconds histogram",
        "tpps_http_request_duration_seconds_bucket{route=\"render\",le=\"+Inf\"} 2", "tpps_queue_depth 0",
        "tpps_renders_in_flight 0", "tpps_program_cache_misses_total 1", "tpps_program_cache_hits_total 0",
        "tpps_compile_seconds_total", "tpps_render_stage_seconds_count{stage=\"encode\",kind=\"render\",method=\"",
        "tpps_up 1"})
    EXPECT_NE(m.find(needle), std::string::npos) << needle;
  if (HasFailure()) ADD_FAILURE() << m;
}

TEST_F(ServerTest, PresetsListTheirWeights) {
  auto r = get("/v1/presets");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  json p = json::parse(r->body);
  ASSERT_GE(p["presets"].size(), 4u);
  EXPECT_EQ(p["presets"][0]["name"], "tetrahedron");
  EXPECT_EQ(p["presets"][0]["weights"]["D"], "w");
  EXPECT_FALSE(p["methods"].empty());
}

TEST_F(ServerTest, ViewerPageAndAssetsAreServed) {
  auto page = get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  // Relative URLs only: the page works behind a proxy that serves it under a sub-path.
  EXPECT_NE(page->body.find("src=\"viewer/viewer.js\""), std::string::npos);
  EXPECT_EQ(page->body.find("=\"/"), std::string::npos);
  auto js = get("/viewer/viewer.js");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->status, 200);
  EXPECT_EQ(js->body.find("fetch(\"/"), std::string::npos);
  EXPECT_EQ(js->get_header_value("Content-Type").rfind("text/javascript", 0), 0u);
  EXPECT_EQ(get("/viewer/nope.js")->status, 404);
}

}  // namespace tpps::server::test
