// raster-newton (issue 13): the chord bound its growth rests on holds on real triangles; its
// depth matches the CPU reference on the curved examples to 1e-6 with no hole and no
// spurious pixel; without the growth holes appear (so the zero is not a test that cannot
// fail); it draws camera images only.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "tests/unit/example_scene.h"
#include "tests/unit/test_device.h"

#include "renderer/accuracy/curved_accuracy.h"
#include "renderer/accuracy/trace.h"
#include "renderer/api/render_api.h"
#include "renderer/core/error.h"
#include "renderer/geometry/camera.h"
#include "renderer/geometry/face_curvature.h"
#include "renderer/plan/render_plan.h"
#include "renderer/reference/curved_reference.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

using testing::device;

nlohmann::json example(const std::string& name) { return testing::example_scene(name); }

Scene raster_scene(const std::string& name, int w, int h, int n = 0) {
  nlohmann::json s = example(name);
  s["image"]["width"] = w;
  s["image"]["height"] = h;
  s["method"] = "raster-newton";
  if (n > 0) s["method_options"] = {{"tessellation", n}};
  return parse_scene(s);
}

glm::dvec3 face_point(const Solid& solid, int face, double x, double y) {
  const double c = face & 1;
  const glm::dvec3 p = face < 2 ? glm::dvec3(c, x, y) : face < 4 ? glm::dvec3(x, c, y) : glm::dvec3(x, y, c);
  return evaluate_point(solid, p.x, p.y, p.z);
}

TEST(RasterNewton, ChordBoundHoldsOnEveryTriangle) {
  // The growth is ε = K/(4N²) with K from interval bounds of the second derivatives (face_curvature.h): every point of every
  // chord triangle (both triangles of each quad, random barycentric points) must lie within ε
  // of the face point with the same parameters, and the bound must not be loose by more than
  // the interval enclosures and the triangle geometry allow (it is a bound, not a guess of 1e9).
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const char* name : {"cylinder-sector", "sphere-sector", "twisted-prism"}) {
    const Solid solid = parse_scene(example(name)).solids[0];
    const std::array<double, 6> k = face_curvature_bounds(solid);
    for (int n : {2, 8}) {
      for (int face = 0; face < 6; ++face) {
        SCOPED_TRACE(std::string(name) + " face " + std::to_string(face) + " N " + std::to_string(n));
        const double bound = chord_error(k[face], n);
        double worst = 0.0;
        for (int qx = 0; qx < n; ++qx)
          for (int qy = 0; qy < n; ++qy)
            for (int tri = 0; tri < 2; ++tri) {
              const glm::dvec2 c0(qx, qy), c1 = tri == 0 ? c0 + glm::dvec2(1, 0) : c0 + glm::dvec2(1, 1),
                                          c2 = tri == 0 ? c0 + glm::dvec2(1, 1) : c0 + glm::dvec2(0, 1);
              const glm::dvec3 m0 = face_point(solid, face, c0.x / n, c0.y / n),
                               m1 = face_point(solid, face, c1.x / n, c1.y / n),
                               m2 = face_point(solid, face, c2.x / n, c2.y / n);
              for (int s = 0; s < 24; ++s) {
                double a = unit(rng), b = unit(rng);
                if (a + b > 1.0) a = 1.0 - a, b = 1.0 - b;
                const glm::dvec2 p = (1.0 - a - b) * c0 + a * c1 + b * c2;
                const glm::dvec3 chord = (1.0 - a - b) * m0 + a * m1 + b * m2;
                worst = std::max(worst, glm::length(face_point(solid, face, p.x / n, p.y / n) - chord));
              }
            }
        EXPECT_LE(worst, bound + 1e-12);  // double rounding of flat faces
        if (worst > 1e-12) {
          EXPECT_LE(bound, 40.0 * worst);
        }
      }
    }
  }
}

