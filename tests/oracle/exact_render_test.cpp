// exact_render: the GPU path's frame layout, the same faces where both see the solid,
// cancellation, and the plan-time error for solids exact cannot take.
#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "renderer/oracle/exact.h"
#include "renderer/core/error.h"
#include "renderer/api/render_api.h"
#include "renderer/plan/render_plan.h"
#include "test_solids.h"

namespace tpps {
namespace {

Scene scene_of(std::vector<Solid> solids, int width, int height) {
  Scene s;
  s.solids = std::move(solids);
  s.image.width = width;
  s.image.height = height;
  s.image.background = {0.1, 0.2, 0.3, 1.0};
  s.camera.theta = 2.0;
  s.camera.phi = 1.2;
  s.camera.radius = 13.0;
  return s;
}

Solid paper_tetrahedron() { return testing::preset_solid("tetrahedron", {0, 0, 0}, {3, 5, 0}, {8, 3, 0}, {4, 2, 7}); }

TEST(ExactRender, FrameLayoutMatchesTheGpuPath) {
  Scene scene = scene_of({paper_tetrahedron()}, 96, 72);
  const Frame exact = exact_render(resolve_scene(scene), kOutAll, {});
  scene.method = Method::NewtonFd;
  RenderDevice device({});
  const Frame gpu = device.draw(plan_render(resolve_scene(scene), kOutAll)).frame;
  ASSERT_EQ(exact.width, gpu.width);
  ASSERT_EQ(exact.height, gpu.height);
  ASSERT_EQ(exact.color.size(), gpu.color.size());
  ASSERT_EQ(exact.exit.size(), gpu.exit.size());
  // Corner pixel: a miss — background, Z = +inf, face -1.
  EXPECT_FLOAT_EQ(exact.color[0], 0.1f);
  EXPECT_FLOAT_EQ(exact.color[3], 1.0f);
  EXPECT_TRUE(std::isinf(exact.depth[0]));
  EXPECT_EQ(exact.depth[3], -1.0f);
  EXPECT_EQ(exact.entry[3], -1.0f);
  int both = 0, same_face = 0, coverage_differs = 0;
  for (std::size_t i = 0; i < exact.depth.size(); i += 4) {
    const bool e = exact.depth[i + 3] >= 0, g = gpu.depth[i + 3] >= 0;
    coverage_differs += e != g;
    if (!(e && g)) continue;
    ++both;
    same_face += exact.entry[i + 3] == gpu.entry[i + 3];
    EXPECT_NEAR(exact.depth[i], gpu.depth[i], 1e-3 * exact.depth[i]);
    EXPECT_NEAR(exact.normal[i] * exact.normal[i] + exact.normal[i + 1] * exact.normal[i + 1] +
                    exact.normal[i + 2] * exact.normal[i + 2], 1.0, 1e-5);
  }
  EXPECT_GT(both, 300);
  EXPECT_GE(same_face, both - both / 20);      // differences only along edges
  EXPECT_LE(coverage_differs, exact.width);    // float rays vs double rays along silhouettes
}

TEST(ExactRender, NearestSolidWins) {
  Solid near = paper_tetrahedron();
  Solid far = paper_tetrahedron();
  for (glm::dvec3& p : far.points) p = p * 0.5 + glm::dvec3(2.0, 1.0, 1.0);  // inside the first
  const Frame f = exact_render(resolve_scene(scene_of({far, near}, 48, 36)), kOutDepth, {});
  int hits = 0;
  for (std::size_t i = 0; i < f.depth.size(); i += 4)
    if (f.depth[i + 3] >= 0) {
      ++hits;
      EXPECT_EQ(f.depth[i + 3], 1.0f);  // the enclosing one is in front
    }
  EXPECT_GT(hits, 50);
}

TEST(ExactRender, CancelsBetweenRows) {
  std::atomic<bool> cancel{true};
  gl::StopToken stop;
  stop.cancel = &cancel;
  EXPECT_THROW(exact_render(resolve_scene(scene_of({paper_tetrahedron()}, 64, 64)), kOutColor, stop), gl::DrawCancelled);
}

TEST(ExactRender, CurvedSolidIsNotRenderable) {
  Solid curved = paper_tetrahedron();
  curved.preset.clear();
  curved.weights = {expr::parse("1-u-v-w-0.3*u*v"), expr::parse("u"), expr::parse("v"), expr::parse("w+0.3*u*v")};
  try {
    exact_render(resolve_scene(scene_of({paper_tetrahedron(), curved}, 8, 8)), kOutColor, {});
    FAIL() << "expected a UserError";
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "solids[1]");
    EXPECT_EQ(e.kind(), "not_renderable");
  }
}

TEST(ExactRender, RenderSceneEncodesAPng) {
  Scene scene = scene_of({paper_tetrahedron()}, 32, 24);
  scene.method = Method::Exact;
  RenderDevice device({});
  const RenderOutput out = render_scene(device, scene);
  EXPECT_EQ(out.method, Method::Exact);
  EXPECT_EQ(out.stats.renderer, "cpu");
  ASSERT_GT(out.bytes.size(), 8u);
  EXPECT_EQ(out.bytes[1], 'P');
}

}  // namespace
}  // namespace tpps
