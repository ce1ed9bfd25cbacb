// Every GPU method on known answers: the paper's example, a non-convex solid's intervals,
// applicability errors, auto's choice, several solids, anti-aliased coverage.
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "tests/unit/test_device.h"

#include "renderer/core/error.h"
#include "renderer/api/render_api.h"
#include "renderer/plan/render_plan.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

using nlohmann::json;

using testing::device;

json paper_solid() {
  return json::parse(R"({"preset": "tetrahedron",
      "points": {"A": [0,0,0], "B": [3,5,0], "C": [8,3,0], "D": [4,2,7]}})");
}

// Quarter annulus, radii 1..2, height 1: not convex.
json annulus() {
  return json::parse(R"J({"points": {"O": [0,0,0], "X": [1,0,0], "Y": [0,1,0], "Z": [0,0,1]},
      "weights": {"X": "(1+v)*cos(u*pi/2)", "Y": "(1+v)*sin(u*pi/2)", "Z": "w"}})J");
}

std::vector<SegmentHit> run(const json& solid, const json& segments, const std::string& method) {
  json r = {{"solid", solid}, {"segments", segments}, {"method", method}};
  return intersect_hits(device(), resolve_intersect(parse_intersect_request(r)));
}

class EveryMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMethod, PaperWorkedExample) {
  auto hits = run(paper_solid(), {{{7, 5, 4}, {0, 1, 2}}}, GetParam());
  ASSERT_TRUE(hits[0].hit);
  const double tol = GetParam() == "march" ? 2e-5 : 1e-5;
  EXPECT_NEAR(hits[0].t_in, 9.0 / 22, tol);
  EXPECT_NEAR(hits[0].t_out, 12.0 / 19, tol);
  EXPECT_EQ(face_name(hits[0].face_in), "u=0");
  EXPECT_EQ(face_name(hits[0].face_out), "u=1");
  EXPECT_NEAR(hits[0].uvw_in.y, 0.25, 1e-4);
  EXPECT_NEAR(hits[0].uvw_in.z, 5.0 / 11, 1e-4);
  EXPECT_NEAR(hits[0].uvw_out.y, 4.0 / 9, 1e-4);
  EXPECT_NEAR(hits[0].uvw_out.z, 52.0 / 133, 1e-4);
  auto miss = run(paper_solid(), {{{20, 20, 20}, {21, 20, 25}}}, GetParam());
  EXPECT_FALSE(miss[0].hit);
}

INSTANTIATE_TEST_SUITE_P(Methods, EveryMethod, ::testing::Values("newton-fd", "newton", "planes", "march", "auto"));

TEST(Methods, MarchReportsEveryIntervalOfANonConvexSolid) {
  // x + y = 1.2 at z = 0.5 crosses the annulus twice (analytic ends below).
  auto hits = run(annulus(), {{{-0.5, 1.7, 0.5}, {1.7, -0.5, 0.5}}}, "march");
  ASSERT_TRUE(hits[0].hit);
  ASSERT_EQ(hits[0].intervals.size(), 2u);
  const double r = std::sqrt(1.44 - 0.88);  // roots of t² − 1.2t + 0.22 (r = 1) in x
  const double x1 = (1.2 - r) / 2, x2 = (1.2 + r) / 2;
  auto s = [](double x) { return (x + 0.5) / 2.2; };
  EXPECT_NEAR(hits[0].intervals[0].first, s(0.0), 1e-5);
  EXPECT_NEAR(hits[0].intervals[0].second, s(x1), 1e-5);
  EXPECT_NEAR(hits[0].intervals[1].first, s(x2), 1e-5);
  EXPECT_NEAR(hits[0].intervals[1].second, s(1.2), 1e-5);
}

TEST(Methods, PlanesRefusesCurvedSolids) {
  try {
    run(annulus(), {{{0, 0, 0}, {1, 1, 1}}}, "planes");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(e.kind(), "not_renderable");
    EXPECT_EQ(e.path(), "solid");
    EXPECT_NE(e.message().find("curved"), std::string::npos) << e.what();
  }
}

// What auto resolves to for a scene of `solid`, seen from an orbit of radius 8 (the whole
// solid in front of the eye).
Method auto_method(const Solid& solid) {
  Scene scene;
  scene.solids = {solid};
  scene.camera.radius = 8.0;
  return resolve_scene(scene).method;
}

TEST(Methods, AutoPicksPlanesForFacetedAndRasterNewtonForOneCurvedSolid) {
  EXPECT_EQ(auto_method(parse_solid(paper_solid(), "s", 0)), Method::Planes);
  EXPECT_EQ(auto_method(parse_solid(annulus(), "s", 0)), Method::RasterNewton);
  json hex = json::parse(R"({"preset": "hexahedron", "points": {"A": [0,0,0], "B": [1,0,0], "C": [1,1,0],
      "D": [0,1,0], "E": [0,0,1], "F": [1,0,1], "G": [1,1,1], "H": [0,1,1]}})");
  EXPECT_EQ(auto_method(parse_solid(hex, "s", 0)), Method::Planes);  // a unit cube
  hex["points"]["G"] = {1.3, 1.2, 1.4};  // bilinear faces now
  EXPECT_EQ(auto_method(parse_solid(hex, "s", 0)), Method::RasterNewton);
}