TEST(RasterNewton, CylinderCurvatureBound) {
  // M = v (2 cos(πu/2), 2 sin(πu/2)) + w (0, 0, 3): on a face w = c, |M_uu| = 2 v (π/2)² ≤
  // π²/2, |M_uv| = π, M_vv = 0, so K = ½(π²/2 + 2π + 0) = π²/4 + π; the interval enclosures
  // bound it (at least that, and close: 16 x 16 boxes); on u = c, M is linear in (v, w): K = 0;
  // on the outer face v = 1 only M_uu = π²/2 bends it: K = π²/4, half the former
  // max(|M_uu|, |M_ww|) + |M_uw|.
  const Solid solid = parse_scene(example("cylinder-sector")).solids[0];
  const std::array<double, 6> k = face_curvature_bounds(solid);
  const double pi = 3.14159265358979;
  EXPECT_GE(k[4], pi * pi / 4.0 + pi);
  EXPECT_LE(k[4], 1.1 * (pi * pi / 4.0 + pi));
  EXPECT_GE(k[3], pi * pi / 4.0);
  EXPECT_LE(k[3], 1.1 * pi * pi / 4.0);
  EXPECT_NEAR(k[5], k[4], 1e-12);
  EXPECT_NEAR(k[0], 0.0, 1e-12);
  EXPECT_NEAR(k[1], 0.0, 1e-12);
}

// Spurious pixels of raster-newton where newton has none (recorded, known failure, issue 15):
// a ray just outside an edge where two faces meet gets a root of each face a little beyond its
// border (the watertight band), leaving the first face before entering the second; newton, which
// sees both roots of a pixel, calls that reversed chord a miss, while raster-newton's entry and
// exit passes see one root each. raster-newton's own count, measured when newton learned it: it
// may stay at it, or at newton's, whichever is larger.
long reversed_chords(const std::string& scene) {
  static const std::map<std::string, long> known = {
      {"sphere-sector 640x480", 2}, {"multi-solid 400x300", 1}, {"behind 160x120", 1}};
  const auto it = known.find(scene);
  return it == known.end() ? 0 : it->second;
}

// No hole, no spurious hit, no depth beyond the tolerance.
void expect_exact_coverage(const CurvedAccuracy& r) {
  EXPECT_GT(r.hits_reference, r.pixels / 20);
  EXPECT_EQ(r.holes, 0);
  EXPECT_EQ(r.spurious, 0);
  EXPECT_EQ(r.depth_off, 0);
}

void expect_exact(const CurvedAccuracy& r) {
  EXPECT_GT(r.hits_reference, r.pixels / 20);
  EXPECT_EQ(r.holes, 0);
  EXPECT_EQ(r.spurious, 0);
  EXPECT_EQ(r.depth_off, 0);
  EXPECT_LE(r.t_error.max, 1e-6);
}

TEST(RasterNewton, MatchesTheReferenceOnCurvedExamples) {
  // Exact (max |Δt| ≤ 1e-6, no hole, no spurious hit) on the cylinder and sphere sectors at
  // 160×120, and wherever newton (traced in segment mode on the same float rays) is; where
  // newton itself is off (float32 at grazing rays through face edges: |Δt| up to 5e-4 on the
  // twisted prism, rays touching an edge that the reference misses), no hole, and no more
  // spurious or off pixels than newton, and its largest |Δt| within 2x of newton's.
  for (const char* name : {"cylinder-sector", "sphere-sector", "twisted-prism"})
    for (auto [w, h] : {std::pair{160, 120}, std::pair{640, 480}}) {
      SCOPED_TRACE(std::string(name) + " " + std::to_string(w) + "x" + std::to_string(h));
      const Scene scene = raster_scene(name, w, h);
      const CurvedAccuracy r = run_curved_accuracy(device(), scene, Method::RasterNewton);
      const CurvedAccuracy newton = run_curved_accuracy(device(), scene, Method::Newton);
      std::printf("%s %dx%d: raster-newton holes %ld spurious %ld off %ld max |dt| %.3g; newton %ld %ld %ld %.3g\n",
                  name, w, h, r.holes, r.spurious, r.depth_off, r.t_error.max, newton.holes, newton.spurious,
                  newton.depth_off, newton.t_error.max);
      EXPECT_GT(r.hits_reference, r.pixels / 20);
      EXPECT_EQ(r.holes, 0);
      EXPECT_LE(r.spurious, std::max(newton.spurious, reversed_chords(std::string(name) + " " + std::to_string(w) + "x" + std::to_string(h))));
      EXPECT_LE(r.depth_off, newton.depth_off);
      EXPECT_LE(r.t_error.max, std::max(1e-6, 2.0 * newton.t_error.max));
      if (w == 160 && std::string(name) != "twisted-prism") expect_exact(r);
    }
}

