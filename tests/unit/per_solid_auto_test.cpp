// auto chooses per solid (issue 13): planes for a certified convex faceted solid, and for a
// curved one raster-newton (the faceted one then drawn as its hull in the same rasterized
// program) or, where that does not fit, newton in one ray program that dispatches on the
// solid; answers list what traced each one.
#include <gtest/gtest.h>

#include "tests/unit/test_device.h"

#include "renderer/api/render_api.h"
#include "renderer/plan/render_plan.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

using nlohmann::json;
using testing::device;

json tetrahedron(double dx) {
  return {{"preset", "tetrahedron"},
          {"points", {{"A", {2.5 + dx, 0, 0}}, {"B", {4 + dx, 0, 0}}, {"C", {2.5 + dx, 1.5, 0}}, {"D", {2.5 + dx, 0, 1.5}}}}};
}

json cylinder_sector() {
  return {{"points", {{"O", {0, 0, 0}}, {"X", {2, 0, 0}}, {"Y", {0, 2, 0}}, {"Z", {0, 0, 3}}}},
          {"weights", {{"X", "v*cos(u*pi/2)"}, {"Y", "v*sin(u*pi/2)"}, {"Z", "w"}}}};
}

json scene(const std::string& method, double dx = 0.0, int samples = 1) {
  return {{"solids", {tetrahedron(dx), cylinder_sector()}},
          {"camera", {{"orbit", {{"theta", 0.9}, {"phi", 1.0}, {"radius", 12}}}}},
          {"image", {{"width", 96}, {"height", 72}, {"samples", samples}}},
          {"method", method}};
}

Frame depth_of(const json& request) {
  return render_frame(device(), resolve_scene(parse_scene(request)), kOutDepth).frame;
}

// Pixels whose nearest solid differs, or whose depth differs by more than `relative`.
int differing(const Frame& a, const Frame& b, double relative) {
  int n = 0;
  for (std::size_t i = 0; i < a.depth.size(); i += 4) {
    const bool ha = a.depth[i + 3] >= 0, hb = b.depth[i + 3] >= 0;
    if (ha != hb || a.depth[i + 3] != b.depth[i + 3]) ++n;
    else if (ha && std::abs(a.depth[i] - b.depth[i]) > relative * std::abs(b.depth[i])) ++n;
  }
  return n;
}

TEST(PerSolidAuto, PlanesForTheFacetedSolidNewtonForTheCurvedOne) {
  const ResolvedScene r = resolve_scene(parse_scene(scene("auto", 0.0, 4)));  // 4 samples: no raster-newton
  EXPECT_EQ(r.method, Method::Newton);
  ASSERT_EQ(r.solid_methods.size(), 2u);
  EXPECT_EQ(r.solid_methods[0], Method::Planes);
  EXPECT_EQ(r.solid_methods[1], Method::Newton);
  const RenderPlan plan = plan_render(r, kOutColor8);
  EXPECT_NE(plan.fragment_source.find("planes_intersect"), std::string::npos);
  EXPECT_NE(plan.fragment_source.find("newton_intersect"), std::string::npos);
  EXPECT_NE(plan.fragment_source.find("const int SOLID_METHOD[NUM_SOLIDS]"), std::string::npos);
  EXPECT_NE(plan.fragment_source.find("#define SOLID_GROUPS"), std::string::npos);
  // One method named: one method everywhere, no dispatch.
  const ResolvedScene n = resolve_scene(parse_scene(scene("newton")));
  EXPECT_EQ(n.solid_methods, (std::vector<Method>{Method::Newton, Method::Newton}));
  EXPECT_EQ(plan_render(n, kOutColor8).fragment_source.find("SOLID_METHOD"), std::string::npos);
}

