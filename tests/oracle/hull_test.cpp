// Hulls of the presets (vertex, facet and edge counts; which parameter face each facet is)
// and the plan-time convex-faceted check.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "renderer/oracle/exact.h"
#include "renderer/core/error.h"
#include "renderer/oracle/polytope.h"
#include "renderer/scene/presets.h"
#include "test_solids.h"

namespace tpps {
namespace {

struct Expected {
  const char* preset;
  std::size_t vertices, facets, edges;
  std::set<int> faces;
};

TEST(PresetHulls, HaveTheDocumentedCountsAndFaces) {
  const Expected table[] = {{"tetrahedron", 4, 4, 6, {0, 1, 3, 4}},        // v=0 edge, w=1 point
                            {"prism", 6, 5, 9, {0, 1, 3, 4, 5}},           // v=0 collapses to an edge
                            {"pyramid", 5, 5, 8, {0, 1, 2, 3, 4}},         // w=1 is the apex
                            {"parallelepiped", 8, 6, 12, {0, 1, 2, 3, 4, 5}}};
  std::mt19937_64 rng(3);
  for (const Expected& e : table)
    for (int trial = 0; trial < 10; ++trial) {
      glm::dvec3 a, b, c, d;
      do {
        a = testing::dyadic_point(rng), b = testing::dyadic_point(rng), c = testing::dyadic_point(rng),
        d = testing::dyadic_point(rng);
      } while (std::abs(glm::dot(b - a, glm::cross(c - a, d - a))) < 1.0);
      const Polytope poly = solid_polytope(testing::preset_solid(e.preset, a, b, c, d), "solids[0]");
      EXPECT_EQ(poly.vertices.size(), e.vertices) << e.preset;
      EXPECT_EQ(poly.facets.size(), e.facets) << e.preset;
      EXPECT_EQ(poly.edges.size(), e.edges) << e.preset;
      std::set<int> faces;
      for (const PolytopeFacet& f : poly.facets) faces.insert(f.face);
      EXPECT_EQ(faces, e.faces) << e.preset;
      for (const PolytopeFacet& f : poly.facets)  // outward: every vertex on the inner side
        for (const glm::dvec3& v : poly.vertices) EXPECT_LE(glm::dot(f.normal, v) + f.offset, 1e-12);
    }
}

TEST(PresetHulls, PlanarHexahedronIsABoxAndATwistedOneIsCurved) {
  const Preset* preset = find_preset("hexahedron");
  ASSERT_NE(preset, nullptr);
  Solid s;
  s.preset = "hexahedron";
  s.point_names = preset->point_names;
  for (const std::string& w : preset->weights) s.weights.push_back(expr::parse(w));
  s.points = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}, {0, 0, 3}, {2, 0, 3}, {2, 1, 3}, {0, 1, 3}};
  const Polytope box = solid_polytope(s, "solids[0]");
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.facets.size(), 6u);
  std::set<int> faces;
  for (const PolytopeFacet& f : box.facets) faces.insert(f.face);
  EXPECT_EQ(faces, (std::set<int>{0, 1, 2, 3, 4, 5}));
  s.points[6].z = 3.5;  // G lifted: faces u=1, v=1 and w=1 become bilinear, not planar
  EXPECT_THROW(solid_polytope(s, "solids[0]"), UserError);
}

TEST(ExactApplicable, PaperTetrahedronPasses) {
  EXPECT_NO_THROW(check_exact_applicable(testing::preset_solid("tetrahedron", {0, 0, 0}, {3, 5, 0}, {8, 3, 0}, {4, 2, 7}),
                                         "solids[0]"));
}

TEST(ExactApplicable, CurvedFaceIsRejectedWithItsName) {
  // A parallelepiped with D's weight bent by 0.3·u·v: faces w=0 and w=1 become curved.
  Solid s = testing::preset_solid("parallelepiped", {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  s.preset.clear();
  s.weights = {expr::parse("1-u-v-w-0.3*u*v"), expr::parse("u"), expr::parse("v"), expr::parse("w+0.3*u*v")};
  try {
    check_exact_applicable(s, "solids[2]");
    FAIL() << "expected a UserError";
  } catch (const UserError& e) {
    EXPECT_EQ(e.kind(), "not_renderable");
    EXPECT_EQ(e.path(), "solids[2]");
    EXPECT_EQ(e.message(), "exact needs a convex faceted solid: face w=0 is curved");
  }
}

TEST(ExactApplicable, FoldedSolidWithPlanarFacesIsRejected) {
  // B's weight 4u(1-u) goes out and back: every face is planar, but u=0 and u=1 map to the
  // same plane, so the corner images are coplanar while the solid is not flat.
  Solid s = testing::preset_solid("parallelepiped", {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  s.preset.clear();
  s.weights = {expr::parse("1-4*u*(1-u)-v-w"), expr::parse("4*u*(1-u)"), expr::parse("v"), expr::parse("w")};
  try {
    check_exact_applicable(s, "solids[1]");
    FAIL() << "expected a UserError";
  } catch (const UserError& e) {
    EXPECT_EQ(e.kind(), "not_renderable");
    EXPECT_NE(e.message().find("coplanar"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace tpps