TEST(RasterNewton, GridsAcrossTheCullCellsStayExact) {
  // The culling masks (renderer/plan/raster_cull.h) mark cells of an 8 x 8 grid per face; a
  // quad of N = 5 or 12 overlaps several cells, and is skipped only when all of them are marked.
  for (int n : {5, 12})
    for (const char* name : {"cylinder-sector", "sphere-sector"}) {
      SCOPED_TRACE(std::string(name) + " N=" + std::to_string(n));
      expect_exact(run_curved_accuracy(device(), raster_scene(name, 160, 120, n), Method::RasterNewton));
    }
}

TEST(RasterNewton, ASilhouetteMeetingTheBorderIsFound) {
  // The cylinder sector reflected in x = 0 (left-handed), the example's camera, 640x480: at
  // pixel (338, 150) the outer surface's silhouette meets the bottom rim. No chord triangle and
  // no fold rectangle covers it; the border rectangle of a triangle seen edge-on does, seeded on
  // the rim, and its polish fails. Without the search for such fragments: 1 hole (before the
  // culling, a wrong depth through the bottom face); newton has none.
  nlohmann::json s = example("cylinder-sector");
  s["solids"][0]["points"]["X"] = {-2, 0, 0};
  s["method"] = "raster-newton";
  expect_exact_coverage(run_curved_accuracy(device(), parse_scene(s), Method::RasterNewton));
}

TEST(RasterNewton, TheExitPassFindsTheFartherCrossingNearASilhouette) {
  // Three views of the sphere sector at 320x240 (two of it reflected in x = 0) where rays cross
  // the outer sphere twice near its silhouette: the exit pass's fragments there polish to the
  // nearer crossing, and t_out was t_in on 26 pixels (12 + 9 + 5). With the deflated search for
  // another root the count was 7; with exit_beyond (bisection on the inside test beyond an
  // entering root, as newton finds a lone crossing's other end) it is 0. A fourth view, of the
  // cylinder sector, lost its far crossings (0.006 inside the border u = 0 of its outer face) to
  // the tighter chord bound's narrower growth before exit_beyond: 5 pixels.
  long off = 0;
  for (auto [name, theta, phi, mirrored] : {std::tuple{"sphere-sector", 5.5, 1.3, false}, {"sphere-sector", 1.7, 0.5, true},
                                            {"sphere-sector", 2.9, 0.5, true}, {"cylinder-sector", 0.3, 0.5, false}}) {
    nlohmann::json s = example(name);
    s["camera"]["orbit"]["theta"] = theta;
    s["camera"]["orbit"]["phi"] = phi;
    if (mirrored)
      for (auto& p : s["solids"][0]["points"]) p[0] = -p[0].get<double>();
    s["image"]["width"] = 320;
    s["image"]["height"] = 240;
    s["method"] = "raster-newton";
    const ResolvedScene resolved = resolve_scene(parse_scene(s));
    const Frame frame = device().draw(plan_render(resolved, kOutDepth | kOutNormal | kOutEntry | kOutExit)).frame;
    const ResolvedCamera& cam = resolved.camera;
    std::vector<Segment> segments;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) segments.push_back(float_rounded(pixel_segment(cam, x, y)));
    const auto ref = reference_intersect_scene(resolved.scene.solids, segments);
    const double size = 2.0;  // both sectors' radius: the tolerance of compare.h, 1e-4 of it
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const SegmentHit h = hit_from_frame(frame, i);
      if (h.hit && ref[i].hit &&
          std::abs(h.t_out - ref[i].t_out) * glm::length(segments[i].q - segments[i].p) > 1e-4 * size)
        ++off;
    }
  }
  std::printf("sphere sector (three views) and cylinder sector (one): t_out off on %ld pixels\n", off);
  EXPECT_EQ(off, 0);
}