TEST(PerSolidAuto, RasterNewtonForTheCurvedOneAndTheFacetedOneAsItsHull) {
  const ResolvedScene r = resolve_scene(parse_scene(scene("auto")));
  EXPECT_EQ(r.method, Method::RasterNewton);
  EXPECT_EQ(r.solid_methods, (std::vector<Method>{Method::Planes, Method::RasterNewton}));
  // Two programs: the cylinder's (polished, no hull code) and the tetrahedron's (its hull,
  // clipped by planes, no polish compiled in), each of one solid.
  const RenderPlan plan = plan_render(r, kOutColor8);
  ASSERT_EQ(plan.more_programs.size(), 1u);
  EXPECT_EQ(plan.solid_program, (std::vector<int>{1, 0}));
  EXPECT_EQ(plan.solid_local, (std::vector<int>{0, 0}));
  EXPECT_EQ(plan.fragment_source.find("#define RASTER_HULLS"), std::string::npos);
  EXPECT_NE(plan.fragment_source.find("const int NUM_SOLIDS = 1;"), std::string::npos);
  const RenderPlan& hulls = plan.more_programs[0];
  EXPECT_NE(hulls.fragment_source.find("planes_intersect"), std::string::npos);
  EXPECT_NE(hulls.fragment_source.find("#define RASTER_HULLS"), std::string::npos);
  EXPECT_NE(hulls.vertex_source.find("hull_vertex"), std::string::npos);
  ASSERT_EQ(hulls.solid_draws[0].size(), 1u);  // the polygon of the corners' images, grown:
  EXPECT_EQ(hulls.solid_draws[0][0].first, 0);
  EXPECT_EQ(hulls.solid_draws[0][0].count, 6 * 3 + 8 * 6);  // a fan of 6 triangles, 8 edges' rectangles
  EXPECT_EQ(hulls.frame_origin, plan.frame_origin);  // one frame: the pixel rays rounded alike
  EXPECT_EQ(hulls.frame_scale, plan.frame_scale);
  // raster-newton asked for: every solid polished, no hull, no planes.
  json asked_request = scene("raster-newton");
  asked_request["method_options"] = {{"tessellation", 8}};  // the grid the ranges below are counted in
  const RenderPlan asked = plan_render(resolve_scene(parse_scene(asked_request)), kOutColor8);
  EXPECT_EQ(asked.fragment_source.find("#define RASTER_HULLS"), std::string::npos);
  // Both as face grids: whole faces of 42 N² vertices each (the collapsed ones skipped), no hull.
  const int per_face = 42 * 8 * 8;
  for (const std::vector<VertexRange>& draws : asked.solid_draws) {
    ASSERT_FALSE(draws.empty());
    for (const VertexRange& r : draws) {
      EXPECT_EQ(r.first % per_face, 0);
      EXPECT_EQ(r.count % per_face, 0);
    }
  }
}

TEST(PerSolidAuto, BothProgramsOfARasterizedSceneCountAsAdded) {
  // The context is renewed after so many programs (render_device.cpp): a scene drawn by two
  // programs adds two. A weight no other test uses makes both programs new here.
  json request = scene("auto");
  request["solids"][1]["weights"]["Z"] = "w*1.000123";
  request["solids"][0] = {{"points", {{"O", {2.5, 0, 0}}, {"X", {4, 0, 0}}, {"Y", {2.5, 1.5, 0}}, {"Z", {2.5, 0, 1.5}}}},
                          {"weights", {{"O", "1-u-v-w*1.000123"}, {"X", "u"}, {"Y", "v"}, {"Z", "w*1.000123"}}}};  // a box
  const RenderPlan plan = plan_render(resolve_scene(parse_scene(request)), kOutColor8);
  ASSERT_EQ(plan.more_programs.size(), 1u);
  const DrawResult first = device().draw(plan);
  EXPECT_FALSE(first.stats.cache_hit);
  EXPECT_EQ(first.stats.programs_added, 2);
  const DrawResult again = device().draw(plan);
  EXPECT_TRUE(again.stats.cache_hit);
  EXPECT_EQ(again.stats.programs_added, 0);
}

TEST(PerSolidAuto, TheMixedProgramDrawsWhatNewtonDraws) {
  const Frame mixed = depth_of(scene("auto"));
  const Frame newton = depth_of(scene("newton"));
  int hits = 0;
  for (std::size_t i = 3; i < mixed.depth.size(); i += 4) hits += mixed.depth[i] >= 0;
  EXPECT_GT(hits, 300);  // of 96 x 72: both solids are in view
  // Same solid at every pixel, the same depth to float32 rounding of two methods; a pixel or
  // two may sit on a silhouette where the methods' float rounding differs.
  EXPECT_LE(differing(mixed, newton, 1e-4), 2);
  // The comparison can fail: the tetrahedron moved by 2 % of its size changes many pixels.
  EXPECT_GT(differing(depth_of(scene("auto", 0.03)), newton, 1e-4), 20);
  // 4 samples per pixel: the ray program of planes and newton (no raster-newton), against
  // newton on both.
  EXPECT_EQ(resolve_scene(parse_scene(scene("auto", 0.0, 4))).method, Method::Newton);
  EXPECT_LE(differing(depth_of(scene("auto", 0.0, 4)), depth_of(scene("newton", 0.0, 4)), 1e-4), 2);
}

TEST(PerSolidAuto, AnswersListWhatTracedEachSolid) {
  const RenderOutput out = render_scene(device(), parse_scene(scene("auto")));
  EXPECT_EQ(out.solid_methods, (std::vector<Method>{Method::Planes, Method::RasterNewton}));
  const json stats = stats_json(out);
  EXPECT_EQ(stats["solid_methods"], json({"planes", "raster-newton"}));
  EXPECT_EQ(stats["method"], "raster-newton");
}

}  // namespace
}  // namespace tpps
