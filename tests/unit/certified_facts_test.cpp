// Certified facts (renderer/geometry/certified_facts.h): what the sample grids miss between
// their points — a spike above the sampled box, a bump that makes a "flat" face curved, a weight
// sum that leaves 1 in a narrow band, a pole — is found by the interval searches, and what the
// presets and examples are (convex faceted or curved, their boxes) does not change.
#include <string>

#include <gtest/gtest.h>

#include "renderer/core/error.h"
#include "renderer/geometry/certified_facts.h"
#include "renderer/geometry/solid_checks.h"
#include "renderer/geometry/solid_facts.h"
#include "renderer/resolve/resolved_scene.h"
#include "renderer/scene/scene_json.h"

namespace tpps {
namespace {

using nlohmann::json;

json scene_of(json solid) {
  return {{"solids", json::array({std::move(solid)})}, {"image", {{"width", 32}, {"height", 24}}}, {"method", "auto"}};
}

Solid parsed(const json& solid) { return parse_scene(scene_of(solid)).solids.at(0); }

json preset(const std::string& name, double shift) {
  json points;
  const char* names[8] = {"A", "B", "C", "D", "E", "F", "G", "H"};
  const double at[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const int count = 4;
  for (int i = 0; i < count; ++i) points[names[i]] = {at[i][0] + shift, at[i][1] * 2, at[i][2] * 3};
  return {{"preset", name}, {"points", points}};
}

// The unit cube's corner points with weights whose face w=1 carries a narrow bump at u = 0.53,
// between every sample of the grids (height `height` above z = 1).
json bumped_cube(double height) {
  return {{"points", {{"O", {0, 0, 0}}, {"X", {1, 0, 0}}, {"Y", {0, 1, 0}}, {"Z", {0, 0, 1}}}},
          {"weights",
           {{"X", "u"}, {"Y", "v"}, {"Z", "w*(1+" + std::to_string(height) + "*exp(-((u-0.53)*400)^2))"}}}};
}

TEST(CertifiedFacts, PresetsStayConvexFacetedWithTheirSampledBoxes) {
  for (const std::string name : {"tetrahedron", "prism", "pyramid", "parallelepiped"}) {
    SCOPED_TRACE(name);
    const Solid s = parsed(preset(name, 0.25));
    const SolidFacts f = solid_facts(s, true);
    EXPECT_TRUE(f.faces.convex_faceted) << f.faces.reason;
    const Bounds sampled = sampled_bounds(s);
    for (int k = 0; k < 3; ++k) {  // nothing between the samples: the box is the sampled one
      EXPECT_EQ(f.bounds.lo[k], sampled.lo[k]);
      EXPECT_EQ(f.bounds.hi[k], sampled.hi[k]);
    }
  }
}


TEST(CertifiedFacts, ExamplesKeepTheirClassAndContainDenseSamples) {
  const json cylinder = {{"points", {{"O", {0, 0, 0}}, {"X", {2, 0, 0}}, {"Y", {0, 2, 0}}, {"Z", {0, 0, 3}}}},
                         {"weights", {{"X", "v*cos(u*pi/2)"}, {"Y", "v*sin(u*pi/2)"}, {"Z", "w"}}}};
  const Solid s = parsed(cylinder);
  const SolidFacts f = solid_facts(s, true);
  EXPECT_FALSE(f.faces.convex_faceted);
  EXPECT_NE(f.faces.reason.find("curved"), std::string::npos) << f.faces.reason;
  const Bounds sampled = sampled_bounds(s);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(f.bounds.lo[k], sampled.lo[k]);
    EXPECT_EQ(f.bounds.hi[k], sampled.hi[k]);
  }
  std::vector<glm::dvec3> uvw;
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j)
      for (int l = 0; l <= 40; ++l) uvw.emplace_back(i / 40.0, j / 40.0, l / 40.0);
  for (const glm::dvec3& m : SolidSampler(s).points(uvw))
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(m[k] >= f.bounds.lo[k] && m[k] <= f.bounds.hi[k]);
}

TEST(CertifiedFacts, SpikeBetweenTheSamplesIsInsideTheBoxes) {
  const Solid s = parsed(bumped_cube(3.0));
  const Bounds sampled = sampled_bounds(s);
  ASSERT_LT(sampled.hi.z, 1.2) << "the bump must lie between the samples for this test to mean anything";
  const SolidFacts f = solid_facts(s, true);
  const glm::dvec3 top = evaluate_point(s, 0.53, 0.5, 1.0);
  EXPECT_NEAR(top.z, 4.0, 1e-12);
  EXPECT_GE(f.bounds.hi.z, top.z);
  EXPECT_LT(f.bounds.hi.z, 4.5);  // and not much above it
  ASSERT_TRUE(f.face_bounds);
  EXPECT_GE((*f.face_bounds)[5].hi.z, top.z);  // face w=1
  for (int face : {0, 1, 2, 3}) EXPECT_GE((*f.face_bounds)[face].hi.z, evaluate_point(s, face < 2 ? face : 0.53, face < 2 ? 0.5 : face - 2, 1.0).z);
}

TEST(CertifiedFacts, BumpBetweenTheSamplesMakesTheFaceCurved) {
  // 1e-3 high: the samples of face w=1 (9x9 and 8x8 between) all lie on z = 1 within 1e-20.
  const Solid s = parsed(bumped_cube(1e-3));
  const SolidFacts f = solid_facts(s, false);
  EXPECT_FALSE(f.faces.convex_faceted);
  EXPECT_NE(f.faces.reason.find("face w=1 is curved between its samples"), std::string::npos) << f.faces.reason;
  EXPECT_FALSE(f.faces.face_planar[5]);
  EXPECT_TRUE(f.faces.face_planar[4]);
  // auto therefore runs a curved method on it (raster-newton: one solid), not planes.
  const ResolvedScene r = resolve_scene(parse_scene(scene_of(bumped_cube(1e-3))));
  EXPECT_EQ(r.solid_methods.at(0), Method::RasterNewton);
  // The same solid without the bump is a cube: planes.
  json cube = bumped_cube(0.0);
  cube["weights"]["Z"] = "w";
  EXPECT_EQ(resolve_scene(parse_scene(scene_of(cube))).solid_methods.at(0), Method::Planes);
}

TEST(CertifiedFacts, ConvexityIsDecidedBetweenTheSamples) {
  // Faces u=0, u=1 and w=0 flat, face w=1 moved in x by a narrow fold at v = 0.53: no sample of
  // any face sees it.
  json s = {{"points", {{"O", {0, 0, 0}}, {"X", {1, 0, 0}}, {"Y", {0, 1, 0}}, {"Z", {0, 0, 1}}}},
            {"weights", {{"X", "u+0.2*w*exp(-((v-0.53)*400)^2)"}, {"Y", "v"}, {"Z", "w"}}}};
  const SolidFacts f = solid_facts(parsed(s), false);
  EXPECT_FALSE(f.faces.convex_faceted) << "a fold between the samples must not pass as convex faceted";
  EXPECT_NE(f.faces.reason.find("between"), std::string::npos) << f.faces.reason;
}

TEST(CertifiedFacts, WeightSumLeavingOneBetweenTheSamplesIsRefused) {
  json s = {{"points", {{"A", {0, 0, 0}}, {"B", {1, 0, 0}}, {"C", {0, 1, 0}}, {"D", {0, 0, 1}}}},
            {"weights", {{"A", "1-u-v-w"}, {"B", "u+1e-3*exp(-((v-0.53)*4000)^2)"}, {"C", "v"}, {"D", "w"}}}};
  try {
    parse_scene(scene_of(s));
    FAIL() << "accepted a weight sum of 1.001 at v = 0.53";
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "solids[0].weights");
    EXPECT_NE(e.message().find("between the sample points"), std::string::npos) << e.message();
  }
  // Without the bump it is accepted (the polynomial sum is exactly 1).
  s["weights"]["B"] = "u";
  EXPECT_NO_THROW(parse_scene(scene_of(s)));
  // A sum that is 1 by sin² + cos² (not provable by intervals) passes on the samples.
  json trig = {{"points", {{"A", {0, 0, 0}}, {"B", {1, 0, 0}}, {"C", {0, 1, 0}}, {"D", {0, 0, 1}}}},
               {"weights", {{"A", "(1-w)*cos(u)^2"}, {"B", "(1-w)*sin(u)^2"}, {"C", "w*v"}, {"D", "w*(1-v)"}}}};
  EXPECT_NO_THROW(parse_scene(scene_of(trig)));
}

TEST(CertifiedFacts, PoleBetweenTheSamplesIsRefusedWithTheSolidNamed) {
  json s = {{"points", {{"O", {0, 0, 0}}, {"X", {1, 0, 0}}, {"Y", {0, 1, 0}}, {"Z", {0, 0, 1}}}},
            {"weights", {{"X", "u+1e-9/(v-0.53)"}, {"Y", "v"}, {"Z", "w"}}}};
  const Scene scene = parse_scene(scene_of(s));  // every sample is finite
  try {
    resolve_scene(scene);
    FAIL() << "a solid with a pole was resolved";
  } catch (const UserError& e) {
    EXPECT_EQ(e.path(), "solids[0].weights");
    EXPECT_NE(e.message().find("could not be bounded"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace tpps