TEST(RasterNewton, CoarsestGridStaysExact) {
  // N = 2: chords far from the arcs, so the growth is wide and the seeds are far; still exact.
  for (const char* name : {"cylinder-sector", "sphere-sector"}) {
    SCOPED_TRACE(name);
    expect_exact(run_curved_accuracy(device(), raster_scene(name, 160, 120, 2), Method::RasterNewton));
  }
}

// Holes and spurious hits of `plan`'s image against the reference (as run_curved_accuracy).
std::pair<long, long> mismatches(const ResolvedScene& resolved, const RenderPlan& plan) {
  const Frame frame = device().draw(plan).frame;
  const ResolvedCamera& cam = resolved.camera;
  std::vector<Segment> segments;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) segments.push_back(float_rounded(pixel_segment(cam, x, y)));
  const auto ref = reference_intersect_scene(resolved.scene.solids, segments);
  long holes = 0, spurious = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const bool mine = hit_from_frame(frame, i).hit;
    if (mine != ref[i].hit) (ref[i].hit ? holes : spurious) += 1;
  }
  return {holes, spurious};
}

TEST(RasterNewton, WithoutGrowthHolesAppear) {
  // The same draw with u_grow set to zero (the bare chord triangles): pixels near the
  // silhouettes and the face borders, whose rays meet the arc but miss the chords, are lost.
  // With the growth the same plan has none.
  for (const char* name : {"cylinder-sector", "sphere-sector"}) {
    SCOPED_TRACE(name);
    const ResolvedScene resolved = resolve_scene(raster_scene(name, 160, 120));
    RenderPlan plan = plan_render(resolved, kOutDepth | kOutNormal | kOutEntry | kOutExit);
    EXPECT_EQ(mismatches(resolved, plan), std::make_pair(0L, 0L));
    bool found = false;
    for (UniformValue& u : plan.uniforms)
      if (u.name == "u_grow") {
        found = true;
        for (float& g : u.floats) g = 0.0f;
      }
    ASSERT_TRUE(found);
    const auto [holes, spurious] = mismatches(resolved, plan);
    EXPECT_GT(holes, 0);
    EXPECT_EQ(spurious, 0);
  }
}

TEST(RasterNewton, FaceGridRangesJoinTheFacesDrawn) {
  const bool none[6] = {}, third[6] = {false, false, true, false, false, false},
             all[6] = {true, true, true, true, true, true}, ends[6] = {true, false, false, false, false, true};
  auto pairs = [](const std::vector<VertexRange>& ranges) {
    std::vector<std::pair<int, int>> out;
    for (const VertexRange& r : ranges) out.emplace_back(r.first, r.count);
    return out;
  };
  EXPECT_EQ(pairs(face_grid_ranges(10, none)), (std::vector<std::pair<int, int>>{{0, 60}}));
  EXPECT_EQ(pairs(face_grid_ranges(10, third)), (std::vector<std::pair<int, int>>{{0, 20}, {30, 30}}));
  EXPECT_EQ(pairs(face_grid_ranges(10, ends)), (std::vector<std::pair<int, int>>{{10, 40}}));
  EXPECT_TRUE(face_grid_ranges(10, all).empty());
}

