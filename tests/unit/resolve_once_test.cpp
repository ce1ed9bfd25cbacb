// The resolve stage samples every solid once per request (renderer/resolve): a render, an
// intersect and a CPU-method render each cost exactly one sampled_bounds and one
// analyze_faces per new solid, and per-face bounds only where the chosen method reads them.
// A second request for the same solids (another camera) samples nothing.
#include <atomic>
#include <string>

#include <gtest/gtest.h>

#include "tests/unit/test_device.h"

#include "renderer/api/cpu_methods.h"
#include "renderer/api/render_api.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

using nlohmann::json;
using testing::device;

// Solids no earlier test has seen (the facts are memoized by content): each call shifts the
// points by a new offset.
double fresh_offset() {
  static std::atomic<int> n{0};
  return 1e-3 * (++n) + 0.123456789;
}

json tetrahedron() {
  const double o = fresh_offset();
  return {{"preset", "tetrahedron"},
          {"points", {{"A", {o, 0, 0}}, {"B", {1 + o, 0, 0}}, {"C", {o, 1, 0}}, {"D", {o, 0, 1}}}}};
}

json cylinder_sector() {
  const double o = fresh_offset();
  return {{"points", {{"O", {o, 0, 0}}, {"X", {2 + o, 0, 0}}, {"Y", {o, 2, 0}}, {"Z", {o, 0, 3}}}},
          {"weights", {{"X", "v*cos(u*pi/2)"}, {"Y", "v*sin(u*pi/2)"}, {"Z", "w"}}}};
}

// The change of the sampling counters over `work`.
template <class F>
SamplingCounts counted(F&& work) {
  const SamplingCounts before = sampling_counts();
  work();
  const SamplingCounts after = sampling_counts();
  return {after.bounds - before.bounds, after.faces - before.faces, after.face_bounds - before.face_bounds};
}

json scene_of(json solids, const std::string& method, const std::string& format = "png") {
  return {{"solids", std::move(solids)},
          {"image", {{"width", 48}, {"height", 32}, {"format", format}}},
          {"method", method}};
}

TEST(ResolveOnce, RenderSamplesEachSolidOnce) {
  json request = scene_of({tetrahedron(), tetrahedron(), cylinder_sector()}, "auto");
  request["image"]["samples"] = 4;  // antialiased: newton for the curved solid, planes for the others
  RenderOutput out;
  const SamplingCounts c = counted([&] { out = render_scene(device(), parse_scene(request)); });
  EXPECT_EQ(out.method, Method::Newton);
  EXPECT_EQ(out.solid_methods, (std::vector<Method>{Method::Planes, Method::Planes, Method::Newton}));
  EXPECT_EQ(c.bounds, 3u);
  EXPECT_EQ(c.faces, 3u);
  EXPECT_EQ(c.face_bounds, 1u);  // newton reads per-face boxes; planes does not
  // One sample: raster-newton for the curved solid, the others as hulls; no face boxes at all.
  json raster = request;
  raster["image"].erase("samples");
  raster["solids"][2]["weights"]["Z"] = "w*1.0";  // another solid: sampled afresh
  const SamplingCounts r = counted([&] { out = render_scene(device(), parse_scene(raster)); });
  EXPECT_EQ(out.method, Method::RasterNewton);
  EXPECT_EQ(out.solid_methods, (std::vector<Method>{Method::Planes, Method::Planes, Method::RasterNewton}));
  EXPECT_EQ(r.face_bounds, 0u);
  // The same solids from another camera: nothing is sampled again.
  request["camera"] = {{"orbit", {{"theta", 2.0}, {"phi", 0.7}}}};
  const SamplingCounts again = counted([&] { render_scene(device(), parse_scene(request)); });
  EXPECT_EQ(again.bounds + again.faces + again.face_bounds, 0u);
}

TEST(ResolveOnce, PlanesReadsNoFaceBounds) {
  const json request = scene_of({tetrahedron(), tetrahedron()}, "auto");
  RenderOutput out;
  const SamplingCounts c = counted([&] { out = render_scene(device(), parse_scene(request)); });
  EXPECT_EQ(out.method, Method::Planes);
  EXPECT_EQ(c.bounds, 2u);
  EXPECT_EQ(c.faces, 2u);
  EXPECT_EQ(c.face_bounds, 0u);
}

TEST(ResolveOnce, IntersectSamplesTheSolidOnce) {
  for (const bool curved : {false, true}) {
    const json request = {{"solid", curved ? cylinder_sector() : tetrahedron()},
                          {"segments", {{{-1, 0.2, 0.2}, {3, 0.2, 0.2}}, {{0.3, -1, 0.1}, {0.3, 3, 0.1}}}}};
    json answer;
    const SamplingCounts c = counted([&] { answer = intersect_segments(device(), parse_intersect_request(request)); });
    EXPECT_EQ(answer["method"], curved ? "march" : "planes");
    EXPECT_EQ(c.bounds, 1u) << curved;
    EXPECT_EQ(c.faces, 1u) << curved;
    EXPECT_EQ(c.face_bounds, curved ? 1u : 0u);
    EXPECT_TRUE(answer["results"][0]["hit"]) << answer.dump();
  }
}

// `exact` runs on the CPU through the registry (the oracle registers it; the core does not
// call the oracle), from the same resolved scene.
TEST(ResolveOnce, CpuMethodComesThroughTheRegistry) {
  EXPECT_TRUE(runs_on_cpu(Method::Exact));
  EXPECT_FALSE(runs_on_cpu(Method::Planes));
  EXPECT_NO_THROW(cpu_method(Method::Exact));
  const json request = scene_of({tetrahedron()}, "exact", "exr");
  RenderOutput out;
  const SamplingCounts c = counted([&] { out = render_scene(device(), parse_scene(request)); });
  EXPECT_EQ(out.method, Method::Exact);
  EXPECT_EQ(out.stats.renderer, "cpu");
  EXPECT_FALSE(out.bytes.empty());
  EXPECT_EQ(c.bounds, 1u);
  EXPECT_EQ(c.faces, 1u);
}

// The counters count: sampling a solid directly moves them (so the zeros above can fail).
TEST(ResolveOnce, CountersMoveWhenSampled) {
  const Solid s = parse_solid(tetrahedron(), "solid", 0);
  const SamplingCounts c = counted([&] {
    const Bounds b = sampled_bounds(s);
    analyze_faces(s, b);
    analyze_faces(s, b);
  });
  EXPECT_EQ(c.bounds, 1u);
  EXPECT_EQ(c.faces, 2u);
}

}  // namespace
}  // namespace tpps
