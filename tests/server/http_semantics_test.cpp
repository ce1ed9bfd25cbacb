// What HTTP clients and proxies expect of every answer: RFC 9457 problems, request ids,
// CORS (off by default, preflight answered when on), liveness and readiness probes, and
// process facts in /metrics; caching (GET renders with ETag, Cache-Control, 304; 412 for
// a POST), content negotiation (Vary, q-values, 406), 405 with Allow, the OpenAPI document.
#include <gtest/gtest.h>

#include <regex>

#include "server/base64url.h"
#include "server/openapi.h"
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
  EXPECT_EQ(pre->get_header_value("Allow"), "GET, HEAD, POST, OPTIONS");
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
  // A render varies by both, in one field.
  auto render = c.Get(("/v1/render?scene=" + base64url_encode(small_scene(8, 8).dump())).c_str(),
                      {{"Origin", "http://notebook.example"}});
  ASSERT_TRUE(render);
  EXPECT_EQ(render->get_header_value("Vary"), "Accept, Origin");
  EXPECT_EQ(render->get_header_value_count("Vary"), 1u);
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

std::string scene_url(const json& scene) { return "/v1/render?scene=" + base64url_encode(scene.dump()); }

TEST_F(ServerTest, GetRenderIsCacheableAndRevalidatesWith304) {
  const json scene = small_scene(24, 24);
  auto first = get(scene_url(scene));
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  EXPECT_EQ(first->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(first->get_header_value("Cache-Control"), "public, max-age=86400");
  EXPECT_EQ(first->get_header_value("Vary"), "Accept");
  EXPECT_EQ(first->get_header_value_count("Vary"), 1u);
  const std::string etag = first->get_header_value("ETag");
  ASSERT_EQ(etag.size(), 34u);
  // The POST of the same scene is the same answer, with the same validator.
  auto posted = post("/v1/render", scene.dump(2));
  ASSERT_TRUE(posted);
  EXPECT_EQ(posted->get_header_value("ETag"), etag);
  EXPECT_EQ(posted->body, first->body);
  EXPECT_FALSE(posted->has_header("Cache-Control"));
  for (const std::string& condition : {etag, "W/" + etag, "\"other\", " + etag, std::string("*")}) {
    auto again = client()->Get(scene_url(scene).c_str(), {{"If-None-Match", condition}});
    ASSERT_TRUE(again);
    EXPECT_EQ(again->status, 304) << condition;
    EXPECT_TRUE(again->body.empty());
    EXPECT_EQ(again->get_header_value("ETag"), etag);
    EXPECT_EQ(again->get_header_value("Cache-Control"), "public, max-age=86400");
    EXPECT_EQ(again->get_header_value("Vary"), "Accept");
  }
  auto stale = client()->Get(scene_url(scene).c_str(), {{"If-None-Match", "\"other\""}});
  ASSERT_TRUE(stale);
  EXPECT_EQ(stale->status, 200);
  auto head = client()->Head(scene_url(scene).c_str(), {{"If-None-Match", etag}});
  ASSERT_TRUE(head);
  EXPECT_EQ(head->status, 304);
  // Another format is another representation: another ETag (the scene names none here,
  // so Accept chooses; PNG by default is the same resource as "format": "png").
  json unnamed = scene;
  unnamed["image"].erase("format");
  auto png = get(scene_url(unnamed));
  ASSERT_TRUE(png);
  EXPECT_EQ(png->get_header_value("ETag"), etag);
  auto exr = client()->Get(scene_url(unnamed).c_str(), {{"Accept", "image/x-exr"}});
  ASSERT_TRUE(exr);
  EXPECT_EQ(exr->get_header_value("Content-Type"), "image/x-exr");
  EXPECT_NE(exr->get_header_value("ETag"), etag);
}

TEST_F(ServerTest, PostWithMatchingIfNoneMatchIsPreconditionFailed) {
  const std::string body = small_scene(16, 16).dump();
  auto first = post("/v1/render", body);
  ASSERT_TRUE(first);
  const std::string etag = first->get_header_value("ETag");
  for (const std::string& condition : {etag, std::string("*")}) {
    auto again = post("/v1/render", body, {{"If-None-Match", condition}});
    ASSERT_TRUE(again);
    EXPECT_EQ(again->status, 412) << condition;
    EXPECT_EQ(again->get_header_value("Content-Type"), "application/problem+json");
    EXPECT_EQ(json::parse(again->body)["code"], "precondition_failed");
    EXPECT_EQ(again->get_header_value("ETag"), etag);
  }
}

TEST_F(ServerTest, AcceptIsNegotiatedWithQValuesAnd406) {
  const json scene = small_scene(16, 16);
  json no_format = scene;
  no_format["image"].erase("format");
  auto exr = post("/v1/render", no_format.dump(), {{"Accept", "image/png;q=0, image/x-exr"}});
  ASSERT_TRUE(exr);
  EXPECT_EQ(exr->status, 200);
  EXPECT_EQ(exr->get_header_value("Content-Type"), "image/x-exr");
  EXPECT_EQ(exr->get_header_value("Vary"), "Accept");
  auto png = post("/v1/render", no_format.dump(), {{"Accept", "image/*"}});
  ASSERT_TRUE(png);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  auto none = post("/v1/render", no_format.dump(), {{"Accept", "application/json, image/png;q=0"}});
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 406);
  EXPECT_EQ(none->get_header_value("Vary"), "Accept");
  const json problem = json::parse(none->body);
  EXPECT_EQ(problem["code"], "not_acceptable");
  EXPECT_EQ(problem["available"], json({"image/png", "image/x-exr"}));
  // The body names png but Accept excludes it: 406 as well; a bad scene is still 400 first.
  auto refused = post("/v1/render", scene.dump(), {{"Accept", "image/x-exr"}});
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 406);
  json bad = scene;
  bad["image"]["width"] = 0;
  auto invalid = post("/v1/render", bad.dump(), {{"Accept", "image/x-exr"}});
  ASSERT_TRUE(invalid);
  EXPECT_EQ(invalid->status, 400);
}

