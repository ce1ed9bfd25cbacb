// The GPU path end to end on llvmpipe: the paper's worked example, known-answer images,
// output channels, the program cache.
#include <cmath>

#include <gtest/gtest.h>

#include "tests/unit/test_device.h"
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <glm/geometric.hpp>

#include "renderer/resolve/resolved_scene.h"
#include "renderer/geometry/camera.h"
#include "renderer/core/error.h"
#include "renderer/gl/glsl_validate.h"
#include "renderer/image/image_encode.h"
#include "renderer/api/render_api.h"
#include "renderer/plan/render_plan.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

using nlohmann::json;

using testing::device;

const char* kPaperSolid = R"({"preset": "tetrahedron",
    "points": {"A": [0,0,0], "B": [3,5,0], "C": [8,3,0], "D": [4,2,7]}})";

TEST(Render, PaperWorkedExampleThroughGlsl) {
  json r = {{"solid", json::parse(kPaperSolid)}, {"segments", {{{7, 5, 4}, {0, 1, 2}}}}, {"method", "newton-fd"}};
  std::vector<SegmentHit> hits = intersect_hits(device(), resolve_intersect(parse_intersect_request(r)));
  ASSERT_EQ(hits.size(), 1u);
  const SegmentHit& h = hits[0];
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t_in, 9.0 / 22, 1e-5);
  EXPECT_NEAR(h.t_out, 12.0 / 19, 1e-5);
  EXPECT_EQ(face_name(h.face_in), "u=0");
  EXPECT_NEAR(h.uvw_in.x, 0.0, 1e-5);
  EXPECT_NEAR(h.uvw_in.y, 1.0 / 4, 1e-5);
  EXPECT_NEAR(h.uvw_in.z, 5.0 / 11, 1e-5);
  EXPECT_EQ(face_name(h.face_out), "u=1");
  EXPECT_NEAR(h.uvw_out.x, 1.0, 1e-5);
  EXPECT_NEAR(h.uvw_out.y, 4.0 / 9, 1e-5);
  EXPECT_NEAR(h.uvw_out.z, 52.0 / 133, 1e-5);
  EXPECT_GT(h.iterations, 0);
}

TEST(Render, IntersectManySegmentsKeepsOrder) {
  json segs = json::array();
  for (int i = 0; i < 2500; ++i)  // more than one row of the segment texture
    segs.push_back(i % 2 ? json{{7, 5, 4}, {0, 1, 2}} : json{{20, 20, 20}, {21, 20, 20}});
  json r = {{"solid", json::parse(kPaperSolid)}, {"segments", segs}};
  std::vector<SegmentHit> hits = intersect_hits(device(), resolve_intersect(parse_intersect_request(r)));
  ASSERT_EQ(hits.size(), 2500u);
  for (int i = 0; i < 2500; ++i) {
    ASSERT_EQ(hits[i].hit, i % 2 == 1) << i;
    if (hits[i].hit) {
      ASSERT_NEAR(hits[i].t_in, 9.0 / 22, 1e-5) << i;
    }
  }
}

// A 2 x 1.5 x 1 box seen from +z.
json box_scene(const std::string& projection, int size) {
  json s = {{"solids", {{{"preset", "parallelepiped"},
                         {"points", {{"A", {0, 0, 0}}, {"B", {2, 0, 0}}, {"C", {0, 1.5, 0}}, {"D", {0, 0, 1}}}}}}},
            {"camera", {{"eye", {1, 0.75, 10}}, {"target", {1, 0.75, 0}}, {"projection", projection}}},
            {"image", {{"width", size}, {"height", size}, {"format", "exr"}}},
            {"method", "newton-fd"}};
  if (projection == "orthographic") s["camera"]["height"] = 4.0;
  return s;
}

DrawResult draw_scene(const json& request) {
  return device().draw(plan_render(resolve_scene(parse_scene(request)), kOutAll));
}

TEST(Render, OrthographicCoverageIsProjectedArea) {
  const int size = 200;  // 0.02 world units per pixel: the box covers 100 x 75 pixels
  DrawResult r = draw_scene(box_scene("orthographic", size));
  int covered = 0;
  for (int i = 0; i < size * size; ++i) covered += r.frame.color[4 * i + 3] > 0.5f;
  const int expected = 100 * 75, ring = 2 * (100 + 75) + 4;
  EXPECT_NEAR(covered, expected, ring);
  // Centre pixel: the ray from the image plane at z = 10 meets the top face z = 1.
  const int centre = (size / 2) * size + size / 2;
  EXPECT_NEAR(r.frame.depth[4 * centre], 9.0, 1e-4);
  EXPECT_EQ(static_cast<int>(r.frame.entry[4 * centre + 3]), 5);  // face w=1
  EXPECT_NEAR(r.frame.normal[4 * centre + 2], 1.0, 1e-2);         // normal +z
  // A corner pixel misses: Z = +inf, face -1.
  EXPECT_TRUE(std::isinf(r.frame.depth[0]));
  EXPECT_EQ(static_cast<int>(r.frame.entry[3]), -1);
}

