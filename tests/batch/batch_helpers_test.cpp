// Unit tests of the pure helpers behind `tpps batch`, `compare` and `golden`.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "cli/batch_manifest.h"
#include "cli/batch_names.h"
#include "cli/batch_progress.h"
#include "cli/image_compare.h"
#include "renderer/core/error.h"

using namespace tpps::cli;

TEST(SanitizeOutputName, StaysInsideTheDirectory) {
  EXPECT_EQ(sanitize_output_name("frame-01"), "frame-01");
  EXPECT_EQ(sanitize_output_name("../../etc/passwd"), "etc_passwd");
  EXPECT_EQ(sanitize_output_name("/abs/x.png"), "abs_x");
  EXPECT_EQ(sanitize_output_name("a\\..\\b.EXR"), "a_b");
  EXPECT_EQ(sanitize_output_name(".hidden"), "_hidden");
  EXPECT_EQ(sanitize_output_name("sp ace:*?"), "sp_ace___");
  EXPECT_EQ(sanitize_output_name(".."), "");
  EXPECT_EQ(sanitize_output_name(""), "");
  EXPECT_EQ(sanitize_output_name(std::string(500, 'x')).size(), 160u);
}

TEST(Shard, ParsesAndSelects) {
  Shard s = parse_shard("1/3");
  EXPECT_TRUE(s.selects(1));
  EXPECT_TRUE(s.selects(4));
  EXPECT_FALSE(s.selects(3));
  EXPECT_EQ(s.suffix(), ".shard-1-of-3");
  EXPECT_EQ(parse_shard("0/1").suffix(), "");
  for (const char* bad : {"3/3", "1", "a/2", "1/0", "-1/2", "1/2/3", ""})
    EXPECT_THROW(parse_shard(bad), tpps::UserError) << bad;
}

TEST(FrameName, PadsToTheFrameCount) {
  EXPECT_EQ(frame_name("spin", 7, 120), "spin-0007");
  EXPECT_EQ(frame_name("spin", 7, 100001), "spin-000007");
}

TEST(Manifest, TrustsOnlyMatchingFiles) {
  Manifest m;
  const std::string bytes = "PNG bytes";
  m.set("a.png", {"h1", bytes.size(), content_hash(bytes)});
  EXPECT_TRUE(m.complete("a.png", "h1", bytes));
  EXPECT_FALSE(m.complete("a.png", "h2", bytes));            // other request
  EXPECT_FALSE(m.complete("a.png", "h1", "PNG byt"));         // truncated
  EXPECT_FALSE(m.complete("a.png", "h1", "PNG bytez"));       // same size, other content
  EXPECT_FALSE(m.complete("b.png", "h1", bytes));
  Manifest round;
  round.merge_json(m.to_json());
  EXPECT_TRUE(round.complete("a.png", "h1", bytes));
  round.merge_json(nlohmann::json::parse(R"({"entries": {"x": 1, "y": {"bytes": -1}}})"));
  EXPECT_EQ(round.size(), 1u);
}

TEST(RequestHash, IgnoresKeyOrderButNotValues) {
  auto a = nlohmann::json::parse(R"({"image": {"width": 4, "height": 3}})");
  auto b = nlohmann::json::parse(R"({"image": {"height": 3, "width": 4}})");
  auto c = nlohmann::json::parse(R"({"image": {"height": 3, "width": 5}})");
  EXPECT_EQ(request_hash(a, "png"), request_hash(b, "png"));
  EXPECT_NE(request_hash(a, "png"), request_hash(c, "png"));
  EXPECT_NE(request_hash(a, "png"), request_hash(a, "exr"));
}

TEST(Progress, FormatsBarAndLine) {
  ProgressState s{30, 120, 1, 0, 29, 2.0};
  EXPECT_EQ(format_bar(s, 10), "[##........] 30/120  25%  14.5 frames/s  ETA 0:06  1 failed");
  EXPECT_EQ(format_line(s), "batch: 30/120 done, 1 failed, 0 skipped, 14.5 frames/s, ETA 0:06");
  EXPECT_EQ(format_duration(3725), "1:02:05");
}

namespace {
Image image(std::vector<std::string> channels, std::vector<float> px, int w = 2, int h = 1) {
  return Image{w, h, std::move(channels), std::move(px)};
}
constexpr float kInf = std::numeric_limits<float>::infinity();
}  // namespace

TEST(CompareImages, IdenticalIncludingInfinity) {
  Image a = image({"R", "Z"}, {0.5f, kInf, 0.25f, 3.0f});
  CompareResult r = compare_images(a, a, {});
  EXPECT_TRUE(r.pass);
  EXPECT_EQ(r.max_error, 0.0);
  EXPECT_TRUE(std::isinf(r.psnr));
}

TEST(CompareImages, InfinityAgainstFiniteFails) {
  Image a = image({"R", "Z"}, {0.5f, kInf, 0.25f, 3.0f});
  Image b = image({"R", "Z"}, {0.5f, 7.0f, 0.25f, 3.0f});
  Thresholds loose{1.0, 100.0, 1e9};
  CompareResult r = compare_images(a, b, loose);
  EXPECT_FALSE(r.pass);
  EXPECT_TRUE(r.hardfail);
  EXPECT_EQ(r.channels[1].nonfinite_mismatches, 1u);
  EXPECT_EQ(r.max_channel, "Z");
  EXPECT_EQ(r.mean_error, 0.0);  // the finite values agree
}

TEST(CompareImages, ThresholdsAsIdiff) {
  Image a = image({"R"}, {0.0f, 0.0f, 0.0f, 0.0f}, 4, 1);
  Image b = image({"R"}, {0.0f, 0.01f, 0.0f, 0.3f}, 4, 1);
  EXPECT_FALSE(compare_images(a, b, {}).pass);
  CompareResult r = compare_images(a, b, {0.02, 25.0, 1.0});
  EXPECT_EQ(r.failing_pixels, 1u);
  EXPECT_TRUE(r.pass);  // 25 % may fail
  EXPECT_FALSE(compare_images(a, b, {0.02, 25.0, 0.2}).pass);  // hardfail
  EXPECT_FALSE(compare_images(a, b, {0.02, 20.0, 1.0}).pass);
  EXPECT_NEAR(r.mean_error, 0.31 / 4, 1e-7);
}

TEST(CompareImages, MismatchesAreBadInput) {
  Image a = image({"R"}, {0, 0}), b = image({"R"}, {0, 0, 0, 0}, 2, 2), c = image({"G"}, {0, 0});
  EXPECT_THROW(compare_images(a, b, {}), tpps::UserError);
  EXPECT_THROW(compare_images(a, c, {}), tpps::UserError);
}

TEST(GoldenThresholds, FromTheSceneOrDefaults) {
  auto scene = nlohmann::json::parse(R"({"solids": [], "golden": {"fail": 0.1}})");
  Thresholds t = take_golden_thresholds(scene);
  EXPECT_EQ(t.fail, 0.1);
  EXPECT_EQ(t.failpercent, golden_default_thresholds().failpercent);
  EXPECT_FALSE(scene.contains("golden"));
  auto bad = nlohmann::json::parse(R"({"golden": {"fial": 0.1}})");
  try {
    take_golden_thresholds(bad);
    FAIL();
  } catch (const tpps::UserError& e) {
    EXPECT_EQ(e.path(), "golden.fial");
  }
}