TEST(Methods, AutoKeepsNewtonWhereRasterNewtonDoesNotFit) {
  // raster-newton finds surfaces, not segment ends: a pixel ray that may start or end inside
  // a solid (eye in the bounds, far plane through them), several samples per pixel, a kinked
  // weight or too many triangles keep newton. A faceted solid beside the curved one is drawn
  // as its hull (planes) in the same program, unless it reaches the eye.
  Scene scene;
  scene.solids = {parse_solid(annulus(), "s", 0)};
  scene.camera.radius = 8.0;
  const ResolvedScene fits = resolve_scene(scene);
  ASSERT_EQ(fits.method, Method::RasterNewton);
  EXPECT_EQ(fits.solid_methods, std::vector<Method>{Method::RasterNewton});
  ASSERT_TRUE(fits.facts[0].face_curvature);  // its growth bound, computed once
  Scene near = scene;  // the default orbit (radius 2 max|coordinate| = 2) reaches into the bounds
  near.camera.radius.reset();
  EXPECT_EQ(resolve_scene(near).method, Method::Newton);
  Scene inside = scene;
  inside.camera.has_eye = true;
  inside.camera.eye = 0.5 * (fits.facts[0].bounds.lo + fits.facts[0].bounds.hi);
  inside.camera.target = inside.camera.eye + glm::dvec3(1, 0, 0);
  EXPECT_EQ(resolve_scene(inside).method, Method::Newton);
  Scene short_far = scene;
  short_far.camera.far = 0.5 * glm::length(fits.camera.target - fits.camera.eye);
  EXPECT_EQ(resolve_scene(short_far).method, Method::Newton);
  Scene antialiased = scene;
  antialiased.image.samples = 4;
  EXPECT_EQ(resolve_scene(antialiased).method, Method::Newton);
  Scene two = scene;
  two.solids.push_back(parse_solid(paper_solid(), "s", 1));
  two.camera.radius = 40.0;  // both in front of the eye
  const ResolvedScene mixed = resolve_scene(two);
  EXPECT_EQ(mixed.method, Method::RasterNewton);
  EXPECT_EQ(mixed.solid_methods, (std::vector<Method>{Method::RasterNewton, Method::Planes}));
  EXPECT_FALSE(mixed.facts[1].face_curvature);  // not polished: no growth bound needed
  Scene two_near = two;  // the faceted one around the eye
  two_near.camera.has_eye = true;
  two_near.camera.eye = 0.5 * (mixed.facts[1].bounds.lo + mixed.facts[1].bounds.hi);
  two_near.camera.target = 0.5 * (fits.facts[0].bounds.lo + fits.facts[0].bounds.hi);
  const ResolvedScene near_mixed = resolve_scene(two_near);
  EXPECT_EQ(near_mixed.method, Method::Newton);
  EXPECT_EQ(near_mixed.solid_methods, (std::vector<Method>{Method::Newton, Method::Planes}));
  json kinked = annulus();  // a kink: the growth bound holds only between kinks
  kinked["weights"]["Z"] = "w*(1+0.1*abs(u-0.5))";
  Scene with_kink = scene;
  with_kink.solids = {parse_solid(kinked, "s", 0)};
  EXPECT_EQ(resolve_scene(with_kink).method, Method::Newton);
  Scene fine = scene;  // N = 1024 would draw 88 M triangles
  fine.method_options.tessellation = 1024;
  EXPECT_EQ(resolve_scene(fine).method, Method::Newton);
  Scene asked = scene;  // a method asked for is kept
  asked.method = Method::Newton;
  EXPECT_EQ(resolve_scene(asked).method, Method::Newton);
}

// Two unit cubes along x; an orthographic camera looking down -z sees both.
json two_cubes(const std::string& method, int samples) {
  auto cube = [](double x0, double z0) {
    return json{{"preset", "parallelepiped"},
                {"points", {{"A", {x0, 0, z0}}, {"B", {x0 + 1, 0, z0}}, {"C", {x0, 1, z0}}, {"D", {x0, 0, z0 + 1}}}}};
  };
  return {{"solids", {cube(0, 0), cube(0.5, 1)}},  // the second overlaps the first in x, higher up
          {"camera", {{"eye", {0.77, 0.52, 10}}, {"target", {0.77, 0.52, 0}}, {"projection", "orthographic"}, {"height", 2.0}}},
          {"image", {{"width", 64}, {"height", 64}, {"samples", samples}}},
          {"method", method}};
}

