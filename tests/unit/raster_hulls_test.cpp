// Faceted solids drawn as hulls beside curved ones (auto's raster-newton scenes): the
// convex polygon of a hull's corners on screen covers every pixel of it, however small its
// facets, and draws little more than those pixels. That the whole scene matches the reference
// pixel for pixel: RasterNewton.AutoDrawsFacetedSolidsAsHullsBesideCurvedOnes
// (raster_newton_test.cpp).
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/unit/example_scene.h"
#include "tests/unit/test_device.h"

#include "renderer/accuracy/curved_accuracy.h"
#include "renderer/plan/render_plan.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

using testing::device;
using testing::example_scene;

TEST(RasterNewton, AHullIsTheOutlineOfItsCornersOnScreen) {
  // A hull is drawn as the convex polygon of its corners' images, so no facet of it can go
  // missing. A frustum whose top is a tiny square (half side 7e-4 to 1e-3 of 1, about a pixel
  // or two on screen), seen from above: its top facet was dropped as too small by the earlier
  // draw of the hull's facet triangles (its area under 1e-6 of the hull's size squared), and
  // its neighbours' edges grew by a pixel at most: 4 holes at half side 1e-3 and 512x512, and
  // 2 to 16 in each image when only the outline's edges grew. Every pixel must match the
  // reference.
  for (double top : {7e-4, 1e-3})
    for (int size : {256, 512}) {
      SCOPED_TRACE("top half side " + std::to_string(top) + ", " + std::to_string(size) + " px");
      const nlohmann::json sj = {
          {"solids",
           {{{"points", {{"O", {4, 0, 0}}, {"X", {6, 0, 0}}, {"Y", {4, 2, 0}}, {"Z", {4, 0, 1}}}},
             {"weights", {{"X", "v*cos(u*pi/2)"}, {"Y", "v*sin(u*pi/2)"}, {"Z", "w"}}}},
            {{"preset", "hexahedron"},
             {"points",
              {{"A", {-1, -1, 0}}, {"B", {1, -1, 0}}, {"C", {1, 1, 0}}, {"D", {-1, 1, 0}}, {"E", {-top, -top, 1}},
               {"F", {top, -top, 1}}, {"G", {top, top, 1}}, {"H", {-top, top, 1}}}}}}},
          {"camera", {{"eye", {0.013, 0.00858, 1.3}}, {"target", {0, 0, 0.5}}}},
          {"image", {{"width", size}, {"height", size}}},
          {"method", "auto"}};
      const Scene scene = parse_scene(sj);
      const ResolvedScene resolved = resolve_scene(scene);
      ASSERT_EQ(resolved.method, Method::RasterNewton);
      ASSERT_EQ(resolved.solid_methods[1], Method::Planes);  // drawn as its hull
      const CurvedAccuracy r = run_curved_accuracy(device(), scene, Method::Auto);
      EXPECT_GT(r.hits_reference, r.pixels / 4);
      EXPECT_EQ(r.holes, 0);
      EXPECT_EQ(r.spurious, 0);
      EXPECT_EQ(r.depth_off, 0);
    }
}

TEST(RasterNewton, AHullDrawsLittleMoreThanItsPixels) {
  // The polygon of a hull's corners on screen covers each of its pixels once, plus the strips
  // that grow its outline and the blocks the driver shades along it: 1.2 fragment invocations
  // per pixel seen here on llvmpipe, where the hull's facet triangles, each edge grown by a
  // pixel, drew 1.64. (Other drivers count their own blocks: the ratio is checked on llvmpipe.)
  nlohmann::json sj = example_scene("curved-and-faceted");
  sj["image"]["width"] = 1280;  // at 320x240 those blocks alone make 1.9 per pixel
  sj["image"]["height"] = 960;
  RenderPlan plan = plan_render(resolve_scene(parse_scene(sj)), kOutDepth);
  ASSERT_EQ(plan.more_programs.size(), 1u);
  for (std::vector<VertexRange>& draws : plan.solid_draws) draws.clear();  // the hulls alone
  const DrawResult drawn = device().draw(plan);
  if (drawn.stats.fragment_invocations < 0) GTEST_SKIP() << "the driver counts no fragment invocations";
  long long seen = 0;
  for (std::size_t i = 3; i < drawn.frame.depth.size(); i += 4) seen += drawn.frame.depth[i] >= 0;
  std::printf("hulls: %lld fragment invocations for %lld pixels\n", drawn.stats.fragment_invocations, seen);
  EXPECT_GT(seen, 50000);
  if (device().renderer().find("llvmpipe") != std::string::npos)
    EXPECT_LT(double(drawn.stats.fragment_invocations), 1.5 * double(seen));
}

}  // namespace
}  // namespace tpps