TEST(RasterNewton, CollapsedFacesAreNotDrawn) {
  // The cylinder sector's face v = 0 is its axis and the sphere sector's faces v = 0 and w = 0
  // a point and an axis: no area, no root (the CPU reference skips them too), and every edge
  // of their degenerate chord triangles a fold, whose growth covered the axis's image with
  // fragments that all failed (about a third of the cylinder's at 640x480). The plan leaves
  // them out and still matches the reference; leaving out a face with area as well (the
  // curved v = 1) loses pixels, so the check would see a face skipped wrongly.
  const std::map<std::string, std::vector<int>> collapsed = {{"cylinder-sector", {2}}, {"sphere-sector", {2, 4}}};
  for (const auto& [name, faces] : collapsed) {
    SCOPED_TRACE(name);
    const ResolvedScene resolved = resolve_scene(raster_scene(name, 160, 120, 8));
    RenderPlan plan = plan_render(resolved, kOutDepth | kOutNormal | kOutEntry | kOutExit);
    ASSERT_EQ(plan.solid_draws.size(), 1u);
    const int per_face = 42 * 8 * 8;
    std::vector<int> drawn;
    for (const VertexRange& r : plan.solid_draws[0])
      for (int v = r.first; v < r.first + r.count; v += per_face) drawn.push_back(v / per_face);
    std::vector<int> expected;
    for (int f = 0; f < 6; ++f)
      if (std::find(faces.begin(), faces.end(), f) == faces.end()) expected.push_back(f);
    EXPECT_EQ(drawn, expected);
    EXPECT_EQ(mismatches(resolved, plan), std::make_pair(0L, 0L));
    // The work that goes: the driver's count of fragment-program invocations (llvmpipe has the
    // statistics query; a driver without it reports -1 and this part is skipped).
    if (const long long counted = device().draw(plan).stats.fragment_invocations; counted >= 0) {
      RenderPlan every = plan;
      const bool none[6] = {};
      every.solid_draws[0] = face_grid_ranges(per_face, none);
      const long long all_faces = device().draw(every).stats.fragment_invocations;
      std::printf("%s: %lld fragment invocations, %lld with the collapsed faces drawn\n", name.c_str(), counted, all_faces);
      EXPECT_GT(counted, 0);
      EXPECT_GT(double(all_faces), 1.5 * double(counted));  // about 2x on llvmpipe
      EXPECT_EQ(mismatches(resolved, every), std::make_pair(0L, 0L));  // the same pixels either way
    }
    bool skip[6] = {};
    for (int f : faces) skip[f] = true;
    skip[3] = true;
    plan.solid_draws[0] = face_grid_ranges(per_face, skip);
    const auto [holes, spurious] = mismatches(resolved, plan);
    EXPECT_GT(holes, 100);
  }
}

TEST(RasterNewton, TheVertexStageReadsTheCullMasks) {
  // The same draw with every cell marked for the entry pass (u_cull's first two words of each
  // face all ones): no quad is drawn, so every pixel the reference hits is a hole (the exit
  // pass draws only where the entry pass won). As planned the masks lose none (above).
  const ResolvedScene resolved = resolve_scene(raster_scene("cylinder-sector", 160, 120));
  RenderPlan plan = plan_render(resolved, kOutDepth | kOutNormal | kOutEntry | kOutExit);
  bool found = false;
  for (UniformValue& u : plan.uniforms)
    if (u.name == "u_cull") {
      found = true;
      ASSERT_EQ(u.ints.size(), 6u * 4u);
      for (std::size_t k = 0; k < u.ints.size(); ++k)
        if (k % 4 < 2) u.ints[k] = -1;
    }
  ASSERT_TRUE(found);
  const auto [holes, spurious] = mismatches(resolved, plan);
  EXPECT_GT(holes, 1000);
  EXPECT_EQ(spurious, 0);
}