TEST(Render, PerspectiveCentreRayMatchesCpuCamera) {
  const int size = 201;  // odd: the centre pixel's ray is the view axis
  json request = box_scene("perspective", size);
  DrawResult r = draw_scene(request);
  const int centre = (size / 2) * size + size / 2;
  EXPECT_NEAR(r.frame.depth[4 * centre], 9.0, 1e-4);
  // Off-centre pixel: the CPU camera's segment hits the plane z = 1 at the GPU's distance.
  Scene scene = parse_scene(request);
  ResolvedCamera cam = resolve_scene(scene).camera;
  const int x = 120, y = 90;
  Segment s = pixel_segment(cam, x, y);
  const double t = (1.0 - s.p.z) / (s.q.z - s.p.z);
  const double z = t * glm::length(s.q - s.p);
  EXPECT_NEAR(r.frame.depth[4 * (y * size + x)], z, 1e-4);
}

TEST(Render, ExrHasDocumentedChannels) {
  RenderOutput out = render_scene(device(), parse_scene(box_scene("orthographic", 32)));
  EXPECT_EQ(out.content_type, "image/x-exr");
  OIIO::Filesystem::IOMemReader reader(out.bytes.data(), out.bytes.size());
  auto in = OIIO::ImageInput::open("x.exr", nullptr, &reader);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.width, 32);
  std::vector<std::string> names(spec.channelnames.begin(), spec.channelnames.end());
  std::vector<std::string> expected = exr_channel_names();
  std::sort(names.begin(), names.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(names, expected);
  EXPECT_EQ(spec.get_string_attribute("tpps:method"), "newton-fd");
}

TEST(Render, CameraAndPointChangesReuseTheProgram) {
  json request = box_scene("orthographic", 16);
  draw_scene(request);
  request["camera"]["eye"] = {3, 2, 9};
  request["solids"][0]["points"]["B"] = {2.5, 0, 0};
  DrawResult r = draw_scene(request);
  EXPECT_TRUE(r.stats.cache_hit);
  EXPECT_EQ(r.stats.compile_ms, 0.0);
}

// An 8x8 render of a weights-defined solid whose expression (so program) differs for each i.
json new_program_scene(int i, const std::string& method) {
  return {{"solids", {{{"points", {{"O", {0, 0, 0}}, {"X", {1, 0, 0}}, {"Y", {0, 1, 0}}, {"Z", {0, 0, 1}}}},
                       {"weights", {{"X", "u*(1+" + std::to_string(i + 1) + "*v*w/100)"}, {"Y", "v"}, {"Z", "w"}}}}}},
          {"image", {{"width", 8}, {"height", 8}}},
          {"method", method}};
}

TEST(Render, ProgramCacheKeepsTheProgramInUse) {
  // Least recently used goes first: a scene drawn between every new program stays cached
  // while 30 others (more than the cache holds) come and go.
  json hot = box_scene("orthographic", 8);
  draw_scene(hot);
  for (int i = 0; i < 30; ++i) {
    const json cold = new_program_scene(i, "newton-fd");
    EXPECT_FALSE(draw_scene(cold).stats.cache_hit) << i;
    EXPECT_TRUE(draw_scene(hot).stats.cache_hit) << i;
  }
}

TEST(Render, ContextIsRenewedAfterManyCompiles) {
  // Every `compiles_per_context` compiles the render thread replaces its context between
  // jobs (llvmpipe keeps memory per compiled program until its context goes); draws go on.
  RenderDevice renewing(gl::PlatformOptions{}, /*compiles_per_context=*/2);
  for (int i = 0; i < 5; ++i) {
    const json scene = new_program_scene(i, "newton");
    DrawResult r = renewing.draw(plan_render(resolve_scene(parse_scene(scene)), kOutDepth));
    EXPECT_FALSE(r.stats.cache_hit) << i;
    EXPECT_GE(r.frame.depth[4 * (4 * 8 + 4) + 3], 0.0f) << "the centre ray hits, draw " << i;
  }
  EXPECT_EQ(renewing.renewals(), 2);  // before the third and the fifth draw
  EXPECT_EQ(renewing.rebuilds(), 0);
  EXPECT_TRUE(renewing.healthy());
}

TEST(Render, GlslangErrorQuotesGeneratedLine) {
  try {
    gl::validate_glsl("#version 450 core\nout vec4 c;\nvoid main() { c = vec4(nope); }\n", true);
    FAIL();
  } catch (const InternalError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("at line 3"), std::string::npos) << m;
    EXPECT_NE(m.find("vec4(nope)"), std::string::npos) << m;
  }
}

TEST(Render, CancelledBeforeFirstTile) {
  std::atomic<bool> cancel{true};
  gl::StopToken stop;
  stop.cancel = &cancel;
  EXPECT_THROW(device().draw(plan_render(resolve_scene(parse_scene(box_scene("orthographic", 64))), kOutColor), stop),
               gl::DrawCancelled);
}

}  // namespace
}  // namespace tpps
