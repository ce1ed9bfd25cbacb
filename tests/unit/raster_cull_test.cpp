// raster-newton's culling masks (renderer/plan/raster_cull.h): every cell a mask marks holds
// only crossings of the kind the pass skips, checked on a dense sample of each marked cell in
// double; and the check itself catches masks proved for another eye.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/unit/example_scene.h"

#include "renderer/expr/expr.h"
#include "renderer/plan/raster_cull.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

nlohmann::json example(const std::string& name) {
  nlohmann::json j = testing::example_scene(name);
  j["method"] = "raster-newton";
  return j;
}

// How the ray from `cam`'s eye (or along its forward) crosses `face` of `solid` at (x, y), in
// double: +1 enters, -1 leaves, 0 undecided (a collapsed parametrization or a tangent ray);
// `side_undecided`, when given, tells a collapse (n · M_in ≈ 0) from a tangent ray.
int crossing_at(const Solid& solid, int face, double x, double y, const ResolvedCamera& cam,
                bool* side_undecided = nullptr) {
  const int fixed = face / 2, ax = face < 2 ? 1 : 0, ay = face < 4 ? 2 : 1;
  double uvw[3];
  uvw[fixed] = face & 1;
  uvw[ax] = x;
  uvw[ay] = y;
  glm::dvec3 m(0.0), d[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
  for (std::size_t w = 0; w < solid.weights.size(); ++w) {
    m += solid.points[w] * expr::eval(*solid.weights[w], uvw[0], uvw[1], uvw[2]);
    for (int var = 0; var < 3; ++var)
      d[var] += solid.points[w] * expr::eval(*expr::derivative(solid.weights[w], var), uvw[0], uvw[1], uvw[2]);
  }
  const glm::dvec3 n = glm::cross(d[ax], d[ay]);
  const glm::dvec3 in = (face & 1) ? -d[fixed] : d[fixed];
  const glm::dvec3 view = cam.projection == Projection::Orthographic ? cam.forward : m - cam.eye;
  const double side = glm::dot(n, in), along = glm::dot(n, view);
  const bool collapse = std::abs(side) <= 1e-12 * glm::length(n) * glm::length(in);
  if (side_undecided) *side_undecided = collapse;
  if (collapse) return 0;
  if (std::abs(along) <= 1e-12 * glm::length(n) * glm::length(view)) return 0;
  return (side > 0) == (along > 0) ? 1 : -1;
}

bool marked(const std::vector<int>& masks, std::size_t solid, int face, int pass, int cell) {
  const std::uint32_t word = static_cast<std::uint32_t>(masks[(solid * 6 + face) * 4 + 2 * pass + cell / 32]);
  return (word >> (cell % 32)) & 1u;
}

struct Tally {
  int marked[2] = {0, 0};  // cells, per pass
  int cells = 0;
  int violations = 0;      // samples of a marked cell that cross the other way, or undecided inside the face
  int on_collapse = 0;     // samples on the face's border where its crossing is undecided (an axis, a pole)
};

// The crossing at (x, y) of a face, or where n · M_in is undecided on the face's border (n or
// M_in vanishes there: an axis, a pole), the crossing 1e-9 into the face from it, which the
// masks stand for there; `on_collapse` tells which. A tangent ray stays undecided.
int crossing_or_limit(const Solid& solid, int face, double x, double y, const ResolvedCamera& cam, bool& on_collapse) {
  bool side_undecided = false;
  const int c = crossing_at(solid, face, x, y, cam, &side_undecided);
  const bool border = x == 0.0 || x == 1.0 || y == 0.0 || y == 1.0;
  on_collapse = c == 0 && side_undecided && border;
  if (!on_collapse) return c;
  const double in = 1e-9;
  return crossing_at(solid, face, x == 0.0 ? in : x == 1.0 ? 1.0 - in : x, y == 0.0 ? in : y == 1.0 ? 1.0 - in : y, cam);
}

// Checks `masks` against the rays of `cam`: 9 x 9 samples per marked cell, borders included.
Tally check(const ResolvedScene& r, const std::vector<int>& masks, const ResolvedCamera& cam) {
  Tally t;
  for (std::size_t s = 0; s < r.scene.solids.size(); ++s)
    for (int face = 0; face < 6; ++face)
      for (int cell = 0; cell < kCullCells * kCullCells; ++cell) {
        ++t.cells;
        for (int pass = 0; pass < 2; ++pass) {
          if (!marked(masks, s, face, pass, cell)) continue;
          ++t.marked[pass];
          const int want = pass == 0 ? -1 : 1;  // the entry pass skips leaving crossings
          for (int a = 0; a <= 8; ++a)
            for (int b = 0; b <= 8; ++b) {
              const double x = (cell % kCullCells + a / 8.0) / kCullCells, y = (cell / kCullCells + b / 8.0) / kCullCells;
              bool on_collapse = false;
              if (crossing_or_limit(r.scene.solids[s], face, x, y, cam, on_collapse) != want) ++t.violations;
              t.on_collapse += on_collapse;
            }
        }
      }
  return t;
}

TEST(RasterCull, MarkedCellsHoldOnlyTheCrossingsTheirPassSkips) {
  // "mirrored": the cylinder sector reflected in x = 0, a left-handed parametrization (the
  // Jacobian's determinant negative), where the side the solid lies on flips with the normal.
  for (const char* name : {"cylinder-sector", "sphere-sector", "twisted-prism", "annulus-sector", "mirrored"})
    for (const char* projection : {"perspective", "orthographic"}) {
      SCOPED_TRACE(std::string(name) + ", " + projection);
      const bool mirrored = std::string(name) == "mirrored";
      nlohmann::json j = example(mirrored ? "cylinder-sector" : name);
      if (mirrored) j["solids"][0]["points"]["X"] = {-2, 0, 0};
      if (std::string(projection) == "orthographic") {
        j["camera"] = {{"eye", {7.0, -5.0, 6.0}}, {"target", {0.5, 0.5, 0.8}}, {"projection", "orthographic"}, {"height", 5.0}};
      }
      const ResolvedScene r = resolve_scene(parse_scene(j));
      const std::vector<int> masks = raster_cull_masks(r);
      ASSERT_EQ(masks.size(), r.scene.solids.size() * 6 * 4);
      const Tally t = check(r, masks, r.camera);
      EXPECT_EQ(t.violations, 0);
      // Not vacuous: a closed solid turns about half its surface away in each pass (marked
      // here: 128-256 cells of 384 for the entry pass, 64-192 for the exit pass).
      EXPECT_GT(t.marked[0], t.cells / 4);
      EXPECT_GT(t.marked[1], t.cells / 8);
    }
}

int marked_cells(const std::vector<int>& masks, int face, int pass) {
  int n = 0;
  for (int cell = 0; cell < kCullCells * kCullCells; ++cell) n += marked(masks, 0, face, pass, cell);
  return n;
}

TEST(RasterCull, CellsAlongAnAxisOrAPoleAreProvedOffIt) {
  // Where n = M_x × M_y or M_in vanishes on a face's border (the cylinder sector's axis v = 0,
  // the sphere sector's pole w = 0 and centre v = 0), the interval sign there is 0; its
  // derivative across the border proves the cells next to it (face_patches.cpp, vanishes). The
  // cylinder's back faces u = 0, u = 1 (M_in = ∂M/∂u = 0 on the axis) and w = 0 (n = 0 at
  // its centre) were 56 of 64 cells without it, and a quad next to an unmarked cell is drawn.
  const ResolvedScene cylinder = resolve_scene(parse_scene(example("cylinder-sector")));
  const std::vector<int> c = raster_cull_masks(cylinder);
  for (int face : {0, 1, 4}) EXPECT_EQ(marked_cells(c, face, 0), 64) << "cylinder face " << face;
  EXPECT_EQ(marked_cells(c, 5, 1), 64) << "cylinder top, exit pass";
  const Tally tc = check(cylinder, c, cylinder.camera);
  EXPECT_EQ(tc.violations, 0);
  EXPECT_GT(tc.on_collapse, 0);  // the axis samples, decided 1e-9 off it
  // The sphere sector: its sphere's pole row (exit pass) and the quarter disks' rows along the
  // z axis; the corner cell of u = 0 and u = 1 at the centre, where both vanish, stays unproved.
  const ResolvedScene sphere = resolve_scene(parse_scene(example("sphere-sector")));
  const std::vector<int> m = raster_cull_masks(sphere);
  EXPECT_EQ(marked_cells(m, 3, 1), 64);
  EXPECT_EQ(marked_cells(m, 5, 0), 64);
  for (int face : {0, 1}) EXPECT_EQ(marked_cells(m, face, 0), 63) << "sphere face " << face;
  EXPECT_EQ(check(sphere, m, sphere.camera).violations, 0);
  // The same solids with v running the other way (v -> 1 - v): the axis and the centre lie on
  // the borders at 1, where the derivative into the patch is -d/dv.
  for (const char* name : {"cylinder-sector", "sphere-sector"}) {
    SCOPED_TRACE(std::string(name) + ", v reversed");
    nlohmann::json j = example(name);
    for (auto& [point, weight] : j["solids"][0]["weights"].items()) {
      std::string w = weight.get<std::string>();
      for (std::size_t at = w.find('v'); at != std::string::npos; at = w.find('v', at + 5)) w.replace(at, 1, "(1-v)");
      weight = w;
    }
    const ResolvedScene r = resolve_scene(parse_scene(j));
    const std::vector<int> reversed = raster_cull_masks(r);
    const std::vector<int>& plain_masks = std::string(name) == "cylinder-sector" ? c : m;
    int marked_plain = 0, marked_reversed = 0;
    for (int face = 0; face < 6; ++face)
      for (int pass = 0; pass < 2; ++pass) {
        marked_plain += marked_cells(plain_masks, face, pass);
        marked_reversed += marked_cells(reversed, face, pass);
      }
    EXPECT_EQ(marked_reversed, marked_plain);  // the same cells, mirrored in v
    const Tally t = check(r, reversed, r.camera);
    EXPECT_EQ(t.violations, 0);
    EXPECT_GT(t.on_collapse, 0);
  }
}

TEST(RasterCull, TheCheckFindsMasksProvedForTheOppositeEye) {
  // The same check fails on masks proved for the eye mirrored through the target: they mark
  // the faces that turn towards the real eye.
  const ResolvedScene r = resolve_scene(parse_scene(example("cylinder-sector")));
  ResolvedScene mirrored = r;
  mirrored.camera.eye = 2.0 * r.camera.target - r.camera.eye;
  mirrored.camera.forward = -r.camera.forward;
  const Tally t = check(r, raster_cull_masks(mirrored), r.camera);
  EXPECT_GT(t.violations, 1000);
}

TEST(RasterCull, APassWhoseRaysMayStartOrEndInsideTheBoundsMarksNothing) {
  // An explicit raster-newton request is not held to auto's raster_newton_fits: an eye in the
  // bounds (the entry pass's root may leave the solid) or a far end inside them (the exit
  // pass's root may enter it) marks nothing for that pass.
  const ResolvedScene r = resolve_scene(parse_scene(example("cylinder-sector")));
  const glm::dvec3 centre = 0.5 * (r.facts[0].bounds.lo + r.facts[0].bounds.hi);
  auto words = [](const std::vector<int>& masks, int pass) {
    int any = 0;
    for (int face = 0; face < 6; ++face) any |= masks[face * 4 + 2 * pass] | masks[face * 4 + 2 * pass + 1];
    return any;
  };
  const std::vector<int> as_planned = raster_cull_masks(r);
  EXPECT_NE(words(as_planned, 0), 0);
  EXPECT_NE(words(as_planned, 1), 0);
  for (const Projection projection : {Projection::Perspective, Projection::Orthographic}) {
    ResolvedScene inside = r;
    inside.camera.projection = projection;
    inside.camera.eye = centre - 0.1 * inside.camera.forward;  // its plane cuts the bounds
    EXPECT_EQ(words(raster_cull_masks(inside), 0), 0);
    ResolvedScene near_far = r;
    near_far.camera.projection = projection;
    near_far.camera.far = glm::length(centre - r.camera.eye);  // the far end inside the bounds
    EXPECT_EQ(words(raster_cull_masks(near_far), 1), 0);
    EXPECT_NE(words(raster_cull_masks(near_far), 0), 0);
  }
}

TEST(RasterCull, NothingIsMarkedOnACollapsedFaceOrAHull) {
  // The cylinder sector's face v = 0 is its axis (every point (0, 0, 3w)): no normal, no
  // direction. In a scene with a curved solid auto draws the tetrahedron as its hull (planes).
  nlohmann::json j = example("cylinder-sector");
  j["method"] = "auto";
  j["solids"].push_back({{"preset", "tetrahedron"},
                         {"points", {{"A", {3, 3, 0}}, {"B", {4, 3, 0}}, {"C", {3, 4, 0}}, {"D", {3, 3, 1}}}}});
  const ResolvedScene r = resolve_scene(parse_scene(j));
  ASSERT_EQ(r.solid_methods[0], Method::RasterNewton);
  ASSERT_EQ(r.solid_methods[1], Method::Planes);
  const std::vector<int> masks = raster_cull_masks(r);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(masks[2 * 4 + k], 0) << "face v=0, word " << k;
  for (int k = 6 * 4; k < 12 * 4; ++k) EXPECT_EQ(masks[static_cast<std::size_t>(k)], 0) << "hull, int " << k;
}

}  // namespace
}  // namespace tpps
