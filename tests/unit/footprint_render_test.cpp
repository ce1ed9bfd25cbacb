// The screen footprint on the GPU: a render that shades only its footprint (and clears the
// rest) is bit for bit the render that shades every pixel, in every output channel.
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "renderer/plan/render_plan.h"
#include "renderer/scene/scene_json.h"
#include "tests/unit/test_device.h"

namespace tpps {
namespace {

using nlohmann::json;

json example(const std::string& name) {
  std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/" + name + ".json");
  return json::parse(in);
}

// Float channels compared as bits; the first difference named.
void expect_same(const std::vector<float>& a, const std::vector<float>& b, const char* channel, int width, int stride) {
  ASSERT_EQ(a.size(), b.size()) << channel;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(float)) != 0) {
      const std::size_t pixel = i / stride;
      FAIL() << channel << " differs at pixel (" << pixel % width << ", " << pixel / width << ") component "
             << i % stride << ": " << a[i] << " with the footprint, " << b[i] << " without";
    }
}

void expect_footprint_invisible(json request, const std::string& method, double max_fraction) {
  request["method"] = method;
  request["image"]["width"] = 160;
  request["image"]["height"] = 120;
  const RenderPlan with = plan_render(resolve_scene(parse_scene(request)), kOutAll);
  ASSERT_TRUE(with.footprint.has_value()) << method;
  ASSERT_GE(with.footprint->polygon.size(), 3u) << method;
  EXPECT_LT(with.footprint->area(), max_fraction * 160 * 120) << method << ": the footprint is not in use";
  RenderPlan without = with;
  without.footprint.reset();
  const DrawResult a = testing::device().draw(with), b = testing::device().draw(without);
  EXPECT_LT(a.stats.shaded_pixels, b.stats.shaded_pixels);
  SCOPED_TRACE(method);
  expect_same(a.frame.color, b.frame.color, "colour", 160, 4);
  expect_same(a.frame.depth, b.frame.depth, "depth", 160, 4);
  expect_same(a.frame.normal, b.frame.normal, "normal+iterations", 160, 4);
  expect_same(a.frame.entry, b.frame.entry, "entry", 160, 4);
  expect_same(a.frame.exit, b.frame.exit, "exit", 160, 4);
  expect_same(a.frame.more, b.frame.more, "intervals", 160, 8);
}

TEST(FootprintRender, TetrahedronEveryRayMethod) {
  for (const char* method : {"planes", "newton", "march"})
    expect_footprint_invisible(example("tetrahedron"), method, method == std::string("planes") ? 0.2 : 0.6);
}

TEST(FootprintRender, MultiSolidAntialiased) {
  json request = example("multi-solid");
  request["image"]["samples"] = 4;
  expect_footprint_invisible(request, "auto", 0.9);
  expect_footprint_invisible(request, "march", 0.9);
}

TEST(FootprintRender, CurvedSolidCutByTheImageEdge) {
  json request = example("cylinder-sector");
  request["camera"] = {{"eye", {9, 7, 5}}, {"target", {2.5, 0.5, 2.5}}, {"fov_y_deg", 30}};  // the solid at the left edge
  expect_footprint_invisible(request, "newton", 0.95);
}

TEST(FootprintRender, OrthographicPrismOffCentre) {
  json request = example("prism");
  request["camera"] = {{"projection", "orthographic"}, {"height", 6.0}, {"orbit", {{"theta", 2.0}, {"phi", 0.6}}}};
  expect_footprint_invisible(request, "planes", 0.6);
}

TEST(FootprintRender, NothingOnScreenIsTheClearedImage) {
  json request = example("tetrahedron");
  request["camera"] = {{"eye", {-20, -10, 2}}, {"target", {-20, 30, 2}}};  // in front, off to the side
  request["method"] = "planes";
  request["image"]["width"] = 64;
  request["image"]["height"] = 48;
  const RenderPlan with = plan_render(resolve_scene(parse_scene(request)), kOutAll);
  ASSERT_TRUE(with.footprint.has_value());
  EXPECT_TRUE(with.footprint->polygon.empty());
  EXPECT_TRUE(with.footprint->rect.empty());
  RenderPlan without = with;
  without.footprint.reset();
  const DrawResult a = testing::device().draw(with), b = testing::device().draw(without);
  EXPECT_EQ(a.stats.shaded_pixels, 0);
  expect_same(a.frame.color, b.frame.color, "colour", 64, 4);
  expect_same(a.frame.depth, b.frame.depth, "depth", 64, 4);
  expect_same(a.frame.normal, b.frame.normal, "normal+iterations", 64, 4);
  expect_same(a.frame.more, b.frame.more, "intervals", 64, 8);
}

}  // namespace
}  // namespace tpps
