// GL failure injection and recovery: a draw that fails in the GL layer answers a clean 503
// JSON, the render thread rebuilds its context while /healthz answers 503, and later
// requests are served as before (same bytes).
#include <thread>

#include "renderer/gl/render_device.h"
#include "server_fixture.h"

namespace tpps::server::test {

class FaultTest : public ServerTest {
 protected:
  // Polls /healthz until it answers `status` (at most `timeout`); the last answer.
  httplib::Result wait_health(int status, std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      auto r = get("/healthz");
      if ((r && r->status == status) || std::chrono::steady_clock::now() > until) return r;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  void TearDown() override {
    inject_draw_failures(0);
    ServerTest::TearDown();
  }
};

TEST_F(FaultTest, FailedDrawGives503ThenTheContextIsRebuilt) {
  const std::string body = small_scene(64, 48).dump();
  auto reference = post("/v1/render", body);
  ASSERT_TRUE(reference);
  ASSERT_EQ(reference->status, 200);

  inject_draw_failures(1, std::chrono::milliseconds(1500));
  auto failed = post("/v1/render", body);
  ASSERT_TRUE(failed);
  EXPECT_EQ(failed->status, 503);
  EXPECT_EQ(failed->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_EQ(failed->get_header_value("Retry-After"), "1");
  EXPECT_EQ(error_of(failed)["code"], "gpu_context_lost") << failed->body;

  // The device went unhealthy before the answer was sent; the rebuild waits 1.5 s.
  auto during = get("/healthz");
  ASSERT_TRUE(during);
  EXPECT_EQ(during->status, 503) << during->body;
  json h = json::parse(during->body);
  EXPECT_EQ(h["status"], "recovering");
  EXPECT_EQ(h["error"]["code"], "gpu_context_lost");
  EXPECT_NE(h["error"]["message"].get<std::string>().find("injected"), std::string::npos) << during->body;
  EXPECT_NE(get("/metrics")->body.find("tpps_up 0"), std::string::npos);

  auto after = wait_health(200, std::chrono::seconds(30));
  ASSERT_TRUE(after);
  ASSERT_EQ(after->status, 200) << after->body;
  EXPECT_EQ(json::parse(after->body)["gpu_context_rebuilds"], 1);

  // The new context renders the same image (the program cache started empty).
  auto again = post("/v1/render", body);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 200);
  EXPECT_EQ(again->get_header_value("X-Program-Cache"), "miss");
  EXPECT_EQ(again->body, reference->body);
  auto hit = post("/v1/intersect", R"({"solid":{"preset":"tetrahedron","points":{"A":[0,0,0],"B":[3,5,0],"C":[8,3,0],"D":[4,2,7]}},
                                       "segments":[[[7,5,4],[0,1,2]]],"method":"newton-fd"})");
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->status, 200) << hit->body;
  EXPECT_TRUE(json::parse(hit->body)["results"][0]["hit"].get<bool>());

  const std::string metrics = get("/metrics")->body;
  EXPECT_NE(metrics.find("tpps_up 1"), std::string::npos);
  EXPECT_NE(metrics.find("tpps_gpu_context_rebuilds_total 1"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("tpps_jobs_rejected_total{reason=\"gpu_context_lost\"} 1"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("tpps_http_requests_total{route=\"render\",status=\"503\"} 1"), std::string::npos);
}

TEST_F(FaultTest, RequestsArrivingDuringTheRebuildWaitAndSucceed) {
  inject_draw_failures(1, std::chrono::milliseconds(700));
  auto failed = post("/v1/render", small_scene(32, 32).dump());
  ASSERT_TRUE(failed);
  EXPECT_EQ(failed->status, 503);
  // Sent while the context is being rebuilt: queued, then drawn on the new context.
  auto r = post("/v1/render", small_scene(48, 40).dump());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(decode(r->body, "x.png").width, 48);
  EXPECT_EQ(get("/healthz")->status, 200);
}

TEST_F(FaultTest, SeveralFailuresInARowEachRecover) {
  inject_draw_failures(3);
  for (int i = 0; i < 3; ++i) {
    auto r = post("/v1/render", small_scene(16, 16).dump());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 503) << i;
    EXPECT_EQ(error_of(r)["code"], "gpu_context_lost");
  }
  auto r = post("/v1/render", small_scene(16, 16).dump());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  ASSERT_EQ(wait_health(200, std::chrono::seconds(30))->status, 200);
  EXPECT_NE(get("/metrics")->body.find("tpps_gpu_context_rebuilds_total 3"), std::string::npos);
}

}  // namespace tpps::server::test