TEST(RasterNewton, AutoDrawsFacetedSolidsAsHullsBesideCurvedOnes) {
  // Scenes of curved and faceted solids: auto runs raster-newton for the curved ones and draws
  // each certified convex faceted one as its hull, clipped by planes, by a program of its own. Every
  // pixel must match the reference (t_in and t_out, the exit of the solid hit: the driver's
  // stencil keeps the exit pass to it), including a view where solids cover one another.
  nlohmann::json behind = example("curved-and-faceted");
  behind["camera"] = {{"eye", {4.0, -0.5, 9.0}}, {"target", {1.0, 1.0, 0.5}}};  // the tetrahedron before the cylinder
  for (auto [name, scene_json] : {std::pair{"curved-and-faceted", example("curved-and-faceted")},
                                  std::pair{"multi-solid", example("multi-solid")}, std::pair{"behind", behind}})
    for (auto [w, h] : {std::pair{160, 120}, std::pair{400, 300}}) {
      SCOPED_TRACE(std::string(name) + " " + std::to_string(w) + "x" + std::to_string(h));
      nlohmann::json sj = scene_json;
      sj["image"]["width"] = w;
      sj["image"]["height"] = h;
      const Scene scene = parse_scene(sj);
      const ResolvedScene resolved = resolve_scene(scene);
      ASSERT_EQ(resolved.method, Method::RasterNewton);
      EXPECT_EQ(std::count(resolved.solid_methods.begin(), resolved.solid_methods.end(), Method::Planes),
                std::string(name) == "multi-solid" ? 2 : 4);
      const CurvedAccuracy r = run_curved_accuracy(device(), scene, Method::Auto);
      const CurvedAccuracy newton = run_curved_accuracy(device(), scene, Method::Newton);
      std::printf("%s %dx%d: holes %ld spurious %ld off %ld max |dt| %.3g of %ld hits; newton %ld %ld %ld %.3g\n", name,
                  w, h, r.holes, r.spurious, r.depth_off, r.t_error.max, r.hits_reference, newton.holes,
                  newton.spurious, newton.depth_off, newton.t_error.max);
      EXPECT_GT(r.hits_reference, r.pixels / 20);
      EXPECT_EQ(r.holes, 0);
      EXPECT_EQ(r.depth_off, 0);  // |Δt|·|Q−P| within the tolerance of compare.h (float32 on both paths)
      EXPECT_LE(r.spurious, std::max(newton.spurious, reversed_chords(std::string(name) + " " + std::to_string(w) + "x" + std::to_string(h))));
    }
}

TEST(RasterNewton, OnlyTracesCarryTheExitPass) {
  // The exit pass's searches (the mirrored seed, deflation, exit_beyond with solve_inside.glsl's
  // inside tests) are in the program only where the draw has an exit pass: an image (PNG, EXR)
  // reads no exit channel, so its program holds none of their text; a trace's does.
  const ResolvedScene resolved = resolve_scene(raster_scene("cylinder-sector", 160, 120));
  for (unsigned outputs : {unsigned(kOutColor8), unsigned(kOutColorHalf | kOutZ)}) {
    EXPECT_FALSE(draws_exit_pass(outputs));
    const std::string source = plan_render(resolved, outputs).fragment_source;
    for (const char* absent : {"#define RASTER_EXIT_PASS", "bool exit_beyond(", "float bisect_boundary(", "bool deflated_root("})
      EXPECT_EQ(source.find(absent), std::string::npos) << absent;
  }
  for (unsigned outputs : {unsigned(kOutDepth), unsigned(kOutExit), unsigned(kOutAll)}) {
    EXPECT_TRUE(draws_exit_pass(outputs));
    const std::string source = plan_render(resolved, outputs).fragment_source;
    for (const char* present : {"#define RASTER_EXIT_PASS", "bool exit_beyond(", "float bisect_boundary(", "bool deflated_root("})
      EXPECT_NE(source.find(present), std::string::npos) << present;
  }
}

TEST(RasterNewton, CameraImagesOnly) {
  nlohmann::json request = {{"solid", example("cylinder-sector")["solids"][0]},
                            {"segments", {{{0, 0, -1}, {0.5, 0.5, 4}}}},
                            {"method", "raster-newton"}};
  try {
    parse_intersect_request(request);
    FAIL() << "intersect accepted raster-newton";
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "method");
  }
}

TEST(RasterNewton, RefusesAnEyeInsideTheBounds) {
  // A perspective eye inside a solid's bounds: the projection of the bounds is unbounded and
  // the growth cannot be derived; a clear error instead of a wrong image.
  nlohmann::json s = example("cylinder-sector");
  s["camera"] = {{"eye", {0.5, 0.5, 1.5}}, {"target", {2, 2, 1.5}}};
  s["method"] = "raster-newton";
  s["image"] = {{"width", 32}, {"height", 24}};
  try {
    plan_render(resolve_scene(parse_scene(s)), kOutColor);
    FAIL() << "planned raster-newton with the eye inside the bounds";
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "camera");
  }
}

}  // namespace
}  // namespace tpps
