// The frame a client receives: EXR channel subsets and compressions over HTTP, their errors,
// and the render thread handing frames to the HTTP workers for encoding.
#include <atomic>
#include <chrono>
#include <thread>

#include "server_fixture.h"

namespace tpps::server::test {

TEST_F(ServerTest, ExrChannelSubsetHoldsExactlyThoseChannels) {
  json scene = small_scene(40, 30);
  scene["image"]["format"] = "exr";
  scene["image"]["channels"] = {"Z", "A", "u"};
  scene["image"]["exr_compression"] = "piz";
  auto r = post("/v1/render", scene.dump());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  Decoded d = decode(r->body, "x.exr");
  std::sort(d.channel_names.begin(), d.channel_names.end());
  EXPECT_EQ(d.channel_names, (std::vector<std::string>{"A", "Z", "u"}));
  for (const char* h : {"X-Plan-Ms", "X-Total-Ms", "X-Encode-Ms"}) EXPECT_TRUE(r->has_header(h)) << h;
}

TEST_F(ServerTest, BadImageOutputFieldsAre400WithThePath) {
  struct Case {
    json image;
    std::string path, part;
  };
  const std::vector<Case> cases = {
      {{{"format", "exr"}, {"channels", {"R", "X"}}}, "image.channels[1]", "unknown channel"},
      {{{"format", "exr"}, {"channels", {"Z", "Z"}}}, "image.channels[1]", "listed twice"},
      {{{"format", "exr"}, {"channels", json::array()}}, "image.channels", "at least one"},
      {{{"format", "png"}, {"channels", {"Z"}}}, "image.channels", "exr"},
      {{{"png_compression", "tiny"}}, "image.png_compression", "expected one of"},
      {{{"format", "exr"}, {"exr_compression", "lz4"}}, "image.exr_compression", "expected one of"},
  };
  for (const Case& c : cases) {
    json scene = small_scene(16, 16);
    for (const auto& [k, v] : c.image.items()) scene["image"][k] = v;
    auto r = post("/v1/render", scene.dump());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << c.image.dump();
    EXPECT_EQ(error_of(r)["code"], "invalid_scene");
    EXPECT_EQ(error_of(r)["path"], c.path) << r->body;
    EXPECT_NE(error_of(r)["message"].get<std::string>().find(c.part), std::string::npos) << r->body;
  }
}

TEST_F(ServerTest, TheRenderThreadDrawsTheNextJobWhileAFrameIsEncoded) {
  // A large EXR spends most of its time in encoding, on its HTTP worker; a small PNG posted
  // once the EXR's draw is running is drawn next and answered before the EXR is encoded.
  json big = small_scene(1024, 1024);
  big["image"]["format"] = "exr";
  big["image"]["exr_compression"] = "zip";
  std::atomic<int> big_status{0}, order{0}, big_done_at{0}, small_done_at{0};
  std::thread t([&] {
    auto r = post("/v1/render", big.dump());
    big_status = r ? r->status : -1;
    big_done_at = ++order;
  });
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (server_->service().metrics.renders_in_flight == 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  auto small = post("/v1/render", small_scene(16, 16).dump());
  small_done_at = ++order;
  t.join();
  ASSERT_TRUE(small);
  EXPECT_EQ(small->status, 200);
  EXPECT_EQ(big_status.load(), 200);
  EXPECT_LT(small_done_at.load(), big_done_at.load()) << "the small render waited for the big one's encode";
  const std::string metrics = get("/metrics")->body;
  EXPECT_NE(metrics.find("tpps_render_busy_seconds_total "), std::string::npos);
  EXPECT_EQ(metrics.find("tpps_render_busy_seconds_total 0\n"), std::string::npos) << "busy time counted";
}

TEST_F(ServerTest, DeadlineStillGives504WithEncodingOffTheRenderThread) {
  json exr = small_scene(1024, 1024);
  exr["image"]["format"] = "exr";
  auto r = post("/v1/render", exr.dump(), {{"X-Deadline-Ms", "1"}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 504) << r->body.substr(0, 200);
  EXPECT_EQ(error_of(r)["code"], "deadline_exceeded");
  const std::string metrics = get("/metrics")->body;
  EXPECT_EQ(metrics.find("tpps_render_stage_seconds_count{stage=\"encode\""), std::string::npos)
      << "a frame past its deadline is not encoded";
}

}  // namespace tpps::server::test