TEST_F(ServerTest, GetRenderSceneParameterErrors) {
  auto missing = get("/v1/render");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 400);
  EXPECT_EQ(json::parse(missing->body)["code"], "missing_parameter");
  auto not_base64 = get("/v1/render?scene=e30%2B");  // "e30+": '+' is base64, not base64url
  ASSERT_TRUE(not_base64);
  EXPECT_EQ(not_base64->status, 400);
  EXPECT_EQ(json::parse(not_base64->body)["path"], "scene");
  auto not_json = get("/v1/render?scene=" + base64url_encode("{\"solids\": ["));
  ASSERT_TRUE(not_json);
  EXPECT_EQ(not_json->status, 400);
  EXPECT_EQ(json::parse(not_json->body)["code"], "invalid_json");
  auto too_long = get("/v1/render?scene=" + std::string(kMaxSceneParameter + 1, 'A'));
  ASSERT_TRUE(too_long);
  EXPECT_EQ(too_long->status, 414);
  EXPECT_EQ(json::parse(too_long->body)["path"], "scene");
  auto way_too_long = get("/v1/render?scene=" + std::string(9000, 'A'));
  ASSERT_TRUE(way_too_long);
  EXPECT_EQ(way_too_long->status, 414);
  EXPECT_EQ(way_too_long->get_header_value("Content-Type"), "application/problem+json");
}

TEST_F(ServerTest, WrongMethodsAre405WithAllow) {
  auto put = client()->Put("/v1/render", "{}", "application/json");
  ASSERT_TRUE(put);
  EXPECT_EQ(put->status, 405);
  EXPECT_EQ(put->get_header_value("Allow"), "GET, HEAD, POST, OPTIONS");
  auto del = client()->Delete("/v1/presets");
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 405);
  EXPECT_EQ(del->get_header_value("Allow"), "GET, HEAD, OPTIONS");
  auto post_presets = post("/v1/presets", "{}");
  ASSERT_TRUE(post_presets);
  EXPECT_EQ(post_presets->status, 405);
  auto options = client()->Options("/v1/intersect");
  ASSERT_TRUE(options);
  EXPECT_EQ(options->get_header_value("Allow"), "POST, OPTIONS");
  EXPECT_EQ(get("/v1/presets")->status, 200);  // the connection handling survived
}

TEST_F(ServerTest, OpenApiDocumentDescribesEveryRoute) {
  auto r = get("/v1/openapi.json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const json doc = json::parse(r->body);
  EXPECT_EQ(doc["openapi"], "3.1.0");
  EXPECT_EQ(doc, openapi_document());
  for (const Route& route : routes()) {
    std::string path = route.path;
    if (path.find('(') != std::string::npos) path = "/viewer/{file}";
    std::string method = route.method;
    for (char& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    EXPECT_TRUE(doc["paths"].contains(path) && doc["paths"][path].contains(method)) << route.method << " " << path;
  }
  const json& scene = doc["components"]["schemas"]["Scene"];
  EXPECT_EQ(scene["properties"]["solids"]["maxItems"], 64);
  EXPECT_EQ(doc["components"]["schemas"]["Image"]["properties"]["samples"]["enum"], json({1, 4, 9, 16}));
}

}  // namespace
}  // namespace tpps::server::test