TEST(Methods, NearestSolidWins) {
  for (const char* method : {"newton-fd", "newton", "planes", "march", "tessellate"}) {
    DrawResult r = device().draw(plan_render(resolve_scene(parse_scene(two_cubes(method, 1))), kOutAll));
    // Pixel column at x ≈ 0.75 (both cubes): the upper one (solid 1, top at z = 2) is nearer.
    const int centre = 32 * 64 + 32;
    EXPECT_EQ(static_cast<int>(r.frame.depth[4 * centre + 3]), 1) << method;
    EXPECT_NEAR(r.frame.depth[4 * centre], 8.0, 1e-3) << method;
    // x ≈ 0.1 only the lower cube: solid 0 at depth 9.
    const int left = 32 * 64 + 12;
    EXPECT_EQ(static_cast<int>(r.frame.depth[4 * left + 3]), 0) << method;
    EXPECT_NEAR(r.frame.depth[4 * left], 9.0, 1e-3) << method;
  }
}

TEST(Methods, TessellateMatchesPlanesOnAFacetedSolid) {
  // Flat faces are exact at any N: the rasterized baseline must see the same surface through
  // the same pixel rays (entry and exit), apart from silhouette pixels.
  json scene = {{"solids", {paper_solid()}}, {"image", {{"width", 80}, {"height", 60}}}, {"method", "planes"}};
  DrawResult planes = device().draw(plan_render(resolve_scene(parse_scene(scene)), kOutDepth | kOutEntry | kOutExit));
  scene["method"] = "tessellate";
  scene["method_options"] = {{"tessellation", 3}};
  DrawResult tess = device().draw(plan_render(resolve_scene(parse_scene(scene)), kOutDepth | kOutEntry | kOutExit));
  int both = 0, differ = 0;
  for (int i = 0; i < 80 * 60; ++i) {
    const SegmentHit a = hit_from_frame(planes.frame, i), b = hit_from_frame(tess.frame, i);
    if (a.hit != b.hit) {
      ++differ;
      continue;
    }
    if (!a.hit) continue;
    ++both;
    EXPECT_NEAR(a.t_in, b.t_in, 1e-5) << i;
    EXPECT_NEAR(a.t_out, b.t_out, 1e-5) << i;
    EXPECT_EQ(a.face_in, b.face_in) << i;
  }
  EXPECT_GT(both, 250);
  EXPECT_LE(differ, 4);  // pixel centres exactly on the silhouette
}

TEST(Methods, PlanesClipsInDoublePrecisionWhenAsked) {
  // The paper's example: t_in = 9/22, t_out = 12/19. With fp64 clipping the only error left
  // is rounding t to float: the answers are the floats nearest to the exact values (the
  // float32 clip misses t_in by one ulp).
  json request = {{"solid", paper_solid()}, {"segments", {{{7, 5, 4}, {0, 1, 2}}}}, {"method", "planes"},
                  {"method_options", {{"precision", "double"}}}};
  const auto hits = intersect_hits(device(), resolve_intersect(parse_intersect_request(request)));
  ASSERT_TRUE(hits[0].hit);
  EXPECT_EQ(static_cast<float>(hits[0].t_in), static_cast<float>(9.0 / 22.0));
  EXPECT_EQ(static_cast<float>(hits[0].t_out), static_cast<float>(12.0 / 19.0));
  request["method"] = "newton";  // the other methods evaluate weights: no fp64 sin/cos in GLSL
  try {
    intersect_hits(device(), resolve_intersect(parse_intersect_request(request)));
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "method_options.precision");
    EXPECT_EQ(e.kind(), "not_renderable");
  }
  request["method_options"]["precision"] = "half";
  EXPECT_THROW(parse_intersect_request(request), UserError);
}

TEST(Methods, TessellateIsForImagesOnly) {
  try {
    run(paper_solid(), {{{0, 0, 0}, {1, 1, 1}}}, "tessellate");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "method");
    EXPECT_NE(e.message().find("rasterizes"), std::string::npos) << e.what();
  }
  json scene = {{"solids", {paper_solid()}}, {"method", "tessellate"}, {"image", {{"samples", 4}}}};
  EXPECT_THROW(
      try { parse_scene(scene); } catch (const UserError& e) {
        EXPECT_EQ(e.path(), "image.samples");
        throw;
      },
      UserError);
  scene["image"]["samples"] = 1;
  scene["method_options"] = {{"tessellation", 1000}};  // 12 M triangles: refused before any GL work
  EXPECT_THROW(
      try { parse_scene(scene); } catch (const UserError& e) {
        EXPECT_EQ(e.path(), "method_options.tessellation");
        throw;
      },
      UserError);
}

TEST(Methods, SamplesGiveFractionalCoverageAtEdges) {
  DrawResult one = device().draw(plan_render(resolve_scene(parse_scene(two_cubes("planes", 1))), kOutColor));
  DrawResult aa = device().draw(plan_render(resolve_scene(parse_scene(two_cubes("planes", 16))), kOutColor));
  int partial = 0;
  double sum1 = 0, sum16 = 0;
  for (int i = 0; i < 64 * 64; ++i) {
    const float a = aa.frame.color[4 * i + 3];
    partial += a > 0.01f && a < 0.99f;
    sum1 += one.frame.color[4 * i + 3];
    sum16 += a;
  }
  EXPECT_GT(partial, 20);                   // the silhouette is anti-aliased
  EXPECT_NEAR(sum16, sum1, 0.05 * sum1);    // same area either way
}

}  // namespace
}  // namespace tpps
