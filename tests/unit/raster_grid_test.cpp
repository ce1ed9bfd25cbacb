// raster-newton's grid when a request names none (renderer/plan/raster_growth.h,
// raster_newton_grid): the coarsest of 8, 12, 16 whose chord error projects to at most 4 px,
// so a large image of a strongly bent solid gets a finer grid and a small one keeps N = 8; a
// request's own N wins; the plan draws the grid picked.
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "renderer/plan/raster_growth.h"
#include "renderer/plan/render_plan.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

ResolvedScene resolved(const std::string& name, int w, int h, int n = 0) {
  std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/" + name + ".json");
  nlohmann::json s = nlohmann::json::parse(in);
  s["image"]["width"] = w;
  s["image"]["height"] = h;
  s["method"] = "raster-newton";
  if (n > 0) s["method_options"] = {{"tessellation", n}};
  return resolve_scene(parse_scene(s));
}

TEST(RasterGrid, FinerWhereTheBandIsWide) {
  // The band is the chord error projected, K h²/8: a quarter at twice the N.
  const ResolvedScene sphere = resolved("sphere-sector", 1920, 1080);
  EXPECT_NEAR(raster_band_pixels(sphere, 8) / raster_band_pixels(sphere, 16), 4.0, 1e-4);
  EXPECT_GT(raster_band_pixels(sphere, 12), kRasterBandPixels);  // 5.0 px
  EXPECT_EQ(raster_newton_grid(sphere, 0), 16);
  EXPECT_LE(raster_band_pixels(sphere, 16), kRasterBandPixels);  // 2.8 px
  EXPECT_EQ(raster_newton_grid(resolved("cylinder-sector", 1920, 1080), 0), 12);
  EXPECT_EQ(raster_newton_grid(resolved("sphere-sector", 640, 480), 0), 12);
  for (const char* name : {"cylinder-sector", "twisted-prism", "annulus-sector"})
    EXPECT_EQ(raster_newton_grid(resolved(name, 640, 480), 0), 8) << name;
  for (const char* name : {"cylinder-sector", "sphere-sector", "twisted-prism", "annulus-sector"})
    EXPECT_EQ(raster_newton_grid(resolved(name, 320, 240), 0), 8) << name;
  EXPECT_EQ(raster_newton_grid(resolved("sphere-sector", 1920, 1080, 8), 8), 8);  // asked
}

TEST(RasterGrid, ACappedBandKeepsTheCoarsestGrid) {
  // sqrt(v) bends without bound at v = 0: the chord bound is infinite, the growth at its cap
  // (the whole screen), and no finer grid narrows it; it would only cost 4x the quads.
  std::ifstream in(std::string(TPPS_SOURCE_DIR) + "/examples/cylinder-sector.json");
  nlohmann::json s = nlohmann::json::parse(in);
  s["solids"][0]["weights"] = {{"X", "sqrt(v)*cos(u*pi/2)"}, {"Y", "sqrt(v)*sin(u*pi/2)"}, {"Z", "w"}};
  s["image"]["width"] = 1920;
  s["image"]["height"] = 1080;
  s["method"] = "raster-newton";
  const ResolvedScene r = resolve_scene(parse_scene(s));
  EXPECT_FALSE(std::isfinite(raster_band_pixels(r, 16)));
  EXPECT_EQ(raster_newton_grid(r, 0), 8);
}

TEST(RasterGrid, ThePlanDrawsTheGridItPicks) {
  // The sphere sector draws 4 faces (v = 0 and w = 0 collapse): 42 vertices per quad.
  for (const auto& [w, h, n] : {std::tuple{1920, 1080, 16}, std::tuple{640, 480, 12}, std::tuple{320, 240, 8}}) {
    const RenderPlan plan = plan_render(resolved("sphere-sector", w, h), kOutColor8);
    ASSERT_EQ(plan.solid_draws.size(), 1u);
    long long vertices = 0;
    for (const VertexRange& r : plan.solid_draws[0]) vertices += r.count;
    EXPECT_EQ(vertices, 4LL * 42 * n * n) << w << "x" << h;
  }
  const RenderPlan asked = plan_render(resolved("sphere-sector", 1920, 1080, 8), kOutColor8);
  long long vertices = 0;
  for (const VertexRange& r : asked.solid_draws[0]) vertices += r.count;
  EXPECT_EQ(vertices, 4LL * 42 * 8 * 8);
}

}  // namespace
}  // namespace tpps
